//! [`FrameTargets`]: everything whose size is the frame's.

use super::FrameInputs;
use crate::passes::{target, GBuffer, LightingPass, ResolvePass};
use crate::RenderError;

/// Bytes of per-pixel sums: a specular and a diffuse `vec4<f32>`.
pub const SUM_BYTES_PER_PIXEL: u64 = 32;

/// The per-pixel sums of one pixel, as the lighting pass leaves them for the resolve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelSums {
    /// The specular sum (LTC: Σ of Eq. 27's specular terms; BRDF: Σ f_s E n·l).
    pub specular: [f32; 3],
    /// The diffuse sum (LTC: Eq. 27's diffuse terms; BRDF: Σ (f_d / c) E n·l; floor: Σ E n·l).
    pub diffuse: [f32; 3],
    /// Lights the clustered loop tested at this pixel (0 for the brute-force loop).
    pub lights_tested: u32,
}

/// The size-dependent targets of a frame: the G-buffer, the per-pixel sums, the HDR radiance
/// and the display target, with the bind groups that read or write them. [`crate::Renderer::resize`]
/// rebuilds them and nothing else.
pub struct FrameTargets {
    size: (u32, u32),
    pub(crate) gbuffer: GBuffer,
    pub(crate) sums: wgpu::Buffer,
    pub(crate) radiance: (wgpu::Texture, wgpu::TextureView),
    pub(crate) display: (wgpu::Texture, wgpu::TextureView),
    /// Group 0 of the lighting and resolve passes.
    pub(crate) frame_group: wgpu::BindGroup,
    /// Group 2 of the lighting pass (sums, read-write).
    pub(crate) sums_group: wgpu::BindGroup,
    /// Group 2 of the resolve pass (its settings and the sums, read-only).
    pub(crate) resolve_group: wgpu::BindGroup,
}

/// Checks that a frame of `size` fits the device: its textures and its sums' storage binding.
pub(crate) fn check_size(device: &wgpu::Device, size: (u32, u32)) -> Result<(), RenderError> {
    let l = device.limits();
    let max = l.max_texture_dimension_2d;
    if size.0 == 0 || size.1 == 0 || size.0 > max || size.1 > max {
        return Err(RenderError::FrameSize { width: size.0, height: size.1, max });
    }
    let bytes = u64::from(size.0) * u64::from(size.1) * SUM_BYTES_PER_PIXEL;
    let limit = l.max_storage_buffer_binding_size.min(l.max_buffer_size);
    if bytes > limit {
        return Err(RenderError::FrameTooLargeForSums { width: size.0, height: size.1, bytes, limit });
    }
    Ok(())
}

impl FrameTargets {
    /// Allocates the targets of a frame size and binds them to the passes' layouts.
    pub(crate) fn new(
        device: &wgpu::Device,
        size: (u32, u32),
        display_format: wgpu::TextureFormat,
        inputs: &FrameInputs,
        lighting: &LightingPass,
        resolve: &ResolvePass,
    ) -> Result<Self, RenderError> {
        check_size(device, size)?;
        let gbuffer = GBuffer::new(device, size);
        let sums = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("per-pixel light sums"),
            size: u64::from(size.0) * u64::from(size.1) * SUM_BYTES_PER_PIXEL,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Ok(Self {
            size,
            frame_group: inputs.bind(device, &gbuffer),
            sums_group: lighting.bind_sums(device, &sums),
            resolve_group: resolve.bind_sums(device, &sums),
            radiance: target(device, "radiance", size, resolve.radiance_format()),
            display: target(device, "display", size, display_format),
            gbuffer,
            sums,
        })
    }

    /// Width and height in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// The G-buffer (for callers that fill it with their own pass).
    pub fn gbuffer(&self) -> &GBuffer {
        &self.gbuffer
    }

    /// The per-pixel sums buffer (two `vec4<f32>` per pixel, rows top to bottom).
    pub fn sums_buffer(&self) -> &wgpu::Buffer {
        &self.sums
    }

    /// The HDR radiance target (linear, before exposure).
    pub fn radiance_texture(&self) -> &wgpu::Texture {
        &self.radiance.0
    }

    /// The tone-mapped display target.
    pub fn display_texture(&self) -> &wgpu::Texture {
        &self.display.0
    }

    /// The display target's view.
    pub fn display_view(&self) -> &wgpu::TextureView {
        &self.display.1
    }

    /// Reads the sums of the last frame back (blocks).
    pub fn read_sums(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Vec<PixelSums>, RenderError> {
        let f = crate::readback::f32s(&crate::readback::read_buffer(device, queue, &self.sums)?);
        Ok(f.chunks_exact(8)
            .map(|c| PixelSums {
                specular: [c[0], c[1], c[2]],
                diffuse: [c[4], c[5], c[6]],
                lights_tested: c[7] as u32,
            })
            .collect())
    }
}
