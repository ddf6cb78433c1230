//! The renderer's errors: each one is a sentence a user can act on, with wgpu's own error as
//! its source where there is one.

/// What can go wrong in `ltc-render`.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No adapter matched (no GPU driver and no software Vulkan driver).
    #[error(
        "no graphics adapter found; on a machine without a GPU driver install Mesa's lavapipe \
         (Debian/Ubuntu: `apt-get install mesa-vulkan-drivers libvulkan1`), or pick one with \
         WGPU_BACKEND / WGPU_ADAPTER_NAME"
    )]
    NoAdapter(#[source] wgpu::RequestAdapterError),
    /// The adapter refused to create a device.
    #[error("the adapter `{adapter}` could not create a device")]
    Device {
        /// Adapter name.
        adapter: String,
        /// wgpu's reason.
        #[source]
        source: wgpu::RequestDeviceError,
    },
    /// A specular and a diffuse table of different sizes.
    #[error(transparent)]
    Tables(#[from] crate::TableSizeMismatch),
    /// A light outside the domain the renderer shades ([`crate::Light::validate`]).
    #[error("light {index} ({kind}): {source}")]
    InvalidLight {
        /// Its index in the list given.
        index: usize,
        /// Its type's name (`point`, `spot`, `directional`).
        kind: &'static str,
        /// The quantity and its value.
        #[source]
        source: crate::lights::InvalidLight,
    },
    /// A camera the renderer cannot draw from ([`crate::Camera::validate`]).
    #[error("the camera cannot be drawn from: {0}")]
    InvalidCamera(String),
    /// Output settings out of their domain ([`crate::Output::validate`]).
    #[error("the output settings are not valid: {0}")]
    InvalidSettings(String),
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
    /// The frame's per-pixel sums do not fit one storage binding of the device.
    #[error(
        "a frame of {width}×{height} needs {bytes} bytes of per-pixel sums, over this device's storage \
         binding limit of {limit} bytes; render a smaller frame or request higher limits"
    )]
    FrameTooLargeForSums {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
        /// Bytes of sums the frame needs.
        bytes: u64,
        /// The device's limit.
        limit: u64,
    },
    /// The device's uniform bindings are smaller than one batch of lights.
    #[error(
        "a batch of lights is a {need}-byte uniform binding, and this device allows {have} bytes \
         (request wgpu::Limits::default() or the adapter's limits)"
    )]
    UniformBindingTooSmall {
        /// Bytes one batch binds.
        need: u64,
        /// The device's `max_uniform_buffer_binding_size`.
        have: u64,
    },
    /// The clustered loop's light lists need more references than one storage binding holds.
    #[error("the cluster lists need {needed} light references, over this device's {max}; use fewer or shorter-range lights")]
    ClusterOverflow {
        /// References the lists need.
        needed: u32,
        /// The most one list can hold on this device.
        max: u32,
    },
    /// The cluster lists still overflowed after growing (the light set changed between frames).
    #[error("the cluster lists overflowed three times in a row (capacity {capacity} light references)")]
    ClusterListsUnsettled {
        /// The capacity reached.
        capacity: u32,
    },
    /// The device cannot create the renderer's resources or pipelines (a downlevel backend such
    /// as OpenGL ES lacks 32-bit float render targets, storage buffers in fragment shaders, …).
    #[error(
        "this device cannot run the renderer: {reason}; it needs a Vulkan, Metal or DX12 class \
         driver (on Linux without one, install Mesa's lavapipe: `apt-get install \
         mesa-vulkan-drivers libvulkan1`, and set WGPU_BACKEND=vulkan)"
    )]
    Unsupported {
        /// The first thing the device refused, as wgpu words it.
        reason: String,
    },
    /// wgpu reported validation errors.
    #[error("GPU validation error: {0}")]
    Validation(String),
    /// Reading a result back from the GPU failed.
    #[error("reading back from the GPU failed")]
    Readback(#[source] ReadbackError),
    /// Writing an output file failed.
    #[error("{path}: could not write the file")]
    Output {
        /// The file.
        path: String,
        /// What went wrong.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// Why a read-back failed.
#[derive(Debug, thiserror::Error)]
pub enum ReadbackError {
    /// Waiting for the GPU failed.
    #[error("waiting for the GPU failed")]
    Poll(#[from] wgpu::PollError),
    /// Mapping the buffer failed.
    #[error("mapping the buffer failed")]
    Map(#[from] wgpu::BufferAsyncError),
    /// The mapped range could not be read.
    #[error("reading the mapped range failed")]
    MapRange(#[from] wgpu::MapRangeError),
    /// The mapping callback never ran.
    #[error("the buffer's mapping callback never ran")]
    NoCallback,
}
