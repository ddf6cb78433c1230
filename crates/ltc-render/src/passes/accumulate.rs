use super::{storage_entry, FrameBindings, ModePipelines};
use crate::lights::{GpuPointLight, PointLight};
use crate::{LtcGpuTables, RenderError};

const LIGHT_BYTES: u64 = std::mem::size_of::<GpuPointLight>() as u64;

/// Lights one dispatch adds (`BATCH_SIZE` in `lights.wgsl`): one 32 KiB uniform binding.
/// Bounded batches also keep every dispatch short.
pub const BATCH_SIZE: u32 = 1024;

/// How the accumulation pass shades.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum ShadingMode {
    /// Linearly transformed cosines (Eq. 27).
    Ltc,
    /// The exact BRDF per light (Eq. 28).
    Brdf,
    /// Only Σ E·max(n·l, 0): the cost floor of a light loop.
    Floor,
}

impl ShadingMode {
    /// Every mode.
    pub const ALL: [ShadingMode; 3] = [ShadingMode::Ltc, ShadingMode::Brdf, ShadingMode::Floor];

    /// `ltc`, `brdf` or `floor`.
    pub fn name(self) -> &'static str {
        match self {
            ShadingMode::Ltc => "ltc",
            ShadingMode::Brdf => "brdf",
            ShadingMode::Floor => "floor",
        }
    }

    pub(crate) fn code(self) -> u32 {
        match self {
            ShadingMode::Ltc => 0,
            ShadingMode::Brdf => 1,
            ShadingMode::Floor => 2,
        }
    }
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct BatchUniform {
    first: u32,
    count: u32,
    _pad: [u32; 2],
}

/// The light storage buffer, the per-batch uniforms and the per-pixel sums (group 2 of the
/// accumulation pass).
pub struct LightBuffer {
    lights: wgpu::Buffer,
    _batches: wgpu::Buffer,
    stride: u64,
    count: u32,
    batch_size: u32,
    /// Per pixel: specular sum, diffuse sum (two vec4).
    pub sums: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl LightBuffer {
    /// The most lights this device can hold in one light buffer.
    pub fn max_lights(device: &wgpu::Device) -> usize {
        (Self::max_bytes(device) / LIGHT_BYTES) as usize / BATCH_SIZE as usize * BATCH_SIZE as usize
    }

    fn max_bytes(device: &wgpu::Device) -> u64 {
        let l = device.limits();
        // The light buffer is bound in 32 KiB windows, so only the whole-buffer limit applies;
        // the per-pixel sums are checked against the storage binding limit separately.
        l.max_buffer_size.min(u64::from(u32::MAX))
    }

    fn new(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        lights: &[PointLight],
        pixels: u64,
        batch_size: u32,
    ) -> Result<Self, RenderError> {
        use wgpu::util::DeviceExt;
        let max = Self::max_lights(device);
        let bytes = lights.len() as u64 * LIGHT_BYTES;
        if lights.len() > max {
            return Err(RenderError::TooManyLights {
                count: lights.len(),
                bytes,
                limit: Self::max_bytes(device),
                max,
            });
        }
        let mut raw: Vec<GpuPointLight> = lights.iter().map(GpuPointLight::from).collect();
        // Pad to whole batches: each batch binds a full 32 KiB window; the padding is never read.
        raw.resize(
            lights.len().div_ceil(batch_size as usize).max(1) * batch_size as usize,
            bytemuck::Zeroable::zeroed(),
        );
        let lights_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("point lights"),
            contents: bytemuck::cast_slice(&raw),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        let stride = u64::from(device.limits().min_uniform_buffer_offset_alignment).max(16);
        let n_batches = lights.len().div_ceil(batch_size as usize).max(1);
        let mut batch_bytes = vec![0u8; n_batches * stride as usize];
        for b in 0..n_batches {
            let first = b as u32 * batch_size;
            let count = (lights.len() as u32).saturating_sub(first).min(batch_size);
            let u = BatchUniform { first, count, _pad: [0; 2] };
            let o = b * stride as usize;
            batch_bytes[o..o + 16].copy_from_slice(bytemuck::bytes_of(&u));
        }
        let batches = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("light batches"),
            contents: &batch_bytes,
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let sums = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("per-pixel light sums"),
            size: (pixels * 32).max(32),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("lights + sums"),
            layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &lights_buf,
                        offset: 0,
                        size: wgpu::BufferSize::new(u64::from(batch_size) * LIGHT_BYTES),
                    }),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &batches,
                        offset: 0,
                        size: wgpu::BufferSize::new(16),
                    }),
                },
                wgpu::BindGroupEntry { binding: 2, resource: sums.as_entire_binding() },
            ],
        });
        Ok(Self {
            lights: lights_buf,
            _batches: batches,
            stride,
            count: lights.len() as u32,
            batch_size,
            sums,
            bind_group,
        })
    }

    /// Number of lights.
    pub fn len(&self) -> u32 {
        self.count
    }

    /// Whether there are no lights.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Number of dispatches a frame makes.
    pub fn batch_count(&self) -> u32 {
        self.count.div_ceil(self.batch_size)
    }

    /// The light storage buffer (for callers that update lights in place).
    pub fn light_buffer(&self) -> &wgpu::Buffer {
        &self.lights
    }
}

/// The accumulation pass: three compute pipelines (LTC, BRDF, floor) over one layout.
pub struct AccumulatePass {
    layout: wgpu::BindGroupLayout,
    pipelines: ModePipelines,
    batch_size: u32,
}

impl AccumulatePass {
    /// Builds the pipelines.
    pub fn new(device: &wgpu::Device, frame: &FrameBindings, tables: &LtcGpuTables) -> Self {
        let module =
            crate::shaders::module(device, "accumulate.wgsl", crate::shaders::ACCUMULATE_SOURCE_FILES);
        let c = wgpu::ShaderStages::COMPUTE;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lights + sums"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: c,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: true,
                        min_binding_size: wgpu::BufferSize::new(u64::from(BATCH_SIZE) * LIGHT_BYTES),
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: c,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: true,
                        min_binding_size: wgpu::BufferSize::new(16),
                    },
                    count: None,
                },
                storage_entry(2, c, false),
            ],
        });
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("accumulate"),
            bind_group_layouts: &[Some(&frame.layout), Some(&tables.layout), Some(&layout)],
            immediate_size: 0,
        });
        Self {
            pipelines: ModePipelines::new(device, &pl, &module, "accumulate"),
            layout,
            batch_size: BATCH_SIZE,
        }
    }

    /// Uploads a light list and allocates the sums for `pixels` pixels.
    pub fn create_lights(
        &self,
        device: &wgpu::Device,
        lights: &[PointLight],
        pixels: u64,
    ) -> Result<LightBuffer, RenderError> {
        LightBuffer::new(device, &self.layout, lights, pixels, self.batch_size)
    }

    /// Clears the sums and adds every batch of lights, in one compute pass.
    #[allow(clippy::too_many_arguments)]
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        mode: ShadingMode,
        frame: &FrameBindings,
        tables: &LtcGpuTables,
        lights: &LightBuffer,
        size: (u32, u32),
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        encoder.clear_buffer(&lights.sums, 0, None);
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("accumulate"),
            timestamp_writes: timestamps,
        });
        pass.set_pipeline(self.pipelines.get(mode));
        pass.set_bind_group(0, frame.bind_group(), &[]);
        pass.set_bind_group(1, &tables.bind_group, &[]);
        for b in 0..lights.batch_count() {
            let light_offset = (u64::from(b) * u64::from(lights.batch_size) * LIGHT_BYTES) as u32;
            let batch_offset = (u64::from(b) * lights.stride) as u32;
            pass.set_bind_group(2, &lights.bind_group, &[light_offset, batch_offset]);
            pass.dispatch_workgroups(size.0.div_ceil(8), size.1.div_ceil(8), 1);
        }
    }
}
