//! Orthographic cameras, as glTF gives them (xmag, ymag, znear, zfar): the loader keeps them, the
//! G-buffer, the view vector and the clusters handle them. The positions the lighting reconstructs
//! from the G-buffer lie on the rasterised surfaces (an independent check of the rays against
//! the projection), the GPU matches its twin, and the clustered loop equals brute force.

#[allow(dead_code)]
mod common;

use common::assert_clustered_equals_brute_force;
use common::gltf_writer::{quad, test_dir, GltfWriter};
use common::twin::check_twin;
use glam::Vec3;
use ltc_render::{
    FrameSettings, GpuContext, GpuScene, LightLoop, LightMix, LightType, Projection, Scene, ShadingMode,
};
use serde_json::json;

fn gpu() -> GpuContext {
    GpuContext::new().unwrap_or_else(|e| panic!("{e}"))
}

/// The sphere grid seen by an orthographic camera from above and in front.
fn ortho_grid() -> Scene {
    let mut s = Scene::sphere_grid();
    s.camera.projection = Projection::Orthographic { xmag: 5.0, ymag: 3.2 };
    s.camera.near = 0.0;
    s
}

#[test]
fn a_gltf_orthographic_camera_loads_with_its_parameters() {
    let mut w = GltfWriter::default();
    let (p, n, _, i) = quad();
    let (pos, nor, idx) = (w.floats(&p, "VEC3"), w.floats(&n, "VEC3"), w.indices(&i, 16));
    let root = json!({
        "scene": 0,
        "scenes": [{ "nodes": [0, 1] }],
        "nodes": [{ "mesh": 0 }, { "camera": 0, "translation": [0.0, 0.0, 3.0] }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": pos, "NORMAL": nor }, "indices": idx }] }],
        "cameras": [{ "type": "orthographic", "orthographic": { "xmag": 1.5, "ymag": 1.0, "znear": 0.0, "zfar": 8.0 } }],
    });
    let path = w.write(&test_dir("ortho-camera"), "ortho", root);
    let loaded = ltc_render::gltf::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let c = loaded.scene.camera;
    assert_eq!(c.projection, Projection::Orthographic { xmag: 1.5, ymag: 1.0 });
    assert_eq!((c.position, c.near, c.far), (Vec3::new(0.0, 0.0, 3.0), 0.0, 8.0));
    // The quad (x, y in [-1, 1] at z = 0) fills the view's height exactly.
    let top = c.view_proj(1.5).project_point3(Vec3::new(0.0, 1.0, 0.0));
    assert!((top.y - 1.0).abs() < 1e-5, "{top}");
}

#[test]
fn reconstructed_positions_lie_on_the_surfaces_for_both_projections() {
    let gpu = gpu();
    for (name, scene) in [("perspective", Scene::sphere_grid()), ("orthographic", ortho_grid())] {
        let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
        let size = (128, 80);
        let mut r = common::renderer(&gpu, size);
        r.set_lights(&gpu.device, &scene.random_lights(1, 8)).expect("lights");
        r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &FrameSettings::default()).expect("render");
        let g = r.read(&gpu.device, &gpu.queue, ltc_render::frame::GBufferTargets).expect("gbuffer");
        // Upward-facing pixels are the ground (y = 0) or a sphere's top (y = 0.8).
        let (mut up, mut off) = (0, vec![]);
        for y in 0..size.1 {
            for x in 0..size.0 {
                let Some(s) = g.surface(x, y, &scene.camera) else { continue };
                if s.normal.y > 0.9999 {
                    up += 1;
                    let h = s.position.y;
                    if h.abs() > 2e-3 && (h - 0.8).abs() > 2e-3 {
                        off.push((x, y, h));
                    }
                }
            }
        }
        assert!(up > 1000, "{name}: {up} upward pixels");
        assert!(
            off.is_empty(),
            "{name}: {} reconstructed points off the surfaces, e.g. {:?}",
            off.len(),
            &off[..off.len().min(3)]
        );
        gpu.check().expect("no validation error");
    }
}

#[test]
fn an_orthographic_view_matches_the_twin_and_clusters_like_brute_force() {
    let gpu = gpu();
    let scene = ortho_grid();
    let lights = scene.random_lights(
        4,
        LightMix::of(LightType::Point, 40).with(LightType::Spot, 20).with(LightType::Directional, 1),
    );
    for &mode in ShadingMode::ALL {
        check_twin(&gpu, &scene, &lights, mode, LightLoop::BruteForce, &format!("ortho-{}", mode.name()));
    }
    let local: Vec<_> = scene
        .random_lights(
            9,
            LightMix::of(LightType::Point, 300).with(LightType::Spot, 100).with(LightType::Directional, 1),
        )
        .into_iter()
        .map(|l| l.with_range(0.8))
        .collect();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = common::renderer(&gpu, (160, 96));
    r.set_lights(&gpu.device, &local).expect("lights");
    for &mode in ShadingMode::ALL {
        let stats =
            assert_clustered_equals_brute_force(&gpu, &mut r, &gs, &scene.camera, mode, "orthographic");
        // Culling works: a light of 0.8 m reaches a small part of the clusters.
        assert!(stats.total < 100 * 401, "{stats:?}");
    }
    gpu.check().expect("no validation error");
}
