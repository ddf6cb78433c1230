//! What real glTF files use beyond the core: `KHR_texture_transform` (offset, rotation, scale,
//! and its `texCoord` override) and `TEXCOORD_1` give the image of the same texture with the
//! coordinates transformed beforehand; skins, morph targets and every used extension the loader
//! does not apply are named in a warning, once per file.

#[allow(dead_code)]
mod common;

use common::gltf_writer::{png, quad, test_dir, GltfWriter};
use common::max_rel_diff;
use glam::{Vec2, Vec3};
use ltc_render::{gltf, wgpu, FrameSettings, GpuContext, GpuScene, Light, Renderer, Scene, UvTransform};
use serde_json::{json, Value};
use std::path::PathBuf;

/// A 4×4 texture of distinct colours.
fn texture_png() -> Vec<u8> {
    let rgba: Vec<u8> = (0..16u8).flat_map(|i| [i * 16, 255 - i * 12, (i * 37) % 255, 255]).collect();
    png(4, 4, &rgba)
}

/// A textured quad facing a camera on +z: `uv0` and `uv1` per vertex, and the base colour
/// texture reference `texture` (JSON).
fn textured_quad(name: &str, uv0: &[f32], uv1: Option<&[f32]>, texture: Value) -> PathBuf {
    let mut w = GltfWriter::default();
    let (p, n, _, i) = quad();
    let (pos, nor) = (w.floats(&p, "VEC3"), w.floats(&n, "VEC3"));
    let mut attributes = json!({ "POSITION": pos, "NORMAL": nor, "TEXCOORD_0": w.floats(uv0, "VEC2") });
    if let Some(uv1) = uv1 {
        attributes["TEXCOORD_1"] = json!(w.floats(uv1, "VEC2"));
    }
    let idx = w.indices(&i, 16);
    let image = w.image_view(&texture_png());
    let root = json!({
        "scene": 0,
        "scenes": [{ "nodes": [0, 1] }],
        "extensionsUsed": ["KHR_texture_transform"],
        "nodes": [{ "mesh": 0 }, { "camera": 0, "translation": [0.0, 0.0, 2.6] }],
        "cameras": [{ "type": "perspective", "perspective": { "yfov": 0.9, "znear": 0.1, "zfar": 10.0 } }],
        "meshes": [{ "primitives": [{ "attributes": attributes, "indices": idx, "material": 0 }] }],
        "materials": [{ "pbrMetallicRoughness": { "baseColorTexture": texture, "metallicFactor": 0.0, "roughnessFactor": 0.6 } }],
        "textures": [{ "source": 0, "sampler": 0 }],
        "samplers": [{ "magFilter": 9729, "minFilter": 9729, "wrapS": 10497, "wrapT": 10497 }],
        "images": [{ "bufferView": image, "mimeType": "image/png" }],
    });
    w.write(&test_dir(name), name, root)
}

fn render(gpu: &GpuContext, path: &PathBuf) -> Vec<[f32; 4]> {
    let loaded = gltf::load(path).unwrap_or_else(|e| panic!("{e}"));
    assert!(loaded.warnings.is_empty(), "{}: {:?}", path.display(), loaded.warnings);
    let scene: Scene = loaded.scene;
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = Renderer::new(&gpu.device, &gpu.queue, (96, 96), wgpu::TextureFormat::Rgba8UnormSrgb)
        .expect("renderer");
    r.set_lights(&gpu.device, &[Light::point(Vec3::new(0.3, 0.4, 1.5), Vec3::ONE, 3.0)]).expect("lights");
    r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &FrameSettings::default()).expect("render");
    gpu.check().expect("no validation error");
    r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance")
}

#[test]
fn transformed_and_second_texture_coordinates_equal_coordinates_transformed_beforehand() {
    let gpu = GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let (_, _, uv, _) = quad();
    let t = UvTransform {
        tex_coord: 0,
        offset: Vec2::new(0.25, -0.1),
        rotation: 0.4,
        scale: Vec2::new(1.5, 0.75),
    };
    let moved: Vec<f32> =
        uv.chunks_exact(2).flat_map(|c| t.apply(Vec2::new(c[0], c[1])).to_array()).collect();
    let junk = [0.9f32, 0.1].repeat(4);
    let transform = json!({ "offset": [0.25, -0.1], "rotation": 0.4, "scale": [1.5, 0.75] });

    let reference = render(&gpu, &textured_quad("pre-transformed", &moved, None, json!({ "index": 0 })));
    let cases = [
        // KHR_texture_transform on TEXCOORD_0.
        (
            "transformed",
            textured_quad(
                "transformed",
                &uv,
                None,
                json!({ "index": 0, "extensions": { "KHR_texture_transform": transform } }),
            ),
        ),
        // The texture names TEXCOORD_1 (TEXCOORD_0 holds other coordinates).
        (
            "texcoord-1",
            textured_quad("texcoord-1", &junk, Some(&moved), json!({ "index": 0, "texCoord": 1 })),
        ),
        // The transform's own texCoord overrides the texture's.
        (
            "override",
            textured_quad(
                "override",
                &junk,
                Some(&uv),
                json!({ "index": 0, "texCoord": 0, "extensions": { "KHR_texture_transform": {
            "offset": [0.25, -0.1], "rotation": 0.4, "scale": [1.5, 0.75], "texCoord": 1 } } }),
            ),
        ),
    ];
    let lit = reference.iter().filter(|p| p[0] + p[1] + p[2] > 0.0).count();
    assert!(lit > 96 * 96 / 4, "the quad covers {lit} pixels");
    for (name, path) in cases {
        let got = render(&gpu, &path);
        let (e, i) = max_rel_diff(&got, &reference);
        println!("{name}: largest relative difference {e:.2e}");
        assert!(e <= 1e-3, "{name}: differs from the pre-transformed texture by {e} at pixel {i}");
    }
    // The untransformed texture does differ (the check can fail).
    let plain = render(&gpu, &textured_quad("plain", &uv, None, json!({ "index": 0 })));
    assert!(max_rel_diff(&plain, &reference).0 > 0.05);
}

#[test]
fn what_the_loader_does_not_apply_is_named_once_per_file() {
    let mut w = GltfWriter::default();
    let (p, n, _, i) = quad();
    let (pos, nor, idx) = (w.floats(&p, "VEC3"), w.floats(&n, "VEC3"), w.indices(&i, 16));
    let offsets = w.floats(&[0.0, 0.0, 0.1].repeat(4), "VEC3");
    let root = json!({
        "scene": 0,
        "scenes": [{ "nodes": [0, 1] }],
        "extensionsUsed": ["KHR_materials_pbrSpecularGlossiness", "KHR_materials_clearcoat", "KHR_materials_transmission",
                           "KHR_texture_transform", "KHR_lights_punctual", "EXT_some_vendor_thing"],
        "nodes": [{ "mesh": 0, "skin": 0 }, { "mesh": 0, "translation": [2.0, 0.0, 0.0] }],
        "skins": [{ "joints": [1] }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": pos, "NORMAL": nor }, "indices": idx, "material": 0,
                                      "targets": [{ "POSITION": offsets }] }] }],
        "materials": [
            { "extensions": { "KHR_materials_clearcoat": { "clearcoatFactor": 1.0 } } },
            { "extensions": { "KHR_materials_clearcoat": { "clearcoatFactor": 0.5 } } },
        ],
    });
    let path = w.write(&test_dir("unapplied"), "unapplied", root);
    let loaded = gltf::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let warnings = &loaded.warnings;
    let named = |what: &str| warnings.iter().filter(|w| w.contains(what)).count();
    for what in [
        "KHR_materials_pbrSpecularGlossiness",
        "KHR_materials_clearcoat",
        "KHR_materials_transmission",
        "EXT_some_vendor_thing",
        "bind pose",
        "morph targets",
    ] {
        assert_eq!(named(what), 1, "`{what}` in {warnings:#?}");
    }
    // Applied extensions are not named.
    assert_eq!(named("KHR_texture_transform") + named("KHR_lights_punctual"), 0, "{warnings:#?}");
    assert_eq!(warnings.len(), 6, "{warnings:#?}");
    // Still drawn: both instances of the quad.
    assert_eq!(loaded.scene.instances.len(), 2);
}

/// `EXT_lights_area`: a rectangle light placed by a scaled, turned node lights the quad as the
/// same light made by hand, with no warning; an unknown type and a missing light are named.
#[test]
fn ext_lights_area_rectangles_are_placed_by_their_nodes() {
    let gpu = GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let mut w = GltfWriter::default();
    let (p, n, _, i) = quad();
    let (pos, nor, idx) = (w.floats(&p, "VEC3"), w.floats(&n, "VEC3"), w.indices(&i, 16));
    // A quarter turn about z: (0, 0, sin 45°, cos 45°).
    let quarter = std::f64::consts::FRAC_1_SQRT_2;
    let root = json!({
        "scene": 0,
        "scenes": [{ "nodes": [0, 1, 2, 3, 4] }],
        "extensionsUsed": ["EXT_lights_area"],
        "extensions": { "EXT_lights_area": { "lights": [
            { "type": "rect", "color": [1.0, 0.8, 0.6], "intensity": 40.0, "size": 0.25, "rect": { "aspect": 2.0 } },
            { "type": "ring" },
        ] } },
        "nodes": [
            { "mesh": 0 },
            { "camera": 0, "translation": [0.0, 0.0, 2.6] },
            // Above the quad, facing it along its -Z (the quad faces +z), turned a quarter about
            // z (its width along +y), scaled by 2 (the largest |component|).
            { "translation": [0.2, 0.1, 0.8], "rotation": [0.0, 0.0, quarter, quarter], "scale": [2.0, -1.0, 1.0],
              "extensions": { "EXT_lights_area": { "light": 0 } } },
            { "extensions": { "EXT_lights_area": { "light": 1 } } },
            { "extensions": { "EXT_lights_area": { "light": 7 } } },
        ],
        "cameras": [{ "type": "perspective", "perspective": { "yfov": 0.9, "znear": 0.1, "zfar": 10.0 } }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": pos, "NORMAL": nor }, "indices": idx, "material": 0 }] }],
        "materials": [{ "pbrMetallicRoughness": { "metallicFactor": 0.0, "roughnessFactor": 0.5 } }],
    });
    let path = w.write(&test_dir("area-lights"), "area-lights", root);
    let loaded = gltf::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let warnings = &loaded.warnings;
    assert_eq!(warnings.len(), 2, "{warnings:#?}");
    assert!(warnings.iter().any(|w| w.contains("type 'ring'")), "{warnings:#?}");
    assert!(warnings.iter().any(|w| w.contains("light 7")), "{warnings:#?}");
    let scene = loaded.scene;
    assert_eq!(scene.lights.len(), 1);
    // Width = size × scale × aspect = 1, height = size × scale = 0.5.
    let by_hand =
        Light::rect(Vec3::new(0.2, 0.1, 0.8), Vec3::NEG_Z, Vec3::Y, 1.0, 0.5, Vec3::new(1.0, 0.8, 0.6), 40.0);
    let l = scene.lights[0];
    assert!(
        (l.position - by_hand.position).length() < 1e-6 && (l.direction - by_hand.direction).length() < 1e-6,
        "{l:?}"
    );
    let (
        ltc_render::LightKind::Rect { x_axis, width, height },
        ltc_render::LightKind::Rect { x_axis: x2, .. },
    ) = (l.kind, by_hand.kind)
    else {
        panic!("rects: {l:?}")
    };
    assert!(
        (x_axis - x2).length() < 1e-6 && (width - 1.0).abs() < 1e-6 && (height - 0.5).abs() < 1e-6,
        "{l:?}"
    );
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = Renderer::new(&gpu.device, &gpu.queue, (96, 96), wgpu::TextureFormat::Rgba8UnormSrgb)
        .expect("renderer");
    let mut image = |lights: &[Light]| {
        r.set_lights(&gpu.device, lights).expect("lights");
        // The panel's own surface left out: an ulp of its size moves its edge by a pixel.
        let s = FrameSettings { hide_emitters: true, ..Default::default() };
        r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &s).expect("render");
        r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance")
    };
    let from_file = image(&scene.lights);
    let made = image(&[by_hand]);
    assert!(from_file.iter().any(|p| p[0] > 0.0), "the light lights the quad");
    // The node transform rounds the axes and sizes by an ulp or so.
    let (e, _) = max_rel_diff(&from_file, &made);
    assert!(e < 1e-3, "{e}");
    gpu.check().expect("no validation error");
}
