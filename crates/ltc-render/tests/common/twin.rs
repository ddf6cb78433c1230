//! The GPU against its CPU twin ([`ltc_render::cpu`]) on the same G-buffer.

#![allow(dead_code)] // for the test crates that do not compare with the twin

use ltc_render::cpu::shade_image;
use ltc_render::{
    wgpu, FrameSettings, GpuContext, GpuScene, Light, LightLoop, Renderer, Scene, ShadingMode, View,
};

/// Writes `-actual` (GPU) and `-difference` images of a failed comparison under target/.
pub fn save_failure(name: &str, size: (u32, u32), actual: &[[f32; 4]], expected: &[[f64; 3]]) -> String {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/test-output");
    let _ = std::fs::create_dir_all(&dir);
    let max = expected.iter().map(|p| p[0].max(p[1]).max(p[2])).fold(1e-30, f64::max);
    let to8 = |x: f64| ((x / max).clamp(0.0, 1.0).sqrt() * 255.0) as u8;
    let a: Vec<u8> =
        actual.iter().flat_map(|p| [to8(p[0].into()), to8(p[1].into()), to8(p[2].into()), 255]).collect();
    let d: Vec<u8> = actual
        .iter()
        .zip(expected)
        .flat_map(|(p, q)| {
            let e = (0..3).map(|k| (f64::from(p[k]) - q[k]).abs()).fold(0.0, f64::max);
            [to8(e * 100.0), 0, 0, 255]
        })
        .collect();
    let pa = dir.join(format!("{name}-actual.png"));
    let pd = dir.join(format!("{name}-difference.png"));
    let _ = ltc_render::output::write_png(&pa, size.0, size.1, &a);
    let _ = ltc_render::output::write_png(&pd, size.0, size.1, &d);
    format!("wrote {} and {}", pa.display(), pd.display())
}

/// The relative tolerance of [`check_twin`] per pixel and channel.
pub const TOLERANCE: f64 = 1e-3;

/// GPU radiance against the CPU twin on the same G-buffer: relative error per pixel and channel
/// ≤ 1e-3, pixels below 1e-4 of the image maximum excepted.
pub fn check_twin(
    gpu: &GpuContext,
    scene: &Scene,
    lights: &[Light],
    mode: ShadingMode,
    light_loop: LightLoop,
    name: &str,
) {
    check_twin_within(gpu, scene, lights, mode, light_loop, name, TOLERANCE);
}

/// [`check_twin`] with another relative tolerance per pixel and channel.
pub fn check_twin_within(
    gpu: &GpuContext,
    scene: &Scene,
    lights: &[Light],
    mode: ShadingMode,
    light_loop: LightLoop,
    name: &str,
    tolerance: f64,
) {
    let mut r = twin_renderer(gpu);
    check_twin_on(gpu, &mut r, scene, lights, mode, light_loop, name, tolerance);
}

/// The renderer [`check_twin_on`] takes: 96 × 64. One renderer serves many checks (its
/// pipelines are compiled once).
pub fn twin_renderer(gpu: &GpuContext) -> Renderer {
    Renderer::new(&gpu.device, &gpu.queue, (96, 64), wgpu::TextureFormat::Rgba8UnormSrgb).expect("renderer")
}

/// [`check_twin_within`] on a renderer of [`twin_renderer`]'s size.
#[allow(clippy::too_many_arguments)]
pub fn check_twin_on(
    gpu: &GpuContext,
    r: &mut Renderer,
    scene: &Scene,
    lights: &[Light],
    mode: ShadingMode,
    light_loop: LightLoop,
    name: &str,
    tolerance: f64,
) {
    let size = r.size();
    r.set_lights(&gpu.device, lights).expect("lights");
    let gs = GpuScene::new(&gpu.device, &gpu.queue, scene);
    // The floor has no specular lobe: only its full view is compared.
    let views: &[View] =
        if mode == ShadingMode::Floor { &[View::Full] } else { &[View::Full, View::Specular] };
    for &view in views {
        let mut s = FrameSettings { mode, light_loop, ..Default::default() };
        s.output.view = view;
        r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &s).expect("render");
        let got = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
        let g = r.read(&gpu.device, &gpu.queue, ltc_render::frame::GBufferTargets).expect("gbuffer");
        let (spec, diff) = (
            ltc_fit::embedded_table(ltc_fit::Lobe::Specular),
            ltc_fit::embedded_table(ltc_fit::Lobe::Diffuse),
        );
        let cpu = shade_image(&g, &scene.camera, lights, mode, &spec, &diff);
        let want: Vec<[f64; 3]> = cpu
            .iter()
            .map(|[sp, di]| match view {
                View::Specular => sp.to_array(),
                _ => (*sp + *di).to_array(),
            })
            .collect();
        let max = want.iter().map(|p| p[0].max(p[1]).max(p[2])).fold(0.0, f64::max);
        assert!(max > 0.0, "{name}: the CPU image is black");
        let mut worst = (0.0, 0);
        for (i, (p, q)) in got.iter().zip(&want).enumerate() {
            for k in 0..3 {
                if q[k] < 1e-4 * max && f64::from(p[k]) < 1e-4 * max {
                    continue;
                }
                let e = (f64::from(p[k]) - q[k]).abs() / q[k].max(1e-4 * max);
                if e > worst.0 {
                    worst = (e, i);
                }
            }
        }
        if worst.0 > tolerance {
            let msg = save_failure(&format!("{name}-{view:?}"), size, &got, &want);
            panic!("{name} {view:?}: relative error {} at pixel {} > {tolerance}; {msg}", worst.0, worst.1);
        }
    }
    gpu.check().expect("no validation error");
}
