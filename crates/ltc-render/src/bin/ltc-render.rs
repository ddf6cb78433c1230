//! `ltc-render`: render one frame headless and write PNG, EXR and JSON.

use anyhow::{bail, Context, Result};
use clap::Parser;
use ltc_render::cli::LightArgs;
use ltc_render::output::{write_exr, write_json, write_png, ExrLayer, FrameRecord};
use ltc_render::{
    FrameSettings, GpuContext, GpuScene, LightLoop, LightRange, Output, Renderer, Scene, ShadingMode,
    ToneMap, View,
};
use std::path::PathBuf;

/// Render one frame of the built-in sphere-grid scene or of a glTF 2.0 file.
#[derive(Parser)]
#[command(name = "ltc-render", version)]
struct Args {
    /// Shading mode.
    #[arg(long, value_enum, default_value_t = ShadingMode::Ltc)]
    mode: ShadingMode,
    /// Width in pixels.
    #[arg(long, default_value_t = 256)]
    width: u32,
    /// Height in pixels.
    #[arg(long, default_value_t = 256)]
    height: u32,
    /// A glTF 2.0 scene (.gltf or .glb) instead of the built-in sphere grid; its lights
    /// (KHR_lights_punctual: point, spot, directional; EXT_lights_area: rect, disk) are added to the random ones.
    #[arg(long)]
    scene: Option<PathBuf>,
    #[command(flatten)]
    lights: LightArgs,
    /// Linear exposure before the tone map.
    #[arg(long, default_value_t = 1.0)]
    exposure: f32,
    /// Tone map of the PNG.
    #[arg(long, value_enum, default_value_t = ToneMap::Aces)]
    tonemap: ToneMap,
    /// Every light at every pixel (`brute-force`), or only the lights of the pixel's cluster.
    #[arg(long = "light-loop", alias = "culling", value_enum, default_value_t = LightLoop::BruteForce)]
    light_loop: LightLoop,
    /// What the PNG shows.
    #[arg(long, value_enum, default_value_t = View::Full)]
    view: View,
    /// Output prefix: writes PREFIX.png, PREFIX.exr and PREFIX.json.
    #[arg(long, default_value = "frame")]
    out: PathBuf,
    /// Instead of one frame, render LTC and BRDF, print relL1 between them (total, specular,
    /// diffuse) and write PREFIX-ltc.png, PREFIX-brdf.png and PREFIX-difference.png.
    #[arg(long)]
    compare: bool,
    /// BRDF mode's sampling of an area light: the exact BRDF on N x N cells of each light.
    #[arg(long = "area-samples", default_value_t = ltc_render::lights::rect::DEFAULT_AREA_SAMPLES)]
    area_samples: u32,
}

fn main() {
    ltc_render::heap::keep_freed_memory();
    if let Err(e) = run(Args::parse()) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn run(a: Args) -> Result<()> {
    let mix = a.lights.counts;
    if mix.total() > 1 << 24 {
        bail!("{} must add up to at most 16777216", LightArgs::count_flags());
    }
    if !(a.exposure.is_finite() && a.exposure >= 0.0) {
        bail!("--exposure must be a finite number ≥ 0 (got {})", a.exposure);
    }
    if !(a.lights.light_range >= 0.0 && a.lights.light_range.is_finite()) {
        bail!("--light-range must be a finite number ≥ 0");
    }
    // The output folder exists before any work is done (created where it is missing).
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    }
    let scene = match &a.scene {
        Some(path) => {
            let loaded = ltc_render::gltf::load(path)?;
            for w in &loaded.warnings {
                eprintln!("warning: {}: {w}", path.display());
            }
            loaded.scene
        }
        None => Scene::sphere_grid(),
    };
    let gpu = GpuContext::new()?;
    let gpu_scene = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r =
        Renderer::new(&gpu.device, &gpu.queue, (a.width, a.height), wgpu::TextureFormat::Rgba8UnormSrgb)?;
    let range = LightRange::from_metres(a.lights.light_range);
    let lights: Vec<_> = scene
        .lights
        .iter()
        .copied()
        .chain(scene.random_lights(a.lights.seed, mix))
        .map(|l| range.apply(l, a.light_loop))
        .collect();
    r.set_lights(&gpu.device, &lights)?;
    if !(1..=256).contains(&a.area_samples) {
        bail!("--area-samples must be within 1..=256 (got {})", a.area_samples);
    }
    r.set_area_light_samples(&gpu.device, a.area_samples)?;
    let mode = a.mode;
    let output = Output { view: a.view, tone_map: a.tonemap, exposure: a.exposure, ..Default::default() };
    let mut settings =
        FrameSettings { mode, light_loop: a.light_loop, output, hide_emitters: a.lights.hide_emitters };
    if a.compare {
        let c = ltc_render::compare::compare_modes(&gpu, &mut r, &gpu_scene, &scene.camera, &settings)?;
        println!(
            "{} {}x{} {} lights: relL1 LTC vs BRDF = {:.4} (specular {:.4}, diffuse {:.4})",
            gpu.adapter_name(),
            a.width,
            a.height,
            lights.len(),
            c.rel_l1,
            c.rel_l1_specular,
            c.rel_l1_diffuse
        );
        let name = |s: &str| PathBuf::from(format!("{}-{s}.png", a.out.display()));
        write_png(&name("ltc"), a.width, a.height, &c.ltc_display)?;
        write_png(&name("brdf"), a.width, a.height, &c.brdf_display)?;
        write_png(&name("difference"), a.width, a.height, &c.difference_image(4.0))?;
        gpu.check()?;
        return Ok(());
    }
    r.render(&gpu.device, &gpu.queue, &gpu_scene, &scene.camera, &settings)?;
    let times = r.pass_times(&gpu.device).transpose()?;
    let display = r.read(&gpu.device, &gpu.queue, ltc_render::frame::DisplayTarget)?;
    let mut extra_layers = vec![];
    if a.light_loop == LightLoop::Clustered {
        let counts = r
            .read(&gpu.device, &gpu.queue, ltc_render::frame::SumsBuffer)?
            .iter()
            .map(|s| s.lights_tested)
            .collect::<Vec<u32>>();
        extra_layers.push(ExrLayer::from_pixels(
            "lights_per_cluster",
            ["Y"],
            counts.iter().map(|&c| [c as f32]),
        ));
        if let Some(s) = r.cluster_stats() {
            eprintln!(
                "clusters: {} light references, at most {} lights in one cluster (capacity {}); {} lights shaded at every pixel (they reach most of the view)",
                s.total, s.max_per_cluster, s.capacity, s.wide_lights
            );
        }
    }
    settings.output.view = View::Full;
    r.resolve_again(&gpu.device, &gpu.queue, &settings);
    let radiance = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget)?;
    let g = r.read(&gpu.device, &gpu.queue, ltc_render::frame::GBufferTargets)?;
    let mut lobes = vec![];
    for view in [View::Specular, View::Diffuse] {
        settings.output.view = view;
        r.resolve_again(&gpu.device, &gpu.queue, &settings);
        lobes.push(r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget)?);
    }
    gpu.check()?;
    let positions: Vec<[f32; 3]> = (0..a.height)
        .flat_map(|y| (0..a.width).map(move |x| (x, y)))
        .map(|(x, y)| {
            g.surface(x, y, &scene.camera).map(|s| s.position.as_vec3().to_array()).unwrap_or([0.0; 3])
        })
        .collect();
    let rgb = |v: &Vec<[f32; 4]>| v.iter().map(|p| [p[0], p[1], p[2]]).collect::<Vec<_>>();
    let png = a.out.with_extension("png");
    let exr = a.out.with_extension("exr");
    let json = a.out.with_extension("json");
    write_png(&png, a.width, a.height, &display)?;
    write_exr(
        &exr,
        a.width,
        a.height,
        vec![
            ExrLayer::from_pixels("radiance", ["R", "G", "B"], rgb(&radiance).into_iter()),
            ExrLayer::from_pixels("position", ["X", "Y", "Z"], positions.into_iter()),
            ExrLayer::from_pixels(
                "normal",
                ["X", "Y", "Z"],
                g.normal_roughness.iter().map(|p| [p[0], p[1], p[2]]),
            ),
            ExrLayer::from_pixels(
                "base_color",
                ["R", "G", "B"],
                g.base_metallic.iter().map(|p| [p[0], p[1], p[2]]),
            ),
            ExrLayer::from_pixels("metallic", ["Y"], g.base_metallic.iter().map(|p| [p[3]])),
            ExrLayer::from_pixels("roughness", ["Y"], g.normal_roughness.iter().map(|p| [p[3]])),
            ExrLayer::from_pixels("specular", ["R", "G", "B"], rgb(&lobes[0]).into_iter()),
            ExrLayer::from_pixels("diffuse", ["R", "G", "B"], rgb(&lobes[1]).into_iter()),
        ]
        .into_iter()
        .chain(extra_layers)
        .collect(),
    )?;
    let c = scene.camera;
    write_json(
        &json,
        &FrameRecord {
            adapter: gpu.adapter_name(),
            mode,
            resolution: [a.width, a.height],
            camera_position: c.position.to_array(),
            camera_target: c.target.to_array(),
            fov_y_degrees: c.fov_y.to_degrees(),
            lights: r.lights(),
            gpu_times: times,
        },
    )
    .context("writing the JSON sidecar")?;
    if let Some(t) = times {
        let passes: Vec<String> =
            t.by_pass().iter().map(|(name, secs)| format!("{name} {:.3} ms", secs * 1e3)).collect();
        eprintln!("{}: {}", gpu.adapter_name(), passes.join(", "));
    }
    eprintln!("wrote {}, {}, {}", png.display(), exr.display(), json.display());
    Ok(())
}
