//! Adapter and device set-up from wgpu's usual environment variables, with validation errors
//! collected instead of panicking.

use crate::RenderError;
use std::sync::{Arc, Mutex};

/// A device and queue made by [`GpuContext::new`], with the adapter's description.
///
/// Library users who own a device do not need this: every pass takes `&wgpu::Device`.
///
/// ```no_run
/// let gpu = ltc_render::GpuContext::new()?;
/// println!("rendering on {}", gpu.adapter_name());
/// # Ok::<(), ltc_render::RenderError>(())
/// ```
pub struct GpuContext {
    /// The adapter the device was made on.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    errors: Arc<Mutex<Vec<String>>>,
}

impl GpuContext {
    /// Creates a headless device. The adapter follows `WGPU_BACKEND`, `WGPU_ADAPTER_NAME` and
    /// `WGPU_POWER_PREF`; timestamp queries are enabled where the adapter has them.
    pub fn new() -> Result<Self, RenderError> {
        pollster::block_on(Self::new_async())
    }

    /// The async form of [`GpuContext::new`].
    pub async fn new_async() -> Result<Self, RenderError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = wgpu::util::initialize_adapter_from_env_or_default(&instance, None)
            .await
            .map_err(RenderError::NoAdapter)?;
        Self::from_adapter(adapter).await
    }

    /// Creates the device on a given adapter (for windowed use, an adapter compatible with the
    /// window's surface).
    pub async fn from_adapter(adapter: wgpu::Adapter) -> Result<Self, RenderError> {
        let features = adapter.features() & wgpu::Features::TIMESTAMP_QUERY;
        let desc = wgpu::DeviceDescriptor {
            label: Some("ltc-render device"),
            required_features: features,
            required_limits: wgpu::Limits::default().using_resolution(adapter.limits()),
            ..Default::default()
        };
        let (device, queue) = adapter
            .request_device(&desc)
            .await
            .map_err(|source| RenderError::Device { adapter: adapter.get_info().name, source })?;
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut v) = sink.lock() {
                v.push(e.to_string());
            }
        }));
        Ok(Self { adapter, device, queue, errors })
    }

    /// The adapter's name, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub fn adapter_name(&self) -> String {
        self.adapter.get_info().name
    }

    /// Whether GPU timestamps are available.
    pub fn has_timestamps(&self) -> bool {
        self.device.features().contains(wgpu::Features::TIMESTAMP_QUERY)
    }

    /// Returns and clears the validation errors reported so far.
    pub fn take_errors(&self) -> Vec<String> {
        self.errors.lock().map(|mut v| std::mem::take(&mut *v)).unwrap_or_default()
    }

    /// Fails with every validation error reported so far, if any.
    pub fn check(&self) -> Result<(), RenderError> {
        let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
        let errors = self.take_errors();
        if errors.is_empty() {
            Ok(())
        } else {
            Err(RenderError::Validation(errors.join("\n")))
        }
    }
}
