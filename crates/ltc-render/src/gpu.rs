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
    /// `WGPU_POWER_PREF`; without them, an adapter that can run the renderer
    /// ([`GpuContext::can_run_renderer`]) is preferred, a GPU before a software one. Timestamp
    /// queries are enabled where the adapter has them.
    pub fn new() -> Result<Self, RenderError> {
        pollster::block_on(Self::new_async())
    }

    /// The async form of [`GpuContext::new`].
    pub async fn new_async() -> Result<Self, RenderError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let chosen = ["WGPU_BACKEND", "WGPU_ADAPTER_NAME"].iter().any(|v| std::env::var_os(v).is_some());
        if !chosen {
            let rank = |a: &wgpu::Adapter| match a.get_info().device_type {
                wgpu::DeviceType::DiscreteGpu => 0,
                wgpu::DeviceType::IntegratedGpu => 1,
                wgpu::DeviceType::VirtualGpu => 2,
                wgpu::DeviceType::Other => 3,
                wgpu::DeviceType::Cpu => 4,
            };
            let mut capable: Vec<wgpu::Adapter> = instance
                .enumerate_adapters(wgpu::Backends::all())
                .await
                .into_iter()
                .filter(Self::can_run_renderer)
                .collect();
            capable.sort_by_key(rank);
            if let Some(adapter) = capable.into_iter().next() {
                return Self::from_adapter(adapter).await;
            }
        }
        let adapter = wgpu::util::initialize_adapter_from_env_or_default(&instance, None)
            .await
            .map_err(RenderError::NoAdapter)?;
        Self::from_adapter(adapter).await
    }

    /// Tells whether an adapter has what the renderer needs: compute shaders, six storage buffers
    /// per shader stage, R32Uint and Rgba16Float render targets and a 32 KiB uniform binding.
    /// WebGL, for one, does not.
    ///
    /// ```no_run
    /// let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    /// for a in pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all())) {
    ///     println!("{}: {}", a.get_info().name, ltc_render::GpuContext::can_run_renderer(&a));
    /// }
    /// ```
    pub fn can_run_renderer(adapter: &wgpu::Adapter) -> bool {
        let down = adapter.get_downlevel_capabilities();
        let renderable = |f| {
            adapter
                .get_texture_format_features(f)
                .allowed_usages
                .contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
        };
        let limits = adapter.limits();
        down.flags.contains(wgpu::DownlevelFlags::COMPUTE_SHADERS)
            && limits.max_storage_buffers_per_shader_stage >= 6
            && limits.max_uniform_buffer_binding_size >= crate::frame::BATCH_BYTES
            && renderable(crate::frame::DISTANCE_FORMAT)
            && renderable(crate::frame::RADIANCE_FORMAT_FALLBACK)
    }

    /// Creates the device on a given adapter (for windowed use, an adapter compatible with the
    /// window's surface).
    pub async fn from_adapter(adapter: wgpu::Adapter) -> Result<Self, RenderError> {
        // Timestamps for the pass times; subgroups for the lane fetch (crate::LightFetch).
        let features = adapter.features() & (wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::SUBGROUP);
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

    /// Returns the adapter's name, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub fn adapter_name(&self) -> String {
        self.adapter.get_info().name
    }

    /// Tells whether GPU timestamps are available.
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
