//! [`Renderer`]: the three passes, the size-dependent targets and the light list of one view.

use crate::passes::{
    AccumulatePass, ClusterBindings, ClusterPass, ClusterStats, Culling, FrameBindings, FrameUniform,
    GBuffer, GBufferPass, LightBuffer, ResolvePass, ResolveSettings,
};
use crate::scene::{Camera, GpuScene};
use crate::timing::{GpuTimer, PassTimes};
use crate::{LtcGpuTables, PointLight, RenderError};

/// A complete frame: G-buffer, accumulation and resolve, on the caller's device and queue.
///
/// Pipelines and layouts are built once in [`Renderer::new`]; [`Renderer::resize`] rebuilds only
/// the size-dependent targets; [`Renderer::encode_frame`] records a frame into any encoder.
///
/// ```no_run
/// use ltc_render::{GpuContext, GpuScene, Renderer, ResolveSettings, Scene, ShadingMode};
/// let gpu = GpuContext::new()?;
/// let scene = Scene::sphere_grid();
/// let gpu_scene = GpuScene::new(&gpu.device, &gpu.queue, &scene);
/// let mut r = Renderer::new(&gpu.device, &gpu.queue, (256, 256), wgpu::TextureFormat::Rgba8UnormSrgb)?;
/// r.set_lights(&gpu.device, &scene.random_lights(1, 100))?;
/// let settings = ResolveSettings { mode: ShadingMode::Ltc, ..Default::default() };
/// let mut encoder = gpu.device.create_command_encoder(&Default::default());
/// r.encode_frame(&gpu.queue, &mut encoder, &gpu_scene, &scene.camera, &settings);
/// gpu.queue.submit([encoder.finish()]);
/// let radiance = r.read_radiance(&gpu.device, &gpu.queue)?;
/// # Ok::<(), ltc_render::RenderError>(())
/// ```
pub struct Renderer {
    size: (u32, u32),
    /// The LTC tables (group 1).
    pub tables: LtcGpuTables,
    /// Frame uniform and G-buffer bindings (group 0).
    pub frame: FrameBindings,
    /// The G-buffer pass.
    pub gbuffer_pass: GBufferPass,
    /// The accumulation pass.
    pub accumulate: AccumulatePass,
    /// The resolve pass.
    pub resolve: ResolvePass,
    /// Clustered light culling (assignment and clustered accumulation).
    pub clusters: ClusterPass,
    /// The G-buffer of the current size.
    pub gbuffer: GBuffer,
    cluster_bindings: ClusterBindings,
    last_cluster_stats: Option<ClusterStats>,
    lights: LightBuffer,
    light_list: Vec<PointLight>,
    sums_bind_group: wgpu::BindGroup,
    radiance: (wgpu::Texture, wgpu::TextureView),
    display: (wgpu::Texture, wgpu::TextureView),
    timer: Option<GpuTimer>,
}

fn check_device(device: &wgpu::Device) -> Result<(), RenderError> {
    let need = u64::from(crate::passes::BATCH_SIZE) * std::mem::size_of::<crate::GpuPointLight>() as u64;
    let have = device.limits().max_uniform_buffer_binding_size;
    if have < need {
        return Err(RenderError::Unsupported(format!(
            "a batch of lights is a {need}-byte uniform binding, and this device allows {have} bytes \
             (request wgpu::Limits::default() or the adapter's limits)"
        )));
    }
    Ok(())
}

fn check_size(device: &wgpu::Device, size: (u32, u32)) -> Result<(), RenderError> {
    let l = device.limits();
    let max = l.max_texture_dimension_2d;
    let sums = u64::from(size.0) * u64::from(size.1) * 32;
    if size.0 == 0 || size.1 == 0 || size.0 > max || size.1 > max || sums > l.max_storage_buffer_binding_size
    {
        return Err(RenderError::FrameSize { width: size.0, height: size.1, max });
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
        check_device(device)?;
        check_size(device, size)?;
        let tables = LtcGpuTables::embedded(device);
        let mut frame = FrameBindings::new(device);
        let gbuffer_pass = GBufferPass::new(device);
        let accumulate = AccumulatePass::new(device, &frame, &tables);
        let resolve = ResolvePass::new(device, &frame, &tables, display_format);
        let gbuffer = GBuffer::new(device, size);
        frame.bind(device, &gbuffer);
        let lights = accumulate.create_lights(device, &[], u64::from(size.0) * u64::from(size.1))?;
        let sums_bind_group = resolve.bind_sums(device, &lights);
        let clusters = ClusterPass::new(device, &frame, &tables, 1 << 20);
        let cluster_bindings = clusters.bind(device, &lights);
        let radiance = resolve.create_radiance_target(device, size);
        let display = crate::passes::gbuffer_target(device, "display", size, display_format);
        let timer = GpuTimer::new(device, queue);
        Ok(Self {
            size,
            tables,
            frame,
            gbuffer_pass,
            accumulate,
            resolve,
            clusters,
            gbuffer,
            cluster_bindings,
            last_cluster_stats: None,
            lights,
            light_list: vec![],
            sums_bind_group,
            radiance,
            display,
            timer,
        })
    }

    /// Frame size in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// The current lights.
    pub fn lights(&self) -> &[PointLight] {
        &self.light_list
    }

    /// The light buffer (its sums hold the last frame's per-pixel sums).
    pub fn light_buffer(&self) -> &LightBuffer {
        &self.lights
    }

    /// Rebuilds what depends on the size (G-buffer, sums, targets); pipelines are kept.
    pub fn resize(&mut self, device: &wgpu::Device, size: (u32, u32)) -> Result<(), RenderError> {
        check_size(device, size)?;
        if size == self.size {
            return Ok(());
        }
        self.size = size;
        self.gbuffer = GBuffer::new(device, size);
        self.frame.bind(device, &self.gbuffer);
        self.radiance = self.resolve.create_radiance_target(device, size);
        self.display = crate::passes::gbuffer_target(device, "display", size, self.resolve.display_format);
        let lights = std::mem::take(&mut self.light_list);
        self.set_lights(device, &lights)
    }

    /// Replaces the light list. Lists longer than a batch are drawn in several dispatches; a list
    /// beyond what the device can bind is refused with [`RenderError::TooManyLights`].
    pub fn set_lights(&mut self, device: &wgpu::Device, lights: &[PointLight]) -> Result<(), RenderError> {
        self.lights =
            self.accumulate.create_lights(device, lights, u64::from(self.size.0) * u64::from(self.size.1))?;
        self.sums_bind_group = self.resolve.bind_sums(device, &self.lights);
        self.cluster_bindings = self.clusters.bind(device, &self.lights);
        self.light_list = lights.to_vec();
        Ok(())
    }

    /// Shades with other tables than the embedded ones (e.g. a fit of another resolution);
    /// pipelines are kept.
    ///
    /// # Panics
    /// If the two tables differ in size.
    pub fn set_tables(
        &mut self,
        device: &wgpu::Device,
        specular: &ltc_fit::LtcTable,
        diffuse: &ltc_fit::LtcTable,
    ) {
        self.tables.replace(device, specular, diffuse);
    }

    /// Updates the light list: in place (one buffer write) when the count is unchanged, else as
    /// [`Renderer::set_lights`]. For animated lights.
    pub fn update_lights(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        lights: &[PointLight],
    ) -> Result<(), RenderError> {
        if lights.len() != self.light_list.len() || lights.is_empty() {
            return self.set_lights(device, lights);
        }
        let raw: Vec<crate::GpuPointLight> = lights.iter().map(crate::GpuPointLight::from).collect();
        queue.write_buffer(self.lights.light_buffer(), 0, bytemuck::cast_slice(&raw));
        self.light_list.clear();
        self.light_list.extend_from_slice(lights);
        Ok(())
    }

    /// Records a whole frame: G-buffer, (light assignment,) accumulation in `settings.mode`,
    /// resolve. With [`Culling::Clustered`], check [`Renderer::read_cluster_stats`] after the
    /// submission: an overflowed frame is incomplete ([`Renderer::render`] does this for you).
    pub fn encode_frame(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        scene: &GpuScene,
        camera: &Camera,
        settings: &ResolveSettings,
    ) {
        let aspect = self.size.0 as f32 / self.size.1 as f32;
        let vp = camera.view_proj(aspect);
        self.gbuffer_pass.set_camera(queue, vp, camera.position);
        queue.write_buffer(
            &self.frame.uniform,
            0,
            bytemuck::bytes_of(&FrameUniform::new(camera, self.size.0, self.size.1)),
        );
        self.gbuffer_pass.encode(
            encoder,
            &self.gbuffer,
            scene,
            self.timer.as_ref().map(|t| t.render_writes(0)),
        );
        self.encode_lighting(queue, encoder, camera, settings);
    }

    /// Records the lighting only (light assignment, accumulation and resolve) over the current
    /// G-buffer, for callers that fill [`Renderer::gbuffer`] and the frame uniform themselves.
    pub fn encode_lighting(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        camera: &Camera,
        settings: &ResolveSettings,
    ) {
        self.resolve.set_settings(queue, settings);
        let ts = |pass| self.timer.as_ref().map(|t| t.compute_writes(pass));
        match settings.culling {
            Culling::Clustered => {
                self.clusters.set_camera(queue, camera, self.size, self.lights.len());
                self.clusters.encode_assign(encoder, &self.cluster_bindings, ts(1));
                self.clusters.encode_accumulate(
                    encoder,
                    settings.mode,
                    &self.frame,
                    &self.tables,
                    &self.cluster_bindings,
                    &self.lights,
                    self.size,
                    ts(2),
                );
            }
            Culling::BruteForce => {
                // An empty pass keeps the assignment's timestamps defined (0 s).
                drop(encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("no light assignment"),
                    timestamp_writes: ts(1),
                }));
                self.accumulate.encode(
                    encoder,
                    settings.mode,
                    &self.frame,
                    &self.tables,
                    &self.lights,
                    self.size,
                    ts(2),
                );
            }
        }
        self.resolve.encode(
            encoder,
            &self.frame,
            &self.tables,
            &self.sums_bind_group,
            &self.radiance.1,
            &self.display.1,
            self.timer.as_ref().map(|t| t.render_writes(3)),
        );
        if let Some(t) = &self.timer {
            t.encode_resolve(encoder);
        }
    }

    /// Encodes and submits a frame. With clustered culling it reads the assignment's stats back
    /// and, if the cluster lists overflowed, grows them and renders the frame again, so no light
    /// is ever dropped.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &GpuScene,
        camera: &Camera,
        settings: &ResolveSettings,
    ) -> Result<(), RenderError> {
        for _ in 0..3 {
            let mut encoder =
                device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
            self.encode_frame(queue, &mut encoder, scene, camera, settings);
            queue.submit([encoder.finish()]);
            if settings.culling == Culling::BruteForce {
                return Ok(());
            }
            let stats = self.read_cluster_stats(device)?;
            if !stats.overflowed {
                return Ok(());
            }
            self.clusters.grow(device, stats.total)?;
            self.cluster_bindings = self.clusters.bind(device, &self.lights);
        }
        Err(RenderError::Unsupported("the cluster lists kept overflowing".into()))
    }

    /// Reads the light-assignment stats of the last submitted clustered frame (blocks).
    pub fn read_cluster_stats(&mut self, device: &wgpu::Device) -> Result<ClusterStats, RenderError> {
        let s = self.clusters.read_stats(device)?;
        self.last_cluster_stats = Some(s);
        Ok(s)
    }

    /// The stats of the last clustered frame read back, if any.
    pub fn cluster_stats(&self) -> Option<ClusterStats> {
        self.last_cluster_stats
    }

    /// Re-runs only the resolve (e.g. for another [`crate::View`]) over the last sums.
    pub fn resolve_again(&self, device: &wgpu::Device, queue: &wgpu::Queue, settings: &ResolveSettings) {
        self.resolve.set_settings(queue, settings);
        let mut encoder =
            device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("resolve") });
        self.resolve.encode(
            &mut encoder,
            &self.frame,
            &self.tables,
            &self.sums_bind_group,
            &self.radiance.1,
            &self.display.1,
            None,
        );
        queue.submit([encoder.finish()]);
    }

    /// GPU time of each pass of the last submitted frame, where timestamps are supported.
    pub fn pass_times(&self, device: &wgpu::Device) -> Option<Result<PassTimes, RenderError>> {
        self.timer.as_ref().map(|t| t.read(device))
    }

    /// The HDR radiance target (linear, before exposure).
    pub fn radiance_texture(&self) -> &wgpu::Texture {
        &self.radiance.0
    }

    /// The tone-mapped display target.
    pub fn display_texture(&self) -> &wgpu::Texture {
        &self.display.0
    }

    /// The display target's view.
    pub fn display_view(&self) -> &wgpu::TextureView {
        &self.display.1
    }

    /// Linear radiance of the last frame, RGBA per pixel, rows top to bottom.
    pub fn read_radiance(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Vec<[f32; 4]>, RenderError> {
        let b = crate::readback::read_texture(device, queue, &self.radiance.0, 16)?;
        Ok(crate::readback::f32s(&b).chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect())
    }

    /// The display target's bytes (4 per pixel).
    pub fn read_display(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Vec<u8>, RenderError> {
        crate::readback::read_texture(device, queue, &self.display.0, 4)
    }

    /// The G-buffer of the last frame, decoded.
    pub fn read_gbuffer(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<crate::cpu::GBufferData, RenderError> {
        use crate::readback::{f16s, f32s, read_texture};
        let four = |v: Vec<f32>| v.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect::<Vec<_>>();
        let g = &self.gbuffer;
        Ok(crate::cpu::GBufferData {
            width: self.size.0,
            height: self.size.1,
            normal_roughness: four(f16s(&read_texture(device, queue, &g.normal_roughness.0, 8)?)),
            base_metallic: four(f16s(&read_texture(device, queue, &g.base_metallic.0, 8)?)),
            emissive: four(f16s(&read_texture(device, queue, &g.emissive.0, 8)?)),
            distance: f32s(&read_texture(device, queue, &g.distance.0, 4)?),
        })
    }
}
