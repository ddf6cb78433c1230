use super::{buffer_entry, compute_pipeline, storage_entry, LightAssignPass};
use crate::frame::{Frame, FrameInputs, BATCH_BYTES};
use crate::settings::{LightLoop, ShadingMode};
use crate::{LtcGpuTables, RenderError};

/// Lights one brute-force dispatch adds (`BATCH_SIZE` in the shaders): one 32 KiB uniform
/// binding. Bounded batches also keep every dispatch short.
pub const BATCH_SIZE: u32 = 1024;

/// How the brute-force loop fetches its lights: which suits the adapter.
///
/// ```
/// use ltc_render::LightFetch;
/// // A discrete GPU, or a device without subgroup operations, loads each light once per wave.
/// assert_eq!(LightFetch::for_adapter(wgpu::DeviceType::DiscreteGpu, true, (32, 64)), LightFetch::Uniform);
/// // Lavapipe on a 256-bit CPU: eight lanes per subgroup.
/// assert_eq!(LightFetch::for_adapter(wgpu::DeviceType::Cpu, true, (8, 8)), LightFetch::Lanes);
/// assert_eq!(LightFetch::for_adapter(wgpu::DeviceType::Cpu, false, (8, 8)), LightFetch::Uniform);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightFetch {
    /// Every invocation loads the same light at the same index: on a GPU one scalar load per
    /// wave, four lights per group.
    Uniform,
    /// Eight lights per group, one loaded per SIMD lane and handed to every lane with
    /// `subgroupBroadcast`: for CPU adapters (lavapipe), whose uniform loads are one load per
    /// vector lane. Needs `wgpu::Features::SUBGROUP` and subgroups of exactly eight lanes.
    Lanes,
}

impl LightFetch {
    /// Lanes per subgroup that [`LightFetch::Lanes`] needs (the shaders' `LANE_COUNT`).
    pub const LANES: u32 = 8;

    /// The fetch for an adapter of this type, with or without `wgpu::Features::SUBGROUP`, and
    /// with these (smallest, largest) subgroup sizes: [`LightFetch::Lanes`] on a CPU whose
    /// subgroups are always [`LightFetch::LANES`] wide, [`LightFetch::Uniform`] otherwise.
    pub fn for_adapter(device_type: wgpu::DeviceType, subgroups: bool, subgroup_sizes: (u32, u32)) -> Self {
        let fixed_eight = subgroup_sizes == (Self::LANES, Self::LANES);
        if device_type == wgpu::DeviceType::Cpu && subgroups && fixed_eight {
            LightFetch::Lanes
        } else {
            LightFetch::Uniform
        }
    }

    /// The fetch for a device: [`LightFetch::for_adapter`] with its adapter and features.
    pub fn for_device(device: &wgpu::Device) -> Self {
        let info = device.adapter_info();
        let subgroups = device.features().contains(wgpu::Features::SUBGROUP);
        Self::for_adapter(info.device_type, subgroups, (info.subgroup_min_size, info.subgroup_max_size))
    }
}

/// The lighting pass: one compute entry point (`lighting` in `lighting.wgsl`) with the light
/// loop written once, built as one pipeline per [`ShadingMode`] × [`LightLoop`] through the
/// pipeline-overridable constants `SHADING_MODE` and `LIGHT_LOOP`, each twice: for light sets
/// of point lights only, and with the spot and directional loops (`OTHER_LIGHT_TYPES`).
///
/// Bind groups: 0 frame + G-buffer ([`FrameInputs`]), 1 LTC tables, 2 the sums
/// ([`crate::FrameTargets`]), 3 the light list ([`crate::LightSet`]).
pub struct LightingPass {
    sums_layout: wgpu::BindGroupLayout,
    lights_layout: wgpu::BindGroupLayout,
    /// One per [`LightingPass::KERNELS`] entry, in its order, for point lights only; then the
    /// same for light sets with other types.
    pipelines: Vec<wgpu::ComputePipeline>,
    fetch: LightFetch,
}

impl LightingPass {
    /// The six specialisations, in the order [`LightingPass::new`] builds them.
    pub const KERNELS: [(ShadingMode, LightLoop); 6] = [
        (ShadingMode::Ltc, LightLoop::BruteForce),
        (ShadingMode::Brdf, LightLoop::BruteForce),
        (ShadingMode::Floor, LightLoop::BruteForce),
        (ShadingMode::Ltc, LightLoop::Clustered),
        (ShadingMode::Brdf, LightLoop::Clustered),
        (ShadingMode::Floor, LightLoop::Clustered),
    ];

    /// Builds the pipelines, with the light fetch that suits the device
    /// ([`LightFetch::for_device`]).
    pub fn new(
        device: &wgpu::Device,
        inputs: &FrameInputs,
        tables: &LtcGpuTables,
    ) -> Result<Self, RenderError> {
        Self::with_fetch(device, inputs, tables, LightFetch::for_device(device))
    }

    /// Builds the pipelines with a given light fetch; [`LightFetch::Lanes`] is refused on a
    /// device without `wgpu::Features::SUBGROUP`.
    pub fn with_fetch(
        device: &wgpu::Device,
        inputs: &FrameInputs,
        tables: &LtcGpuTables,
        fetch: LightFetch,
    ) -> Result<Self, RenderError> {
        let defs: &[&str] = match fetch {
            LightFetch::Uniform => &[],
            LightFetch::Lanes if device.features().contains(wgpu::Features::SUBGROUP) => &[crate::shaders::LIGHT_LANES],
            LightFetch::Lanes => {
                return Err(RenderError::Unsupported {
                    reason: "the lane fetch needs subgroup operations (wgpu::Features::SUBGROUP), which this device was not created with".into(),
                })
            }
        };
        let module = crate::shaders::module_with(device, crate::shaders::LIGHTING, defs)?;
        let c = wgpu::ShaderStages::COMPUTE;
        let sums_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lighting sums"),
            entries: &[storage_entry(0, c, false)],
        });
        let dynamic_uniform = |binding, size: u64| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: c,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: true,
                min_binding_size: wgpu::BufferSize::new(size),
            },
            count: None,
        };
        let lights_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lighting lights"),
            entries: &[
                dynamic_uniform(0, BATCH_BYTES),
                dynamic_uniform(1, 16),
                storage_entry(2, c, true),
                storage_entry(3, c, true),
                storage_entry(4, c, true),
                storage_entry(5, c, true),
                storage_entry(6, c, true),
                storage_entry(7, c, true),
            ],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("lighting"),
            bind_group_layouts: &[
                Some(&inputs.layout),
                Some(&tables.layout),
                Some(&sums_layout),
                Some(&lights_layout),
            ],
            immediate_size: 0,
        });
        let pipelines = [false, true]
            .iter()
            .flat_map(|&others| Self::KERNELS.iter().map(move |k| (others, k)))
            .map(|(others, (mode, light_loop))| {
                let constants = [
                    ("SHADING_MODE", f64::from(mode.code())),
                    ("LIGHT_LOOP", f64::from(light_loop.code())),
                    ("OTHER_LIGHT_TYPES", f64::from(u8::from(others))),
                ];
                compute_pipeline(device, &layout, &module, "lighting", &constants)
            })
            .collect();
        Ok(Self { sums_layout, lights_layout, pipelines, fetch })
    }

    /// The light fetch its pipelines were built with.
    pub fn fetch(&self) -> LightFetch {
        self.fetch
    }

    fn pipeline(
        &self,
        mode: ShadingMode,
        light_loop: LightLoop,
        other_types: bool,
    ) -> &wgpu::ComputePipeline {
        let i = Self::KERNELS.iter().position(|k| *k == (mode, light_loop)).unwrap_or(0);
        &self.pipelines[i + usize::from(other_types) * Self::KERNELS.len()]
    }

    /// Group 2 over a frame's sums.
    pub(crate) fn bind_sums(&self, device: &wgpu::Device, sums: &wgpu::Buffer) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("lighting sums"),
            layout: &self.sums_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: sums.as_entire_binding() }],
        })
    }

    /// Group 3 over a light list: its buffer (a batch window, and whole), its batches, and the
    /// cluster grid and lists.
    pub(crate) fn bind_lights(
        &self,
        device: &wgpu::Device,
        lights: &wgpu::Buffer,
        cones: &wgpu::Buffer,
        batches: &wgpu::Buffer,
        assign: &LightAssignPass,
        cluster_indices: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
        let window = |buffer, size| {
            wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer,
                offset: 0,
                size: wgpu::BufferSize::new(size),
            })
        };
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("lighting lights"),
            layout: &self.lights_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: window(lights, BATCH_BYTES) },
                wgpu::BindGroupEntry { binding: 1, resource: window(batches, 16) },
                buffer_entry(2, &assign.grid),
                buffer_entry(3, lights),
                buffer_entry(4, &assign.counts),
                buffer_entry(5, &assign.offsets),
                buffer_entry(6, cluster_indices),
                buffer_entry(7, cones),
            ],
        })
    }

    /// Clears the sums and adds the lights: one dispatch per batch for the brute-force loop, one
    /// for the clustered loop (whose cluster lists [`LightAssignPass::encode`] must have built
    /// earlier in the same frame).
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        frame: &Frame<'_>,
        mode: ShadingMode,
        light_loop: LightLoop,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let targets = frame.targets;
        let lights = frame.lights;
        encoder.clear_buffer(&targets.sums, 0, None);
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("lighting"),
            timestamp_writes: timestamps,
        });
        pass.set_pipeline(self.pipeline(mode, light_loop, lights.has_other_types()));
        pass.set_bind_group(0, &targets.frame_group, &[]);
        pass.set_bind_group(crate::TableSlot::RENDERER.group, &frame.tables.bind_group, &[]);
        pass.set_bind_group(2, &targets.sums_group, &[]);
        let (w, h) = targets.size();
        let groups = (w.div_ceil(8), h.div_ceil(8));
        match light_loop {
            LightLoop::BruteForce => {
                for b in 0..lights.batch_count() {
                    let light_offset = (u64::from(b) * BATCH_BYTES) as u32;
                    let batch_offset = (u64::from(b) * lights.batch_stride) as u32;
                    pass.set_bind_group(3, &lights.lighting_group, &[light_offset, batch_offset]);
                    pass.dispatch_workgroups(groups.0, groups.1, 1);
                }
            }
            LightLoop::Clustered => {
                pass.set_bind_group(3, &lights.lighting_group, &[0, 0]);
                pass.dispatch_workgroups(groups.0, groups.1, 1);
            }
        }
    }
}
