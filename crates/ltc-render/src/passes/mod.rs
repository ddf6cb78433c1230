//! The three passes of a frame. Each owns its pipelines and bind group layouts, is created once
//! and encoded per frame into any command encoder.
//!
//! 1. [`GBufferPass`]: instanced meshes → normal + roughness, base colour + metallic, emissive,
//!    distance along the ray.
//! 2. [`AccumulatePass`]: per pixel, the per-light sums of Eq. 27 (LTC), Eq. 28 (BRDF) or the
//!    floor, in batches of lights added into one storage buffer.
//!    [`ClusterPass`] is its clustered form: a light-assignment pass and a loop over the pixel's
//!    cluster only.
//! 3. [`ResolvePass`]: sums → radiance (HDR target) and a tone-mapped display target.

mod accumulate;
mod clusters;
mod frame;
mod gbuffer;
mod resolve;

pub use accumulate::{AccumulatePass, LightBuffer, ShadingMode, BATCH_SIZE};
pub use clusters::{ClusterBindings, ClusterPass, ClusterStats, CLUSTERS_X, CLUSTERS_Y, CLUSTERS_Z};
pub use frame::{FrameBindings, FrameUniform};
pub use gbuffer::{target as gbuffer_target, GBuffer, GBufferPass};
pub use resolve::{Culling, ResolvePass, ResolveSettings, ToneMap, View};

pub(crate) fn uniform_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

pub(crate) fn storage_entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
    read_only: bool,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

pub(crate) fn texture_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A compute pipeline of an entry point.
pub(crate) fn compute_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    entry: &str,
) -> wgpu::ComputePipeline {
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: Some(layout),
        module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        cache: None,
    })
}

/// One compute pipeline per shading mode, entry points `<prefix>_ltc`, `_brdf` and `_floor`.
pub(crate) struct ModePipelines {
    ltc: wgpu::ComputePipeline,
    brdf: wgpu::ComputePipeline,
    floor: wgpu::ComputePipeline,
}

impl ModePipelines {
    pub(crate) fn new(
        device: &wgpu::Device,
        layout: &wgpu::PipelineLayout,
        module: &wgpu::ShaderModule,
        prefix: &str,
    ) -> Self {
        let make = |mode: ShadingMode| {
            compute_pipeline(device, layout, module, &format!("{prefix}_{}", mode.name()))
        };
        Self { ltc: make(ShadingMode::Ltc), brdf: make(ShadingMode::Brdf), floor: make(ShadingMode::Floor) }
    }

    pub(crate) fn get(&self, mode: ShadingMode) -> &wgpu::ComputePipeline {
        match mode {
            ShadingMode::Ltc => &self.ltc,
            ShadingMode::Brdf => &self.brdf,
            ShadingMode::Floor => &self.floor,
        }
    }
}
