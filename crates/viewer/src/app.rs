//! The egui application: a side panel of settings, the rendered view with orbit/pan/zoom, a
//! help window, keyboard shortcuts, GPU times and a plot of frame and pass times.

use crate::view::{max_lights, DisplayMode, ViewCore, ViewSettings};
use eframe::egui;
use eframe::egui_wgpu;
use ltc_render::LightType;
use ltc_render::{wgpu, LightLoop, ToneMap};
use std::collections::VecDeque;
use std::path::PathBuf;
use std::time::Instant;

/// Keyboard shortcuts, as listed in the help window and the README.
pub const SHORTCUTS: &[(&str, &str)] = &[
    ("L", "LTC shading"),
    ("B", "exact BRDF shading"),
    ("D", "difference heat map (LTC vs BRDF)"),
    ("H", "lights per cluster heat map"),
    ("C", "clustered culling on/off"),
    ("Space", "pause / resume the light animation"),
    ("P", "screenshot (viewer-<n>.png)"),
    ("R", "reset the camera"),
    ("F1", "this help"),
    ("drag", "orbit · right/middle drag or shift+drag: pan · scroll: zoom"),
];

/// A request to write the frame to a file after some frames, then quit.
#[derive(Clone, Debug, PartialEq)]
pub struct ScreenshotRequest {
    /// PNG to write.
    pub path: PathBuf,
    /// Frames to render first.
    pub frames: usize,
    /// Close the window once it is written (`--screenshot`), or keep running (the P key).
    pub exit_after: bool,
    /// The whole window, side panel and plot included (`--window-screenshot`), instead of the
    /// rendered view alone.
    pub whole_window: bool,
}

/// Where egui's screenshot callback leaves the window's pixels.
type WindowPixels = std::sync::Arc<std::sync::Mutex<Option<std::sync::Arc<egui::ColorImage>>>>;

/// The viewer application.
pub struct ViewerApp {
    /// The render core; `None` where no wgpu device was available.
    pub core: Option<ViewCore>,
    /// Why there is no core, or the last rendering error.
    pub fatal: Option<String>,
    adapter: String,
    render_state: Option<egui_wgpu::RenderState>,
    native_texture: Option<egui::TextureId>,
    registered_size: (u32, u32),
    difference_texture: Option<egui::TextureHandle>,
    frame_times: VecDeque<f32>,
    /// GPU time per pass of the last frames (seconds), where timestamps are available.
    gpu_times: VecDeque<ltc_render::PassTimes>,
    /// A whole-window screenshot requested from egui, written when its pixels arrive.
    window_shot: Option<(ScreenshotRequest, WindowPixels)>,
    last_frame: Option<Instant>,
    show_help: bool,
    screenshot: Option<ScreenshotRequest>,
    frames_rendered: usize,
    /// When frame 10 was rendered, for the mean frame rate after warm-up.
    warm_since: Option<(Instant, usize)>,
    screenshots_taken: usize,
    /// A message for the status line (screenshots written, …).
    pub status: Option<String>,
}

impl ViewerApp {
    /// Opens a glTF scene file in the view (command line, dropped file); errors show in the
    /// side panel.
    pub fn open_scene(&mut self, path: &std::path::Path) {
        if let (Some(core), Some(rs)) = (self.core.as_mut(), self.render_state.as_ref()) {
            core.load_scene_file(&rs.device, &rs.queue, path);
        }
    }

    /// Builds the app on eframe's wgpu device.
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        settings: ViewSettings,
        screenshot: Option<ScreenshotRequest>,
    ) -> Self {
        let mut app = Self {
            core: None,
            fatal: None,
            adapter: String::new(),
            render_state: cc.wgpu_render_state.clone(),
            native_texture: None,
            registered_size: (0, 0),
            difference_texture: None,
            frame_times: VecDeque::with_capacity(PLOT_FRAMES),
            gpu_times: VecDeque::with_capacity(PLOT_FRAMES),
            window_shot: None,
            last_frame: None,
            show_help: false,
            screenshot,
            frames_rendered: 0,
            warm_since: None,
            screenshots_taken: 0,
            status: None,
        };
        match &cc.wgpu_render_state {
            None => app.fatal = Some(
                "no wgpu device: install Mesa's lavapipe (apt-get install mesa-vulkan-drivers libvulkan1) \
                     or a Vulkan driver"
                    .into(),
            ),
            Some(rs) => {
                app.adapter = rs.adapter.get_info().name;
                match ViewCore::new(
                    &rs.device,
                    &rs.queue,
                    wgpu::TextureFormat::Rgba8UnormSrgb,
                    (64, 64),
                    settings,
                ) {
                    Ok(core) => app.core = Some(core),
                    Err(e) => app.fatal = Some(e.to_string()),
                }
            }
        }
        app
    }

    /// The last rendered frame as RGBA8 rows (for tests and screenshots).
    pub fn read_frame(&self) -> Result<Vec<u8>, String> {
        match (&self.core, &self.render_state) {
            (Some(core), Some(rs)) => core.read_frame(&rs.device, &rs.queue).map_err(|e| e.to_string()),
            _ => Err(self.fatal.clone().unwrap_or_else(|| "no render core".into())),
        }
    }

    /// Frames per second over the last second of frames (the viewer's own frame timer).
    pub fn fps(&self) -> f32 {
        let n = self.frame_times.len().min(30);
        if n == 0 {
            return 0.0;
        }
        let sum: f32 = self.frame_times.iter().rev().take(n).sum();
        n as f32 / sum.max(1e-6)
    }

    fn handle_keys(&mut self, ctx: &egui::Context) {
        let Some(core) = self.core.as_mut() else { return };
        let pressed = |k| ctx.input(|i| i.key_pressed(k));
        let s = &mut core.settings;
        if pressed(egui::Key::L) {
            s.display = DisplayMode::Ltc;
        }
        if pressed(egui::Key::B) {
            s.display = DisplayMode::Brdf;
        }
        if pressed(egui::Key::D) {
            s.display = DisplayMode::Difference;
        }
        if pressed(egui::Key::H) {
            s.display = DisplayMode::LightCount;
        }
        if pressed(egui::Key::C) {
            s.light_loop = if s.light_loop == LightLoop::Clustered {
                LightLoop::BruteForce
            } else {
                LightLoop::Clustered
            };
        }
        if pressed(egui::Key::Space) {
            s.animate = !s.animate;
        }
        if pressed(egui::Key::R) {
            core.camera.reset();
        }
        if pressed(egui::Key::F1) {
            self.show_help = !self.show_help;
        }
        if pressed(egui::Key::P) {
            self.screenshots_taken += 1;
            self.pending_screenshot(PathBuf::from(format!("viewer-{}.png", self.screenshots_taken)));
        }
    }

    fn pending_screenshot(&mut self, path: PathBuf) {
        self.screenshot = Some(ScreenshotRequest {
            path,
            frames: self.frames_rendered + 1,
            exit_after: false,
            whole_window: false,
        });
    }

    fn side_panel(&mut self, ui: &mut egui::Ui, dt: f32) {
        let fps = self.fps();
        let Some(core) = self.core.as_mut() else { return };
        ui.heading("LTC lights");
        ui.label(format!("adapter: {}", self.adapter));
        ui.horizontal(|ui| {
            ui.label(format!("scene: {}", core.scene_name));
            if core.scene_name != crate::view::BUILT_IN_SCENE && ui.button("built-in").clicked() {
                if let Some(rs) = self.render_state.as_ref() {
                    core.show_built_in_scene(&rs.device, &rs.queue);
                }
            }
        });
        if !core.warnings.is_empty() {
            ui.collapsing(format!("{} warning(s) from the scene file", core.warnings.len()), |ui| {
                for w in &core.warnings {
                    ui.label(w);
                }
            });
        }
        ui.small("drop a .gltf or .glb file on the window to open it");
        let s = &mut core.settings;
        ui.separator();
        ui.label("shading");
        ui.horizontal_wrapped(|ui| {
            ui.selectable_value(&mut s.display, DisplayMode::Ltc, "LTC");
            ui.selectable_value(&mut s.display, DisplayMode::Brdf, "BRDF");
            ui.selectable_value(&mut s.display, DisplayMode::Difference, "Difference");
            ui.selectable_value(&mut s.display, DisplayMode::LightCount, "Lights per cluster");
        });
        if s.display == DisplayMode::Difference {
            ui.add(
                egui::Slider::new(&mut s.difference_scale, 0.25..=64.0).logarithmic(true).text("heat scale"),
            );
            match core.last_rel_l1 {
                Some(e) => ui.label(format!("relL1 (LTC vs BRDF, this frame): {e:.4}")),
                None => ui.label("relL1: —"),
            };
        }
        let mut culled = s.light_loop == LightLoop::Clustered;
        ui.checkbox(&mut culled, "clustered light culling");
        s.light_loop = if culled { LightLoop::Clustered } else { LightLoop::BruteForce };
        ui.separator();
        for t in LightType::ALL {
            let count = &mut s.light_counts[t];
            let slider = egui::Slider::new(count, 0..=max_lights(t)).logarithmic(t.is_clustered());
            ui.add(slider.text(format!("{} lights", t.name())));
            if t.is_area() {
                let size = &mut s.area_sizes[t];
                ui.add(
                    egui::Slider::new(size, 0.1..=10.0)
                        .logarithmic(true)
                        .text(format!("{} size ×", t.name())),
                );
            }
            if t == LightType::Point {
                ui.horizontal(|ui| {
                    for n in [100, 500, 1000, 5000] {
                        if ui.button(n.to_string()).clicked() {
                            s.light_counts[t] = n;
                        }
                    }
                });
            }
        }
        ui.add(egui::Slider::new(&mut s.light_range, 0.0..=5.0).text("light range (m, 0 = unbounded)"));
        let mut emitters = !s.hide_emitters;
        ui.checkbox(&mut emitters, "draw the area lights' surfaces");
        s.hide_emitters = !emitters;
        ui.checkbox(&mut s.animate, "animate lights");
        ui.add(egui::Slider::new(&mut s.intensity, 0.0..=10.0).logarithmic(true).text("intensity"));
        let mut over = s.material_override.is_some();
        ui.checkbox(&mut over, "override material");
        if over {
            let (mut r, mut m) = s.material_override.unwrap_or((0.5, 0.0));
            ui.add(egui::Slider::new(&mut r, 0.0..=1.0).text("roughness"));
            ui.add(egui::Slider::new(&mut m, 0.0..=1.0).text("metallic"));
            s.material_override = Some((r, m));
        } else {
            s.material_override = None;
        }
        ui.separator();
        ui.add(egui::Slider::new(&mut s.exposure, 0.01..=16.0).logarithmic(true).text("exposure"));
        egui::ComboBox::from_label("tone map").selected_text(s.tone_map.name()).show_ui(ui, |ui| {
            for &t in ToneMap::ALL {
                ui.selectable_value(&mut s.tone_map, t, t.name());
            }
        });
        ui.add(egui::Slider::new(&mut s.render_scale, 0.1..=1.0).text("render scale"));
        ui.separator();
        let (w, h) = core.renderer.size();
        ui.label(format!(
            "{w}×{h} px, {} lights, {:.1} fps, frame {:.1} ms",
            core.renderer.lights().len(),
            fps,
            dt * 1e3
        ));
        match core.last_pass_times {
            Some(t) => {
                ui.label(format!(
                    "GPU: G-buffer {:.2} ms · light assignment {:.2} ms · lighting {:.2} ms · resolve {:.2} ms",
                    t.gbuffer * 1e3,
                    t.assign * 1e3,
                    t.lighting * 1e3,
                    t.resolve * 1e3
                ));
            }
            None => {
                ui.label("GPU times: this device has no timestamp queries");
            }
        }
        if let Some(st) =
            core.renderer.cluster_stats().filter(|_| culled || s.display == DisplayMode::LightCount)
        {
            ui.label(format!("clusters: {} light refs, at most {} in one", st.total, st.max_per_cluster));
            let warn = egui::Color32::from_rgb(255, 190, 90);
            let lights = core.renderer.lights().len();
            if culled && st.wide_lights > 0 {
                ui.colored_label(
                    warn,
                    format!(
                        "{} of {lights} lights reach most of the view: every pixel shades them, as \
                         without culling (give the lights a range)",
                        st.wide_lights
                    ),
                );
            }
            let share = cluster_share(st.total, lights.saturating_sub(st.wide_lights as usize));
            if culled && share >= CROWDED_CLUSTERS {
                ui.colored_label(
                    warn,
                    format!(
                        "a cluster holds {:.0} % of the listed lights on average: culling saves \
                         little here (give the lights a range)",
                        100.0 * share
                    ),
                );
            }
        }
        time_plot(ui, &self.frame_times, &self.gpu_times);
        ui.horizontal(|ui| {
            if ui.button("reset camera (R)").clicked() {
                core.camera.reset();
            }
            if ui.button("help (F1)").clicked() {
                self.show_help = true;
            }
        });
        if let Some(e) = &core.error {
            ui.separator();
            ui.colored_label(egui::Color32::from_rgb(255, 110, 90), format!("error: {e}"));
        }
        if let Some(m) = &self.status {
            ui.label(m);
        }
    }

    fn view(&mut self, ui: &mut egui::Ui, rs: &egui_wgpu::RenderState, dt: f32) {
        let avail = ui.available_size();
        let ppp = ui.ctx().pixels_per_point();
        let Some(core) = self.core.as_mut() else { return };
        let scale = core.settings.render_scale.clamp(0.05, 1.0);
        let size = (
            (avail.x * ppp * scale).round().max(0.0) as u32,
            (avail.y * ppp * scale).round().max(0.0) as u32,
        );
        if size.0 < 2 || size.1 < 2 {
            return; // minimized or collapsed
        }
        if let Err(e) = core.frame(&rs.device, &rs.queue, size, dt) {
            core.error = Some(e.to_string());
            return;
        }
        self.frames_rendered += 1;
        if self.frames_rendered == 10 {
            self.warm_since = Some((Instant::now(), self.frames_rendered));
        }
        let id = if core.settings.display == DisplayMode::Difference {
            let img = egui::ColorImage::from_rgba_unmultiplied(
                [size.0 as usize, size.1 as usize],
                &core.difference_rgba,
            );
            match &mut self.difference_texture {
                Some(t) => t.set(img, egui::TextureOptions::LINEAR),
                None => {
                    self.difference_texture =
                        Some(ui.ctx().load_texture("difference", img, egui::TextureOptions::LINEAR))
                }
            }
            self.difference_texture.as_ref().map(|t| t.id())
        } else {
            // The renderer's own display texture, sampled by egui: no copy through the CPU.
            let view = core.renderer.display_view();
            let mut r = rs.renderer.write();
            match self.native_texture {
                Some(id) if self.registered_size == size => Some(id),
                Some(id) => {
                    r.update_egui_texture_from_wgpu_texture(&rs.device, view, wgpu::FilterMode::Linear, id);
                    self.registered_size = size;
                    Some(id)
                }
                None => {
                    let id = r.register_native_texture(&rs.device, view, wgpu::FilterMode::Linear);
                    self.native_texture = Some(id);
                    self.registered_size = size;
                    Some(id)
                }
            }
        };
        let Some(id) = id else { return };
        let response = ui.add(
            egui::Image::new(egui::load::SizedTexture::new(id, avail)).sense(egui::Sense::click_and_drag()),
        );
        let drag = response.drag_delta();
        let shift = ui.input(|i| i.modifiers.shift);
        if response.dragged_by(egui::PointerButton::Primary) && !shift {
            core.camera.orbit(drag.x, drag.y);
        } else if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
            || (response.dragged_by(egui::PointerButton::Primary) && shift)
        {
            core.camera.pan(drag.x, drag.y);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                core.camera.zoom(scroll / 50.0);
            }
        }
    }

    fn take_screenshot_if_due(&mut self, ctx: &egui::Context, rs: &egui_wgpu::RenderState) {
        if let Some((req, pixels)) = self.window_shot.take() {
            let image = pixels.lock().ok().and_then(|mut p| p.take());
            match image {
                Some(image) => {
                    let [w, h] = image.size;
                    let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
                    let result = ltc_render::output::write_png(&req.path, w as u32, h as u32, &bytes)
                        .map_err(|e| e.to_string());
                    self.finish_screenshot(ctx, &req, result);
                }
                None => {
                    self.window_shot = Some((req, pixels));
                    ctx.request_repaint();
                }
            }
            return;
        }
        let Some(req) = self.screenshot.clone() else { return };
        if self.frames_rendered < req.frames {
            return;
        }
        self.screenshot = None;
        if req.whole_window {
            let pixels = WindowPixels::default();
            let sink = pixels.clone();
            ctx.request_screenshot(move |image| {
                if let Ok(mut p) = sink.lock() {
                    *p = Some(image);
                }
            });
            self.window_shot = Some((req, pixels));
            return;
        }
        let Some(core) = self.core.as_ref() else { return };
        let (w, h) = core.renderer.size();
        let result = core
            .read_frame(&rs.device, &rs.queue)
            .map_err(|e| e.to_string())
            .and_then(|px| ltc_render::output::write_png(&req.path, w, h, &px).map_err(|e| e.to_string()));
        self.finish_screenshot(ctx, &req, result);
    }

    fn finish_screenshot(
        &mut self,
        ctx: &egui::Context,
        req: &ScreenshotRequest,
        result: Result<(), String>,
    ) {
        self.status = Some(match result {
            Ok(()) => format!("wrote {}", req.path.display()),
            Err(e) => format!("screenshot failed: {e}"),
        });
        eprintln!("{}", self.status.as_deref().unwrap_or_default());
        if req.exit_after {
            if let Some((t0, f0)) = self.warm_since {
                let n = self.frames_rendered - f0;
                eprintln!(
                    "{} frames; after the first 10: {:.1} fps (the viewer's frame timer, mean over {n} frames)",
                    self.frames_rendered,
                    n as f32 / t0.elapsed().as_secs_f32().max(1e-6)
                );
            }
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }
}

/// Frames the time plot shows.
const PLOT_FRAMES: usize = 240;

/// The share of the listed lights (those in the cluster lists, not shaded at every pixel) an
/// average cluster holds from which the panel says that culling saves little. With ranges of
/// 0.35 m it is below 0.1 % in the built-in scene; the lights whose derived ranges reach most of
/// the view are shaded at every pixel instead ([`ltc_render::ClusterStats::wide_lights`]), which
/// the panel says too.
const CROWDED_CLUSTERS: f64 = 0.25;

/// The share of `lights` lights that an average cluster of the grid holds, for `refs` light
/// references in all (0 without lights).
fn cluster_share(refs: u32, lights: usize) -> f64 {
    let clusters = f64::from(
        ltc_render::frame::CLUSTERS_X * ltc_render::frame::CLUSTERS_Y * ltc_render::frame::CLUSTERS_Z,
    );
    if lights == 0 {
        return 0.0;
    }
    f64::from(refs) / (clusters * lights as f64)
}

/// Frame time and GPU time per pass over the last frames, in milliseconds: axes with units, a
/// rolling window (the newest frame at 0), automatic scale, values on hover.
fn time_plot(ui: &mut egui::Ui, frames: &VecDeque<f32>, gpu: &VecDeque<ltc_render::PassTimes>) {
    use egui_plot::{Legend, Line, Plot, PlotPoints};
    let series = |values: Vec<f64>| -> PlotPoints<'static> {
        let n = values.len() as f64;
        values.into_iter().enumerate().map(|(i, v)| [i as f64 - n + 1.0, v]).collect()
    };
    // Head room above the curves for the legend.
    let top = frames.iter().map(|t| f64::from(*t) * 1e3).fold(1.0, f64::max) * 1.9;
    Plot::new("frame times")
        .height(170.0)
        .include_y(top)
        .legend(Legend::default().position(egui_plot::Corner::LeftTop))
        .x_axis_label("frame (0: newest)")
        .y_axis_label("ms")
        .include_y(0.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .show(ui, |plot| {
            plot.line(Line::new("frame", series(frames.iter().map(|t| f64::from(*t) * 1e3).collect())));
            if !gpu.is_empty() {
                for k in 0..4 {
                    let name = gpu[0].by_pass()[k].0;
                    plot.line(Line::new(name, series(gpu.iter().map(|t| t.by_pass()[k].1 * 1e3).collect())));
                }
            }
        });
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        let now = Instant::now();
        let dt = self.last_frame.map(|t| (now - t).as_secs_f32()).unwrap_or(1.0 / 60.0).min(0.5);
        self.last_frame = Some(now);
        if self.frame_times.len() == PLOT_FRAMES {
            self.frame_times.pop_front();
        }
        self.frame_times.push_back(dt);
        if let Some(t) = self.core.as_ref().and_then(|c| c.last_pass_times) {
            if self.gpu_times.len() == PLOT_FRAMES {
                self.gpu_times.pop_front();
            }
            self.gpu_times.push_back(t);
        }
        if let Some(fatal) = &self.fatal {
            egui::CentralPanel::default().show(ui, |ui| {
                ui.colored_label(egui::Color32::from_rgb(255, 110, 90), fatal);
            });
            return;
        }
        let dropped: Vec<PathBuf> =
            ctx.input(|i| i.raw.dropped_files.iter().map(|f| f.path().to_path_buf()).collect());
        if let Some(p) = dropped.first() {
            self.open_scene(p);
        }
        self.handle_keys(&ctx);
        egui::Panel::left("settings").resizable(true).default_size(300.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| self.side_panel(ui, dt));
        });
        let Some(rs) = frame.wgpu_render_state().cloned() else { return };
        egui::CentralPanel::default().show(ui, |ui| self.view(ui, &rs, dt));
        egui::Window::new("help").open(&mut self.show_help).show(&ctx, |ui| {
            egui::Grid::new("keys").show(ui, |ui| {
                for (k, what) in SHORTCUTS {
                    ui.monospace(*k);
                    ui.label(*what);
                    ui.end_row();
                }
            });
        });
        self.take_screenshot_if_due(&ctx, &rs);
        ctx.request_repaint();
    }
}
