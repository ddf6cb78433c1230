//! Area lights (`EXT_lights_area`'s `rect` and `disk`, and the `sphere` and `tube` lights)
//! through the renderer, in every shading mode and both light loops: the GPU against its CPU
//! twin, clustered against brute force with the one-sided lights' plane culling, LTC against the
//! exact BRDF per shape, tiny lights against the point lights they tend to, a tube of length 0
//! against its sphere and thin tubes against their line, hostile placements (across the surface,
//! touching it, inside a light, of zero size, at grazing views) with no NaN, no negative value
//! and nothing from behind a light, and the lights' own surfaces in the frame.

#[allow(dead_code)]
mod common;

use common::assert_clustered_equals_brute_force;
use common::twin::{check_twin_on, twin_renderer};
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

#[test]
fn gpu_matches_the_cpu_twin_for_area_lights_in_every_mode_and_loop() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let rects = scene.random_lights(3, LightMix::of(LightType::Rect, 8));
    let disks = scene.random_lights(5, LightMix::of(LightType::Disk, 8));
    let spheres = scene.random_lights(6, LightMix::of(LightType::Sphere, 8));
    let tubes = scene.random_lights(7, LightMix::of(LightType::Tube, 8));
    let mixed: Vec<Light> = scene
        .random_lights(
            4,
            LightMix::of(LightType::Rect, 6)
                .with(LightType::Disk, 6)
                .with(LightType::Sphere, 6)
                .with(LightType::Tube, 6)
                .with(LightType::Point, 12)
                .with(LightType::Spot, 6),
        )
        .into_iter()
        .map(|l| l.with_range(3.0))
        .collect();
    // One renderer for every check: its pipelines are compiled once.
    let mut r = twin_renderer(&gpu);
    // The rectangles alone, the disks alone, and both with punctual lights and ranges.
    let sets =
        [("rects", rects), ("disks", disks), ("spheres", spheres), ("tubes", tubes), ("mixed-ranges", mixed)];
    for (name, lights) in sets {
        for &mode in ShadingMode::ALL {
            for &light_loop in LightLoop::ALL {
                let lights: Vec<Light> =
                    lights.iter().map(|l| LightRange::Own.apply(*l, light_loop)).collect();
                // An area light's closed form sums terms that partly cancel (a light near the
                // horizon's edge terms, a disk's eigenvalues), each weight carrying the rounding
                // of two or three reciprocal square roots: f32 rounds the sum to about 1e-3 of
                // itself, and to over 2e-3 at a dim pixel (1.4e-4 of the image's brightest,
                // rectangles in LTC mode): three times the punctual lights' 1e-3 allowance.
                let tolerance = 3e-3;
                check_twin_on(
                    &gpu,
                    &mut r,
                    &scene,
                    &lights,
                    mode,
                    light_loop,
                    &format!("area-{name}-{}-{}", mode.name(), light_loop.name()),
                    tolerance,
                );
            }
        }
    }
}

#[test]
fn clustered_area_lights_equal_brute_force_and_are_culled_by_their_plane() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let lights: Vec<Light> = scene
        .random_lights(9, LightMix::of(LightType::Rect, 80).with(LightType::Disk, 80))
        .into_iter()
        .map(|l| l.with_range(1.5))
        .collect();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = common::renderer(&gpu, (160, 96));
    r.set_lights(&gpu.device, &lights).expect("lights");
    for &mode in ShadingMode::ALL {
        assert_clustered_equals_brute_force(&gpu, &mut r, &gs, &scene.camera, mode, "area lights");
    }
    let rect_refs = r.cluster_stats().expect("stats").total;
    // The same lights as small spheres of the same range (culled by their range spheres, and
    // shaded at every pixel where the panels would be: the same wide-light share) reach the
    // clusters behind the panels too.
    let as_points: Vec<Light> =
        lights.iter().map(|l| Light::sphere(l.position, 0.01, l.color, 1.0).with_range(l.range)).collect();
    r.set_lights(&gpu.device, &as_points).expect("lights");
    r.render(
        &gpu.device,
        &gpu.queue,
        &gs,
        &scene.camera,
        &settings(ShadingMode::Floor, LightLoop::Clustered),
    )
    .expect("points");
    let point_refs = r.cluster_stats().expect("stats").total;
    println!("{rect_refs} cluster references as flat lights, {point_refs} as spheres");
    assert!(
        (rect_refs as f64) < 0.8 * point_refs as f64,
        "one-sided lights reach {rect_refs} clusters, spheres {point_refs}"
    );
    // Sphere and tube lights, culled by their range spheres.
    let volumes: Vec<Light> = scene
        .random_lights(10, LightMix::of(LightType::Sphere, 80).with(LightType::Tube, 80))
        .into_iter()
        .map(|l| l.with_range(1.5))
        .collect();
    r.set_lights(&gpu.device, &volumes).expect("lights");
    for &mode in ShadingMode::ALL {
        assert_clustered_equals_brute_force(&gpu, &mut r, &gs, &scene.camera, mode, "sphere and tube lights");
    }
    gpu.check().expect("no validation error");
}

/// The error of LTC against the exact BRDF over 100 lights of one shape sized 0.1–0.5 m on the
/// built-in scene (the lights' own surfaces left out), the reference at 24 × 24 cells per light
/// (the default quadrature's distance from it is the other figure printed): within 3 % for the
/// flat lights and the sphere, 5 % for the tube. The default 8 × 8 cells are within 0.5 % of the
/// 24 × 24 ones for every shape but the tube, whose half-hidden surface cells and thin
/// highlights leave them within 2 %. One frame per mode and quadrature: the two lobes' errors on
/// their own are the CLI's (`ltc-render --compare`), at 256².
#[test]
fn ltc_area_lights_are_within_three_percent_of_the_exact_brdf() {
    let shapes = [
        (LightType::Rect, 0.03, 0.005),
        (LightType::Disk, 0.03, 0.005),
        (LightType::Sphere, 0.03, 0.005),
        (LightType::Tube, 0.05, 0.02),
    ];
    for (shape, bound, quadrature_bound) in shapes {
        ltc_against_brdf(shape, bound, quadrature_bound);
    }
}

fn ltc_against_brdf(shape: LightType, bound: f64, quadrature_bound: f64) {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = common::renderer(&gpu, (96, 96));
    r.set_lights(&gpu.device, &scene.random_lights(1, LightMix::of(shape, 100))).expect("lights");
    let frame = |r: &mut ltc_render::Renderer, mode| {
        let s = FrameSettings { hide_emitters: true, ..settings(mode, LightLoop::BruteForce) };
        r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &s).expect("render");
        r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance")
    };
    let ltc = frame(&mut r, ShadingMode::Ltc);
    let default_brdf = frame(&mut r, ShadingMode::Brdf);
    r.set_area_light_samples(&gpu.device, 24).expect("samples");
    let brdf = frame(&mut r, ShadingMode::Brdf);
    let (total, quadrature) = (rel_l1(&ltc, &brdf), rel_l1(&default_brdf, &brdf));
    let name = shape.name();
    println!(
        "{name}: relL1 LTC vs BRDF (24² cells) {total:.4}; default BRDF quadrature vs 24²: {quadrature:.4}"
    );
    assert!(total <= bound, "{name}: relL1 {total} > {bound}");
    assert!(
        quadrature <= quadrature_bound,
        "{name}: the default quadrature is {quadrature} from the converged one"
    );
    gpu.check().expect("no validation error");
}

/// A small square, and a disk of radius 1 mm, far from the surface are the point light of
/// L A cos θ′ at their centre, and a sphere of radius 1 mm the point light of L π r², in LTC and
/// BRDF mode.
#[test]
fn a_tiny_rectangle_disk_and_sphere_are_the_point_light_they_tend_to() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = common::renderer(&gpu, (96, 64));
    let (centre, luminance) = (Vec3::new(0.3, 2.0, 1.0), 5e5f32);
    let dir = (Vec3::new(0.0, 0.0, 0.0) - centre).normalize();
    let square = Light::rect(centre, dir, Vec3::X, 2e-3, 2e-3, Vec3::ONE, luminance);
    let disk = Light::disk(centre, dir, 1e-3, Vec3::ONE, luminance);
    let sphere = Light::sphere(centre, 1e-3, Vec3::ONE, luminance);
    let cases =
        [square, disk, sphere].into_iter().flat_map(|p| [(p, ShadingMode::Ltc), (p, ShadingMode::Brdf)]);
    for (panel, mode) in cases {
        let shape = panel.kind.light_type().name();
        let image = |r: &mut ltc_render::Renderer, lights: &[Light]| {
            r.set_lights(&gpu.device, lights).expect("lights");
            r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings(mode, LightLoop::BruteForce))
                .expect("render");
            r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance")
        };
        let area = image(&mut r, &[panel]);
        // Each pixel sees the panel at its own angle θ′; a point light of the on-axis intensity
        // times the pixel's cos θ′ is its limit.
        let g = r.read(&gpu.device, &gpu.queue, ltc_render::frame::GBufferTargets).expect("gbuffer");
        let point =
            image(&mut r, &[Light::point(centre, Vec3::ONE, luminance * panel.largest_projected_area())]);
        let flat = panel.kind.light_type().has_direction();
        let (mut d, mut n) = (0.0f64, 0.0f64);
        for y in 0..g.height {
            for x in 0..g.width {
                let Some(sp) = g.surface(x, y, &scene.camera) else { continue };
                let i = (x + y * g.width) as usize;
                let cos_light = if flat {
                    dir.as_dvec3().dot((sp.position - centre.as_dvec3()).normalize()).max(0.0)
                } else {
                    1.0
                };
                for k in 0..3 {
                    let want = f64::from(point[i][k] - g.emissive[i][k]) * cos_light;
                    d += (f64::from(area[i][k] - g.emissive[i][k]) - want).abs();
                    n += want.abs();
                }
            }
        }
        let e = d / n.max(1e-30);
        println!("{mode:?}: a tiny {shape} against its point light: relL1 {e:.5}");
        assert!(e <= 0.005, "{shape} {mode:?}: relL1 {e}");
    }
    gpu.check().expect("no validation error");
}

#[test]
fn hostile_rectangles_give_finite_non_negative_light_and_none_from_behind() {
    let gpu = gpu();
    let mut scene = Scene::sphere_grid();
    let w = Vec3::ONE;
    let lights = [
        // Across the ground plane (y = 0), and lying on it facing up (touching every point).
        Light::rect(Vec3::new(0.5, 0.0, 1.0), Vec3::NEG_X, Vec3::Z, 0.6, 0.6, w, 20.0),
        Light::rect(Vec3::new(-0.5, 0.0, 1.0), Vec3::Y, Vec3::X, 0.5, 0.5, w, 20.0),
        // Of zero size, and a line.
        Light::rect(Vec3::new(0.0, 1.0, 0.0), Vec3::NEG_Y, Vec3::X, 0.0, 0.0, w, 20.0),
        Light::rect(Vec3::new(1.0, 1.0, 0.0), Vec3::NEG_Y, Vec3::X, 0.5, 0.0, w, 20.0),
        // Inside a sphere of the grid, and a large one right above the grid.
        Light::rect(Vec3::new(-3.0, 0.4, -1.5), Vec3::NEG_Y, Vec3::X, 0.1, 0.1, w, 50.0),
        Light::rect(Vec3::new(0.0, 0.9, 0.0), Vec3::NEG_Y, Vec3::X, 6.0, 4.0, w, 2.0),
        // Disks: across the plane, on it facing up, of zero radius, large and near, grazing.
        Light::disk(Vec3::new(-1.5, 0.0, 0.5), Vec3::X, 0.4, w, 20.0),
        Light::disk(Vec3::new(1.5, 0.0, -0.5), Vec3::Y, 0.3, w, 20.0),
        Light::disk(Vec3::new(0.5, 1.0, 0.5), Vec3::NEG_Y, 0.0, w, 20.0),
        Light::disk(Vec3::new(0.0, 0.7, 1.0), Vec3::NEG_Y, 3.0, w, 2.0),
        Light::disk(Vec3::new(2.0, 0.01, 2.0), Vec3::new(-1.0, -0.001, 0.0), 0.5, w, 20.0),
    ];
    for (name, eye) in [("default", scene.camera.position), ("grazing", Vec3::new(0.0, 0.05, 6.0))] {
        scene.camera.position = eye;
        let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
        let mut r = common::renderer(&gpu, (128, 96));
        assert_finite_non_negative(&gpu, &mut r, &gs, &scene, &lights, name);
        // Nothing from behind: a panel above the grid facing up lights no point below it.
        let up = Light::rect(Vec3::new(0.0, 2.5, 0.0), Vec3::Y, Vec3::X, 3.0, 3.0, w, 50.0);
        let disk_up = Light::disk(Vec3::new(0.5, 2.5, 0.5), Vec3::Y, 1.5, w, 50.0);
        for (mode, lit) in lit_pixels(&gpu, &mut r, &gs, &scene, &[up, disk_up]) {
            assert_eq!(lit, 0, "{name} {mode:?}: a panel facing away lit {lit} pixels");
        }
    }
    gpu.check().expect("no validation error");
}

/// The lights' own surfaces are in the frame: a panel facing the camera shows its luminance
/// from its emitting side and nothing from behind; `hide_emitters` leaves it out.
#[test]
fn a_panel_is_drawn_with_its_luminance_unless_hidden() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let size = (96, 64);
    let mut r = common::renderer(&gpu, size);
    let cam = scene.camera;
    let forward = (cam.target - cam.position).normalize();
    let colour = Vec3::new(1.0, 0.5, 0.25);
    let centre = cam.position + forward * 1.5;
    let centre_pixel = (size.0 / 2 + size.0 * (size.1 / 2)) as usize;
    let shapes =
        [(-forward, colour * 8.0, false), (forward, Vec3::ZERO, false), (-forward, colour * 8.0, true)];
    for (facing, want, disk) in shapes {
        let panel = if disk {
            Light::disk(centre, facing, 0.2, colour, 8.0)
        } else {
            Light::rect(centre, facing, forward.cross(Vec3::Y), 0.4, 0.3, colour, 8.0)
        };
        r.set_lights(&gpu.device, &[panel]).expect("lights");
        for hide in [false, true] {
            let s =
                FrameSettings { hide_emitters: hide, ..settings(ShadingMode::Ltc, LightLoop::BruteForce) };
            r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &s).expect("render");
            let px = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
            let got = Vec3::from_slice(&px[centre_pixel][..3]);
            if hide {
                // The scene behind the panel: not the panel's luminance.
                assert!((got - colour * 8.0).length() > 1.0, "hidden panel shows {got}");
            } else {
                assert!(
                    (got - want).length() <= 1e-2 * want.length().max(1e-3),
                    "facing {facing}: {got} vs {want}"
                );
            }
        }
    }
    gpu.check().expect("no validation error");
}

/// Mesa's llvmpipe ends every loop of a shader invocation once its loops have run 65,535
/// iterations in all; BRDF mode's quadrature at 48 × 48 cells takes 2,353 per area light, so a
/// pixel that 50 area lights reach needs twice that. The renderer gives such a pixel's area lights
/// to several dispatches on a CPU adapter (on a GPU one dispatch takes them all): at 48² the frame
/// is the one at 24², as a converged quadrature's is, in both loops, and the punctual lights beside
/// them are added once (not once per dispatch). Before the windows, 40 rectangles alone at 48²
/// gave relL1 0.15 against LTC on lavapipe.
#[test]
fn brdf_mode_adds_every_area_light_however_many_cells_a_pixel_takes() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let lights = scene.random_lights(
        11,
        LightMix::of(LightType::Rect, 30).with(LightType::Tube, 20).with(LightType::Point, 20),
    );
    let mut r = common::renderer(&gpu, (32, 32));
    for &light_loop in LightLoop::ALL {
        let drawn: Vec<Light> = lights.iter().map(|l| LightRange::Own.apply(*l, light_loop)).collect();
        r.set_lights(&gpu.device, &drawn).expect("lights");
        let mut frame = |cells| {
            r.set_area_light_samples(&gpu.device, cells).expect("cells");
            let s = FrameSettings { hide_emitters: true, ..settings(ShadingMode::Brdf, light_loop) };
            r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &s).expect("render");
            r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance")
        };
        let (coarse, fine) = (frame(24), frame(48));
        let e = rel_l1(&fine, &coarse);
        println!("{light_loop:?}: BRDF at 48 x 48 cells against 24 x 24, relL1 {e:.4}");
        assert!(e < 0.01, "{light_loop:?}: 48 x 48 cells against 24 x 24: relL1 {e}");
    }
    gpu.check().expect("no validation error");
}

/// Renders `lights` in a mode (brute force, the lights' surfaces left out) and reads the radiance.
fn radiance(
    gpu: &GpuContext,
    r: &mut ltc_render::Renderer,
    gs: &GpuScene,
    scene: &Scene,
    lights: &[Light],
    mode: ShadingMode,
) -> Vec<[f32; 4]> {
    r.set_lights(&gpu.device, lights).expect("lights");
    let s = FrameSettings { hide_emitters: true, ..settings(mode, LightLoop::BruteForce) };
    r.render(&gpu.device, &gpu.queue, gs, &scene.camera, &s).expect("render");
    r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance")
}

/// relL1 of `a` against `b` over RGB.
fn rel_l1(a: &[[f32; 4]], b: &[[f32; 4]]) -> f64 {
    ltc_render::compare::rel_l1(a, b)
}

/// A tube of length 0 is the sphere of its radius, in every mode; and a thin tube is its line:
/// halving its radius at twice the luminance (the same L 2r per metre) changes nothing
/// measurable, and LTC stays within 5 % of the exact BRDF on it.
#[test]
fn a_tube_of_length_zero_is_its_sphere_and_a_thin_tube_its_line() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = common::renderer(&gpu, (96, 64));
    r.set_area_light_samples(&gpu.device, 24).expect("samples");
    let centre = Vec3::new(0.4, 1.2, 0.8);
    let w = Vec3::new(1.0, 0.8, 0.6);
    for &mode in ShadingMode::ALL {
        let sphere = radiance(&gpu, &mut r, &gs, &scene, &[Light::sphere(centre, 0.3, w, 20.0)], mode);
        let tube =
            radiance(&gpu, &mut r, &gs, &scene, &[Light::tube(centre, Vec3::X, 0.0, 0.3, w, 20.0)], mode);
        let e = rel_l1(&tube, &sphere);
        println!("{mode:?}: a tube of length 0 against its sphere: relL1 {e:.5}");
        // LTC and the floor take the same integral; BRDF mode two quadratures (the sphere's
        // cone, the tube's surface cells) of the same integral.
        let bound = if mode == ShadingMode::Brdf { 0.01 } else { 1e-4 };
        assert!(e <= bound, "{mode:?}: relL1 {e} > {bound}");
    }
    let axis = Vec3::new(1.0, 0.1, -0.5);
    let line = |radius: f32| Light::tube(centre, axis, 2.0, radius, w, 0.2 / radius);
    for &mode in [ShadingMode::Ltc, ShadingMode::Brdf].iter() {
        let thin = radiance(&gpu, &mut r, &gs, &scene, &[line(2e-3)], mode);
        let thinner = radiance(&gpu, &mut r, &gs, &scene, &[line(1e-3)], mode);
        let e = rel_l1(&thinner, &thin);
        println!("{mode:?}: a tube of radius 1 mm against 2 mm at the same L 2r: relL1 {e:.5}");
        assert!(e <= 0.01, "{mode:?}: relL1 {e}");
    }
    let ltc = radiance(&gpu, &mut r, &gs, &scene, &[line(1e-3)], ShadingMode::Ltc);
    let brdf = radiance(&gpu, &mut r, &gs, &scene, &[line(1e-3)], ShadingMode::Brdf);
    let e = rel_l1(&ltc, &brdf);
    println!("a thin tube: relL1 LTC vs BRDF {e:.4}");
    assert!(e <= 0.05, "a thin tube: relL1 {e}");
    gpu.check().expect("no validation error");
}

/// Spheres and tubes placed to break the closed forms: around and touching surface points, one
/// containing the camera's view of a grid sphere, crossing the ground's horizon, of zero size,
/// lying along the view, at a grazing view, over every roughness of the grid: every mode gives
/// finite, non-negative light; and nothing inside a light is lit by it.
#[test]
fn hostile_spheres_and_tubes_give_finite_non_negative_light() {
    let gpu = gpu();
    let mut scene = Scene::sphere_grid();
    let w = Vec3::ONE;
    let lights = [
        // Crossing the ground (y = 0), and resting on it.
        Light::sphere(Vec3::new(0.5, 0.0, 1.0), 0.4, w, 20.0),
        Light::sphere(Vec3::new(-0.5, 0.3, 1.0), 0.3, w, 20.0),
        Light::tube(Vec3::new(1.0, 0.0, -1.0), Vec3::Y, 0.6, 0.2, w, 20.0),
        Light::tube(Vec3::new(-1.0, 0.1, 0.0), Vec3::X, 1.0, 0.1, w, 20.0),
        // Of zero size: a point, a segment of radius 0, a tube of length 0.
        Light::sphere(Vec3::new(0.0, 1.0, 0.0), 0.0, w, 20.0),
        Light::tube(Vec3::new(1.0, 1.0, 0.0), Vec3::Z, 0.5, 0.0, w, 20.0),
        Light::tube(Vec3::new(-1.0, 1.0, 0.5), Vec3::Z, 0.0, 0.1, w, 20.0),
        // Around a grid sphere, and a large one over the grid; a long tube along the view.
        Light::sphere(Vec3::new(-3.0, 0.4, -1.5), 0.8, w, 5.0),
        Light::sphere(Vec3::new(0.0, 2.5, 0.0), 2.0, w, 0.5),
        Light::tube(Vec3::new(0.0, 0.6, 2.0), Vec3::Z, 6.0, 0.05, w, 20.0),
    ];
    for (name, eye) in [("default", scene.camera.position), ("grazing", Vec3::new(0.0, 0.05, 6.0))] {
        scene.camera.position = eye;
        let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
        let mut r = common::renderer(&gpu, (128, 96));
        assert_finite_non_negative(&gpu, &mut r, &gs, &scene, &lights, name);
        // Nothing inside: a sphere around the whole grid lights none of it.
        let around = Light::sphere(Vec3::ZERO, 30.0, w, 50.0);
        let tube_around = Light::tube(Vec3::ZERO, Vec3::X, 10.0, 30.0, w, 50.0);
        for light in [around, tube_around] {
            for (mode, lit) in lit_pixels(&gpu, &mut r, &gs, &scene, &[light]) {
                assert_eq!(lit, 0, "{name} {mode:?}: a light around the scene lit {lit} pixels inside it");
            }
        }
    }
    gpu.check().expect("no validation error");
}

/// A sphere and a tube in front of the camera are drawn with their luminance where the pixel's
/// ray meets them, the scene around them as it was; `hide_emitters` leaves them out.
#[test]
fn a_sphere_and_a_tube_are_drawn_with_their_luminance_unless_hidden() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let size = (96, 64);
    let mut r = common::renderer(&gpu, size);
    let cam = scene.camera;
    let forward = (cam.target - cam.position).normalize();
    let colour = Vec3::new(1.0, 0.5, 0.25);
    let centre = cam.position + forward * 1.5;
    let centre_pixel = (size.0 / 2 + size.0 * (size.1 / 2)) as usize;
    let across = forward.cross(Vec3::Y).normalize();
    for light in
        [Light::sphere(centre, 0.1, colour, 8.0), Light::tube(centre, across, 0.4, 0.05, colour, 8.0)]
    {
        r.set_lights(&gpu.device, &[light]).expect("lights");
        let mut drawn = 0;
        for hide in [false, true] {
            let s =
                FrameSettings { hide_emitters: hide, ..settings(ShadingMode::Ltc, LightLoop::BruteForce) };
            r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &s).expect("render");
            let px = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
            let got = Vec3::from_slice(&px[centre_pixel][..3]);
            let want = colour * 8.0;
            if hide {
                assert!((got - want).length() > 1.0, "hidden light shows {got}");
            } else {
                assert!((got - want).length() <= 1e-2 * want.length(), "{got} vs {want}");
                drawn = px
                    .iter()
                    .filter(|p| (Vec3::from_slice(&p[..3]) - want).length() <= 1e-2 * want.length())
                    .count();
            }
        }
        // Its silhouette's pixels, not the square drawn around its bounding sphere: the sphere
        // covers about π ρ² pixels, ρ = (0.1 / 1.5) / tan(fov / 2) × 32, of the square's 4 ρ².
        let name = light.kind.light_type().name();
        let rho = (0.1 / 1.5) / (0.5 * cam.fov_y).tan() * (size.1 / 2) as f32;
        let (disk, square) = (std::f32::consts::PI * rho * rho, 4.0 * rho * rho);
        println!("{name}: {drawn} pixels drawn; a sphere's silhouette {disk:.0}, its square {square:.0}");
        if matches!(light.kind, ltc_render::LightKind::Sphere { .. }) {
            assert!((drawn as f32 - disk).abs() <= 0.25 * disk, "{name}: {drawn} pixels drawn");
        } else {
            assert!(drawn as f32 > disk, "{name}: {drawn} pixels drawn");
        }
    }
    gpu.check().expect("no validation error");
}

/// Renders `lights` in every loop, mode and lobe, and checks that every radiance value is finite
/// and ≥ 0.
fn assert_finite_non_negative(
    gpu: &GpuContext,
    r: &mut ltc_render::Renderer,
    gs: &GpuScene,
    scene: &Scene,
    lights: &[Light],
    name: &str,
) {
    for &light_loop in LightLoop::ALL {
        let drawn: Vec<Light> = lights.iter().map(|l| LightRange::Own.apply(*l, light_loop)).collect();
        r.set_lights(&gpu.device, &drawn).expect("lights");
        for &mode in ShadingMode::ALL {
            for view in [View::Specular, View::Diffuse] {
                let s = FrameSettings {
                    output: ltc_render::Output { view, ..Default::default() },
                    ..settings(mode, light_loop)
                };
                r.render(&gpu.device, &gpu.queue, gs, &scene.camera, &s).expect("render");
                let px =
                    r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
                let bad = px.iter().position(|p| p[..3].iter().any(|x| !x.is_finite() || *x < 0.0));
                assert!(
                    bad.is_none(),
                    "{name} {mode:?} {light_loop:?} {view:?}: bad radiance at pixel {bad:?}"
                );
            }
        }
    }
}

/// Renders `lights` in every mode (clustered) and counts, per mode, the surface pixels they
/// light (radiance above the pixel's own emission).
fn lit_pixels(
    gpu: &GpuContext,
    r: &mut ltc_render::Renderer,
    gs: &GpuScene,
    scene: &Scene,
    lights: &[Light],
) -> Vec<(ShadingMode, usize)> {
    r.set_lights(&gpu.device, lights).expect("lights");
    let mut counts = vec![];
    for &mode in ShadingMode::ALL {
        r.render(&gpu.device, &gpu.queue, gs, &scene.camera, &settings(mode, LightLoop::Clustered))
            .expect("render");
        let px = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
        let g = r.read(&gpu.device, &gpu.queue, ltc_render::frame::GBufferTargets).expect("gbuffer");
        let lit = (0..px.len())
            .filter(|&i| g.distance[i] > 0.0 && (0..3).any(|k| px[i][k] > g.emissive[i][k]))
            .count();
        counts.push((mode, lit));
    }
    counts
}
