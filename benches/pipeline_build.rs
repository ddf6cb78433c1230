//! The pause of a renderer's first frames: `Renderer::new`, then the first frame of each of the
//! lighting pass's eighteen kernels (`LightingPass::KERNELS` × `KernelTypes::ALL`: each shading
//! mode and light loop, for a set of point lights, of punctual lights, and with area lights),
//! less the frame after it. A kernel is built the first time a frame needs it, so this is what
//! the first frame in a new mode, loop or set of light types costs on top of a frame (on
//! lavapipe the pipeline's creation and its first dispatch, where the driver compiles it).
//!
//! `cargo bench --bench pipeline_build` prints a Markdown table (the fastest and slowest of the
//! runs, milliseconds; 64 × 64 frames of the built-in scene) and writes it to
//! `target/pipeline_build/report.md`. Environment: `LTC_BUILD_RUNS=3` (runs, each with a new
//! device and renderer).

use glam::Vec3;
use ltc_render::{
    frame::RadianceTarget, FrameSettings, GpuContext, GpuScene, KernelTypes, Light, LightingPass, Renderer,
    Scene,
};
use std::time::Instant;

type BenchResult<T> = Result<T, Box<dyn std::error::Error>>;

/// Milliseconds since `t`.
fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// A light set that the kernel of `types` shades: one point light, one spot light, one disk.
fn lights_for(types: KernelTypes) -> Vec<Light> {
    let above = Vec3::new(0.0, 1.5, 0.0);
    match types {
        KernelTypes::Points => vec![Light::point(above, Vec3::ONE, 5.0)],
        KernelTypes::Punctual => vec![Light::spot(above, Vec3::NEG_Y, Vec3::ONE, 5.0, 0.0, 1.0)],
        KernelTypes::All => vec![Light::disk(above, Vec3::NEG_Y, 0.3, Vec3::ONE, 5.0)],
    }
}

/// One run on a new device: the renderer's creation, then each kernel's first frame less its
/// second, in milliseconds, by row label.
fn run(scene: &Scene) -> BenchResult<Vec<(String, f64)>> {
    let gpu = GpuContext::new()?;
    let gs = GpuScene::new(&gpu.device, &gpu.queue, scene);
    let t = Instant::now();
    let mut r =
        Renderer::new(&gpu.device, &gpu.queue, (64, 64), ltc_render::wgpu::TextureFormat::Rgba8UnormSrgb)?;
    let mut rows = vec![("Renderer::new (builds ltc / brute-force / Points)".to_string(), ms_since(t))];
    for types in KernelTypes::ALL {
        r.set_lights(&gpu.device, &lights_for(types))?;
        for &(mode, light_loop) in &LightingPass::KERNELS {
            let settings = FrameSettings { mode, light_loop, ..Default::default() };
            let mut frame = || -> BenchResult<f64> {
                let t = Instant::now();
                r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings)?;
                r.read(&gpu.device, &gpu.queue, RadianceTarget)?;
                Ok(ms_since(t))
            };
            let first = frame()?;
            let second = frame()?;
            rows.push((format!("{} / {} / {types:?}", mode.name(), light_loop.name()), first - second));
        }
    }
    gpu.check()?;
    Ok(rows)
}

fn main() -> BenchResult<()> {
    let runs: usize = match std::env::var("LTC_BUILD_RUNS") {
        Ok(v) => v.parse().map_err(|_| format!("LTC_BUILD_RUNS must be a count, not `{v}`"))?,
        Err(_) => 3,
    };
    let scene = Scene::sphere_grid();
    let all: Vec<Vec<(String, f64)>> = (0..runs.max(1)).map(|_| run(&scene)).collect::<BenchResult<_>>()?;
    let adapter = GpuContext::new()?.adapter_name();
    let mut report = format!(
        "First-frame pause per lighting kernel on {adapter} ({} runs, milliseconds, fastest–slowest)\n\n\
         | kernel (mode / loop / light types) | first frame less the next (ms) |\n|---|---|\n",
        all.len()
    );
    let range = |values: &mut dyn Iterator<Item = f64>| {
        values.fold((f64::MAX, f64::MIN), |(lo, hi), t| (lo.min(t), hi.max(t)))
    };
    for (i, (label, _)) in all[0].iter().enumerate() {
        let (lo, hi) = range(&mut all.iter().map(|r| r[i].1));
        report += &format!("| {label} | {lo:.0}–{hi:.0} |\n");
    }
    let (lo, hi) = range(&mut all.iter().map(|r| r.iter().map(|row| row.1).sum()));
    report += &format!("| the renderer and all eighteen | {lo:.0}–{hi:.0} |\n");
    print!("{report}");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/pipeline_build");
    std::fs::create_dir_all(&dir)?;
    std::fs::write(dir.join("report.md"), report)?;
    Ok(())
}
