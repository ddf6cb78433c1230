//! The light-count sweep of the chapter's Table 1, and the same sweep with clustered culling.
//!
//! `cargo bench --bench light_sweep` runs criterion (GPU seconds as its measurement) and then
//! writes `target/light_sweep/report.md`, `report.csv` and `frame_time.svg`.
//! - Table 1: BRDF, LTC and the floor kernel, brute force, at 100, 500, 1000, 5000 unbounded lights.
//! - Culling: lights of range 0.35 m (each reaches a small part of the view), LTC brute force
//!   against LTC and BRDF with clustered culling; the light-assignment pass is timed apart.
//! - Light types: the lighting pass at 1000 lights (or the sweep's largest count below it) of
//!   one type each — point, spot (aimed at the scene), rectangle, disk, sphere, tube (100 of an
//!   area type), directional — in every mode, brute force.
//! - Area lights by shape: a table per shape (rectangle, disk, sphere, tube) at 10, 100 and 1000
//!   lights, brute force, LTC and the floor (BRDF mode up to 100), against as many point lights.
//! - Clustered area lights: 2000 and 20,000 lights of derived range, the four area shapes alike
//!   against as many point lights, LTC; each pass, how each grows with the count, and how many
//!   lights reach so much of the view that every pixel shades them (`ClusterStats::wide_lights`).
//!
//! The cases of Table 1 at one light count, and those of the culling sweep, take their frames in
//! turn (one frame of each, then the next of each), so that a change of the machine's speed during
//! a run weighs on them alike and their ratios hold.
//!
//! Environment: `LTC_SWEEP_RES=1280x720` (default 256x256), `LTC_SWEEP_LIGHTS=100,500,1000,5000`,
//! `LTC_SWEEP_FRAMES=9` (frames per point of the report, median taken), `LTC_SWEEP_SCENE=file.glb`
//! (a glTF scene instead of the built-in sphere grid; the culling lights' range and intensity
//! scale with its bounds), `LTC_SWEEP_SECTIONS=types,shapes,area` (the report's sections after
//! Table 1 and the culling sweep: `types`, the light-type table; `shapes`, a table per area shape;
//! `area`, area lights in the clustered loop; all three unless set, `none` for none).
//! Under `cargo test` (criterion's test mode) each case renders once and no report is written.

use criterion::{criterion_group, Criterion};
use ltc_render::{
    wgpu, FrameSettings, GpuContext, GpuScene, Light, LightLoop, LightMix, LightType, PassTimes, Renderer,
    Scene, ShadingMode,
};
use std::time::{Duration, Instant};

/// Range of the lights of the culling sweep, metres.
const LOCAL_RANGE: f32 = 0.35;
/// Intensity of each light of the culling sweep, candela.
const LOCAL_INTENSITY: f32 = 0.25;
const SEED: u64 = 2024;

struct Setup {
    /// Scene size relative to the built-in one.
    scale: f32,
    gpu: GpuContext,
    scene: Scene,
    gpu_scene: GpuScene,
    renderer: Renderer,
    size: (u32, u32),
}

#[derive(Clone, Copy, PartialEq)]
enum Lights {
    Unbounded,
    Local,
}

#[derive(Clone, Copy)]
struct Case {
    name: &'static str,
    mode: ShadingMode,
    light_loop: LightLoop,
    lights: Lights,
}

const TABLE1: [Case; 3] = [
    Case {
        name: "brdf",
        mode: ShadingMode::Brdf,
        light_loop: LightLoop::BruteForce,
        lights: Lights::Unbounded,
    },
    Case {
        name: "ltc",
        mode: ShadingMode::Ltc,
        light_loop: LightLoop::BruteForce,
        lights: Lights::Unbounded,
    },
    Case {
        name: "floor",
        mode: ShadingMode::Floor,
        light_loop: LightLoop::BruteForce,
        lights: Lights::Unbounded,
    },
];

const CULLING: [Case; 3] = [
    Case {
        name: "ltc-brute-local",
        mode: ShadingMode::Ltc,
        light_loop: LightLoop::BruteForce,
        lights: Lights::Local,
    },
    Case {
        name: "ltc-clustered",
        mode: ShadingMode::Ltc,
        light_loop: LightLoop::Clustered,
        lights: Lights::Local,
    },
    Case {
        name: "brdf-clustered",
        mode: ShadingMode::Brdf,
        light_loop: LightLoop::Clustered,
        lights: Lights::Local,
    },
];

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
    let (scene, scale) = match std::env::var_os("LTC_SWEEP_SCENE") {
        Some(path) => {
            let loaded = ltc_render::gltf::load(&path).unwrap_or_else(|e| panic!("{e}"));
            let radius = loaded.scene.bounds().map_or(1.0, |b| b.radius());
            (loaded.scene, radius / ltc_render::scene::SPHERE_GRID_RADIUS)
        }
        None => (Scene::sphere_grid(), 1.0),
    };
    let gpu_scene = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let size = resolution();
    let renderer = Renderer::new(&gpu.device, &gpu.queue, size, wgpu::TextureFormat::Rgba8UnormSrgb)
        .unwrap_or_else(|e| panic!("{e}"));
    Setup { gpu, scene, gpu_scene, renderer, size, scale }
}

fn light_set(s: &Setup, kind: Lights, n: usize) -> Vec<Light> {
    match kind {
        Lights::Unbounded => s.scene.random_lights(SEED, n),
        Lights::Local => {
            let (range, intensity) = (LOCAL_RANGE * s.scale, LOCAL_INTENSITY * s.scale * s.scale);
            s.scene
                .random_lights(SEED, n)
                .into_iter()
                .map(|l| l.with_intensity(intensity).with_range(range))
                .collect()
        }
    }
}

/// One frame's pass times: GPU timestamps, or wall time around a blocking poll (all of it
/// counted as the lighting pass) where the adapter has none.
fn frame(s: &mut Setup, case: &Case) -> (PassTimes, bool) {
    let settings = FrameSettings { mode: case.mode, light_loop: case.light_loop, ..Default::default() };
    let t0 = Instant::now();
    s.renderer
        .render(&s.gpu.device, &s.gpu.queue, &s.gpu_scene, &s.scene.camera, &settings)
        .unwrap_or_else(|e| panic!("{e}"));
    match s.renderer.pass_times(&s.gpu.device) {
        Some(Ok(t)) => (t, true),
        _ => {
            let _ = s.gpu.device.poll(wgpu::PollType::wait_indefinitely());
            (PassTimes { lighting: t0.elapsed().as_secs_f64(), ..Default::default() }, false)
        }
    }
}

fn sweep(c: &mut Criterion) {
    let mut s = setup();
    let counts = env_list("LTC_SWEEP_LIGHTS", &[100, 500, 1000, 5000]);
    for (group_name, cases) in [("table1", &TABLE1), ("culling", &CULLING)] {
        let mut group = c.benchmark_group(format!("{group_name}_{}x{}", s.size.0, s.size.1));
        group
            .sample_size(10)
            .warm_up_time(Duration::from_millis(500))
            .measurement_time(Duration::from_secs(3));
        for &n in &counts {
            for kind in [Lights::Unbounded, Lights::Local] {
                let cases: Vec<&Case> = cases.iter().filter(|c| c.lights == kind).collect();
                if cases.is_empty() {
                    continue;
                }
                let lights = light_set(&s, kind, n);
                s.renderer.set_lights(&s.gpu.device, &lights).unwrap_or_else(|e| panic!("{e}"));
                for case in cases {
                    group.bench_function(format!("{}/{n}", case.name), |b| {
                        b.iter_custom(|iters| {
                            let total: f64 = (0..iters).map(|_| frame(&mut s, case).0.total()).sum();
                            Duration::from_secs_f64(total)
                        })
                    });
                }
            }
        }
        group.finish();
    }
    if let Some(e) = s.gpu.take_errors().first() {
        panic!("GPU validation error: {e}");
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// One line of the report's CSV: section, light count, case, then the frame's and each pass's
/// milliseconds and the frame rate.
fn csv_row(section: &str, lights: usize, case: &str, t: &PassTimes) -> String {
    format!(
        "{section},{lights},{case},{:.4},{:.4},{:.4},{:.4},{:.4},{:.3}\n",
        t.total() * 1e3,
        t.gbuffer * 1e3,
        t.assign * 1e3,
        t.lighting * 1e3,
        t.resolve * 1e3,
        1.0 / t.total()
    )
}

/// Median pass times of `frames` frames after one warm-up frame.
fn measure(s: &mut Setup, case: &Case, frames: usize, timestamps: &mut bool) -> PassTimes {
    measure_interleaved(s, &[case], frames, timestamps)[0]
}

/// Median pass times of each case over `frames` frames after one warm-up frame each, the cases'
/// frames taken in turn (case 0, case 1, ..., case 0, ...), so that a change of the machine's
/// speed during the run weighs on every case alike and their ratios hold.
fn measure_interleaved(
    s: &mut Setup,
    cases: &[&Case],
    frames: usize,
    timestamps: &mut bool,
) -> Vec<PassTimes> {
    for case in cases {
        frame(s, case);
    }
    let mut t: Vec<Vec<PassTimes>> = vec![Vec::with_capacity(frames); cases.len()];
    for _ in 0..frames {
        for (k, case) in cases.iter().enumerate() {
            let (pt, ok) = frame(s, case);
            *timestamps &= ok;
            t[k].push(pt);
        }
    }
    t.iter()
        .map(|t| {
            let m = |f: fn(&PassTimes) -> f64| median(t.iter().map(f).collect());
            PassTimes {
                gbuffer: m(|t| t.gbuffer),
                assign: m(|t| t.assign),
                lighting: m(|t| t.lighting),
                resolve: m(|t| t.resolve),
            }
        })
        .collect()
}

fn report() {
    let mut s = setup();
    let counts = env_list("LTC_SWEEP_LIGHTS", &[100, 500, 1000, 5000]);
    let frames = env_list("LTC_SWEEP_FRAMES", &[9])[0].max(1);
    let mut timestamps = true;
    // rows[i][k]: counts[i], case k of TABLE1 then CULLING.
    let mut rows: Vec<Vec<PassTimes>> = vec![];
    let mut refs = vec![];
    for &n in &counts {
        let mut row = vec![];
        for kind in [Lights::Unbounded, Lights::Local] {
            let lights = light_set(&s, kind, n);
            s.renderer.set_lights(&s.gpu.device, &lights).unwrap_or_else(|e| panic!("{e}"));
            // The cases of one light set, their frames in turn (measure_interleaved).
            let cases: Vec<&Case> = TABLE1.iter().chain(&CULLING).filter(|c| c.lights == kind).collect();
            row.extend(measure_interleaved(&mut s, &cases, frames, &mut timestamps));
            if cases.iter().any(|c| c.light_loop == LightLoop::Clustered) {
                refs.push(s.renderer.cluster_stats().unwrap_or_default());
            }
        }
        rows.push(row);
    }
    // The backend too: without a Vulkan driver wgpu falls back to OpenGL on the same llvmpipe,
    // whose figures are not Vulkan's.
    let adapter = format!("{} on {:?}", s.gpu.adapter_name(), s.gpu.adapter.get_info().backend);
    let date = std::process::Command::new("date")
        .args(["-u", "+%Y-%m-%d"])
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .unwrap_or_default();
    let timing = if timestamps {
        "GPU timestamp queries"
    } else {
        "wall time around a blocking poll (this adapter has no timestamp queries)"
    };
    let fetch = match s.renderer.light_fetch() {
        ltc_render::LightFetch::Uniform => "uniform (every invocation loads the same light)",
        ltc_render::LightFetch::Lanes => "lanes (one light per subgroup lane, broadcast)",
    };
    let ms = |x: f64| x * 1e3;
    let mut md = format!(
        "# Light-count sweep\n\nAdapter: {adapter}. Light fetch: {fetch}. Resolution: {}×{}. Scene: built-in sphere grid (7×4 spheres, ground plane), \
         seeded random lights (seed {SEED}). Date: {}. Timing: {timing}, median of {frames} frames.\n\n\
         ## Table 1: brute force, unbounded lights\n\n",
        s.size.0,
        s.size.1,
        date.trim()
    );
    md.push_str("| lights | BRDF fps | LTC fps | time saved (ms) | frame ratio BRDF/LTC | lighting BRDF (ms) | lighting LTC (ms) | lighting floor (ms) | lighting ratio BRDF/LTC | LTC/floor |\n|---|---|---|---|---|---|---|---|---|---|\n");
    let mut csv =
        String::from("section,lights,case,frame_ms,gbuffer_ms,assign_ms,lighting_ms,resolve_ms,fps\n");
    for (i, r) in rows.iter().enumerate() {
        let (b, l, f) = (r[0], r[1], r[2]);
        md.push_str(&format!(
            "| {} | {:.1} | {:.1} | {:.2} | {:.2}× | {:.2} | {:.2} | {:.2} | {:.2}× | {:.2}× |\n",
            counts[i],
            1.0 / b.total(),
            1.0 / l.total(),
            ms(b.total() - l.total()),
            b.total() / l.total(),
            ms(b.lighting),
            ms(l.lighting),
            ms(f.lighting),
            b.lighting / l.lighting,
            l.lighting / f.lighting
        ));
        for (k, case) in TABLE1.iter().chain(&CULLING).enumerate() {
            let t = r[k];
            let section = if k < TABLE1.len() { "table1" } else { "culling" };
            csv.push_str(&csv_row(section, counts[i], case.name, &t));
        }
    }
    md.push_str("\n| mode | fixed cost per frame (ms) | per-light cost (µs per light) |\n|---|---|---|\n");
    for (k, case) in TABLE1.iter().enumerate() {
        let pts: Vec<(f64, f64)> = rows.iter().zip(&counts).map(|(r, &n)| (n as f64, r[k].total())).collect();
        let (slope, icpt) = line_fit(&pts);
        md.push_str(&format!("| {} | {:.3} | {:.3} |\n", case.name, ms(icpt), slope * 1e6));
    }
    md.push_str(&format!(
        "\n## Clustered culling: lights of range {LOCAL_RANGE} m, {LOCAL_INTENSITY} cd each\n\n\
         | lights | LTC brute-force lighting (ms) | LTC clustered: assignment (ms) | lighting (ms) | frame (ms) | speed-up of the lighting pass (brute/clustered) | speed-up incl. assignment | clustered LTC vs its 100-light time | BRDF clustered frame (ms) | light refs in clusters | most lights in a cluster |\n|---|---|---|---|---|---|---|---|---|---|---|\n"
    ));
    let k0 = TABLE1.len();
    let base = rows[0][k0 + 1];
    for (i, r) in rows.iter().enumerate() {
        let (brute, cl, bc) = (r[k0], r[k0 + 1], r[k0 + 2]);
        md.push_str(&format!(
            "| {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.1}× | {:.1}× | {:.2}× | {:.2} | {} | {} |\n",
            counts[i],
            ms(brute.lighting),
            ms(cl.assign),
            ms(cl.lighting),
            ms(cl.total()),
            brute.lighting / cl.lighting,
            brute.lighting / (cl.lighting + cl.assign),
            (cl.lighting + cl.assign) / (base.lighting + base.assign),
            ms(bc.total()),
            refs[i].total,
            refs[i].max_per_cluster
        ));
    }
    let sections = std::env::var("LTC_SWEEP_SECTIONS").unwrap_or_else(|_| "types,shapes,area".into());
    let section = |name: &str| sections.split(',').any(|s| s.trim() == name);
    if section("types") {
        md.push_str(&light_types(&mut s, &counts, frames, &mut timestamps, &mut csv));
    }
    if section("shapes") {
        md.push_str(&area_shapes(&mut s, frames, &mut timestamps, &mut csv));
    }
    if section("area") {
        md.push_str(&area_clustered(&mut s, frames, &mut timestamps, &mut csv));
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/light_sweep");
    std::fs::create_dir_all(&dir).expect("target/light_sweep");
    std::fs::write(dir.join("report.md"), &md).expect("report.md");
    std::fs::write(dir.join("report.csv"), &csv).expect("report.csv");
    plot(&dir.join("frame_time.svg"), &rows, &counts, &adapter, s.size);
    println!("\n{md}\nwrote {}", dir.display());
    if let Some(e) = s.gpu.take_errors().first() {
        panic!("GPU validation error: {e}");
    }
}

/// Area lights per type in the light-type table: BRDF mode's reference quadrature costs
/// hundreds of times a point light (`Renderer::set_area_light_samples`), so the table keeps it
/// to a count that a CPU adapter renders in seconds.
const AREA_LIGHTS: usize = 100;

/// The lighting pass per light type: `n` lights of one type each (at most [`AREA_LIGHTS`] of an
/// area type), every mode, brute force.
fn light_types(
    s: &mut Setup,
    counts: &[usize],
    frames: usize,
    timestamps: &mut bool,
    csv: &mut String,
) -> String {
    let n = counts.iter().copied().filter(|&c| c <= 1000).max().unwrap_or(counts[0]);
    let mixes = LightType::ALL.map(|t| (t, if t.is_area() { n.min(AREA_LIGHTS) } else { n }));
    let mut md = format!(
        "\n## Light types: brute force, {n} lights of one type ({} of an area type, BRDF mode at {} × {} cells per light)\n\n\
         | light type | lights | lighting BRDF (ms) | lighting LTC (ms) | lighting floor (ms) | BRDF / LTC | LTC / floor | LTC per light vs a point light |\n|---|---|---|---|---|---|---|---|\n",
        n.min(AREA_LIGHTS),
        s.renderer.area_light_samples(),
        s.renderer.area_light_samples(),
    );
    let mut point_ltc = 0.0;
    // The first type of the list (point lights) is the reference of the last column.
    for (i, (t, count)) in mixes.into_iter().enumerate() {
        let name = t.name();
        let lights = s.scene.random_lights(SEED, LightMix::of(t, count));
        s.renderer.set_lights(&s.gpu.device, &lights).unwrap_or_else(|e| panic!("{e}"));
        let mut t = [0.0; 3];
        for (k, case) in TABLE1.iter().enumerate() {
            let m = measure(s, case, frames, timestamps);
            t[k] = m.lighting;
            csv.push_str(&csv_row(&format!("types-{name}"), count, case.name, &m));
        }
        let [b, l, f] = t;
        // Per light, over the point lights' per light (the pass's fixed cost is small at these
        // counts next to the loop's).
        if i == 0 {
            point_ltc = l / count as f64;
        }
        md.push_str(&format!(
            "| {name} | {count} | {:.2} | {:.2} | {:.2} | {:.2}× | {:.2}× | {:.2}× |\n",
            b * 1e3,
            l * 1e3,
            f * 1e3,
            b / l,
            l / f,
            l / count as f64 / point_ltc
        ));
    }
    md
}

/// The counts of the per-shape table, and the largest at which BRDF mode's quadrature is timed.
const SHAPE_COUNTS: [usize; 3] = [10, 100, 1000];
const SHAPE_BRDF_MAX: usize = 100;

/// Each area shape's own table: the lighting pass at 10, 100 and 1000 lights of the shape
/// (brute force, unbounded), LTC and the floor, BRDF mode up to [`SHAPE_BRDF_MAX`] lights; each
/// light's LTC time against the point lights' at the same count.
fn area_shapes(s: &mut Setup, frames: usize, timestamps: &mut bool, csv: &mut String) -> String {
    let mut md = format!(
        "\n## Area lights by shape: brute force, unbounded (BRDF mode at {} × {} cells per light, up to {SHAPE_BRDF_MAX} lights)\n",
        s.renderer.area_light_samples(),
        s.renderer.area_light_samples(),
    );
    let lighting =
        |s: &mut Setup, lights: &[Light], case: &Case, timestamps: &mut bool, csv: &mut String, tag: &str| {
            s.renderer.set_lights(&s.gpu.device, lights).unwrap_or_else(|e| panic!("{e}"));
            let m = measure(s, case, frames, timestamps);
            csv.push_str(&csv_row(&format!("shapes-{tag}"), lights.len(), case.name, &m));
            m.lighting
        };
    let [brdf, ltc, floor] = &TABLE1;
    let mut points = vec![];
    for &n in &SHAPE_COUNTS {
        let lights = s.scene.random_lights(SEED, n);
        points.push(lighting(s, &lights, ltc, timestamps, csv, "point"));
    }
    for t in LightType::ALL.into_iter().filter(|t| t.is_area()) {
        md.push_str(&format!(
            "\n### {}\n\n| lights | lighting BRDF (ms) | lighting LTC (ms) | lighting floor (ms) | LTC per light (µs) | LTC vs as many point lights |\n|---|---|---|---|---|---|\n",
            t.name()
        ));
        for (k, &n) in SHAPE_COUNTS.iter().enumerate() {
            let lights = s.scene.random_lights(SEED, LightMix::of(t, n));
            let b = (n <= SHAPE_BRDF_MAX).then(|| lighting(s, &lights, brdf, timestamps, csv, t.name()));
            let l = lighting(s, &lights, ltc, timestamps, csv, t.name());
            let f = lighting(s, &lights, floor, timestamps, csv, t.name());
            md.push_str(&format!(
                "| {n} | {} | {:.2} | {:.2} | {:.2} | {:.2}× |\n",
                b.map_or("—".to_string(), |b| format!("{:.2}", b * 1e3)),
                l * 1e3,
                f * 1e3,
                l * 1e6 / n as f64,
                l / points[k]
            ));
        }
    }
    md
}

/// Area lights in the clustered loop: 2000 of them, 500 of each shape (rectangle, disk, sphere,
/// tube), against 2000 point lights, and the same two sets at 20,000 lights; every light with the
/// range the clustered loop derives (`LightRange::Own`), LTC mode; the whole frame and each pass,
/// with how much each grows from 2000 to 20,000 lights.
fn area_clustered(s: &mut Setup, frames: usize, timestamps: &mut bool, csv: &mut String) -> String {
    let case = Case {
        name: "ltc-clustered-derived",
        mode: ShadingMode::Ltc,
        light_loop: LightLoop::Clustered,
        lights: Lights::Local,
    };
    let shapes = [LightType::Rect, LightType::Disk, LightType::Sphere, LightType::Tube];
    let mix = |n: usize| shapes.iter().fold(LightMix::default(), |m, &t| m.with(t, n / shapes.len()));
    let derived = |lights: Vec<Light>| -> Vec<Light> {
        lights.into_iter().map(|l| ltc_render::LightRange::Own.apply(l, LightLoop::Clustered)).collect()
    };
    let mut md = String::from(
        "\n## Clustered area lights: the four shapes alike, of derived range, LTC\n\n\
         | lights | frame (ms) | G-buffer (ms) | assignment (ms) | lighting (ms) | resolve (ms) | light refs in clusters | most lights in a cluster | lights at every pixel |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    // (count, name, times) per set, in the order point, shapes at 2000, then at 20,000.
    let mut rows: Vec<(usize, &str, PassTimes)> = vec![];
    for n in [2000, 20_000] {
        let sets = [
            ("point", derived(s.scene.random_lights(SEED, n))),
            ("rect + disk + sphere + tube", derived(s.scene.random_lights(SEED, mix(n)))),
        ];
        for (name, lights) in sets {
            s.renderer.set_lights(&s.gpu.device, &lights).unwrap_or_else(|e| panic!("{e}"));
            let t = measure(s, &case, frames.min(5), timestamps);
            let refs = s.renderer.cluster_stats().unwrap_or_default();
            csv.push_str(&csv_row(&format!("area-clustered-{}", name.replace(" + ", "-")), n, case.name, &t));
            md.push_str(&format!(
                "| {n} {name} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {} | {} | {} |\n",
                t.total() * 1e3,
                t.gbuffer * 1e3,
                t.assign * 1e3,
                t.lighting * 1e3,
                t.resolve * 1e3,
                refs.total,
                refs.max_per_cluster,
                refs.wide_lights
            ));
            rows.push((n, name, t));
        }
    }
    md.push_str("\n| ratio | frame | lighting pass | assignment |\n|---|---|---|---|\n");
    let ratio = |a: &PassTimes, b: &PassTimes| {
        format!(
            "{:.2}× | {:.2}× | {:.2}×",
            a.total() / b.total(),
            a.lighting / b.lighting,
            a.assign / b.assign
        )
    };
    let [p2, a2, p20, a20] = [&rows[0].2, &rows[1].2, &rows[2].2, &rows[3].2];
    md.push_str(&format!("| area / point, 2000 lights | {} |\n", ratio(a2, p2)));
    md.push_str(&format!("| area / point, 20,000 lights | {} |\n", ratio(a20, p20)));
    md.push_str(&format!("| 20,000 / 2000 point lights | {} |\n", ratio(p20, p2)));
    md.push_str(&format!("| 20,000 / 2000 area lights | {} |\n", ratio(a20, a2)));
    md
}

/// Least-squares line y = slope·x + intercept.
fn line_fit(pts: &[(f64, f64)]) -> (f64, f64) {
    let n = pts.len() as f64;
    let (sx, sy) = (pts.iter().map(|p| p.0).sum::<f64>(), pts.iter().map(|p| p.1).sum::<f64>());
    let sxx = pts.iter().map(|p| p.0 * p.0).sum::<f64>();
    let sxy = pts.iter().map(|p| p.0 * p.1).sum::<f64>();
    let slope = if pts.len() > 1 { (n * sxy - sx * sy) / (n * sxx - sx * sx) } else { 0.0 };
    (slope, (sy - slope * sx) / n)
}

fn plot(path: &std::path::Path, rows: &[Vec<PassTimes>], counts: &[usize], adapter: &str, size: (u32, u32)) {
    use plotters::prelude::*;
    let root = SVGBackend::new(path, (760, 500)).into_drawing_area();
    let _ = root.fill(&WHITE);
    let xs =
        (*counts.iter().min().unwrap_or(&1) as f64 * 0.8, *counts.iter().max().unwrap_or(&10) as f64 * 1.25);
    let all: Vec<f64> = rows.iter().flat_map(|r| r.iter().map(|t| t.total() * 1e3)).collect();
    let ys = (
        all.iter().cloned().fold(f64::INFINITY, f64::min) * 0.7,
        all.iter().cloned().fold(0.0, f64::max) * 1.4,
    );
    let Ok(mut chart) = ChartBuilder::on(&root)
        .caption(
            format!("GPU frame time vs light count — {adapter}, {}×{}", size.0, size.1),
            ("sans-serif", 16),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((xs.0..xs.1).log_scale(), (ys.0..ys.1).log_scale())
    else {
        return;
    };
    let _ = chart.configure_mesh().x_desc("point lights").y_desc("GPU frame time (ms)").draw();
    let colors = [RED, BLUE, BLACK, MAGENTA, CYAN, GREEN];
    for (k, case) in TABLE1.iter().chain(&CULLING).enumerate() {
        let color = colors[k % colors.len()];
        let pts: Vec<(f64, f64)> =
            rows.iter().zip(counts).map(|(r, &n)| (n as f64, r[k].total() * 1e3)).collect();
        if let Ok(series) = chart.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2))) {
            series.label(case.name).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        let _ = chart.draw_series(pts.iter().map(|p| Circle::new(*p, 3, color.filled())));
    }
    let _ = chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .border_style(BLACK)
        .background_style(WHITE)
        .draw();
    let _ = root.present();
}

criterion_group!(benches, sweep);

fn main() {
    // As the viewer and the CLI: on a CPU adapter the frame's memory stays in the process.
    ltc_render::heap::keep_freed_memory();
    benches();
    // `cargo bench` passes --bench; under `cargo test` criterion runs in test mode and the
    // report (which needs real timings) is skipped.
    if std::env::args().any(|a| a == "--bench") {
        report();
    }
    criterion::Criterion::default().configure_from_args().final_summary();
}
