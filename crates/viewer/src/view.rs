//! The viewer's render core, independent of any window: settings, the scene and its lights, the
//! renderer, the difference image, timings. The egui app drives it; so do `--screenshot` runs and
//! the soak test.

use crate::OrbitCamera;
use glam::Vec3;
use ltc_render::{
    wgpu, FrameSettings, GpuScene, Light, LightLoop, LightMix, LightRange, LightType, Output, PassTimes,
    PerType, RenderError, Renderer, Scene, ShadingMode, ToneMap, View,
};

/// What the view shows (`--mode` on the command line).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum DisplayMode {
    /// Linearly transformed cosines.
    Ltc,
    /// The exact BRDF.
    Brdf,
    /// |LTC − BRDF| as a heat map, with the frame's relL1.
    Difference,
    /// Lights per cluster as a heat map (turns clustered culling on).
    LightCount,
}

/// Every setting of the side panel (each also a command-line flag).
#[derive(Clone, Debug, PartialEq)]
pub struct ViewSettings {
    /// What to show.
    pub display: DisplayMode,
    /// Number of random lights of each type, each 0 to [`max_lights`] (spot lights aimed at
    /// random points of the scene).
    pub light_counts: LightMix,
    /// Scale of each area-light type's sizes (1: the random lights' sizes, [`Scene::random_lights`]; every light
    /// of the type, a scene's own included); ignored for the punctual types.
    pub area_sizes: PerType<f32>,
    /// Seed of the light set.
    pub seed: u64,
    /// Whether lights move.
    pub animate: bool,
    /// Scale applied to every light's intensity.
    pub intensity: f32,
    /// Material override (roughness, metallic) for every object, if set.
    pub material_override: Option<(f32, f32)>,
    /// Linear exposure.
    pub exposure: f32,
    /// Tone map.
    pub tone_map: ToneMap,
    /// Render resolution over the view's size in pixels.
    pub render_scale: f32,
    /// Brute-force or clustered light loop.
    pub light_loop: LightLoop,
    /// Give every light this range in metres (0: their own, see [`LightRange`]).
    pub light_range: f32,
    /// Leave the area lights' own surfaces out of the frame.
    pub hide_emitters: bool,
    /// Full scale of the difference heat map, relative to the mean BRDF pixel.
    pub difference_scale: f32,
}

impl Default for ViewSettings {
    fn default() -> Self {
        Self {
            display: DisplayMode::Ltc,
            light_counts: LightMix::of(LightType::Point, 100),
            area_sizes: PerType::from_fn(|_| 1.0),
            seed: 1,
            animate: true,
            intensity: 1.0,
            material_override: None,
            exposure: 1.0,
            tone_map: ToneMap::Aces,
            render_scale: 0.25,
            light_loop: LightLoop::BruteForce,
            light_range: 0.0,
            hide_emitters: false,
            difference_scale: 4.0,
        }
    }
}

/// The most lights of a clustered type (point, spot) the viewer offers.
pub const MAX_LIGHTS: usize = 65_536;
/// The most lights of a type that every pixel loops over (directional) the viewer offers.
pub const MAX_DIRECTIONAL_LIGHTS: usize = 8;

/// Returns the most lights of a type the viewer offers: [`MAX_LIGHTS`] for a clustered type,
/// [`MAX_DIRECTIONAL_LIGHTS`] for one that every pixel loops over.
pub fn max_lights(t: LightType) -> usize {
    if t.is_clustered() {
        MAX_LIGHTS
    } else {
        MAX_DIRECTIONAL_LIGHTS
    }
}

/// The render core of the viewer.
pub struct ViewCore {
    /// Current settings.
    pub settings: ViewSettings,
    /// The camera.
    pub camera: OrbitCamera,
    /// The scene being shown.
    pub scene: Scene,
    /// The renderer (on the caller's device).
    pub renderer: Renderer,
    gpu_scene: GpuScene,
    base_lights: Vec<Light>,
    lights_key: (LightMix, u64),
    applied_override: Option<(f32, f32)>,
    time: f32,
    /// relL1 between LTC and BRDF of the last difference frame.
    pub last_rel_l1: Option<f64>,
    /// GPU time per pass of the last frame, where timestamps exist.
    pub last_pass_times: Option<PassTimes>,
    /// Difference image (RGBA8) of the last difference frame.
    pub difference_rgba: Vec<u8>,
    /// The last error (shown by the UI), if any.
    pub error: Option<String>,
    /// Name of the scene shown (a file name, or [`BUILT_IN_SCENE`]).
    pub scene_name: String,
    /// What the loaded scene file could not show, one sentence each.
    pub warnings: Vec<String>,
}

/// The name the built-in scene is shown under.
pub const BUILT_IN_SCENE: &str = "built-in sphere grid";

impl ViewCore {
    /// A core on the built-in scene, rendering at `size`.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        size: (u32, u32),
        settings: ViewSettings,
    ) -> Result<Self, RenderError> {
        let scene = Scene::sphere_grid();
        let renderer = Renderer::new(device, queue, (size.0.max(1), size.1.max(1)), format)?;
        let gpu_scene = GpuScene::new(device, queue, &scene);
        Ok(Self {
            camera: OrbitCamera::from_camera(&scene.camera),
            settings,
            gpu_scene,
            scene,
            renderer,
            base_lights: vec![],
            lights_key: (LightMix::of(LightType::Point, usize::MAX), 0),
            applied_override: None,
            time: 0.0,
            last_rel_l1: None,
            last_pass_times: None,
            difference_rgba: vec![],
            error: None,
            scene_name: BUILT_IN_SCENE.into(),
            warnings: vec![],
        })
    }

    /// Opens a glTF 2.0 scene (`.gltf` or `.glb`) and shows it, framed from its bounds; its own
    /// lights join the random ones. A file that does not load leaves the current scene and sets
    /// [`ViewCore::error`] to one sentence naming the file and the problem. Returns whether it
    /// loaded.
    pub fn load_scene_file(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        path: &std::path::Path,
    ) -> bool {
        match ltc_render::gltf::load(path) {
            Ok(loaded) => {
                self.set_scene(device, queue, loaded.scene);
                self.scene_name = path
                    .file_name()
                    .map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into());
                self.warnings = loaded.warnings;
                self.error = None;
                true
            }
            Err(e) => {
                self.error = Some(e.to_string());
                false
            }
        }
    }

    /// Goes back to the built-in sphere grid.
    pub fn show_built_in_scene(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) {
        self.set_scene(device, queue, Scene::sphere_grid());
        self.scene_name = BUILT_IN_SCENE.into();
        self.warnings.clear();
        self.error = None;
    }

    fn frame_settings(&self, mode: ShadingMode) -> FrameSettings {
        let s = &self.settings;
        let (view, light_loop) = match s.display {
            DisplayMode::LightCount => (View::LightCount, LightLoop::Clustered),
            _ => (View::Full, s.light_loop),
        };
        let output = Output { view, tone_map: s.tone_map, exposure: s.exposure, heat_scale: 32.0 };
        FrameSettings { mode, light_loop, output, hide_emitters: s.hide_emitters }
    }

    fn light_loop(&self) -> LightLoop {
        self.frame_settings(ShadingMode::Ltc).light_loop
    }

    /// Brings lights, materials and size up to date, then renders one frame (two for the
    /// difference view). `dt` advances the light animation.
    pub fn frame(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        size: (u32, u32),
        dt: f32,
    ) -> Result<(), RenderError> {
        if size.0 == 0 || size.1 == 0 {
            return Ok(()); // minimized
        }
        self.renderer.resize(device, size)?;
        if self.settings.material_override != self.applied_override {
            self.apply_material_override(queue);
        }
        if self.settings.animate {
            self.time += dt;
        }
        self.update_lights(device, queue)?;
        let camera = self.camera.camera();
        match self.settings.display {
            DisplayMode::Difference => {
                let a = self.render_mode(device, queue, &camera, ShadingMode::Ltc)?;
                let b = self.render_mode(device, queue, &camera, ShadingMode::Brdf)?;
                self.last_rel_l1 = Some(ltc_render::compare::rel_l1(&a, &b));
                self.difference_rgba = ltc_render::compare::heat_rgba(
                    &ltc_render::compare::relative_difference(&a, &b),
                    self.settings.difference_scale,
                );
            }
            DisplayMode::Ltc | DisplayMode::LightCount => {
                self.render_only(device, queue, &camera, ShadingMode::Ltc)?
            }
            DisplayMode::Brdf => self.render_only(device, queue, &camera, ShadingMode::Brdf)?,
        }
        self.last_pass_times = self.renderer.pass_times(device).transpose()?;
        Ok(())
    }

    fn render_only(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        camera: &ltc_render::Camera,
        mode: ShadingMode,
    ) -> Result<(), RenderError> {
        let s = self.frame_settings(mode);
        self.renderer.render(device, queue, &self.gpu_scene, camera, &s)
    }

    fn render_mode(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        camera: &ltc_render::Camera,
        mode: ShadingMode,
    ) -> Result<Vec<[f32; 4]>, RenderError> {
        self.render_only(device, queue, camera, mode)?;
        self.renderer.read(device, queue, ltc_render::frame::RadianceTarget)
    }

    fn apply_material_override(&mut self, queue: &wgpu::Queue) {
        let mut materials = self.scene.materials.clone();
        if let Some((roughness, metallic)) = self.settings.material_override {
            for m in &mut materials {
                m.roughness = roughness.clamp(0.0, 1.0);
                m.metallic = metallic.clamp(0.0, 1.0);
            }
        }
        self.gpu_scene.write_materials(queue, &materials);
        self.applied_override = self.settings.material_override;
    }

    /// Shows another scene (a loaded glTF, say): uploads it, frames the camera from it and
    /// rebuilds the light set inside its bounds. The scene's own lights are added to the random
    /// ones.
    pub fn set_scene(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: Scene) {
        self.gpu_scene = GpuScene::new(device, queue, &scene);
        self.camera = OrbitCamera::from_camera(&scene.camera);
        self.scene = scene;
        self.lights_key = (LightMix::of(LightType::Point, usize::MAX), 0);
        self.applied_override = None;
    }

    fn update_lights(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<(), RenderError> {
        let s = &self.settings;
        let mix = LightMix::from_fn(|t| s.light_counts[t].min(max_lights(t)));
        let key = (mix, s.seed);
        if key != self.lights_key {
            self.base_lights = self.scene.lights.clone();
            self.base_lights.extend(self.scene.random_lights(s.seed, mix));
            self.lights_key = key;
        }
        let (light_loop, range) = (self.light_loop(), LightRange::from_metres(s.light_range));
        let (t, k) = (self.time, s.intensity.max(0.0));
        // Circles of 0.35 m in the built-in scene, scaled with the light box.
        let diagonal = |(lo, hi): (Vec3, Vec3)| (hi - lo).length();
        let radius =
            0.35 * diagonal(self.scene.light_bounds) / diagonal(ltc_render::scene::SPHERE_GRID_LIGHT_BOUNDS);
        let lights: Vec<Light> = self
            .base_lights
            .iter()
            .enumerate()
            .map(|(i, l)| {
                // Each light circles its home position at its own rate.
                let phase = i as f32 * 2.399_963;
                let w = 0.4 + 0.6 * ((i * 7919) % 97) as f32 / 97.0;
                let offset = Vec3::new((t * w + phase).cos(), 0.0, (t * w + phase).sin()) * radius;
                let sized = l.with_scaled_size(s.area_sizes[l.kind.light_type()].max(0.0));
                range.apply(
                    Light { position: l.position + offset, intensity: l.intensity * k, ..sized },
                    light_loop,
                )
            })
            .collect();
        self.renderer.update_lights(device, queue, &lights)
    }

    /// The rendered frame as RGBA8 rows (the display target, or the difference image).
    pub fn read_frame(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Vec<u8>, RenderError> {
        if self.settings.display == DisplayMode::Difference && !self.difference_rgba.is_empty() {
            return Ok(self.difference_rgba.clone());
        }
        self.renderer.read(device, queue, ltc_render::frame::DisplayTarget)
    }
}
