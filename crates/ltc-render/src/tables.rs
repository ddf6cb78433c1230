//! The LTC tables on the GPU: one storage buffer holding both tables in interpolation form,
//! and a uniform describing them (the layout `shaders/ltc.wgsl` reads).

use ltc_fit::{Interpolation, LtcTable};
use wgpu::util::DeviceExt;

/// The uniform of `ltc.wgsl` (`LtcTableInfo`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct LtcTableInfo {
    pub(crate) dims: [u32; 4],
    pub(crate) params: [f32; 4],
}

/// Both LTC tables uploaded once, with the bind group layout (group 1) the lighting passes use.
pub struct LtcGpuTables {
    /// Layout of group 1.
    pub layout: wgpu::BindGroupLayout,
    /// Group 1.
    pub bind_group: wgpu::BindGroup,
}

impl LtcGpuTables {
    /// Uploads the tables the crate embeds ([`ltc_fit::embedded_table`]).
    pub fn embedded(device: &wgpu::Device) -> Self {
        Self::new(
            device,
            &ltc_fit::embedded_table(ltc_fit::Lobe::Specular),
            &ltc_fit::embedded_table(ltc_fit::Lobe::Diffuse),
        )
    }

    /// Uploads a specular and a diffuse table of the same size.
    ///
    /// # Panics
    /// If the two tables differ in size (they come from one fit).
    pub fn new(device: &wgpu::Device, specular: &LtcTable, diffuse: &LtcTable) -> Self {
        let vis = wgpu::ShaderStages::COMPUTE | wgpu::ShaderStages::FRAGMENT;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ltc tables"),
            entries: &[crate::passes::uniform_entry(0, vis), crate::passes::storage_entry(1, vis, true)],
        });
        let bind_group = Self::bind(device, &layout, specular, diffuse);
        Self { layout, bind_group }
    }

    /// Replaces the tables (any size the fitter writes), keeping the layout the pipelines use.
    ///
    /// # Panics
    /// If the two tables differ in size.
    pub fn replace(&mut self, device: &wgpu::Device, specular: &LtcTable, diffuse: &LtcTable) {
        self.bind_group = Self::bind(device, &self.layout, specular, diffuse);
    }

    fn bind(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        specular: &LtcTable,
        diffuse: &LtcTable,
    ) -> wgpu::BindGroup {
        assert_eq!(
            (specular.n_roughness(), specular.n_theta()),
            (diffuse.n_roughness(), diffuse.n_theta()),
            "the specular and diffuse tables must have one size"
        );
        let spec = specular.interpolation_form();
        let mut nodes: Vec<f32> = spec.iter().flatten().copied().collect();
        let diffuse_offset = (nodes.len() / 4) as u32;
        nodes.extend(diffuse.interpolation_form().iter().flatten());
        let info = LtcTableInfo {
            dims: [
                specular.n_roughness() as u32,
                specular.n_theta() as u32,
                u32::from(specular.interpolation() == Interpolation::AlphaFactored),
                diffuse_offset,
            ],
            params: [specular.alpha_min() as f32, 0.0, 0.0, 0.0],
        };
        let info_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("ltc table info"),
            contents: bytemuck::bytes_of(&info),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let node_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("ltc table nodes"),
            contents: bytemuck::cast_slice(&nodes),
            usage: wgpu::BufferUsages::STORAGE,
        });
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("ltc tables"),
            layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: info_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: node_buf.as_entire_binding() },
            ],
        })
    }
}
