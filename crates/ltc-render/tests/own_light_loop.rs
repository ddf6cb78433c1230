//! The `own_light_loop` example (a forward renderer with its own shader, lights and loop that
//! imports the WGSL module `ltc_render::ltc` through naga_oil) renders the sphere grid as the
//! crate's deferred LTC pass does: mean FLIP ≤ 0.01 over the pixels where both cover the same
//! surface. A failure writes `-actual` (forward), `-reference` (deferred) and `-difference`
//! PNGs under `target/test-output/`.

#[path = "../examples/own_light_loop.rs"]
mod own_light_loop;

use ltc_render::{wgpu, FrameSettings, GpuContext, GpuScene, LightLoop, Renderer, Scene, ShadingMode};

const SIZE: (u32, u32) = (160, 120);
const MAX_MEAN_FLIP: f32 = 0.01;

fn srgb8(x: f32) -> u8 {
    let c = if x <= 0.0031308 { 12.92 * x } else { 1.055 * x.max(0.0).powf(1.0 / 2.4) - 0.055 };
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

#[test]
fn a_forward_renderer_with_the_module_matches_the_deferred_ltc_pass() {
    let gpu = GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let scene = Scene::sphere_grid();
    let lights = scene.random_lights(11, 96);

    let forward = own_light_loop::ForwardLtc::new(&gpu.device, &gpu.queue).expect("the module composes");
    let actual =
        forward.render(&gpu.device, &gpu.queue, &scene, &scene.camera, &lights, SIZE).expect("forward frame");

    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r =
        Renderer::new(&gpu.device, &gpu.queue, SIZE, wgpu::TextureFormat::Rgba8UnormSrgb).expect("renderer");
    r.set_lights(&gpu.device, &lights).expect("lights");
    let settings =
        FrameSettings { mode: ShadingMode::Ltc, light_loop: LightLoop::BruteForce, ..Default::default() };
    r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings).expect("deferred frame");
    let reference = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
    let gbuffer = r.read(&gpu.device, &gpu.queue, ltc_render::frame::GBufferTargets).expect("gbuffer");
    gpu.check().expect("no validation error");

    // Where the geometry matches: covered in both, and so are the four neighbours (silhouette
    // pixels may be rasterised onto another surface by either pass).
    let (w, h) = (SIZE.0 as usize, SIZE.1 as usize);
    let covered = |i: usize| actual[i][3] > 0.5 && gbuffer.distance[i] > 0.0;
    let inside = |x: usize, y: usize| {
        x > 0
            && y > 0
            && x + 1 < w
            && y + 1 < h
            && [(0, 0), (1, 0), (0, 1)]
                .iter()
                .all(|&(dx, dy)| covered((y + dy) * w + x + dx) && covered((y - dy) * w + x - dx))
    };
    let mask: Vec<bool> = (0..w * h).map(|i| inside(i % w, i / w)).collect();
    let matched = mask.iter().filter(|m| **m).count();
    assert!(matched > w * h / 2, "only {matched} of {} pixels are covered in both", w * h);

    let to8 = |img: &[[f32; 4]], take: &dyn Fn(usize) -> bool| -> Vec<u8> {
        (0..w * h)
            .flat_map(|i| {
                let p = if take(i) { img[i] } else { reference[i] };
                [srgb8(p[0]), srgb8(p[1]), srgb8(p[2])]
            })
            .collect()
    };
    let reference8 = to8(&reference, &|_| true);
    let actual8 = to8(&actual, &|i| mask[i]);
    let flip = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(SIZE.0, SIZE.1, &reference8),
        nv_flip::FlipImageRgb8::with_data(SIZE.0, SIZE.1, &actual8),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    // The pool over the matched pixels alone.
    let values = flip.to_vec();
    let mean = mask.iter().zip(&values).filter(|(m, _)| **m).map(|(_, v)| *v).sum::<f32>() / matched as f32;
    let rel = mask
        .iter()
        .enumerate()
        .filter(|(_, m)| **m)
        .map(|(i, _)| {
            let (a, b) = (actual[i], reference[i]);
            (0..3).map(|k| (a[k] - b[k]).abs()).sum::<f32>() / (b[0] + b[1] + b[2]).max(1e-6)
        })
        .sum::<f32>()
        / matched as f32;
    println!("forward vs deferred LTC over {matched} pixels: mean FLIP {mean:.5}, mean relative L1 {rel:.5}");
    if mean > MAX_MEAN_FLIP {
        let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/test-output");
        let _ = std::fs::create_dir_all(&out);
        let rgba =
            |rgb: &[u8]| -> Vec<u8> { rgb.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect() };
        let heat = rgba(&flip.apply_color_lut(&nv_flip::magma_lut()).to_vec());
        let write = |name: &str, px: &[u8]| {
            let _ = ltc_render::output::write_png(
                &out.join(format!("own_light_loop-{name}.png")),
                SIZE.0,
                SIZE.1,
                px,
            );
        };
        write("actual", &rgba(&actual8));
        write("reference", &rgba(&reference8));
        write("difference", &heat);
        panic!("mean FLIP {mean:.4} > {MAX_MEAN_FLIP}; wrote own_light_loop-actual/-reference/-difference.png in {}", out.display());
    }
}
