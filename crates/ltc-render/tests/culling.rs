//! Clustered light culling: conservative (the image equals brute force with the same range
//! window), exact list sizing with overflow recovery, and many lights.

use glam::Vec3;
#[allow(dead_code)]
mod common;

use common::{assert_clustered_equals_brute_force, max_rel_diff};
use ltc_render::{
    FrameSettings, GpuContext, GpuScene, Light, LightLoop, Scene, ShadingMode, View,
    DEFAULT_IRRADIANCE_CUTOFF,
};

fn gpu() -> GpuContext {
    GpuContext::new().unwrap_or_else(|e| panic!("{e}"))
}

fn settings(mode: ShadingMode, light_loop: LightLoop) -> FrameSettings {
    FrameSettings { mode, light_loop, ..Default::default() }
}

/// Lights that straddle cluster borders, the near plane, the far plane and the camera, lights
/// behind the camera and beyond the far plane reaching in, and lights with a derived range.
fn hard_lights(scene: &Scene) -> Vec<Light> {
    let cam = scene.camera;
    let fwd = (cam.target - cam.position).normalize();
    let light = |p: Vec3, range: f32| Light::point(p, Vec3::new(1.0, 0.8, 0.6), 2.0).with_range(range);
    let mut v = vec![
        light(cam.position, 2.0),                          // at the camera
        light(cam.position + fwd * cam.near, 1.0),         // on the near plane
        light(cam.position + fwd * (cam.near * 0.5), 6.0), // in front of the near plane
        light(cam.position - fwd * 1.0, 8.0),              // behind the camera
        light(cam.position + fwd * (cam.far + 2.0), 40.0), // beyond the far plane, reaching in
        light(Vec3::new(0.0, 0.4, 0.0), 30.0),             // covers everything
        light(Vec3::new(0.0, 0.05, 0.0), 0.3),             // tiny, on the ground
    ];
    // A row of small lights across the view, so their spheres straddle tile borders.
    for i in 0..40 {
        v.push(light(Vec3::new(-4.0 + 0.2 * i as f32, 0.3, 0.5), 0.45));
    }
    v.extend(
        scene
            .random_lights(11, 300)
            .into_iter()
            .map(|l| l.with_intensity(0.3).with_range(0.5))
            .collect::<Vec<_>>(),
    );
    v.extend(
        scene.random_lights(12, 100).into_iter().map(|l| l.with_derived_range(DEFAULT_IRRADIANCE_CUTOFF)),
    );
    v
}

#[test]
fn clustered_equals_brute_force_with_the_same_window() {
    let gpu = gpu();
    let mut scene = Scene::sphere_grid();
    for (name, eye) in [("default", scene.camera.position), ("close", Vec3::new(0.5, 0.9, 2.2))] {
        scene.camera.position = eye;
        let lights = hard_lights(&scene);
        let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
        let mut r = common::renderer(&gpu, (160, 96));
        r.set_lights(&gpu.device, &lights).expect("lights");
        for &mode in ShadingMode::ALL {
            let stats = assert_clustered_equals_brute_force(&gpu, &mut r, &gs, &scene.camera, mode, name);
            // The light that covers everything, at least, is shaded at every pixel; the small ones
            // are listed.
            assert!(stats.wide_lights >= 1 && stats.total > 0, "{name} {mode:?}: {stats:?}");
            assert!((stats.wide_lights as usize) < lights.len() / 2, "{name} {mode:?}: {stats:?}");
        }
    }
    gpu.check().expect("no validation error");
}

/// Lights of every type whose reach covers most of the view (ranges derived from their
/// intensity, and none at all) are shaded at every pixel outside the cluster lists, in every mode
/// (BRDF mode's windows of area lights included): the image equals brute force, and the
/// light-count view counts them at every covered pixel.
#[test]
fn lights_that_reach_most_of_the_view_are_shaded_at_every_pixel_as_brute_force_shades_them() {
    use ltc_render::{LightMix, LightType};
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = common::renderer(&gpu, (96, 64));
    let mix = LightMix::of(LightType::Point, 30)
        .with(LightType::Spot, 10)
        .with(LightType::Rect, 4)
        .with(LightType::Disk, 4)
        .with(LightType::Sphere, 4)
        .with(LightType::Tube, 4)
        .with(LightType::Directional, 1);
    let mut lights: Vec<Light> = scene
        .random_lights(21, mix)
        .into_iter()
        .map(|l| l.with_derived_range(DEFAULT_IRRADIANCE_CUTOFF))
        .collect();
    lights.push(Light::point(Vec3::new(0.0, 1.5, 0.0), Vec3::ONE, 0.5));
    // And small ones, which stay in the lists.
    lights.extend(scene.random_lights(22, 40).into_iter().map(|l| l.with_intensity(0.3).with_range(0.4)));
    r.set_lights(&gpu.device, &lights).expect("lights");
    let clustered = lights.iter().filter(|l| !l.is_directional()).count() as u32;
    for &mode in ShadingMode::ALL {
        let stats = assert_clustered_equals_brute_force(&gpu, &mut r, &gs, &scene.camera, mode, "wide");
        assert!(stats.wide_lights > 10 && stats.wide_lights < clustered, "{mode:?}: {stats:?}");
        assert_eq!(stats.wide_lights, r.light_set().wide_light_count());
    }
    let sums = r.read(&gpu.device, &gpu.queue, ltc_render::frame::SumsBuffer).expect("sums");
    let g = r.read(&gpu.device, &gpu.queue, ltc_render::frame::GBufferTargets).expect("g-buffer");
    let wide = r.light_set().wide_light_count();
    let mut covered = 0;
    for y in 0..g.height {
        for x in 0..g.width {
            if g.surface(x, y, &scene.camera).is_some() {
                covered += 1;
                let tested = sums[(x + y * g.width) as usize].lights_tested;
                assert!(tested > wide, "pixel ({x}, {y}) tested {tested}, {wide} wide lights and a sun");
            }
        }
    }
    assert!(covered > 1000, "{covered} pixels covered");
    gpu.check().expect("no validation error");
}

#[test]
fn overflowing_cluster_lists_grow_and_the_frame_is_redrawn() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = common::renderer(&gpu, (96, 64));
    r.set_lights(
        &gpu.device,
        &scene
            .random_lights(3, 2000)
            .into_iter()
            .map(|l| l.with_intensity(0.3).with_range(0.6))
            .collect::<Vec<_>>(),
    )
    .expect("lights");
    r.set_cluster_capacity(&gpu.device, 64).expect("shrink for the test");
    assert_eq!(r.light_set().cluster_capacity(), 64);
    r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings(ShadingMode::Ltc, LightLoop::Clustered))
        .expect("render");
    let stats = r.cluster_stats().expect("stats");
    assert!(!stats.overflowed, "{stats:?}");
    assert!(r.light_set().cluster_capacity() >= stats.total && stats.total > 64, "{stats:?}");
    let culled = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
    r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings(ShadingMode::Ltc, LightLoop::BruteForce))
        .expect("render");
    let brute = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
    let (e, _) = max_rel_diff(&culled, &brute);
    assert!(e <= 1e-4, "after regrowth the image differs by {e}");
    gpu.check().expect("no validation error");
}

#[test]
fn many_lights_render_with_culling_and_the_light_count_view_shows_them() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = common::renderer(&gpu, (64, 48));
    r.set_lights(
        &gpu.device,
        &scene
            .random_lights(4, 65_536)
            .into_iter()
            .map(|l| l.with_intensity(0.05).with_range(0.2))
            .collect::<Vec<_>>(),
    )
    .expect("65,536 lights");
    let s = settings(ShadingMode::Ltc, LightLoop::Clustered);
    r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &s).expect("render");
    let px = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
    assert!(px.iter().all(|p| p.iter().all(|x| x.is_finite())) && px.iter().any(|p| p[0] > 0.0));
    let stats = r.cluster_stats().expect("stats");
    assert!(stats.total > 65_536 / 4 && !stats.overflowed, "{stats:?}");
    r.resolve_again(
        &gpu.device,
        &gpu.queue,
        &FrameSettings {
            output: ltc_render::Output { view: View::LightCount, heat_scale: 8.0, ..s.output },
            ..s
        },
    );
    let heat = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("heat");
    assert!(heat.iter().any(|p| p[0] > 0.5), "the light-count view is black");
    gpu.check().expect("no validation error");
}

/// The light-count view's figure per pixel (`PixelSums::lights_tested`) lies between the lights
/// whose range reaches the pixel's surface and every light of the set, for a set of point
/// lights only (one list slot per cluster), of the punctual types and of every type (each shaded
/// by its own kernel, `KernelTypes`).
#[test]
fn the_lights_tested_per_pixel_are_bounded_by_the_lights_in_reach_and_the_whole_set() {
    use ltc_render::{LightMix, LightType};
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = common::renderer(&gpu, (96, 64));
    let local = |l: Light| l.with_range(0.8);
    let points: Vec<Light> = scene.random_lights(5, 200).into_iter().map(local).collect();
    let mix = LightMix::of(LightType::Point, 120).with(LightType::Spot, 60).with(LightType::Directional, 2);
    let punctual: Vec<Light> = scene.random_lights(6, mix).into_iter().map(local).collect();
    let mix = mix.with(LightType::Rect, 20).with(LightType::Disk, 20);
    let every: Vec<Light> = scene.random_lights(7, mix).into_iter().map(local).collect();
    for (name, lights) in [("point lights only", points), ("punctual types", punctual), ("every type", every)]
    {
        r.set_lights(&gpu.device, &lights).expect("lights");
        let s = settings(ShadingMode::Floor, LightLoop::Clustered);
        r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &s).expect("render");
        let sums = r.read(&gpu.device, &gpu.queue, ltc_render::frame::SumsBuffer).expect("sums");
        let g = r.read(&gpu.device, &gpu.queue, ltc_render::frame::GBufferTargets).expect("g-buffer");
        let suns = lights.iter().filter(|l| l.is_directional()).count();
        let mut covered = 0;
        for y in 0..g.height {
            for x in 0..g.width {
                let tested = sums[(x + y * g.width) as usize].lights_tested as usize;
                assert!(
                    tested <= lights.len(),
                    "{name}: pixel ({x}, {y}) tested {tested} of {}",
                    lights.len()
                );
                let Some(p) = g.surface(x, y, &scene.camera) else { continue };
                covered += 1;
                // Point lights in reach are in the list (a spot light's cone may exclude it).
                let in_reach = lights
                    .iter()
                    .filter(|l| l.kind.light_type() == LightType::Point)
                    .filter(|l| (l.position.as_dvec3() - p.position).length() < 0.99 * f64::from(l.range))
                    .count();
                assert!(
                    tested >= in_reach + suns,
                    "{name}: pixel ({x}, {y}) tested {tested}, {in_reach} in reach"
                );
            }
        }
        assert!(covered > 1000, "{name}: {covered} pixels covered");
    }
    gpu.check().expect("no validation error");
}
