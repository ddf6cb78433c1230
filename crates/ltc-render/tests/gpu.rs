//! GPU tests on lavapipe (or any Vulkan adapter): the GPU against its CPU twin, LTC against the
//! exact BRDF, no NaN anywhere, light-count edge cases. Every test fails on a validation error.

#[allow(dead_code)]
mod common;

use common::twin::check_twin;
use common::{max_rel_diff, renderer};
use glam::{Mat4, Vec3};
use ltc_render::{
    FrameSettings, GpuContext, GpuScene, Instance, Light, LightLoop, Material, Mesh, RenderError, Renderer,
    Scene, ShadingMode, View,
};

fn gpu() -> GpuContext {
    match GpuContext::new() {
        Ok(g) => g,
        Err(e) => panic!("{e}"),
    }
}

fn settings(mode: ShadingMode) -> FrameSettings {
    FrameSettings { mode, ..Default::default() }
}

#[test]
fn gpu_matches_cpu_twin_in_ltc_and_brdf_modes() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let lights = scene.random_lights(3, 100);
    check_twin(&gpu, &scene, &lights, ShadingMode::Ltc, LightLoop::BruteForce, "twin-ltc");
    check_twin(&gpu, &scene, &lights, ShadingMode::Brdf, LightLoop::BruteForce, "twin-brdf");
    check_twin(&gpu, &scene, &lights, ShadingMode::Floor, LightLoop::BruteForce, "twin-floor");
}

#[test]
fn ltc_is_within_five_percent_of_the_brdf_on_the_default_scene() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let mut r = renderer(&gpu, (256, 256));
    r.set_lights(&gpu.device, &scene.random_lights(1, 100)).expect("lights");
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let c = ltc_render::compare::compare_modes(&gpu, &mut r, &gs, &scene.camera, &settings(ShadingMode::Ltc))
        .expect("compare");
    println!(
        "relL1 LTC vs BRDF: {:.4} (specular {:.4}, diffuse {:.4})",
        c.rel_l1, c.rel_l1_specular, c.rel_l1_diffuse
    );
    assert!(c.rel_l1 <= 0.05, "relL1 {} > 0.05", c.rel_l1);
    gpu.check().expect("no validation error");
}

/// A scene of edge cases: a plane seen at grazing angle, spheres at roughness 0 and 1, metallic
/// 0 and 1, a sphere whose normals point inward (facing away from the viewer), lights on the
/// surface, inside a sphere and behind the plane.
fn edge_scene() -> (Scene, Vec<Light>) {
    let mut s = Scene::sphere_grid();
    let inward = Mesh {
        vertices: Mesh::uv_sphere(16, 8)
            .vertices
            .into_iter()
            .map(|mut v| {
                v.normal = [-v.normal[0], -v.normal[1], -v.normal[2]];
                v
            })
            .collect(),
        indices: Mesh::uv_sphere(16, 8).indices,
    };
    s.meshes.push(inward);
    for (i, (r, m)) in [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)].into_iter().enumerate() {
        s.instances.push(Instance {
            mesh: 2,
            transform: Mat4::from_translation(Vec3::new(-2.0 + i as f32 * 1.3, 1.5, 2.0))
                * Mat4::from_scale(Vec3::splat(0.3)),
            material: s.materials.len(),
        });
        s.materials.push(Material::from_factors(Vec3::ONE, m, r));
    }
    s.camera.position = Vec3::new(0.0, 0.05, 6.0); // grazing over the plane
    s.camera.target = Vec3::new(0.0, 0.0, 0.0);
    let white = |p: Vec3| Light::point(p, Vec3::ONE, 5.0);
    let mut lights = vec![
        white(Vec3::new(0.0, 0.0, 0.0)),    // on the plane
        white(Vec3::new(-3.0, 0.8, -1.5)),  // at a sphere's surface (r = 0.4 at y = 0.4)
        white(Vec3::new(3.0, 0.4, 1.5)),    // at a sphere's centre
        white(Vec3::new(0.0, -1.0, 0.0)),   // behind the plane
        white(Vec3::new(0.5, 0.0001, 3.0)), // just above the plane, near the camera
    ];
    lights.extend(s.random_lights(9, 60));
    (s, lights)
}

#[test]
fn no_nan_or_infinity_in_any_output() {
    let gpu = gpu();
    let (scene, lights) = edge_scene();
    let mut r = renderer(&gpu, (128, 96));
    r.set_lights(&gpu.device, &lights).expect("lights");
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    for &mode in ShadingMode::ALL {
        for view in [View::Full, View::Specular, View::Diffuse] {
            r.render(
                &gpu.device,
                &gpu.queue,
                &gs,
                &scene.camera,
                &FrameSettings {
                    output: ltc_render::Output { view, ..Default::default() },
                    ..settings(mode)
                },
            )
            .expect("render");
            let px = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
            let bad = px.iter().position(|p| p.iter().any(|x| !x.is_finite()));
            assert!(bad.is_none(), "{mode:?} {view:?}: non-finite radiance at pixel {bad:?}");
            // The floor mode has no specular lobe: its specular view is black by design.
            if !(mode == ShadingMode::Floor && view == View::Specular) {
                assert!(px.iter().any(|p| p[0] > 0.0), "{mode:?} {view:?}: black image");
            }
        }
    }
    gpu.check().expect("no validation error");
}

#[test]
fn zero_lights_give_black_and_many_lights_render_in_batches() {
    let gpu = gpu();
    let mut scene = Scene::sphere_grid();
    for m in &mut scene.materials {
        m.emissive = Vec3::ZERO;
    }
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = renderer(&gpu, (64, 64));
    for &mode in ShadingMode::ALL {
        r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings(mode)).expect("render");
        let px = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
        assert!(
            px.iter().all(|p| p[0] == 0.0 && p[1] == 0.0 && p[2] == 0.0),
            "{mode:?}: zero lights must be black"
        );
    }
    // 65,536 lights: 64 batches; the sum equals one batch of 1,024 with 64× the intensity
    // when every batch repeats the same lights.
    let base = scene.random_lights(5, 1024);
    let many: Vec<Light> = (0..64).flat_map(|_| base.iter().copied()).collect();
    assert_eq!(many.len(), 65_536);
    r.set_lights(&gpu.device, &many).expect("65,536 lights");
    assert_eq!(r.light_set().batch_count(), 64);
    r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings(ShadingMode::Ltc)).expect("render");
    let big = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
    let boosted: Vec<Light> = base.iter().map(|l| Light { intensity: l.intensity * 64.0, ..*l }).collect();
    r.set_lights(&gpu.device, &boosted).expect("lights");
    r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings(ShadingMode::Ltc)).expect("render");
    let one = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
    let e = ltc_render::compare::rel_l1(&big, &one);
    assert!(e < 1e-4, "64 batches differ from one batch by relL1 {e}");
    gpu.check().expect("no validation error");
}

#[test]
fn a_light_list_beyond_the_device_limit_is_refused_clearly() {
    let gpu = gpu();
    // Build a renderer on a device whose buffers are limited to 1 MiB (32,768 lights).
    let limits = wgpu::Limits { max_buffer_size: 1 << 20, ..wgpu::Limits::default() };
    let (device, queue) = pollster::block_on(gpu.adapter.request_device(&wgpu::DeviceDescriptor {
        required_limits: limits.using_resolution(gpu.adapter.limits()),
        ..Default::default()
    }))
    .expect("small device");
    assert_eq!(ltc_render::LightSet::max_lights(&device), 32_768);
    let mut r =
        Renderer::new(&device, &queue, (32, 32), wgpu::TextureFormat::Rgba8UnormSrgb).expect("renderer");
    let lights = vec![Light::point(Vec3::Y, Vec3::ONE, 1.0); 40_000];
    match r.set_lights(&device, &lights) {
        Err(e @ RenderError::TooManyLights { .. }) => assert!(e.to_string().contains("40000 lights")),
        other => panic!("expected TooManyLights, got {:?}", other.err()),
    }
    assert!(r.set_lights(&device, &lights[..32_768]).is_ok());
    // A device whose uniform bindings are smaller than one 32 KiB batch is refused up front.
    let (small, small_queue) = pollster::block_on(gpu.adapter.request_device(&wgpu::DeviceDescriptor {
        required_limits: wgpu::Limits::downlevel_defaults().using_resolution(gpu.adapter.limits()),
        ..Default::default()
    }))
    .expect("downlevel device");
    let e = Renderer::new(&small, &small_queue, (32, 32), wgpu::TextureFormat::Rgba8UnormSrgb)
        .err()
        .expect("refused");
    assert!(e.to_string().contains("32768-byte uniform"), "{e}");
}

#[test]
fn resize_keeps_rendering_and_rejects_zero_size() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = renderer(&gpu, (32, 32));
    r.set_lights(&gpu.device, &scene.random_lights(1, 10)).expect("lights");
    r.resize(&gpu.device, (48, 40)).expect("resize");
    assert_eq!(r.lights().len(), 10);
    r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings(ShadingMode::Brdf)).expect("render");
    assert_eq!(
        r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance").len(),
        48 * 40
    );
    assert!(matches!(r.resize(&gpu.device, (0, 10)), Err(RenderError::FrameSize { .. })));
    gpu.check().expect("no validation error");
}

/// Copies a renderer's radiance target into a new buffer inside `encoder` (rows padded to 256
/// bytes), to read back after the submission.
fn copy_radiance(gpu: &GpuContext, r: &Renderer, encoder: &mut wgpu::CommandEncoder) -> (wgpu::Buffer, u32) {
    let (w, h) = r.size();
    let padded = (w * 16).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("radiance copy"),
        size: u64::from(padded * h),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    encoder.copy_texture_to_buffer(
        r.radiance_texture().as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(h),
            },
        },
        wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
    );
    (buffer, padded)
}

fn read_copy(gpu: &GpuContext, r: &Renderer, (buffer, padded): (wgpu::Buffer, u32)) -> Vec<[f32; 4]> {
    let (w, h) = r.size();
    let bytes = ltc_render::readback::map_buffer(&gpu.device, &buffer).expect("map");
    (0..h as usize)
        .flat_map(|y| {
            let row = &bytes[y * padded as usize..][..w as usize * 16];
            ltc_render::readback::f32s(row)
                .chunks_exact(4)
                .map(|c| [c[0], c[1], c[2], c[3]])
                .collect::<Vec<_>>()
        })
        .collect()
}

/// Two frames with different settings and cameras recorded into one encoder are each the frame
/// that rendering it alone gives: the per-frame uniforms travel in the encoder.
#[test]
fn two_frames_recorded_into_one_encoder_are_both_correct() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = renderer(&gpu, (64, 48));
    r.set_lights(
        &gpu.device,
        &scene
            .random_lights(4, 300)
            .into_iter()
            .map(|l| l.with_intensity(0.5).with_range(1.0))
            .collect::<Vec<_>>(),
    )
    .expect("lights");
    let mut moved = scene.camera;
    moved.position += Vec3::new(1.5, 0.5, 0.0);
    let first = settings(ShadingMode::Ltc);
    let mut second =
        FrameSettings { mode: ShadingMode::Brdf, light_loop: ltc_render::LightLoop::Clustered, ..first };
    second.output.exposure = 2.0;
    let alone: Vec<Vec<[f32; 4]>> = [(&scene.camera, &first), (&moved, &second)]
        .iter()
        .map(|(camera, s)| {
            r.render(&gpu.device, &gpu.queue, &gs, camera, s).expect("render");
            r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance")
        })
        .collect();
    assert_ne!(alone[0], alone[1], "the two frames must differ for the test to mean anything");
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    r.encode_frame(&gpu.device, &mut encoder, &gs, &scene.camera, &first);
    let a = copy_radiance(&gpu, &r, &mut encoder);
    r.encode_frame(&gpu.device, &mut encoder, &gs, &moved, &second);
    let b = copy_radiance(&gpu, &r, &mut encoder);
    gpu.queue.submit([encoder.finish()]);
    assert!(!r.read_cluster_stats(&gpu.device).expect("stats").overflowed);
    // The clustered loop adds a cluster's lights in the order the assignment's atomics left them,
    // so the sums agree to rounding, not bit for bit.
    let (e, _) = max_rel_diff(&read_copy(&gpu, &r, a), &alone[0]);
    assert!(e == 0.0, "the first frame took the second one's settings (relative difference {e})");
    let (e, _) = max_rel_diff(&read_copy(&gpu, &r, b), &alone[1]);
    assert!(e <= 1e-5, "the second frame differs from rendering it alone (relative difference {e})");
    gpu.check().expect("no validation error");
}

/// A resize keeps the light set, and a new light count keeps the frame targets.
#[test]
fn resize_and_set_lights_rebuild_only_what_they_own() {
    let gpu = gpu();
    let scene = Scene::sphere_grid();
    let mut r = renderer(&gpu, (32, 32));
    r.set_lights(&gpu.device, &scene.random_lights(1, 10)).expect("lights");
    let sums_before = r.targets().sums_buffer().clone();
    r.set_lights(&gpu.device, &scene.random_lights(1, 2000)).expect("lights");
    assert!(*r.targets().sums_buffer() == sums_before, "a new light list reallocated the sums");
    let lights_before = r.light_set().buffer().clone();
    r.resize(&gpu.device, (40, 24)).expect("resize");
    assert!(*r.light_set().buffer() == lights_before, "a resize uploaded the lights again");
    assert!(*r.targets().sums_buffer() != sums_before, "a resize must reallocate the sums");
    gpu.check().expect("no validation error");
}
