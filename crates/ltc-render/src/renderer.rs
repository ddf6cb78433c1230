//! [`Renderer`]: the four passes, the frame targets and the light set of one view.

use crate::frame::{
    check_size, ClusterStats, Frame, FrameInputs, FrameTargets, FrameUniform, GBuffer, LightSet,
    TargetReadback, Uploads, INITIAL_CLUSTER_CAPACITY,
};
use crate::passes::{GBufferPass, LightAssignPass, LightFetch, LightingPass, ResolvePass};
use crate::scene::{Camera, GpuScene};
use crate::settings::{FrameSettings, LightLoop};
use crate::timing::{GpuTimer, PassTimes};
use crate::{Light, LtcGpuTables, RenderError};

/// A complete frame: G-buffer, light assignment (clustered loop), lighting and resolve, on the
/// caller's device and queue.
///
/// Pipelines and layouts are built once in [`Renderer::new`]; [`Renderer::resize`] rebuilds
/// only the [`FrameTargets`] and [`Renderer::set_lights`] only the [`LightSet`].
/// [`Renderer::encode_frame`] records a frame into any encoder. Each frame's uniforms are
/// recorded into its encoder, so several frames with different settings can be recorded into
/// one encoder (each one overwrites the targets of the one before it, so copy out what you
/// need between them).
///
/// ```no_run
/// use ltc_render::{FrameSettings, GpuContext, GpuScene, Renderer, Scene, ShadingMode};
/// let gpu = GpuContext::new()?;
/// let scene = Scene::sphere_grid();
/// let gpu_scene = GpuScene::new(&gpu.device, &gpu.queue, &scene);
/// let mut r = Renderer::new(&gpu.device, &gpu.queue, (256, 256), wgpu::TextureFormat::Rgba8UnormSrgb)?;
/// r.set_lights(&gpu.device, &scene.random_lights(1, 100))?;
/// let settings = FrameSettings { mode: ShadingMode::Ltc, ..Default::default() };
/// let mut encoder = gpu.device.create_command_encoder(&Default::default());
/// r.encode_frame(&gpu.device, &mut encoder, &gpu_scene, &scene.camera, &settings);
/// gpu.queue.submit([encoder.finish()]);
/// let radiance = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget)?;
/// # Ok::<(), ltc_render::RenderError>(())
/// ```
pub struct Renderer {
    tables: LtcGpuTables,
    inputs: FrameInputs,
    gbuffer_pass: GBufferPass,
    assign_pass: LightAssignPass,
    lighting_pass: LightingPass,
    resolve_pass: ResolvePass,
    targets: FrameTargets,
    lights: LightSet,
    last_cluster_stats: Option<ClusterStats>,
    timer: Option<GpuTimer>,
}

/// The deepest cause of a wgpu error, in one line (e.g. "Format R32Float is not renderable").
fn innermost_cause(e: &wgpu::Error) -> String {
    let mut cause: &dyn std::error::Error = e;
    while let Some(next) = cause.source() {
        cause = next;
    }
    cause
        .to_string()
        .lines()
        .map(str::trim)
        .rfind(|l| !l.is_empty())
        .unwrap_or("a validation error")
        .to_string()
}

/// Every light of a list within the domain the renderer shades.
fn validate_lights(lights: &[Light]) -> Result<(), RenderError> {
    for (index, light) in lights.iter().enumerate() {
        light.validate().map_err(|source| RenderError::InvalidLight {
            index,
            kind: light.kind.light_type().name(),
            source,
        })?;
    }
    Ok(())
}

fn check_device(device: &wgpu::Device) -> Result<(), RenderError> {
    let need = crate::frame::BATCH_BYTES;
    let have = device.limits().max_uniform_buffer_binding_size;
    if have < need {
        return Err(RenderError::UniformBindingTooSmall { need, have });
    }
    Ok(())
}

impl Renderer {
    /// Builds the passes for a frame size and a display format.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        size: (u32, u32),
        display_format: wgpu::TextureFormat,
    ) -> Result<Self, RenderError> {
        Self::with_light_fetch(device, queue, size, display_format, LightFetch::for_device(device))
    }

    /// Builds the passes as [`Renderer::new`] does, with a given light fetch for the brute-force
    /// loop (both give the same image): the hook of the tests and the benchmark that compare them.
    #[doc(hidden)]
    pub fn with_light_fetch(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        size: (u32, u32),
        display_format: wgpu::TextureFormat,
        fetch: LightFetch,
    ) -> Result<Self, RenderError> {
        check_device(device)?;
        check_size(device, size)?;
        // What a downlevel device refuses (formats, storage in fragment shaders, compute) shows as
        // validation errors; they become one error instead of a panic or a broken renderer.
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let renderer = Self::create(device, queue, size, display_format, fetch);
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Unsupported { reason: innermost_cause(&e) });
        }
        renderer
    }

    fn create(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        size: (u32, u32),
        display_format: wgpu::TextureFormat,
        fetch: LightFetch,
    ) -> Result<Self, RenderError> {
        let tables = LtcGpuTables::embedded(device, queue);
        let inputs = FrameInputs::new(device);
        let gbuffer_pass = GBufferPass::new(device)?;
        let assign_pass = LightAssignPass::new(device, &inputs)?;
        let lighting_pass = LightingPass::with_fetch(device, &inputs, &tables, fetch)?;
        let resolve_pass = ResolvePass::new(device, &inputs, &tables, display_format)?;
        let targets = FrameTargets::new(device, size, display_format, &inputs)?;
        let lights =
            LightSet::new(device, &inputs, &[], INITIAL_CLUSTER_CAPACITY, lighting_pass.area_windows())?;
        Ok(Self {
            timer: GpuTimer::new(device, queue),
            tables,
            inputs,
            gbuffer_pass,
            assign_pass,
            lighting_pass,
            resolve_pass,
            targets,
            lights,
            last_cluster_stats: None,
        })
    }

    /// Returns the light fetch of the brute-force loop.
    #[doc(hidden)]
    pub fn light_fetch(&self) -> LightFetch {
        self.lighting_pass.fetch()
    }

    /// Returns the frame size in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.targets.size()
    }

    /// Returns the current lights.
    pub fn lights(&self) -> &[Light] {
        self.lights.lights()
    }

    /// Returns the light set (batches, cluster list capacity).
    pub fn light_set(&self) -> &LightSet {
        &self.lights
    }

    /// Returns the frame targets of the current size.
    pub fn targets(&self) -> &FrameTargets {
        &self.targets
    }

    /// Returns the G-buffer of the current size (for callers that fill it with their own pass
    /// before [`Renderer::encode_lighting`]).
    pub fn gbuffer(&self) -> &GBuffer {
        self.targets.gbuffer()
    }

    /// Rebuilds the size-dependent targets; pipelines and lights are kept.
    pub fn resize(&mut self, device: &wgpu::Device, size: (u32, u32)) -> Result<(), RenderError> {
        check_size(device, size)?;
        if size == self.size() {
            return Ok(());
        }
        self.targets = FrameTargets::new(device, size, self.resolve_pass.display_format(), &self.inputs)?;
        Ok(())
    }

    /// Replaces the light list. Lists longer than a batch are drawn in several dispatches; a list
    /// beyond what the device can bind is refused with [`RenderError::TooManyLights`].
    /// A light outside the domain the renderer shades is refused with
    /// [`RenderError::InvalidLight`], naming it and the value ([`Light::validate`]).
    pub fn set_lights(&mut self, device: &wgpu::Device, lights: &[Light]) -> Result<(), RenderError> {
        validate_lights(lights)?;
        self.rebuild_lights(device, lights)
    }

    /// A new light set for lights already validated.
    fn rebuild_lights(&mut self, device: &wgpu::Device, lights: &[Light]) -> Result<(), RenderError> {
        let capacity = self.lights.cluster_capacity();
        self.lights =
            LightSet::new(device, &self.inputs, lights, capacity, self.lighting_pass.area_windows())?;
        Ok(())
    }

    /// Updates the light list: in place (one buffer write) when the count of each type is
    /// unchanged, else as [`Renderer::set_lights`]. For animated lights.
    pub fn update_lights(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        lights: &[Light],
    ) -> Result<(), RenderError> {
        validate_lights(lights)?;
        if lights.is_empty() || !self.lights.write(queue, lights) {
            return self.rebuild_lights(device, lights);
        }
        Ok(())
    }

    /// Sets BRDF mode's sampling of area lights: the exact BRDF on n × n cells of each light
    /// (at least 1; [`crate::lights::rect::DEFAULT_AREA_SAMPLES`] unless set), the reference the
    /// LTC's closed form is measured against. Rebuilds the lighting pipelines. On a CPU adapter
    /// (Mesa's llvmpipe) at most 125 per side: the n² cells of a light of each area type are loop
    /// iterations of one shader invocation there, which llvmpipe ends after 65,535 in all.
    pub fn set_area_light_samples(&mut self, device: &wgpu::Device, n: u32) -> Result<(), RenderError> {
        if n.max(1) != self.lighting_pass.area_light_samples() {
            let fetch = self.lighting_pass.fetch();
            self.lighting_pass = LightingPass::build(device, &self.inputs, &self.tables, fetch, n)?;
            if self.lighting_pass.area_windows() != self.lights.area_windows() {
                let lights = self.lights.lights().to_vec();
                self.rebuild_lights(device, &lights)?;
            }
        }
        Ok(())
    }

    /// Returns BRDF mode's cells per side of an area light ([`Renderer::set_area_light_samples`]).
    pub fn area_light_samples(&self) -> u32 {
        self.lighting_pass.area_light_samples()
    }

    /// Shades with other tables than the embedded ones (e.g. a fit of another resolution),
    /// uploaded through `queue`; pipelines are kept. Both tables must have one size.
    pub fn set_tables(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        specular: &ltc_fit::LtcTable,
        diffuse: &ltc_fit::LtcTable,
    ) -> Result<(), RenderError> {
        Ok(self.tables.replace(device, queue, specular, diffuse)?)
    }

    fn frame(&self) -> Frame<'_> {
        Frame { inputs: &self.inputs, targets: &self.targets, lights: &self.lights, tables: &self.tables }
    }

    /// Records a whole frame: G-buffer, (light assignment,) lighting in `settings.mode`,
    /// resolve. With [`LightLoop::Clustered`], check [`Renderer::read_cluster_stats`] after the
    /// submission: an overflowed frame is incomplete ([`Renderer::render`] does this for you).
    pub fn encode_frame(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        scene: &GpuScene,
        camera: &Camera,
        settings: &FrameSettings,
    ) {
        // One staging buffer for all of the frame's uniforms, ahead of all of its passes.
        let mut uploads = Uploads::default();
        self.gbuffer_pass.upload(&mut uploads, camera, self.size());
        self.upload_lighting(&mut uploads, camera, settings);
        uploads.record(device, encoder);
        self.gbuffer_pass.encode(
            encoder,
            &self.targets,
            scene,
            (!settings.hide_emitters).then_some(&self.lights),
            self.timer.as_ref().map(|t| t.render_writes(0)),
        );
        self.encode_lighting_passes(encoder, settings);
    }

    /// Queues the uniforms of the light assignment, lighting and resolve passes.
    fn upload_lighting<'a>(&'a self, uploads: &mut Uploads<'a>, camera: &Camera, settings: &FrameSettings) {
        let size = self.size();
        uploads.write(&self.inputs.uniform, bytemuck::bytes_of(&FrameUniform::new(camera, size.0, size.1)));
        self.resolve_pass.upload(uploads, &self.inputs, settings.mode, &settings.output);
        if settings.light_loop == LightLoop::Clustered {
            self.assign_pass.upload(uploads, camera, size, &self.lights);
        }
    }

    /// Records the lighting only (light assignment, lighting and resolve) over the current
    /// G-buffer, for callers that fill [`Renderer::gbuffer`] themselves.
    pub fn encode_lighting(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        camera: &Camera,
        settings: &FrameSettings,
    ) {
        let mut uploads = Uploads::default();
        self.upload_lighting(&mut uploads, camera, settings);
        uploads.record(device, encoder);
        self.encode_lighting_passes(encoder, settings);
    }

    /// Records the light assignment, lighting and resolve passes (their uniforms already queued).
    fn encode_lighting_passes(&self, encoder: &mut wgpu::CommandEncoder, settings: &FrameSettings) {
        let ts = |pass| self.timer.as_ref().map(|t| t.compute_writes(pass));
        let frame = self.frame();
        match settings.light_loop {
            LightLoop::Clustered => self.assign_pass.encode(encoder, &self.lights, ts(1)),
            // An empty pass keeps the assignment's timestamps defined (0 s).
            LightLoop::BruteForce => drop(encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("no light assignment"),
                timestamp_writes: ts(1),
            })),
        }
        self.lighting_pass.encode(encoder, &frame, settings.mode, settings.light_loop, ts(2));
        self.resolve_pass.encode(encoder, &frame, self.timer.as_ref().map(|t| t.render_writes(3)));
        if let Some(t) = &self.timer {
            t.encode_resolve(encoder);
        }
    }

    /// Encodes and submits a frame. With the clustered loop it reads the assignment's
    /// statistics back and, if the cluster lists overflowed, grows them and renders the frame
    /// again, so no light is ever dropped; so too in BRDF mode on a CPU adapter where a pixel
    /// held more area lights than the frame's windows of them covered.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &GpuScene,
        camera: &Camera,
        settings: &FrameSettings,
    ) -> Result<(), RenderError> {
        camera.validate().map_err(RenderError::InvalidCamera)?;
        settings.output.validate().map_err(RenderError::InvalidSettings)?;
        for _ in 0..3 {
            let mut encoder =
                device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
            self.encode_frame(device, &mut encoder, scene, camera, settings);
            queue.submit([encoder.finish()]);
            if settings.light_loop == LightLoop::BruteForce {
                return Ok(());
            }
            let stats = self.read_cluster_stats(device)?;
            if stats.overflowed {
                self.lights.grow_clusters(device, &self.inputs, stats.total)?;
                continue;
            }
            let covered = self.lights.note_area_per_pixel(stats.max_per_cluster);
            if covered || !LightingPass::takes_windows(settings.mode, &self.lights) {
                return Ok(());
            }
        }
        Err(RenderError::ClusterListsUnsettled { capacity: self.lights.cluster_capacity() })
    }

    /// Reads the light-assignment statistics of the last submitted clustered frame (blocks).
    pub fn read_cluster_stats(&mut self, device: &wgpu::Device) -> Result<ClusterStats, RenderError> {
        let s = self.lights.read_cluster_stats(device)?;
        self.last_cluster_stats = Some(s);
        Ok(s)
    }

    /// Returns the statistics of the last clustered frame read back, if any.
    pub fn cluster_stats(&self) -> Option<ClusterStats> {
        self.last_cluster_stats
    }

    /// Sets the cluster lists' capacity to at least `refs` light references (rounded up to a
    /// power of two), for callers that submit clustered frames themselves and see
    /// [`ClusterStats::overflowed`]. [`Renderer::render`] grows them by itself.
    pub fn set_cluster_capacity(&mut self, device: &wgpu::Device, refs: u32) -> Result<(), RenderError> {
        self.lights.grow_clusters(device, &self.inputs, refs)
    }

    /// Re-runs only the resolve over the last sums, with another output (e.g. another
    /// [`crate::View`]) and the sums' own shading mode.
    pub fn resolve_again(&self, device: &wgpu::Device, queue: &wgpu::Queue, settings: &FrameSettings) {
        let mut encoder =
            device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("resolve") });
        let mut uploads = Uploads::default();
        self.resolve_pass.upload(&mut uploads, &self.inputs, settings.mode, &settings.output);
        uploads.record(device, &mut encoder);
        self.resolve_pass.encode(&mut encoder, &self.frame(), None);
        queue.submit([encoder.finish()]);
    }

    /// Returns the GPU time of each pass of the last submitted frame, where timestamps are
    /// supported.
    pub fn pass_times(&self, device: &wgpu::Device) -> Option<Result<PassTimes, RenderError>> {
        self.timer.as_ref().map(|t| t.read(device))
    }

    /// Returns the HDR radiance target (linear, before exposure).
    pub fn radiance_texture(&self) -> &wgpu::Texture {
        self.targets.radiance_texture()
    }

    /// Returns the tone-mapped display target.
    pub fn display_texture(&self) -> &wgpu::Texture {
        self.targets.display_texture()
    }

    /// Returns the display target's view.
    pub fn display_view(&self) -> &wgpu::TextureView {
        self.targets.display_view()
    }

    /// Reads a target of the last frame back (blocks until the GPU is done): the radiance, the
    /// display image, the per-pixel sums or the G-buffer ([`TargetReadback`]).
    ///
    /// ```no_run
    /// # fn f(r: &ltc_render::Renderer, d: &wgpu::Device, q: &wgpu::Queue) -> Result<(), ltc_render::RenderError> {
    /// let rgba = r.read(d, q, ltc_render::frame::RadianceTarget)?;
    /// # Ok(()) }
    /// ```
    pub fn read<T: TargetReadback>(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: T,
    ) -> Result<T::Data, RenderError> {
        target.read(&self.targets, device, queue)
    }
}
