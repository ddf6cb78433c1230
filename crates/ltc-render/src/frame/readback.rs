//! What a frame's targets read back as: [`crate::Renderer::read`] takes one of these and
//! returns its data.

use super::{FrameTargets, PixelSums, RADIANCE_FORMAT};
use crate::readback::{f16s, f32s, read_texture};
use crate::RenderError;

/// A frame target that reads back from the GPU as `Data` (blocking until the GPU is done).
///
/// ```no_run
/// # fn f(r: &ltc_render::Renderer, d: &wgpu::Device, q: &wgpu::Queue) -> Result<(), ltc_render::RenderError> {
/// use ltc_render::frame::{DisplayTarget, RadianceTarget, SumsBuffer};
/// let rgba: Vec<[f32; 4]> = r.read(d, q, RadianceTarget)?;
/// let bytes: Vec<u8> = r.read(d, q, DisplayTarget)?;
/// let tested: Vec<u32> = r.read(d, q, SumsBuffer)?.iter().map(|s| s.lights_tested).collect();
/// # Ok(()) }
/// ```
pub trait TargetReadback {
    /// What the target reads back as.
    type Data;
    /// Reads the target of `targets` back.
    fn read(
        &self,
        targets: &FrameTargets,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Self::Data, RenderError>;
}

/// Linear radiance of the last frame, RGBA per pixel, rows top to bottom (half floats widened
/// where the device keeps radiance in [`super::RADIANCE_FORMAT_FALLBACK`]).
#[derive(Clone, Copy, Debug)]
pub struct RadianceTarget;

impl TargetReadback for RadianceTarget {
    type Data = Vec<[f32; 4]>;
    fn read(
        &self,
        t: &FrameTargets,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Self::Data, RenderError> {
        let texture = t.radiance_texture();
        let values = if texture.format() == RADIANCE_FORMAT {
            f32s(&read_texture(device, queue, texture, 16)?)
        } else {
            f16s(&read_texture(device, queue, texture, 8)?)
        };
        Ok(values.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect())
    }
}

/// The display target's bytes (4 per pixel), rows top to bottom.
#[derive(Clone, Copy, Debug)]
pub struct DisplayTarget;

impl TargetReadback for DisplayTarget {
    type Data = Vec<u8>;
    fn read(
        &self,
        t: &FrameTargets,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Self::Data, RenderError> {
        read_texture(device, queue, t.display_texture(), 4)
    }
}

/// The per-pixel sums of the last frame, rows top to bottom: the lights the clustered loop
/// tested at each pixel are their `lights_tested` (0 after a brute-force frame).
#[derive(Clone, Copy, Debug)]
pub struct SumsBuffer;

impl TargetReadback for SumsBuffer {
    type Data = Vec<PixelSums>;
    fn read(
        &self,
        t: &FrameTargets,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Self::Data, RenderError> {
        let f = f32s(&crate::readback::read_buffer(device, queue, &t.sums)?);
        Ok(f.chunks_exact(8)
            .map(|c| PixelSums {
                specular: [c[0], c[1], c[2]],
                diffuse: [c[4], c[5], c[6]],
                lights_tested: c[7] as u32,
            })
            .collect())
    }
}

/// The G-buffer of the last frame, decoded.
#[derive(Clone, Copy, Debug)]
pub struct GBufferTargets;

impl TargetReadback for GBufferTargets {
    type Data = crate::cpu::GBufferData;
    fn read(
        &self,
        t: &FrameTargets,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Self::Data, RenderError> {
        let four = |v: Vec<f32>| v.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect::<Vec<_>>();
        let g = t.gbuffer();
        let (width, height) = t.size();
        Ok(crate::cpu::GBufferData {
            width,
            height,
            normal_roughness: four(f16s(&read_texture(device, queue, &g.normal_roughness.0, 8)?)),
            base_metallic: four(f16s(&read_texture(device, queue, &g.base_metallic.0, 8)?)),
            emissive: four(f16s(&read_texture(device, queue, &g.emissive.0, 8)?)),
            distance: f32s(&read_texture(device, queue, &g.distance.0, 4)?),
        })
    }
}
