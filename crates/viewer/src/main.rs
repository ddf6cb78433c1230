//! `viewer`: an egui window that shades many lights of every KHR_lights_punctual type (point,
//! spot and directional) and rectangle, disk, sphere and tube area lights with LTC or the exact
//! BRDF, toggled live.

use anyhow::{bail, Result};
use clap::Parser;
use eframe::egui;
use eframe::egui_wgpu;
use ltc_render::cli::LightArgs;
use ltc_render::{wgpu, LightLoop, ToneMap};
use std::path::PathBuf;
use std::sync::Arc;
use viewer::{max_lights, DisplayMode, ScreenshotRequest, ViewSettings, ViewerApp};

/// Many lights of every KHR_lights_punctual type and rectangle, disk, sphere and tube area
/// lights, shaded with LTC or the exact BRDF; every panel setting is also a flag.
#[derive(Parser)]
#[command(name = "viewer", version)]
struct Args {
    /// A glTF 2.0 scene (.gltf or .glb) to open instead of the built-in sphere grid.
    scene: Option<PathBuf>,
    /// Shading mode / view.
    #[arg(long, value_enum, default_value_t = DisplayMode::Ltc)]
    mode: DisplayMode,
    #[command(flatten)]
    lights: LightArgs,
    /// Start with the light animation paused.
    #[arg(long)]
    no_animate: bool,
    /// Scale of every light's intensity.
    #[arg(long, default_value_t = 1.0)]
    intensity: f32,
    /// Override every material's roughness (and --metallic).
    #[arg(long)]
    roughness: Option<f32>,
    /// Override every material's metallic (and --roughness).
    #[arg(long)]
    metallic: Option<f32>,
    /// Linear exposure.
    #[arg(long, default_value_t = 1.0)]
    exposure: f32,
    /// Tone map.
    #[arg(long, value_enum, default_value_t = ToneMap::Aces)]
    tonemap: ToneMap,
    /// Render resolution relative to the view (lavapipe is slow; 1.0 is for GPUs).
    #[arg(long, default_value_t = 0.25)]
    scale: f32,
    /// Clustered light culling.
    #[arg(long)]
    culling: bool,
    /// Window size, WIDTHxHEIGHT (on lavapipe, drawing the window itself costs about as much as
    /// the frame: 1024x576 keeps it interactive).
    #[arg(long, default_value = "1024x576")]
    window: String,
    /// Render this many frames, write the view to FILE (PNG) and exit.
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Like --screenshot, but the whole window: side panel and plot included.
    #[arg(long, conflicts_with = "screenshot")]
    window_screenshot: Option<PathBuf>,
    /// Frames before the screenshot.
    #[arg(long, default_value_t = 10)]
    frames: usize,
}

fn settings(a: &Args) -> Result<ViewSettings> {
    for (t, n) in a.lights.counts.iter() {
        if n > max_lights(t) {
            bail!("{} must be at most {}", LightArgs::count_flag(t), max_lights(t));
        }
    }
    if !(a.lights.light_range.is_finite() && a.lights.light_range >= 0.0) {
        bail!("--light-range must be a finite number ≥ 0");
    }
    for (name, v) in [("--scale", a.scale), ("--exposure", a.exposure), ("--intensity", a.intensity)] {
        if !(v.is_finite() && v >= 0.0) {
            bail!("{name} must be a finite number ≥ 0");
        }
    }
    if !(0.05..=1.0).contains(&a.scale) {
        bail!("--scale must be in [0.05, 1]");
    }
    let over = match (a.roughness, a.metallic) {
        (None, None) => None,
        (r, m) => Some((r.unwrap_or(0.5).clamp(0.0, 1.0), m.unwrap_or(0.0).clamp(0.0, 1.0))),
    };
    Ok(ViewSettings {
        display: a.mode,
        light_counts: a.lights.counts,
        seed: a.lights.seed,
        animate: !a.no_animate,
        intensity: a.intensity,
        material_override: over,
        exposure: a.exposure,
        tone_map: a.tonemap,
        render_scale: a.scale,
        light_loop: if a.culling { LightLoop::Clustered } else { LightLoop::BruteForce },
        light_range: a.lights.light_range,
        hide_emitters: a.lights.hide_emitters,
        ..ViewSettings::default()
    })
}

fn main() -> Result<()> {
    // Lavapipe frees and retakes its per-frame memory: keep it in the process (ltc_render::heap).
    ltc_render::heap::keep_freed_memory();
    let args = Args::parse();
    let settings = settings(&args)?;
    let (w, h) = args
        .window
        .split_once('x')
        .and_then(|(w, h)| Some((w.parse::<f32>().ok()?, h.parse::<f32>().ok()?)))
        .filter(|(w, h)| *w >= 64.0 && *h >= 64.0)
        .ok_or_else(|| anyhow::anyhow!("--window must be WIDTHxHEIGHT, at least 64x64"))?;
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.instance_descriptor.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY);
    // The renderer needs default limits (32 KiB uniform batches) and likes timestamps.
    setup.device_descriptor = Arc::new(|adapter: &wgpu::Adapter| wgpu::DeviceDescriptor {
        label: Some("viewer device"),
        required_features: adapter.features() & wgpu::Features::TIMESTAMP_QUERY,
        required_limits: wgpu::Limits { max_texture_dimension_2d: 8192, ..wgpu::Limits::default() }
            .using_resolution(adapter.limits()),
        ..Default::default()
    });
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([w, h]).with_title("LTC lights"),
        renderer: eframe::Renderer::Wgpu,
        wgpu_options: egui_wgpu::WgpuConfiguration {
            wgpu_setup: egui_wgpu::WgpuSetup::CreateNew(setup),
            // Frames are paced by the renderer, not by the display's refresh.
            surface: egui_wgpu::SurfaceConfig {
                present_mode: wgpu::PresentMode::AutoNoVsync,
                ..egui_wgpu::SurfaceConfig::HIGH_THROUGHPUT
            },
            ..Default::default()
        },
        ..Default::default()
    };
    let screenshot = match (args.screenshot.clone(), args.window_screenshot.clone()) {
        (Some(path), _) => Some((path, false)),
        (None, Some(path)) => Some((path, true)),
        (None, None) => None,
    }
    .map(|(path, whole_window)| ScreenshotRequest {
        path,
        frames: args.frames.max(1),
        exit_after: true,
        whole_window,
    });
    let scene = args.scene.clone();
    // A headless screenshot run that cannot render ends with the reason instead of waiting.
    let headless = screenshot.is_some();
    let fatal = Arc::new(std::sync::Mutex::new(None::<String>));
    let fatal_in_app = fatal.clone();
    let result = eframe::run_native(
        "LTC lights",
        options,
        Box::new(move |cc| {
            let mut app = ViewerApp::new(cc, settings, screenshot);
            if let (true, Some(reason)) = (headless, app.fatal.clone()) {
                if let Ok(mut f) = fatal_in_app.lock() {
                    *f = Some(reason.clone());
                }
                return Err(reason.into());
            }
            if let Some(p) = scene {
                app.open_scene(&p);
            }
            Ok(Box::new(app))
        }),
    );
    if let Some(reason) = fatal.lock().ok().and_then(|mut f| f.take()) {
        bail!("{reason}");
    }
    result.map_err(|e| {
        anyhow::anyhow!(
            "the viewer could not start ({e}); without a GPU driver install Mesa's lavapipe \
             (apt-get install mesa-vulkan-drivers libvulkan1), and run under a display (or xvfb-run)"
        )
    })
}
