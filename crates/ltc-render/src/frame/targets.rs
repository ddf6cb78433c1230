//! [`FrameTargets`]: everything whose size is the frame's.

use super::{buffer_entry, FrameInputs};
use crate::RenderError;

/// G-buffer formats, in attachment order.
pub const NORMAL_ROUGHNESS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Linear base colour and metallic. Half floats, so that every reader decodes the same bits
/// (8-bit sRGB decoding differs by ~0.1 % between drivers).
pub const BASE_METALLIC_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Emissive radiance.
pub const EMISSIVE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Distance from the camera along the pixel's ray (0: no surface), as the bits of an f32:
/// R32Uint is renderable on every backend (R32Float is not on OpenGL ES), and keeps every bit.
pub const DISTANCE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
/// Depth buffer.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The G-buffer textures of one frame size (28 bytes per pixel, plus depth).
pub struct GBuffer {
    /// Normal (xyz, world) and perceptual roughness.
    pub normal_roughness: (wgpu::Texture, wgpu::TextureView),
    /// Linear base colour and metallic.
    pub base_metallic: (wgpu::Texture, wgpu::TextureView),
    /// Emissive radiance.
    pub emissive: (wgpu::Texture, wgpu::TextureView),
    /// Distance along the camera ray; 0 where nothing was drawn.
    pub distance: (wgpu::Texture, wgpu::TextureView),
    /// Depth.
    pub depth: (wgpu::Texture, wgpu::TextureView),
    /// Size in pixels.
    pub size: (u32, u32),
}

/// A 2D render-attachment texture that passes can read and copy back, and its view.
pub(crate) fn target(
    device: &wgpu::Device,
    label: &str,
    size: (u32, u32),
    format: wgpu::TextureFormat,
) -> (wgpu::Texture, wgpu::TextureView) {
    let t = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let v = t.create_view(&wgpu::TextureViewDescriptor::default());
    (t, v)
}

impl GBuffer {
    /// Allocates a G-buffer.
    pub fn new(device: &wgpu::Device, size: (u32, u32)) -> Self {
        Self {
            normal_roughness: target(device, "gbuffer normal+roughness", size, NORMAL_ROUGHNESS_FORMAT),
            base_metallic: target(device, "gbuffer base+metallic", size, BASE_METALLIC_FORMAT),
            emissive: target(device, "gbuffer emissive", size, EMISSIVE_FORMAT),
            distance: target(device, "gbuffer distance", size, DISTANCE_FORMAT),
            depth: target(device, "gbuffer depth", size, DEPTH_FORMAT),
            size,
        }
    }
}

/// Format of the HDR radiance target.
pub const RADIANCE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// The radiance target's format on devices that cannot render to [`RADIANCE_FORMAT`] (OpenGL ES).
pub const RADIANCE_FORMAT_FALLBACK: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// [`RADIANCE_FORMAT`] where the device can render to it, else [`RADIANCE_FORMAT_FALLBACK`]:
/// a device (unlike an adapter) does not say which formats it renders to, so a one-texel target
/// is tried inside an error scope.
pub(crate) fn radiance_format(device: &wgpu::Device) -> wgpu::TextureFormat {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    drop(target(device, "radiance format probe", (1, 1), RADIANCE_FORMAT));
    match pollster::block_on(scope.pop()) {
        None => RADIANCE_FORMAT,
        Some(_) => RADIANCE_FORMAT_FALLBACK,
    }
}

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
    /// Allocates the targets of a frame size and binds them to the layouts of `inputs`.
    pub(crate) fn new(
        device: &wgpu::Device,
        size: (u32, u32),
        display_format: wgpu::TextureFormat,
        inputs: &FrameInputs,
    ) -> Result<Self, RenderError> {
        check_size(device, size)?;
        let gbuffer = GBuffer::new(device, size);
        let sums = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("per-pixel light sums"),
            size: u64::from(size.0) * u64::from(size.1) * SUM_BYTES_PER_PIXEL,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let sums_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("lighting sums"),
            layout: &inputs.sums_layout,
            entries: &[buffer_entry(0, &sums)],
        });
        let resolve_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("resolve"),
            layout: &inputs.resolve_layout,
            entries: &[buffer_entry(0, &inputs.resolve_uniform), buffer_entry(1, &sums)],
        });
        Ok(Self {
            size,
            frame_group: inputs.bind(device, &gbuffer),
            sums_group,
            resolve_group,
            radiance: target(device, "radiance", size, inputs.radiance_format()),
            display: target(device, "display", size, display_format),
            gbuffer,
            sums,
        })
    }

    /// Returns the width and height in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Returns the G-buffer (for callers that fill it with their own pass).
    pub fn gbuffer(&self) -> &GBuffer {
        &self.gbuffer
    }

    /// Returns the per-pixel sums buffer (two `vec4<f32>` per pixel, rows top to bottom).
    pub fn sums_buffer(&self) -> &wgpu::Buffer {
        &self.sums
    }

    /// Returns the HDR radiance target (linear, before exposure).
    pub fn radiance_texture(&self) -> &wgpu::Texture {
        &self.radiance.0
    }

    /// Returns the tone-mapped display target.
    pub fn display_texture(&self) -> &wgpu::Texture {
        &self.display.0
    }

    /// Returns the display target's view.
    pub fn display_view(&self) -> &wgpu::TextureView {
        &self.display.1
    }
}
