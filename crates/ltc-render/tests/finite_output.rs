//! The renderer's guarantee for hostile numbers: for finite inputs every radiance value is
//! finite and ≥ 0, in every shading mode and both light loops. A light the renderer cannot shade
//! that way is refused by `set_lights` / `update_lights` with an error naming it and the value.

mod common;

use glam::Vec3;
use ltc_render::scene::SplitMix64;
use ltc_render::{
    Camera, FrameSettings, GpuContext, GpuScene, Light, LightLoop, LightRange, RenderError, Renderer, Scene,
    ShadingMode,
};

const MODES: [ShadingMode; 3] = [ShadingMode::Ltc, ShadingMode::Brdf, ShadingMode::Floor];
const LOOPS: [LightLoop; 2] = [LightLoop::BruteForce, LightLoop::Clustered];

/// The sphere grid with its first sphere at roughness 0 and its last at roughness 1.
fn scene() -> Scene {
    let mut s = Scene::sphere_grid();
    let n = s.materials.len();
    s.materials[1].roughness = 0.0;
    s.materials[n - 1].roughness = 1.0;
    s
}

/// The device, the scene, its upload and a renderer of `size`.
fn fixture(size: (u32, u32)) -> (GpuContext, Scene, GpuScene, Renderer) {
    let gpu = GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let scene = scene();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let r = common::renderer(&gpu, size);
    (gpu, scene, gs, r)
}

/// The scene's camera, and one grazing the floor (2 cm above it, looking along it).
fn cameras(scene: &Scene) -> [(&'static str, Camera); 2] {
    let grazing = Camera {
        position: Vec3::new(0.0, 0.02, 3.9),
        target: Vec3::new(0.0, 0.0, -4.0),
        near: 0.01,
        ..scene.camera
    };
    [("default view", scene.camera), ("grazing view", grazing)]
}

/// The first pixel of `image` that is not finite or is negative.
fn first_bad(image: &[[f32; 4]]) -> Option<(usize, [f32; 4])> {
    image
        .iter()
        .enumerate()
        .find(|(_, p)| p[..3].iter().any(|c| !c.is_finite() || *c < 0.0))
        .map(|(i, p)| (i, *p))
}

/// Renders `lights` in every mode, loop and view and asserts every radiance value is finite
/// and ≥ 0.
fn assert_finite(
    gpu: &GpuContext,
    r: &mut Renderer,
    gs: &GpuScene,
    scene: &Scene,
    name: &str,
    lights: &[Light],
) {
    for light_loop in LOOPS {
        let drawn: Vec<Light> = lights.iter().map(|&l| LightRange::Own.apply(l, light_loop)).collect();
        r.set_lights(&gpu.device, &drawn).unwrap_or_else(|e| panic!("{name}: {e}"));
        for (view, camera) in cameras(scene) {
            for mode in MODES {
                let settings = FrameSettings { mode, light_loop, ..Default::default() };
                r.render(&gpu.device, &gpu.queue, gs, &camera, &settings).expect("render");
                let image =
                    r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
                if let Some((i, p)) = first_bad(&image) {
                    panic!("{name}, {view}, {mode:?}, {light_loop:?}: pixel {i} is {p:?}");
                }
            }
        }
    }
}

/// A light of one type from its position, colour and intensity.
type MakeLight = dyn Fn(Vec3, Vec3, f32) -> Light;

/// The extremes of a light type's numbers, each alone, as (name, light).
fn extremes(make: impl Fn(Vec3, Vec3, f32) -> Light) -> Vec<(String, Light)> {
    let above = Vec3::new(0.3, 1.0, 0.5);
    // On the floor (y = 0) and on the top of the first sphere (centre (-3, 0.4, -1.5), r 0.4).
    let on_floor = Vec3::new(0.3, 0.0, 0.5);
    let on_sphere = Vec3::new(-3.0, 0.8, -1.5);
    let red = Vec3::new(1.0, 0.0, 0.0);
    vec![
        ("intensity 1e30".into(), make(above, Vec3::ONE, 1e30)),
        ("intensity 1e30, one channel 0".into(), make(above, red, 1e30)),
        ("intensity 3e38".into(), make(above, Vec3::ONE, 3e38)),
        ("range 1e-6".into(), make(above, Vec3::ONE, 10.0).with_range(1e-6)),
        ("range 1e-30".into(), make(above, Vec3::ONE, 10.0).with_range(1e-30)),
        ("range 1e30".into(), make(above, Vec3::ONE, 10.0).with_range(1e30)),
        ("on the floor".into(), make(on_floor, Vec3::ONE, 10.0)),
        ("on the floor, intensity 1e30".into(), make(on_floor, red, 1e30)),
        ("on a sphere".into(), make(on_sphere, Vec3::ONE, 1e30)),
        ("grazing the floor".into(), make(Vec3::new(5.9, 1e-7, 0.0), red, 1e30)),
        ("intensity 0".into(), make(above, Vec3::ONE, 0.0)),
        ("at 1e12 m".into(), make(Vec3::splat(1e12), Vec3::ONE, 3e38)),
    ]
}

#[test]
fn extreme_lights_of_every_type_give_finite_non_negative_pixels_in_every_mode_and_loop() {
    let (gpu, scene, gs, mut r) = fixture((32, 32));
    let down = Vec3::NEG_Y;
    let kinds: [(&str, Box<MakeLight>); 6] = [
        ("point", Box::new(Light::point)),
        ("spot", Box::new(move |p, c, i| Light::spot(p, down, c, i, 0.0, 1.5))),
        ("spot, zero cone", Box::new(move |p, c, i| Light::spot(p, down, c, i, 0.0, 0.0))),
        ("rect", Box::new(move |p, c, i| Light::rect(p, down, Vec3::X, 0.5, 0.3, c, i))),
        ("rect, 1e6 m wide", Box::new(move |p, c, i| Light::rect(p, down, Vec3::X, 1e6, 1e6, c, i))),
        ("disk", Box::new(move |p, c, i| Light::disk(p, down, 0.3, c, i))),
    ];
    for (kind, make) in &kinds {
        let all = extremes(make);
        for (name, light) in &all {
            assert_finite(&gpu, &mut r, &gs, &scene, &format!("{kind} light, {name}"), &[*light]);
        }
        let together: Vec<Light> = all.iter().map(|(_, l)| *l).collect();
        assert_finite(&gpu, &mut r, &gs, &scene, &format!("every {kind} extreme together"), &together);
    }
    let suns = [
        ("straight down, 3e38 lux", Light::directional(down, Vec3::ONE, 3e38)),
        ("grazing, 1e30 lux, one channel 0", Light::directional(Vec3::new(1.0, -1e-7, 0.0), Vec3::X, 1e30)),
        ("from below", Light::directional(Vec3::Y, Vec3::ONE, 1e30)),
        ("along the view", Light::directional(Vec3::new(0.0, -0.02, -7.9), Vec3::ONE, 1e30)),
    ];
    for (name, sun) in suns {
        assert_finite(&gpu, &mut r, &gs, &scene, &format!("directional light, {name}"), &[sun]);
    }
    let together: Vec<Light> = suns.iter().map(|(_, l)| *l).collect();
    assert_finite(&gpu, &mut r, &gs, &scene, "every directional extreme together", &together);
    gpu.check().expect("no validation error");
}

/// A number drawn from the ordinary, the extreme but valid, and (rarely) the invalid.
fn number(rng: &mut SplitMix64) -> f32 {
    const EXTREME: [f32; 9] = [0.0, -0.0, 1e-45, 1e-30, 1e-6, 1e6, 1e12, 1e30, 3.4e38];
    const INVALID: [f32; 4] = [f32::INFINITY, f32::NEG_INFINITY, f32::NAN, -1e30];
    let pick = |pool: &[f32], rng: &mut SplitMix64| pool[(rng.next_u64() % pool.len() as u64) as usize];
    match rng.next_u64() % 40 {
        0 => pick(&INVALID, rng),
        1..=10 => pick(&EXTREME, rng),
        _ => rng.next_f32() * 4.0 - 1.0,
    }
}

fn vector(rng: &mut SplitMix64) -> Vec3 {
    Vec3::new(number(rng), number(rng), number(rng))
}

/// A light of a random type whose every field may be hostile; built as a struct literal too, so
/// that the constructors' clamping does not hide values from the check.
fn random_light(rng: &mut SplitMix64) -> Light {
    let (p, d, c, i) = (vector(rng), vector(rng), vector(rng).abs(), number(rng));
    let light = match rng.next_u64() % 4 {
        0 => Light::point(p, c, i),
        1 => Light::spot(p, d, c, i, number(rng), number(rng)),
        2 => Light::directional(d, c, i),
        _ => Light {
            kind: ltc_render::LightKind::Spot {
                inner_cone_angle: number(rng),
                outer_cone_angle: number(rng),
            },
            position: p,
            direction: d,
            color: c,
            intensity: i,
            range: 0.0,
        },
    };
    if rng.next_u64().is_multiple_of(2) {
        light.with_range(number(rng))
    } else {
        light
    }
}

#[test]
fn random_light_sets_with_extremes_render_finite_pixels_or_are_refused_by_name() {
    let (gpu, scene, gs, mut r) = fixture((24, 24));
    let mut rng = SplitMix64::new(0x11_6475);
    let (mut drawn, mut refused) = (0, 0);
    for set in 0..300 {
        let count = 1 + (rng.next_u64() % 4) as usize;
        let lights: Vec<Light> = (0..count).map(|_| random_light(&mut rng)).collect();
        let mode = MODES[set % 3];
        let light_loop = LOOPS[(set / 3) % 2];
        let lights: Vec<Light> = lights.into_iter().map(|l| LightRange::Own.apply(l, light_loop)).collect();
        let first_invalid = lights.iter().position(|l| l.validate().is_err());
        // Half the sets enter by set_lights, half by update_lights (in place where they can).
        let result = if set % 2 == 0 {
            r.set_lights(&gpu.device, &lights)
        } else {
            r.update_lights(&gpu.device, &gpu.queue, &lights)
        };
        match (result, first_invalid) {
            (Err(RenderError::InvalidLight { index, kind, source }), Some(bad)) => {
                assert_eq!(index, bad, "set {set}: names the first invalid light");
                assert_eq!(kind, lights[bad].kind.light_type().name());
                let message = RenderError::InvalidLight { index, kind, source }.to_string();
                assert!(message.starts_with(&format!("light {bad} ({kind}): its ")), "{message}");
                refused += 1;
            }
            (Ok(()), None) => {
                let settings = FrameSettings { mode, light_loop, ..Default::default() };
                r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings).expect("render");
                let image =
                    r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
                if let Some((i, p)) = first_bad(&image) {
                    panic!("set {set} ({mode:?}, {light_loop:?}) {lights:?}: pixel {i} is {p:?}");
                }
                drawn += 1;
            }
            (result, bad) => {
                panic!("set {set}: {result:?} for the first invalid light {bad:?} of {lights:?}")
            }
        }
    }
    eprintln!("{drawn} sets drawn, {refused} refused");
    assert!(drawn > 30 && refused > 30, "{drawn} drawn, {refused} refused");
    gpu.check().expect("no validation error");
}

#[test]
fn an_invalid_camera_or_exposure_is_refused_not_drawn_black() {
    let (gpu, scene, gs, mut r) = fixture((16, 16));
    let c = scene.camera;
    for (camera, says) in [
        (Camera { near: 10.0, far: 1.0, ..c }, "near plane 10 and far plane 1"),
        (Camera { fov_y: 0.0, ..c }, "field of view 0"),
        (Camera { target: c.position, ..c }, "has no direction"),
        (Camera { position: Vec3::splat(f32::NAN), ..c }, "must be finite"),
    ] {
        let e = r.render(&gpu.device, &gpu.queue, &gs, &camera, &Default::default()).expect_err("refused");
        assert!(e.to_string().contains(says), "{e}");
    }
    let mut settings = FrameSettings::default();
    settings.output.exposure = f32::INFINITY;
    let e = r.render(&gpu.device, &gpu.queue, &gs, &c, &settings).expect_err("refused");
    assert!(e.to_string().contains("exposure inf"), "{e}");
}
