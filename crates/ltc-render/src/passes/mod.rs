//! The four passes of a frame, in order. Each owns its pipelines, built once on the layouts of
//! [`crate::frame::FrameInputs`], and is encoded per frame into any command encoder over a
//! [`crate::frame::Frame`]. The passes know the frame's resources; the frame knows no pass.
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

#[cfg(test)]
pub(crate) use gbuffer::CameraUniform;
pub use gbuffer::GBufferPass;
pub use light_assign::LightAssignPass;
#[doc(hidden)]
pub use lighting::LightFetch;
pub use lighting::{KernelTypes, LightingPass};
pub use resolve::ResolvePass;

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
