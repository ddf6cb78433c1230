//! The frame model: what a frame's GPU resources are, grouped by how long they live, with the
//! bind group layouts they are bound with.
//!
//! | type | lives as long as | holds |
//! |---|---|---|
//! | [`FrameInputs`] | the renderer | every bind group layout of the frame's resources, the frame and resolve uniforms |
//! | [`FrameTargets`] | a frame size ([`crate::Renderer::resize`]) | G-buffer, per-pixel sums, radiance, display |
//! | [`LightSet`] | a light list ([`crate::Renderer::set_lights`]) | lights, brute-force batches, cluster grid and lists, the wide lights' batches ([`wide_lights`]) |
//!
//! The passes ([`crate::passes`]) build their pipelines on these layouts and take a [`Frame`]:
//! the inputs, targets, light set and tables one frame is made of; nothing here knows the
//! passes. The per-frame uniforms (camera, settings, cluster grid) are recorded into the
//! frame's own command encoder, so a frame never sees another frame's settings.

mod bindings;
mod light_set;
mod readback;
mod targets;
mod uniforms;
pub mod wide_lights;

pub(crate) use bindings::{buffer_entry, storage_entry, texture_entry, uniform_entry};
pub(crate) use light_set::{
    AreaWindows, BatchUniform, ClusterStatsRaw, GridUniform, BATCH_BYTES, INITIAL_CLUSTER_CAPACITY,
};
pub use light_set::{ClusterStats, LightSet, BATCH_SIZE, CLUSTERS_X, CLUSTERS_Y, CLUSTERS_Z};
pub use readback::{DisplayTarget, GBufferTargets, RadianceTarget, SumsBuffer, TargetReadback};
pub(crate) use targets::{check_size, radiance_format};
pub use targets::{
    FrameTargets, GBuffer, PixelSums, BASE_METALLIC_FORMAT, DEPTH_FORMAT, DISTANCE_FORMAT, EMISSIVE_FORMAT,
    NORMAL_ROUGHNESS_FORMAT, RADIANCE_FORMAT, RADIANCE_FORMAT_FALLBACK, SUM_BYTES_PER_PIXEL,
};
pub(crate) use uniforms::{cluster_map, slicing_near, ResolveUniform, Uploads};
pub use uniforms::{FrameInputs, FrameUniform};

/// What one frame's passes read and write.
#[derive(Clone, Copy)]
pub struct Frame<'a> {
    /// The layouts and per-frame uniforms.
    pub inputs: &'a FrameInputs,
    /// The size-dependent targets.
    pub targets: &'a FrameTargets,
    /// The light list.
    pub lights: &'a LightSet,
    /// The LTC tables (group 1).
    pub tables: &'a crate::LtcGpuTables,
}
