//! Every light type of KHR_lights_punctual — point, spot, directional — in every shading mode and
//! both light loops: the GPU against its CPU twin, LTC against the exact BRDF, the spot lights'
//! cone culling against brute force, and edge cases (a point at a cone's apex, on its boundary,
//! inner = outer, a directional light below the horizon) with no NaN anywhere.

#[allow(dead_code)]
mod common;

use common::assert_clustered_equals_brute_force;
use common::twin::{check_twin, check_twin_on, twin_renderer, TOLERANCE};
use glam::Vec3;
use ltc_render::{
    FrameSettings, GpuContext, GpuScene, Light, LightLoop, LightMix, LightRange, LightType, Scene,
    ShadingMode, View,
};

fn gpu() -> GpuContext {
    GpuContext::new().unwrap_or_else(|e| panic!("{e}"))
}

fn settings(mode: ShadingMode, light_loop: LightLoop) -> FrameSettings {
    FrameSettings { mode, light_loop, ..Default::default() }
}

/// Spot lights only; a directional light and point lights; all three types with ranges.
fn light_sets(scene: &Scene) -> Vec<(&'static str, Vec<Light>)> {
    let spots = scene.random_lights(5, LightMix::of(LightType::Spot, 60));
    let sun_and_points =
        scene.random_lights(6, LightMix::of(LightType::Point, 60).with(LightType::Directional, 1));
    let mixed: Vec<Light> = scene
        .random_lights(
            7,
            LightMix::of(LightType::Point, 30).with(LightType::Spot, 30).with(LightType::Directional, 2),
        )
        .into_iter()
        .map(|l| LightRange::Fixed(2.5).apply(l, LightLoop::BruteForce))
        .collect();
    vec![("spots", spots), ("sun-and-points", sun_and_points), ("mixed-ranges", mixed)]
}

#[test]
fn gpu_matches_the_cpu_twin_for_every_light_type_in_every_mode_and_loop() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    // One renderer for every check: its pipelines are compiled once.
    let mut r = twin_renderer(&gpu);
    for (name, lights) in light_sets(&scene) {
        for &mode in ShadingMode::ALL {
            for &light_loop in LightLoop::ALL {
                let lights: Vec<Light> =
                    lights.iter().map(|l| LightRange::Own.apply(*l, light_loop)).collect();
                check_twin_on(
                    &gpu,
                    &mut r,
                    &scene,
                    &lights,
                    mode,
                    light_loop,
                    &format!("{name}-{}-{}", mode.name(), light_loop.name()),
                    TOLERANCE,
                );
            }
        }
    }
}

#[test]
fn ltc_is_within_five_percent_of_the_brdf_with_spot_and_directional_lights() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = common::renderer(&gpu, (256, 256));
    let sets = [
        ("spot lights only", scene.random_lights(1, LightMix::of(LightType::Spot, 100))),
        (
            "a directional light and point lights",
            scene.random_lights(1, LightMix::of(LightType::Point, 100).with(LightType::Directional, 1)),
        ),
    ];
    for (name, lights) in sets {
        r.set_lights(&gpu.device, &lights).expect("lights");
        let s = settings(ShadingMode::Ltc, LightLoop::BruteForce);
        let c = ltc_render::compare::compare_modes(&gpu, &mut r, &gs, &scene.camera, &s).expect("compare");
        println!(
            "{name}: relL1 LTC vs BRDF {:.4} (specular {:.4}, diffuse {:.4})",
            c.rel_l1, c.rel_l1_specular, c.rel_l1_diffuse
        );
        assert!(c.rel_l1 <= 0.05, "{name}: relL1 {} > 0.05", c.rel_l1);
    }
    gpu.check().expect("no validation error");
}

/// Spot lights that straddle cluster borders and the near plane, sit at the camera, point at it
/// and away from it, with narrow, wide (90 degree) and hard-edged cones, and random ones with ranges.
fn hard_spots(scene: &Scene) -> Vec<Light> {
    let cam = scene.camera;
    let fwd = (cam.target - cam.position).normalize();
    let c = Vec3::new(1.0, 0.9, 0.7);
    let spot = |p: Vec3, d: Vec3, inner: f32, outer: f32, range: f32| {
        Light::spot(p, d, c, 3.0, inner, outer).with_range(range)
    };
    let mut v = vec![
        spot(cam.position, fwd, 0.1, 0.3, 12.0), // at the camera, looking along
        spot(cam.position + fwd * cam.near, -fwd, 0.2, 0.5, 3.0), // on the near plane, facing the camera
        spot(cam.position - fwd, fwd, 0.0, 0.2, 20.0), // behind the camera, into the view
        spot(Vec3::new(0.0, 3.0, 0.0), Vec3::NEG_Y, 0.05, 0.1, 6.0), // narrow, down
        spot(Vec3::new(-2.0, 0.5, 1.0), Vec3::X, 1.2, std::f32::consts::FRAC_PI_2, 4.0), // a half space
        spot(Vec3::new(2.0, 1.5, -1.0), Vec3::new(-1.0, -1.0, 0.0), 0.4, 0.4, 5.0), // hard edge
        spot(Vec3::new(0.0, 0.4, 0.0), Vec3::Y, 0.3, 0.6, 8.0), // inside a sphere, up
    ];
    v.extend(
        scene.random_lights(21, LightMix::of(LightType::Spot, 200)).into_iter().map(|l| l.with_range(1.5)),
    );
    v
}

#[test]
fn clustered_spot_lights_equal_brute_force_and_are_culled_by_their_cone() {
    let gpu = gpu();
    let mut scene = Scene::sphere_grid();
    for (name, eye) in [("default", scene.camera.position), ("close", Vec3::new(0.5, 0.9, 2.2))] {
        scene.camera.position = eye;
        let mut lights = hard_spots(&scene);
        lights.push(Light::directional(Vec3::new(0.3, -1.0, 0.2), Vec3::ONE, 0.5));
        let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
        let mut r = common::renderer(&gpu, (160, 96));
        r.set_lights(&gpu.device, &lights).expect("lights");
        for &mode in ShadingMode::ALL {
            assert_clustered_equals_brute_force(&gpu, &mut r, &gs, &scene.camera, mode, name);
        }
        // The cone test culls: the same lights as points of the same range reach more clusters
        // (a light shaded at every pixel, outside the lists, counts as reaching every cluster).
        let reach = |s: ltc_render::ClusterStats| {
            use ltc_render::frame::{CLUSTERS_X, CLUSTERS_Y, CLUSTERS_Z};
            u64::from(s.total) + u64::from(s.wide_lights) * u64::from(CLUSTERS_X * CLUSTERS_Y * CLUSTERS_Z)
        };
        let spots_total = reach(r.cluster_stats().expect("stats"));
        let as_points: Vec<Light> = lights
            .iter()
            .filter(|l| !l.is_directional())
            .map(|l| Light::point(l.position, l.color, l.intensity).with_range(l.range))
            .collect();
        r.set_lights(&gpu.device, &as_points).expect("lights");
        r.render(
            &gpu.device,
            &gpu.queue,
            &gs,
            &scene.camera,
            &settings(ShadingMode::Floor, LightLoop::Clustered),
        )
        .expect("points");
        let points_total = reach(r.cluster_stats().expect("stats"));
        println!("{name}: {spots_total} cluster references as spot lights, {points_total} as point lights");
        assert!(
            (spots_total as f64) < 0.7 * points_total as f64,
            "{name}: cones reach {spots_total} clusters, spheres {points_total}"
        );
    }
    gpu.check().expect("no validation error");
}

#[test]
fn edge_cases_of_the_new_light_types_give_no_nan_in_any_mode_or_loop() {
    let gpu = gpu();
    let mut scene = Scene::sphere_grid();
    scene.camera.position = Vec3::new(0.0, 0.05, 6.0); // grazing over the plane
    scene.camera.target = Vec3::ZERO;
    let w = Vec3::ONE;
    let lights = [
        // Apex on the plane, pointing along it and into it.
        Light::spot(Vec3::new(0.5, 0.0, 1.0), Vec3::X, w, 4.0, 0.2, 0.4),
        Light::spot(Vec3::new(-0.5, 0.0, 1.0), Vec3::NEG_Y, w, 4.0, 0.2, 0.4),
        // Apex on a sphere's surface.
        Light::spot(Vec3::new(-3.0, 0.8, -1.5), Vec3::Y, w, 4.0, 0.0, 0.7),
        // inner = outer, and a zero-width cone.
        Light::spot(Vec3::new(1.0, 2.0, 0.0), Vec3::NEG_Y, w, 4.0, 0.3, 0.3),
        Light::spot(Vec3::new(-1.0, 2.0, 0.0), Vec3::NEG_Y, w, 4.0, 0.0, 0.0),
        // A directional light below the horizon of the plane (shining up), and one along -n.
        Light::directional(Vec3::Y, w, 2.0),
        Light::directional(Vec3::NEG_Y, w, 0.5),
        Light::point(Vec3::new(0.0, 1.0, 1.0), w, 2.0),
    ];
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = common::renderer(&gpu, (128, 96));
    for &light_loop in LightLoop::ALL {
        let drawn: Vec<Light> = lights.iter().map(|l| LightRange::Own.apply(*l, light_loop)).collect();
        r.set_lights(&gpu.device, &drawn).expect("lights");
        for &mode in ShadingMode::ALL {
            for view in [View::Full, View::Specular, View::Diffuse] {
                let s = FrameSettings {
                    output: ltc_render::Output { view, ..Default::default() },
                    ..settings(mode, light_loop)
                };
                r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &s).expect("render");
                let px =
                    r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
                let bad = px.iter().position(|p| p.iter().any(|x| !x.is_finite()));
                assert!(
                    bad.is_none(),
                    "{mode:?} {light_loop:?} {view:?}: non-finite radiance at pixel {bad:?}"
                );
            }
        }
    }
    // Below the horizon: a directional light shining up leaves the plane's top dark.
    r.set_lights(&gpu.device, &[Light::directional(Vec3::Y, w, 2.0)]).expect("lights");
    let top = Scene::sphere_grid();
    r.render(&gpu.device, &gpu.queue, &gs, &top.camera, &settings(ShadingMode::Ltc, LightLoop::BruteForce))
        .expect("render");
    let g = r.read(&gpu.device, &gpu.queue, ltc_render::frame::GBufferTargets).expect("gbuffer");
    let px = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
    let lit_upward = (0..px.len()).filter(|&i| g.normal_roughness[i][1] > 0.5 && px[i][0] > 0.0).count();
    assert_eq!(lit_upward, 0, "a light from below lit {lit_upward} upward-facing pixels");
    gpu.check().expect("no validation error");
}

/// Each light type placed by a glTF file (node transforms, cones, ranges) lights a scene as the
/// CPU twin says, in every mode.
#[test]
fn lights_from_a_gltf_file_match_the_twin() {
    use common::gltf_writer::{quad, test_dir, GltfWriter};
    use serde_json::json;
    let mut w = GltfWriter::default();
    let (p, n, _, i) = quad();
    let (pos, nor, idx) = (w.floats(&p, "VEC3"), w.floats(&n, "VEC3"), w.indices(&i, 16));
    // Rotated -90 degrees about x: the node's -Z points down (-Y).
    let down = [-std::f32::consts::FRAC_1_SQRT_2, 0.0, 0.0, std::f32::consts::FRAC_1_SQRT_2];
    let root = json!({
        "scene": 0,
        "scenes": [{ "nodes": [0, 1, 2, 3, 4] }],
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": { "KHR_lights_punctual": { "lights": [
            { "type": "point", "intensity": 3.0, "color": [1.0, 0.6, 0.4], "range": 4.0 },
            { "type": "spot", "intensity": 6.0, "spot": { "innerConeAngle": 0.2, "outerConeAngle": 0.6 } },
            { "type": "directional", "intensity": 0.5, "color": [0.5, 0.7, 1.0] },
        ] } },
        // A floor (the quad turned to face up), lights above it, the camera in front.
        "nodes": [
            { "mesh": 0, "rotation": down, "scale": [3.0, 3.0, 3.0] },
            { "translation": [-1.0, 1.0, 0.5], "extensions": { "KHR_lights_punctual": { "light": 0 } } },
            { "translation": [0.8, 1.5, 0.0], "rotation": down, "extensions": { "KHR_lights_punctual": { "light": 1 } } },
            { "rotation": [-0.3, 0.2, 0.0, 0.93], "extensions": { "KHR_lights_punctual": { "light": 2 } } },
            { "camera": 0, "translation": [0.0, 2.5, 4.0], "rotation": [-0.2588, 0.0, 0.0, 0.9659] },
        ],
        "cameras": [{ "type": "perspective", "perspective": { "yfov": 0.9, "znear": 0.1, "zfar": 20.0 } }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": pos, "NORMAL": nor }, "indices": idx }] }],
    });
    let path = w.write(&test_dir("light-types"), "light-types", root);
    let loaded = ltc_render::gltf::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let scene = loaded.scene;
    assert_eq!(scene.lights.len(), 3);
    let gpu = gpu();
    for &mode in ShadingMode::ALL {
        check_twin(
            &gpu,
            &scene,
            &scene.lights,
            mode,
            LightLoop::BruteForce,
            &format!("gltf-lights-{}", mode.name()),
        );
    }
}
