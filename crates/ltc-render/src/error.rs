//! The renderer's errors: each one is a sentence a user can act on.

/// What can go wrong in `ltc-render`.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No adapter matched (no GPU driver and no software Vulkan driver).
    #[error(
        "no graphics adapter found ({0}); on a machine without a GPU driver install Mesa's lavapipe \
         (Debian/Ubuntu: `apt-get install mesa-vulkan-drivers libvulkan1`), or pick one with \
         WGPU_BACKEND / WGPU_ADAPTER_NAME"
    )]
    NoAdapter(String),
    /// The adapter refused to create a device.
    #[error("the adapter `{adapter}` could not create a device: {reason}")]
    Device {
        /// Adapter name.
        adapter: String,
        /// wgpu's reason.
        reason: String,
    },
    /// The light list does not fit what the device can bind.
    #[error(
        "{count} lights need {bytes} bytes of light storage, over this device's limit of {limit} bytes \
         (at most {max} lights); split the list or use fewer lights"
    )]
    TooManyLights {
        /// Lights asked for.
        count: usize,
        /// Bytes they need.
        bytes: u64,
        /// The device's limit.
        limit: u64,
        /// Most lights that fit.
        max: usize,
    },
    /// An image size of zero or over the device's texture limit.
    #[error("a frame of {width}×{height} is not possible on this device (1..={max} per side)")]
    FrameSize {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
        /// The device's limit.
        max: u32,
    },
    /// The device lacks a capability the renderer needs.
    #[error("this device cannot run the renderer: {0}")]
    Unsupported(String),
    /// wgpu reported a validation error.
    #[error("GPU validation error: {0}")]
    Validation(String),
    /// Reading a result back from the GPU failed.
    #[error("reading back from the GPU failed: {0}")]
    Readback(String),
    /// Writing an output file failed.
    #[error("{path}: {reason}")]
    Output {
        /// The file.
        path: String,
        /// What went wrong.
        reason: String,
    },
}
