//! Across the crates: tables that ltc-fit fits at a resolution other than the default drive the
//! renderer, and the GPU still matches the CPU twin that samples the same tables.

use ltc_fit::fit::{fit_table, FitConfig};
use ltc_fit::Lobe;
use ltc_render::cpu::shade_image;
use ltc_render::{wgpu, FrameSettings, GpuContext, GpuScene, Renderer, Scene, ShadingMode};

#[test]
fn a_coarse_fit_from_ltc_fit_renders_and_matches_the_cpu_twin() {
    let config = FitConfig {
        n_roughness: 12,
        n_theta: 10,
        samples: 512,
        magnitude_samples: 4096,
        ..FitConfig::default()
    };
    let spec = fit_table(Lobe::Specular, &config, &|_| {});
    let diff = fit_table(Lobe::Diffuse, &config, &|_| {});

    let gpu = GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let size = (80, 56);
    let mut r =
        Renderer::new(&gpu.device, &gpu.queue, size, wgpu::TextureFormat::Rgba8UnormSrgb).expect("renderer");
    let lights = scene.random_lights(21, 60);
    r.set_lights(&gpu.device, &lights).expect("lights");
    let settings = FrameSettings { mode: ShadingMode::Ltc, ..Default::default() };
    r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings).expect("render");
    let embedded = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");

    r.set_tables(&gpu.device, &gpu.queue, &spec, &diff).expect("tables of one size");
    r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings).expect("render");
    let coarse = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
    assert_ne!(embedded, coarse, "the fitted tables were not used");

    let g = r.read(&gpu.device, &gpu.queue, ltc_render::frame::GBufferTargets).expect("gbuffer");
    let cpu = shade_image(&g, &scene.camera, &lights, ShadingMode::Ltc, &spec, &diff);
    let max = cpu.iter().map(|[s, d]| (*s + *d).max_element()).fold(0.0, f64::max);
    for (i, (p, [s, d])) in coarse.iter().zip(&cpu).enumerate() {
        let want = (*s + *d).to_array();
        for k in 0..3 {
            if want[k] < 1e-4 * max && f64::from(p[k]) < 1e-4 * max {
                continue;
            }
            let e = (f64::from(p[k]) - want[k]).abs() / want[k].max(1e-4 * max);
            assert!(e <= 1e-3, "pixel {i} channel {k}: GPU {} vs CPU {} (relative {e})", p[k], want[k]);
        }
    }
    gpu.check().expect("no validation error");
}
