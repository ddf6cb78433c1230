//! GPU time per pass from timestamp queries.

/// Seconds each pass of one frame took on the GPU.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct PassTimes {
    /// G-buffer pass.
    pub gbuffer: f64,
    /// Light assignment of clustered culling (0 for brute force).
    pub assign: f64,
    /// Lighting pass (all batches).
    pub lighting: f64,
    /// Resolve pass.
    pub resolve: f64,
}

impl PassTimes {
    /// Returns the sum of the four passes.
    pub fn total(&self) -> f64 {
        self.gbuffer + self.assign + self.lighting + self.resolve
    }

    /// Returns each pass's name and seconds, in frame order.
    ///
    /// ```
    /// let t = ltc_render::PassTimes { lighting: 0.5, ..Default::default() };
    /// assert_eq!(t.by_pass()[2], ("lighting", 0.5));
    /// ```
    pub fn by_pass(&self) -> [(&'static str, f64); 4] {
        [
            ("G-buffer", self.gbuffer),
            ("light assignment", self.assign),
            ("lighting", self.lighting),
            ("resolve", self.resolve),
        ]
    }
}

/// A query set of 8 timestamps (begin and end of each pass: G-buffer, light assignment, lighting,
/// resolve) and its read-back buffers.
pub(crate) struct GpuTimer {
    pub(crate) set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    period_ns: f32,
}

impl GpuTimer {
    /// Creates a timer, or `None` where the device has no timestamp queries.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<Self> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let set = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("pass timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: 8,
        });
        let size = 8 * 8;
        let resolve = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamp resolve"),
            size,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamp readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Some(Self { set, resolve, readback, period_ns: queue.get_timestamp_period() })
    }

    pub(crate) fn render_writes(&self, pass: u32) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(2 * pass),
            end_of_pass_write_index: Some(2 * pass + 1),
        }
    }

    pub(crate) fn compute_writes(&self, pass: u32) -> wgpu::ComputePassTimestampWrites<'_> {
        wgpu::ComputePassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(2 * pass),
            end_of_pass_write_index: Some(2 * pass + 1),
        }
    }

    pub(crate) fn encode_resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.set, 0..8, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, 8 * 8);
    }

    /// Reads the times of the last submitted frame (blocks until the GPU is done).
    pub fn read(&self, device: &wgpu::Device) -> Result<PassTimes, crate::RenderError> {
        let bytes = crate::readback::map_buffer(device, &self.readback)?;
        let t: Vec<u64> =
            bytes.chunks_exact(8).map(|c| u64::from_le_bytes(c.try_into().unwrap_or([0; 8]))).collect();
        let secs = |a: usize| t[2 * a + 1].saturating_sub(t[2 * a]) as f64 * f64::from(self.period_ns) * 1e-9;
        Ok(PassTimes { gbuffer: secs(0), assign: secs(1), lighting: secs(2), resolve: secs(3) })
    }
}
