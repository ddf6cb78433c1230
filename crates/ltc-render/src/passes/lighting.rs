use super::compute_pipeline;
use crate::frame::{AreaWindows, Frame, FrameInputs, BATCH_BYTES};
use crate::settings::{LightLoop, ShadingMode};
use crate::shaders::{Entry, AREA_LIGHT_SAMPLES_KEY, LIGHT_LANES, SHADING_MODE_KEY};
use crate::{LightSet, LightType, LtcGpuTables, RenderError};

/// How the light loops fetch their lights: the renderer picks the one that suits the
/// adapter ([`LightFetch::for_device`]). Not part of the API: the hook of the tests and the
/// benchmark that compare both.
///
/// The lane fetch is a workaround for one driver's behaviour: Mesa's lavapipe (llvmpipe, seen
/// on Mesa 22.3 and later) runs a subgroup as the SIMD lanes of one CPU core, and loads a value
/// that every invocation reads at the same address once per lane, where a GPU loads it once per
/// wave; a value that each invocation reads at its own address (the clustered loop's lights) is
/// a gather across the lanes.
///
/// ```
/// use ltc_render::LightFetch;
/// // A discrete GPU, or a device without subgroup operations, loads each light once per wave.
/// assert_eq!(LightFetch::for_adapter(wgpu::DeviceType::DiscreteGpu, true, (32, 64)), LightFetch::Uniform);
/// // Lavapipe on a 256-bit CPU: eight lanes per subgroup.
/// assert_eq!(LightFetch::for_adapter(wgpu::DeviceType::Cpu, true, (8, 8)), LightFetch::Lanes);
/// assert_eq!(LightFetch::for_adapter(wgpu::DeviceType::Cpu, false, (8, 8)), LightFetch::Uniform);
/// ```
#[doc(hidden)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightFetch {
    /// Every invocation loads its lights itself: in brute force the same light at the same
    /// index, on a GPU one scalar load per wave, four lights per group.
    Uniform,
    /// Eight lights per group, one loaded per SIMD lane and handed to every lane with
    /// `subgroupBroadcast`: in brute force, and in the clustered loop where every covered lane
    /// of a subgroup has the same range of lights. For CPU adapters (lavapipe), whose uniform
    /// loads are one load per vector lane. Needs `wgpu::Features::SUBGROUP` and subgroups of
    /// exactly eight lanes.
    Lanes,
}

impl LightFetch {
    /// Lanes per subgroup that [`LightFetch::Lanes`] needs (the shaders' `LANE_COUNT`).
    pub const LANES: u32 = crate::shaders::LANE_COUNT;

    /// Picks the fetch for an adapter of this type, with or without `wgpu::Features::SUBGROUP`, and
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

    /// Picks the fetch for a device: [`LightFetch::for_adapter`] with its adapter and features.
    pub fn for_device(device: &wgpu::Device) -> Self {
        let info = device.adapter_info();
        let subgroups = device.features().contains(wgpu::Features::SUBGROUP);
        Self::for_adapter(info.device_type, subgroups, (info.subgroup_min_size, info.subgroup_max_size))
    }
}

/// The light types whose loops a lighting kernel holds: a light set is shaded by the smallest
/// kernel that holds its types, so that lights of one kind never pay in registers for the loops
/// of another.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelTypes {
    /// Point lights only.
    Points,
    /// The punctual types: point, spot and directional lights.
    Punctual,
    /// Every type, area lights included.
    All,
}

impl KernelTypes {
    /// The three kernels' type sets, in the order [`LightingPass::prepare_all`] builds them.
    pub const ALL: [KernelTypes; 3] = [KernelTypes::Points, KernelTypes::Punctual, KernelTypes::All];

    /// Returns the kernel a light set needs.
    pub fn of(lights: &LightSet) -> Self {
        if lights.has_area_types() {
            KernelTypes::All
        } else if lights.has_other_types() {
            KernelTypes::Punctual
        } else {
            KernelTypes::Points
        }
    }

    /// Returns the values of `lighting.wgsl`'s pipeline-overridable constants that give the
    /// kernel its loops: `OTHER_LIGHT_TYPES` and `AREA_LIGHT_TYPES` (1 or 0).
    pub fn overrides(self) -> [(&'static str, f64); 2] {
        [
            ("OTHER_LIGHT_TYPES", f64::from(u8::from(self != KernelTypes::Points))),
            ("AREA_LIGHT_TYPES", f64::from(u8::from(self == KernelTypes::All))),
        ]
    }

    /// Tells whether the kernel holds the loop of a light type.
    pub fn holds(self, light_type: LightType) -> bool {
        match self {
            KernelTypes::Points => light_type == LightType::Point,
            KernelTypes::Punctual => !light_type.is_area(),
            KernelTypes::All => true,
        }
    }
}

/// The lighting pass: one compute entry point (`lighting` in `lighting.wgsl`) with the light
/// loop written once, built as one pipeline per [`ShadingMode`] × [`LightLoop`] through the
/// pipeline-overridable constants `SHADING_MODE` and `LIGHT_LOOP`, each three times, one per
/// [`KernelTypes`]: for light sets of point lights only, with the other punctual types' loops
/// (`OTHER_LIGHT_TYPES`), and with the area lights' loops too (`AREA_LIGHT_TYPES`). BRDF mode
/// samples an area light on n × n cells, n the pass's [`LightingPass::area_light_samples`]
/// (`AREA_LIGHT_SAMPLES`).
///
/// Bind groups: 0 frame + G-buffer, 1 LTC tables, 2 the sums ([`crate::FrameTargets`]), 3 the
/// light list ([`crate::LightSet`]), all on the layouts of [`FrameInputs`].
pub struct LightingPass {
    /// One per [`LightingPass::KERNELS`] entry, in its order, for each [`KernelTypes`] in the
    /// order of [`KernelTypes::ALL`]. Each is built the first time a frame needs it
    /// ([`LightingPass::prepare_all`] builds them all): a CPU driver takes seconds to compile the
    /// kernels with the area lights' loops, which a frame of point lights never runs.
    pipelines: Vec<std::sync::OnceLock<wgpu::ComputePipeline>>,
    device: wgpu::Device,
    layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    fetch: LightFetch,
    area_samples: u32,
    area_windows: AreaWindows,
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

    /// Builds the pipelines, with the light fetch that suits the device.
    pub fn new(
        device: &wgpu::Device,
        inputs: &FrameInputs,
        tables: &LtcGpuTables,
    ) -> Result<Self, RenderError> {
        Self::with_fetch(device, inputs, tables, LightFetch::for_device(device))
    }

    /// Builds the pipelines with a given light fetch; [`LightFetch::Lanes`] is refused on a
    /// device without `wgpu::Features::SUBGROUP`.
    #[doc(hidden)]
    pub fn with_fetch(
        device: &wgpu::Device,
        inputs: &FrameInputs,
        tables: &LtcGpuTables,
        fetch: LightFetch,
    ) -> Result<Self, RenderError> {
        Self::build(device, inputs, tables, fetch, crate::lights::rect::DEFAULT_AREA_SAMPLES)
    }

    /// Builds the pipelines with a given light fetch and BRDF mode's cells per side of an area
    /// light (at least 1).
    pub(crate) fn build(
        device: &wgpu::Device,
        inputs: &FrameInputs,
        tables: &LtcGpuTables,
        fetch: LightFetch,
        area_samples: u32,
    ) -> Result<Self, RenderError> {
        let area_samples = area_samples.max(1);
        let area_windows = AreaWindows::for_device(device.adapter_info().device_type, area_samples)?;
        let defs: &[&str] = match fetch {
            LightFetch::Uniform => &[],
            LightFetch::Lanes if device.features().contains(wgpu::Features::SUBGROUP) => &[LIGHT_LANES],
            LightFetch::Lanes => {
                return Err(RenderError::Unsupported {
                    reason: "the lane fetch needs subgroup operations (wgpu::Features::SUBGROUP), which this device was not created with".into(),
                })
            }
        };
        let module = crate::shaders::module(device, Entry::Lighting, defs);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("lighting"),
            bind_group_layouts: &[
                Some(&inputs.layout),
                Some(&tables.layout),
                Some(&inputs.sums_layout),
                Some(&inputs.lights_layout),
            ],
            immediate_size: 0,
        });
        let pipelines =
            (0..KernelTypes::ALL.len() * Self::KERNELS.len()).map(|_| std::sync::OnceLock::new()).collect();
        let pass =
            Self { pipelines, device: device.clone(), layout, module, fetch, area_samples, area_windows };
        // The default kernel now, so that what a device refuses shows where the pass is made.
        pass.pipeline(ShadingMode::Ltc, LightLoop::BruteForce, KernelTypes::Points);
        Ok(pass)
    }

    /// Builds every pipeline now, rather than when a frame first needs it (the ISA report reads
    /// them all from the driver).
    pub fn prepare_all(&self) {
        for types in KernelTypes::ALL {
            for &(mode, light_loop) in &Self::KERNELS {
                self.pipeline(mode, light_loop, types);
            }
        }
    }

    /// Returns the light fetch its pipelines were built with.
    #[doc(hidden)]
    pub fn fetch(&self) -> LightFetch {
        self.fetch
    }

    /// Returns BRDF mode's cells per side of an area light (n × n directions per light).
    pub fn area_light_samples(&self) -> u32 {
        self.area_samples
    }

    /// Returns how many area lights per pixel one dispatch shades in BRDF mode on this device:
    /// the light sets it draws are made for them.
    pub(crate) fn area_windows(&self) -> AreaWindows {
        self.area_windows
    }

    /// Tells whether a frame of `lights` in `mode` gives each pixel's area lights to windows, one
    /// dispatch each (BRDF mode's quadrature; a single window on a GPU).
    pub(crate) fn takes_windows(mode: ShadingMode, lights: &LightSet) -> bool {
        mode == ShadingMode::Brdf && lights.has_area_types()
    }

    fn pipeline(
        &self,
        mode: ShadingMode,
        light_loop: LightLoop,
        types: KernelTypes,
    ) -> &wgpu::ComputePipeline {
        let i = Self::KERNELS.iter().position(|k| *k == (mode, light_loop)).unwrap_or(0);
        let t = KernelTypes::ALL.iter().position(|k| *k == types).unwrap_or(0);
        self.pipelines[i + t * Self::KERNELS.len()].get_or_init(|| {
            let [others, areas] = types.overrides();
            let constants = [
                (SHADING_MODE_KEY, f64::from(mode.code())),
                ("LIGHT_LOOP", f64::from(light_loop.code())),
                others,
                areas,
                (AREA_LIGHT_SAMPLES_KEY, f64::from(self.area_samples)),
            ];
            compute_pipeline(&self.device, &self.layout, &self.module, "lighting", &constants)
        })
    }

    /// Clears the sums and adds the lights: one dispatch per batch for the brute-force loop, one
    /// for the clustered loop (whose cluster lists [`super::LightAssignPass::encode`] must have built
    /// earlier in the same frame), followed by one brute-force dispatch per batch of the frame's
    /// wide lights ([`crate::frame::wide_lights`]). In BRDF mode on a CPU adapter, a dispatch shades a window of each
    /// pixel's area lights at a time, one after the other, so that no invocation runs more loop
    /// iterations than llvmpipe allows.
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
        pass.set_pipeline(self.pipeline(mode, light_loop, KernelTypes::of(lights)));
        pass.set_bind_group(0, &targets.frame_group, &[]);
        pass.set_bind_group(crate::TableSlot::RENDERER.group, &frame.tables.bind_group, &[]);
        pass.set_bind_group(2, &targets.sums_group, &[]);
        let (w, h) = targets.size();
        let groups = (w.div_ceil(8), h.div_ceil(8));
        let windowed = Self::takes_windows(mode, lights);
        match light_loop {
            LightLoop::BruteForce => {
                for b in 0..lights.batch_count() {
                    let light_offset = (u64::from(b) * BATCH_BYTES) as u32;
                    for record in lights.batch_dispatches(b, windowed) {
                        pass.set_bind_group(3, &lights.lighting_group, &[light_offset, record]);
                        pass.dispatch_workgroups(groups.0, groups.1, 1);
                    }
                }
            }
            LightLoop::Clustered => {
                for record in lights.clustered_dispatches(windowed) {
                    pass.set_bind_group(3, &lights.lighting_group, &[0, record]);
                    pass.dispatch_workgroups(groups.0, groups.1, 1);
                }
                // The lights that reach most of the view, at every pixel (frame::wide_lights).
                let wide = lights.wide_dispatches(windowed);
                if !wide.is_empty() {
                    pass.set_pipeline(self.pipeline(mode, LightLoop::BruteForce, KernelTypes::of(lights)));
                }
                for (light_offset, record) in wide {
                    pass.set_bind_group(3, &lights.wide_group, &[light_offset, record]);
                    pass.dispatch_workgroups(groups.0, groups.1, 1);
                }
            }
        }
    }
}
