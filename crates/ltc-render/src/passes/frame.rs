use super::{texture_entry, uniform_entry, GBuffer};
use crate::Camera;
use glam::Vec3;

/// The per-frame uniform of `frame.wgsl` (group 0, binding 0).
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
    /// Width, height, 0, 0.
    pub size: [u32; 4],
}

impl FrameUniform {
    /// The uniform for a camera and frame size.
    pub fn new(camera: &Camera, width: u32, height: u32) -> Self {
        let b = camera.ray_basis(width as f32 / height as f32);
        let v4 = |v: Vec3| [v.x, v.y, v.z, 0.0];
        Self {
            camera_pos: [camera.position.x, camera.position.y, camera.position.z, 1.0],
            forward: v4(b[0]),
            right: v4(b[1]),
            up: v4(b[2]),
            size: [width, height, 0, 0],
        }
    }
}

/// Group 0 of the lighting passes: the frame uniform and the G-buffer, for compute and fragment.
pub struct FrameBindings {
    /// The layout (made once, shared by the accumulate and resolve pipelines).
    pub layout: wgpu::BindGroupLayout,
    /// The uniform buffer.
    pub uniform: wgpu::Buffer,
    bind_group: Option<wgpu::BindGroup>,
}

impl FrameBindings {
    /// Creates the layout and the uniform buffer.
    pub fn new(device: &wgpu::Device) -> Self {
        let vis = wgpu::ShaderStages::COMPUTE | wgpu::ShaderStages::FRAGMENT;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame + g-buffer"),
            entries: &[
                uniform_entry(0, vis),
                texture_entry(1, vis),
                texture_entry(2, vis),
                texture_entry(3, vis),
                texture_entry(4, vis),
            ],
        });
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniform"),
            size: std::mem::size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Self { layout, uniform, bind_group: None }
    }

    /// (Re)binds a G-buffer: call after creating or resizing it.
    pub fn bind(&mut self, device: &wgpu::Device, g: &GBuffer) {
        let view =
            |binding, v| wgpu::BindGroupEntry { binding, resource: wgpu::BindingResource::TextureView(v) };
        self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame + g-buffer"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.uniform.as_entire_binding() },
                view(1, &g.normal_roughness.1),
                view(2, &g.base_metallic.1),
                view(3, &g.emissive.1),
                view(4, &g.distance.1),
            ],
        }));
    }

    /// The bind group of the last [`FrameBindings::bind`].
    ///
    /// # Panics
    /// If no G-buffer was bound yet.
    pub fn bind_group(&self) -> &wgpu::BindGroup {
        self.bind_group.as_ref().expect("FrameBindings::bind must be called before encoding")
    }
}
