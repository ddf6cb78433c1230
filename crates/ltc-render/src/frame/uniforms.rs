//! The per-frame uniform of the lighting passes (group 0 with the G-buffer), and [`Uploads`]:
//! how every per-frame uniform reaches the GPU *inside the command encoder*, so that frames
//! recorded one after another into one encoder each see their own camera and settings.

use super::{storage_entry, texture_entry, uniform_entry, GBuffer, CLUSTERS_X, CLUSTERS_Y, CLUSTERS_Z};
use crate::Camera;
use glam::Vec3;
use wgpu::util::DeviceExt;

/// The per-frame uniform of `frame.wgsl` (`Frame`, group 0, binding 0).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameUniform {
    /// Camera position (xyz).
    pub camera_pos: [f32; 4],
    /// Unit view direction.
    pub forward: [f32; 4],
    /// Right vector scaled by tan(fov/2)·aspect: the ray at NDC x = 1 is forward + right.
    pub right: [f32; 4],
    /// Up vector scaled by tan(fov/2).
    pub up: [f32; 4],
    /// Width, height, orthographic (1) or perspective (0), 0.
    pub size: [u32; 4],
    /// The cluster grid's pixel-to-cluster map: tiles per pixel in x and y, and the depth slice
    /// as log2(depth) z − w (z, w), as the light assignment's grid has it.
    pub cluster_map: [f32; 4],
}

impl FrameUniform {
    /// Makes the uniform for a camera and frame size.
    ///
    /// ```
    /// let u = ltc_render::frame::FrameUniform::new(&ltc_render::Scene::sphere_grid().camera, 64, 32);
    /// assert_eq!(u.size, [64, 32, 0, 0]);
    /// ```
    pub fn new(camera: &Camera, width: u32, height: u32) -> Self {
        let b = camera.ray_basis(width as f32 / height as f32);
        let v4 = |v: Vec3| [v.x, v.y, v.z, 0.0];
        Self {
            camera_pos: [camera.position.x, camera.position.y, camera.position.z, 1.0],
            forward: v4(b[0]),
            right: v4(b[1]),
            up: v4(b[2]),
            size: [width, height, u32::from(camera.is_orthographic()), 0],
            cluster_map: cluster_map(camera, (width, height)),
        }
    }
}

/// The near plane of the cluster grid's exponential slices: the camera's, or for an orthographic
/// camera whose near plane is at 0 a small positive one.
pub(crate) fn slicing_near(camera: &Camera) -> f32 {
    match camera.projection {
        crate::Projection::Perspective => camera.near,
        crate::Projection::Orthographic { .. } => camera.near.max(camera.far * 1e-4),
    }
}

/// Returns the cluster grid's pixel-to-cluster map for a camera and frame size (`ClusterGrid.slicing`
/// and `Frame.cluster_map`; `pixel_cluster` and `depth_slice` in `clusters.wgsl`): tiles per pixel
/// in x and y, and the depth slice as log2(depth) z − w.
pub(crate) fn cluster_map(camera: &Camera, size: (u32, u32)) -> [f32; 4] {
    let near = slicing_near(camera);
    let slices_per_log2 = CLUSTERS_Z as f32 / (camera.far / near).log2();
    [
        CLUSTERS_X as f32 / size.0 as f32,
        CLUSTERS_Y as f32 / size.1 as f32,
        slices_per_log2,
        near.log2() * slices_per_log2,
    ]
}

/// What every frame binds, made once per renderer: the bind group layouts of the frame's
/// resources — group 0 (the frame uniform and the four G-buffer textures, for compute and
/// fragment), the lighting pass's sums and light list, the resolve's settings and sums, the
/// light assignment's group — and the per-frame uniform buffers. The passes build their
/// pipelines on these layouts; [`crate::FrameTargets`] and [`crate::LightSet`] bind their
/// resources to them.
pub struct FrameInputs {
    pub(crate) layout: wgpu::BindGroupLayout,
    pub(crate) uniform: wgpu::Buffer,
    /// Group 2 of the lighting pass: the sums, read-write.
    pub(crate) sums_layout: wgpu::BindGroupLayout,
    /// Group 3 of the lighting pass: the light list (a batch window at a dynamic offset, the
    /// batch's uniform, the cluster grid and lists, every light and every direction entry).
    pub(crate) lights_layout: wgpu::BindGroupLayout,
    /// Group 0 of the light assignment.
    pub(crate) assign_layout: wgpu::BindGroupLayout,
    /// Group 2 of the resolve pass: its settings and the sums, read-only.
    pub(crate) resolve_layout: wgpu::BindGroupLayout,
    /// The resolve pass's settings.
    pub(crate) resolve_uniform: wgpu::Buffer,
    radiance_format: wgpu::TextureFormat,
}

impl FrameInputs {
    /// Creates the layouts and the uniform buffers.
    pub fn new(device: &wgpu::Device) -> Self {
        let vis = wgpu::ShaderStages::COMPUTE | wgpu::ShaderStages::FRAGMENT;
        let float = wgpu::TextureSampleType::Float { filterable: false };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame + g-buffer"),
            entries: &[
                uniform_entry(0, vis),
                texture_entry(1, vis, float),
                texture_entry(2, vis, float),
                texture_entry(3, vis, float),
                texture_entry(4, vis, wgpu::TextureSampleType::Uint),
            ],
        });
        let uniform = |label, size: usize| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let c = wgpu::ShaderStages::COMPUTE;
        let f = wgpu::ShaderStages::FRAGMENT;
        let sums_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lighting sums"),
            entries: &[storage_entry(0, c, false)],
        });
        let dynamic_uniform = |binding, size: u64| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: c,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: true,
                min_binding_size: wgpu::BufferSize::new(size),
            },
            count: None,
        };
        let lights_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lighting lights"),
            entries: &[
                dynamic_uniform(0, super::BATCH_BYTES),
                dynamic_uniform(1, std::mem::size_of::<super::BatchUniform>() as u64),
                storage_entry(2, c, true),
                storage_entry(3, c, true),
                storage_entry(4, c, true),
                storage_entry(5, c, true),
                storage_entry(6, c, true),
                storage_entry(7, c, true),
            ],
        });
        let assign_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("light assignment"),
            entries: &[
                storage_entry(0, c, true),
                storage_entry(1, c, true),
                storage_entry(2, c, false),
                storage_entry(3, c, false),
                storage_entry(4, c, false),
                storage_entry(5, c, false),
                storage_entry(6, c, false),
                storage_entry(7, c, true),
            ],
        });
        let resolve_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("resolve"),
            entries: &[uniform_entry(0, f), storage_entry(1, f, true)],
        });
        Self {
            layout,
            uniform: uniform("frame uniform", std::mem::size_of::<FrameUniform>()),
            sums_layout,
            lights_layout,
            assign_layout,
            resolve_layout,
            resolve_uniform: uniform("resolve settings", std::mem::size_of::<ResolveUniform>()),
            radiance_format: super::radiance_format(device),
        }
    }

    /// Returns the HDR radiance target's format on this device: [`super::RADIANCE_FORMAT`], or
    /// [`super::RADIANCE_FORMAT_FALLBACK`] where the device cannot render to it.
    pub fn radiance_format(&self) -> wgpu::TextureFormat {
        self.radiance_format
    }

    /// Returns the layout of group 0.
    pub fn layout(&self) -> &wgpu::BindGroupLayout {
        &self.layout
    }

    /// Group 0 for a G-buffer.
    pub(crate) fn bind(&self, device: &wgpu::Device, g: &GBuffer) -> wgpu::BindGroup {
        let view =
            |binding, v| wgpu::BindGroupEntry { binding, resource: wgpu::BindingResource::TextureView(v) };
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame + g-buffer"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.uniform.as_entire_binding() },
                view(1, &g.normal_roughness.1),
                view(2, &g.base_metallic.1),
                view(3, &g.emissive.1),
                view(4, &g.distance.1),
            ],
        })
    }
}

/// The resolve's settings (`Resolve` in `resolve.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct ResolveUniform {
    /// Shading mode, view, tone map, 0.
    pub(crate) flags: [u32; 4],
    /// Exposure, heat scale, the largest radiance, 0.
    pub(crate) params: [f32; 4],
}

/// The uniform contents of one frame, gathered by the passes and recorded into the frame's
/// command encoder as copies from one staging buffer, ahead of the passes that read them.
///
/// `queue.write_buffer` would apply every write before the whole submission, so two frames
/// recorded into one encoder would both see the last one's settings; copies in the encoder
/// keep each frame's own.
#[derive(Default)]
pub(crate) struct Uploads<'a> {
    data: Vec<u8>,
    copies: Vec<(u64, &'a wgpu::Buffer, u64)>,
}

impl<'a> Uploads<'a> {
    /// Queues `bytes` for the start of `target`.
    pub(crate) fn write(&mut self, target: &'a wgpu::Buffer, bytes: &[u8]) {
        let offset = self.data.len() as u64;
        self.data.extend_from_slice(bytes);
        // Copy offsets and sizes are multiples of 4.
        self.data.resize(self.data.len().next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT as usize), 0);
        self.copies.push((
            offset,
            target,
            (bytes.len() as u64).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT),
        ));
    }

    /// Records the copies into `encoder`.
    pub(crate) fn record(self, device: &wgpu::Device, encoder: &mut wgpu::CommandEncoder) {
        if self.copies.is_empty() {
            return;
        }
        let staging = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("frame uniforms"),
            contents: &self.data,
            usage: wgpu::BufferUsages::COPY_SRC,
        });
        for (offset, target, size) in self.copies {
            encoder.copy_buffer_to_buffer(&staging, offset, target, 0, size);
        }
    }
}
