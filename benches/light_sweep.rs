//! The light-count sweep of the chapter's Table 1: BRDF against LTC (and the floor kernel) at
//! 100, 500, 1000 and 5000 point lights, GPU time per frame from timestamp queries.
//!
//! `cargo bench --bench light_sweep` runs criterion (GPU seconds as its measurement) and then
//! writes `target/light_sweep/report.md`, `report.csv` and `frame_time.svg`.
//! Environment: `LTC_SWEEP_RES=1280x720` (default 256x256), `LTC_SWEEP_LIGHTS=100,500,1000,5000`,
//! `LTC_SWEEP_FRAMES=9` (frames per point of the report, median taken).
//! Under `cargo test` (criterion's test mode) each case renders once and no report is written.

use criterion::{criterion_group, Criterion};
use ltc_render::{wgpu, GpuContext, GpuScene, Renderer, ResolveSettings, Scene, ShadingMode};
use std::time::{Duration, Instant};

struct Setup {
    gpu: GpuContext,
    scene: Scene,
    gpu_scene: GpuScene,
    renderer: Renderer,
    size: (u32, u32),
}

fn env_list(name: &str, default: &[usize]) -> Vec<usize> {
    std::env::var(name)
        .ok()
        .map(|v| v.split(',').filter_map(|x| x.trim().parse().ok()).collect::<Vec<_>>())
        .filter(|v| !v.is_empty())
        .unwrap_or_else(|| default.to_vec())
}

fn resolution() -> (u32, u32) {
    std::env::var("LTC_SWEEP_RES")
        .ok()
        .and_then(|v| {
            let (w, h) = v.split_once('x')?;
            Some((w.trim().parse().ok()?, h.trim().parse().ok()?))
        })
        .unwrap_or((256, 256))
}

fn setup() -> Setup {
    let gpu = GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let scene = Scene::sphere_grid();
    let gpu_scene = GpuScene::new(&gpu.device, &scene);
    let size = resolution();
    let renderer = Renderer::new(&gpu.device, &gpu.queue, size, wgpu::TextureFormat::Rgba8UnormSrgb)
        .unwrap_or_else(|e| panic!("{e}"));
    Setup { gpu, scene, gpu_scene, renderer, size }
}

/// One frame's (total, accumulate) seconds: GPU timestamps, or wall time around a blocking
/// poll where the adapter has none.
fn frame(s: &Setup, mode: ShadingMode) -> (f64, f64, bool) {
    let settings = ResolveSettings { mode, ..Default::default() };
    let t0 = Instant::now();
    s.renderer.render(&s.gpu.device, &s.gpu.queue, &s.gpu_scene, &s.scene.camera, &settings);
    match s.renderer.pass_times(&s.gpu.device) {
        Some(Ok(t)) => (t.total(), t.accumulate, true),
        _ => {
            let _ = s.gpu.device.poll(wgpu::PollType::wait_indefinitely());
            let w = t0.elapsed().as_secs_f64();
            (w, w, false)
        }
    }
}

const MODES: [ShadingMode; 3] = [ShadingMode::Brdf, ShadingMode::Ltc, ShadingMode::Floor];

fn sweep(c: &mut Criterion) {
    let mut s = setup();
    let counts = env_list("LTC_SWEEP_LIGHTS", &[100, 500, 1000, 5000]);
    let mut group = c.benchmark_group(format!("light_sweep_{}x{}", s.size.0, s.size.1));
    group.sample_size(10).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3));
    for &n in &counts {
        let lights = s.scene.random_lights(2024, n);
        s.renderer.set_lights(&s.gpu.device, &lights).unwrap_or_else(|e| panic!("{e}"));
        for mode in MODES {
            group.bench_function(format!("{}/{n}", mode.name()), |b| {
                b.iter_custom(|iters| {
                    let mut total = 0.0;
                    for _ in 0..iters {
                        total += frame(&s, mode).0;
                    }
                    Duration::from_secs_f64(total)
                })
            });
        }
    }
    group.finish();
    if let Some(e) = s.gpu.take_errors().first() {
        panic!("GPU validation error: {e}");
    }
}

struct Row {
    lights: usize,
    /// Median (frame, accumulate) seconds per mode, in MODES order.
    times: Vec<(f64, f64)>,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn report() {
    let mut s = setup();
    let counts = env_list("LTC_SWEEP_LIGHTS", &[100, 500, 1000, 5000]);
    let frames = env_list("LTC_SWEEP_FRAMES", &[9])[0].max(1);
    let mut rows = vec![];
    let mut timestamps = true;
    for &n in &counts {
        let lights = s.scene.random_lights(2024, n);
        s.renderer.set_lights(&s.gpu.device, &lights).unwrap_or_else(|e| panic!("{e}"));
        let mut times = vec![];
        for mode in MODES {
            frame(&s, mode); // warm-up: pipeline compilation on first use
            let samples: Vec<(f64, f64, bool)> = (0..frames).map(|_| frame(&s, mode)).collect();
            timestamps &= samples.iter().all(|x| x.2);
            times.push((
                median(samples.iter().map(|x| x.0).collect()),
                median(samples.iter().map(|x| x.1).collect()),
            ));
        }
        rows.push(Row { lights: n, times });
    }
    let adapter = s.gpu.adapter_name();
    let date = std::process::Command::new("date")
        .arg("-u")
        .arg("+%Y-%m-%d")
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .unwrap_or_default();
    let timing = if timestamps {
        "GPU timestamp queries"
    } else {
        "wall time around a blocking poll (this adapter has no timestamp queries)"
    };
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/light_sweep");
    std::fs::create_dir_all(&dir).expect("target/light_sweep");
    let mut md = format!(
        "# Light-count sweep\n\nAdapter: {adapter}. Resolution: {}×{}. Scene: built-in sphere grid (7×4 spheres, ground plane), seeded random lights (seed 2024). Date: {}. Timing: {timing}, median of {frames} frames.\n\n",
        s.size.0,
        s.size.1,
        date.trim()
    );
    md.push_str("| lights | BRDF fps | LTC fps | time saved (ms) | frame ratio BRDF/LTC | accumulate BRDF (ms) | accumulate LTC (ms) | accumulate floor (ms) | accumulate ratio BRDF/LTC | LTC/floor |\n|---|---|---|---|---|---|---|---|---|---|\n");
    let mut csv = String::from("lights,mode,frame_ms,accumulate_ms,fps\n");
    for r in &rows {
        let (b, l, f) = (r.times[0], r.times[1], r.times[2]);
        md.push_str(&format!(
            "| {} | {:.1} | {:.1} | {:.2} | {:.2}× | {:.2} | {:.2} | {:.2} | {:.2}× | {:.2}× |\n",
            r.lights,
            1.0 / b.0,
            1.0 / l.0,
            (b.0 - l.0) * 1e3,
            b.0 / l.0,
            b.1 * 1e3,
            l.1 * 1e3,
            f.1 * 1e3,
            b.1 / l.1,
            l.1 / f.1
        ));
        for (k, m) in MODES.iter().enumerate() {
            let (t, a) = r.times[k];
            csv.push_str(&format!(
                "{},{},{:.4},{:.4},{:.3}\n",
                r.lights,
                m.name(),
                t * 1e3,
                a * 1e3,
                1.0 / t
            ));
        }
    }
    // Fixed cost and per-light cost: least-squares line of frame time against light count.
    md.push_str("\n| mode | fixed cost (ms) | per-light cost (µs per light) |\n|---|---|---|\n");
    for (k, m) in MODES.iter().enumerate() {
        let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.lights as f64, r.times[k].0)).collect();
        let n = pts.len() as f64;
        let (sx, sy) = (pts.iter().map(|p| p.0).sum::<f64>(), pts.iter().map(|p| p.1).sum::<f64>());
        let sxx = pts.iter().map(|p| p.0 * p.0).sum::<f64>();
        let sxy = pts.iter().map(|p| p.0 * p.1).sum::<f64>();
        let slope = if pts.len() > 1 { (n * sxy - sx * sy) / (n * sxx - sx * sx) } else { 0.0 };
        let icpt = (sy - slope * sx) / n;
        md.push_str(&format!("| {} | {:.3} | {:.3} |\n", m.name(), icpt * 1e3, slope * 1e6));
    }
    std::fs::write(dir.join("report.md"), &md).expect("report.md");
    std::fs::write(dir.join("report.csv"), &csv).expect("report.csv");
    plot(&dir.join("frame_time.svg"), &rows, &adapter, s.size);
    println!("\n{md}\nwrote {}", dir.display());
    if let Some(e) = s.gpu.take_errors().first() {
        panic!("GPU validation error: {e}");
    }
}

fn plot(path: &std::path::Path, rows: &[Row], adapter: &str, size: (u32, u32)) {
    use plotters::prelude::*;
    let root = SVGBackend::new(path, (720, 480)).into_drawing_area();
    let _ = root.fill(&WHITE);
    let xs = (
        rows.iter().map(|r| r.lights).min().unwrap_or(1) as f64 * 0.8,
        rows.iter().map(|r| r.lights).max().unwrap_or(10) as f64 * 1.25,
    );
    let all: Vec<f64> = rows.iter().flat_map(|r| r.times.iter().map(|t| t.0 * 1e3)).collect();
    let ys = (
        all.iter().cloned().fold(f64::INFINITY, f64::min) * 0.7,
        all.iter().cloned().fold(0.0, f64::max) * 1.4,
    );
    let Ok(mut chart) = ChartBuilder::on(&root)
        .caption(format!("Frame time vs light count — {adapter}, {}×{}", size.0, size.1), ("sans-serif", 16))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((xs.0..xs.1).log_scale(), (ys.0..ys.1).log_scale())
    else {
        return;
    };
    let _ = chart.configure_mesh().x_desc("point lights").y_desc("GPU frame time (ms)").draw();
    for (k, (m, color)) in MODES.iter().zip([RED, BLUE, BLACK]).enumerate() {
        let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.lights as f64, r.times[k].0 * 1e3)).collect();
        if let Ok(series) = chart.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2))) {
            series.label(m.name()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        let _ = chart.draw_series(pts.iter().map(|p| Circle::new(*p, 3, color.filled())));
    }
    let _ = chart.configure_series_labels().border_style(BLACK).background_style(WHITE).draw();
    let _ = root.present();
}

criterion_group!(benches, sweep);

fn main() {
    benches();
    // `cargo bench` passes --bench; under `cargo test` criterion runs in test mode and the
    // report (which needs real timings) is skipped.
    if std::env::args().any(|a| a == "--bench") {
        report();
    }
    criterion::Criterion::default().configure_from_args().final_summary();
}
