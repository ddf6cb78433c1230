//! The four passes of a frame, in order. Each owns its pipelines and bind group layouts, is
//! created once and encoded per frame into any command encoder.
//!
//! 1. [`GBufferPass`] (fragment): instanced meshes → normal + roughness, base colour +
//!    metallic, emissive + occlusion, distance along the camera ray.
//! 2. [`LightAssignPass`] (compute, clustered loop only): per-cluster light lists (count,
//!    prefix sum, fill) over a 32 × 18 × 48 froxel grid.
//! 3. [`LightingPass`] (compute): per pixel, the loop over the lights, written once and
//!    specialised per [`crate::ShadingMode`] (Eq. 27, Eq. 28 or the floor) and
//!    [`crate::LightLoop`] (every light in batches, or the pixel's cluster) by
//!    pipeline-overridable constants; it adds the per-pixel sums.
//! 4. [`ResolvePass`] (fragment, full screen): sums → radiance (HDR target) and a tone-mapped
//!    display target.

mod gbuffer;
mod light_assign;
mod lighting;
mod resolve;

pub use gbuffer::{
    target, GBuffer, GBufferPass, BASE_METALLIC_FORMAT, DEPTH_FORMAT, DISTANCE_FORMAT, EMISSIVE_FORMAT,
    NORMAL_ROUGHNESS_FORMAT,
};
pub use light_assign::{ClusterStats, LightAssignPass, CLUSTERS_X, CLUSTERS_Y, CLUSTERS_Z};
pub use lighting::{LightFetch, LightingPass, BATCH_SIZE};
pub use resolve::{ResolvePass, RADIANCE_FORMAT, RADIANCE_FORMAT_FALLBACK};
// The structs that mirror WGSL structs, for the layout test in `shaders.rs`.
#[cfg(test)]
pub(crate) use {
    gbuffer::CameraUniform, light_assign::ClusterStatsRaw, light_assign::GridUniform, resolve::ResolveUniform,
};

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

pub(crate) fn texture_entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
    sample_type: wgpu::TextureSampleType,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Texture {
            sample_type,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A bind group entry over a whole buffer.
pub(crate) fn buffer_entry(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry { binding, resource: buffer.as_entire_binding() }
}

/// A compute pipeline of an entry point, with pipeline-overridable constants.
pub(crate) fn compute_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    entry: &str,
    constants: &[(&str, f64)],
) -> wgpu::ComputePipeline {
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: Some(layout),
        module,
        entry_point: Some(entry),
        compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
        cache: None,
    })
}
