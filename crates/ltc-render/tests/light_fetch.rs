//! The light loops' two fetches — every invocation loading its light itself
//! (`LightFetch::Uniform`) and one light per SIMD lane handed to every lane by subgroup
//! broadcast (`LightFetch::Lanes`, what a CPU adapter such as lavapipe uses; in the clustered
//! loop where the subgroup's pixels share a range) — give the same image in every mode and both
//! loops, for every light type, across batches and for ranges whose length is no multiple of the
//! lane count.

#[allow(dead_code)]
mod common;

use common::max_rel_diff;
use ltc_render::frame::BATCH_SIZE;
use ltc_render::{
    FrameSettings, GpuContext, GpuScene, Light, LightFetch, LightLoop, LightMix, LightRange, LightType,
    Renderer, Scene, ShadingMode,
};

fn gpu() -> GpuContext {
    GpuContext::new().unwrap_or_else(|e| panic!("{e}"))
}

fn renderer(gpu: &GpuContext, fetch: LightFetch) -> Renderer {
    let format = ltc_render::wgpu::TextureFormat::Rgba8UnormSrgb;
    Renderer::with_light_fetch(&gpu.device, &gpu.queue, (64, 64), format, fetch).expect("renderer")
}

fn has_subgroups(gpu: &GpuContext) -> bool {
    let yes = gpu.device.features().contains(ltc_render::wgpu::Features::SUBGROUP);
    // Lavapipe, which CI runs on, has them: there the lane fetch must be tested.
    assert!(yes || std::env::var_os("CI").is_none(), "no subgroup operations on the CI device");
    if !yes {
        eprintln!("skipped: this device has no subgroup operations, so no lane fetch");
    }
    yes
}

#[test]
fn the_lane_fetch_gives_the_image_of_the_uniform_fetch() {
    let gpu = gpu();
    if !has_subgroups(&gpu) {
        return;
    }
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut uniform = renderer(&gpu, LightFetch::Uniform);
    let mut lanes = renderer(&gpu, LightFetch::Lanes);
    assert_eq!((uniform.light_fetch(), lanes.light_fetch()), (LightFetch::Uniform, LightFetch::Lanes));
    // Two batches, the second of 3 lights; each type's range of a length that is no multiple of
    // eight (nor of four), with ranges on every light.
    let points = scene.random_lights(4, BATCH_SIZE as usize + 3);
    let mixed: Vec<Light> = scene
        .random_lights(
            9,
            LightMix::of(LightType::Point, 29)
                .with(LightType::Spot, 21)
                .with(LightType::Rect, 3)
                .with(LightType::Disk, 2)
                .with(LightType::Sphere, 2)
                .with(LightType::Tube, 2)
                .with(LightType::Directional, 3),
        )
        .into_iter()
        .map(|l| LightRange::Fixed(2.5).apply(l, LightLoop::BruteForce))
        .collect();
    // In the clustered loop, ranges that neighbouring pixels share and ranges that they do not.
    let cases = [
        ("two batches of points", points, LightLoop::BruteForce),
        ("every type with ranges", mixed.clone(), LightLoop::BruteForce),
        ("every type with ranges, clustered", mixed, LightLoop::Clustered),
    ];
    for (name, lights, light_loop) in cases {
        uniform.set_lights(&gpu.device, &lights).expect("lights");
        lanes.set_lights(&gpu.device, &lights).expect("lights");
        for &mode in ShadingMode::ALL {
            let settings = FrameSettings { mode, light_loop, ..Default::default() };
            let image = |r: &mut Renderer| {
                r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings).expect("render");
                r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance")
            };
            let (a, b) = (image(&mut lanes), image(&mut uniform));
            assert!(b.iter().any(|p| p[0] > 0.0), "{name} {mode:?}: black reference");
            let (e, i) = max_rel_diff(&a, &b);
            println!("{name}, {}: lane fetch vs uniform fetch, max relative difference {e:.2e}", mode.name());
            assert!(e <= 1e-4, "{name} {mode:?}: the lane fetch differs by {e} at pixel {i}");
        }
    }
}

/// A device that does not have subgroup operations is refused the lane fetch in one sentence.
#[test]
fn the_lane_fetch_is_refused_without_subgroups() {
    let gpu = gpu();
    if gpu.device.features().contains(ltc_render::wgpu::Features::SUBGROUP) {
        let adapter = &gpu.adapter;
        let (device, queue) =
            pollster::block_on(adapter.request_device(&ltc_render::wgpu::DeviceDescriptor {
                required_limits: ltc_render::wgpu::Limits::default().using_resolution(adapter.limits()),
                ..Default::default()
            }))
            .expect("device");
        let format = ltc_render::wgpu::TextureFormat::Rgba8UnormSrgb;
        let refused = Renderer::with_light_fetch(&device, &queue, (8, 8), format, LightFetch::Lanes).err();
        let message = refused.expect("refused").to_string();
        assert!(message.contains("subgroup"), "{message}");
        // Without the feature, the device's own choice is the uniform fetch.
        assert_eq!(LightFetch::for_device(&device), LightFetch::Uniform);
    }
}
