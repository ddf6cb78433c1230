//! The frame model: what a frame's GPU resources are, grouped by how long they live.
//!
//! | type | lives as long as | holds |
//! |---|---|---|
//! | [`FrameInputs`] | the renderer | group 0's layout and the frame uniform |
//! | [`FrameTargets`] | a frame size ([`crate::Renderer::resize`]) | G-buffer, per-pixel sums, radiance, display |
//! | [`LightSet`] | a light list ([`crate::Renderer::set_lights`]) | lights, brute-force batches, cluster lists |
//!
//! The passes ([`crate::passes`]) take a [`Frame`]: the targets, the light set and the tables
//! one frame is made of. The per-frame uniforms (camera, settings, cluster grid) are recorded
//! into the frame's own command encoder, so a frame never sees another frame's settings.

mod light_set;
mod targets;
mod uniforms;

#[cfg(test)]
pub(crate) use light_set::BatchUniform;
pub use light_set::LightSet;
pub(crate) use light_set::{BATCH_BYTES, INITIAL_CLUSTER_CAPACITY};
pub(crate) use targets::check_size;
pub use targets::{FrameTargets, PixelSums, SUM_BYTES_PER_PIXEL};
pub(crate) use uniforms::Uploads;
pub use uniforms::{FrameInputs, FrameUniform};

/// What one frame's passes read and write.
#[derive(Clone, Copy)]
pub struct Frame<'a> {
    /// The size-dependent targets.
    pub targets: &'a FrameTargets,
    /// The light list.
    pub lights: &'a LightSet,
    /// The LTC tables (group 1).
    pub tables: &'a crate::LtcGpuTables,
}
