//! Bad glTF input: each malformed file (written here) gives one clear error that names the file
//! and the problem, or loads with a warning where the scene can still be drawn; never a panic,
//! and what loads renders without a GPU validation error.

mod common;

use common::gltf_writer::{png, quad, test_dir, GltfWriter};
use ltc_render::gltf::{load, load_slice, GltfError};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

fn scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes")
}

fn error_of(path: &Path) -> GltfError {
    match load(path) {
        Ok(_) => panic!("{} loaded, but it should not", path.display()),
        Err(e) => e,
    }
}

/// Asserts the message names the file and contains `needle`.
fn assert_names(e: &GltfError, path: &Path, needle: &str) {
    let msg = e.to_string();
    assert!(msg.starts_with(&path.display().to_string()), "message does not name the file: {msg}");
    assert!(msg.contains(needle), "message {msg:?} does not say {needle:?}");
    assert!(!msg.contains('\n'), "message is not one line: {msg:?}");
}

/// A quad mesh node scene; `edit` changes the JSON root before writing.
fn quad_file(name: &str, indices_bits: u32, edit: impl FnOnce(&mut Value, &mut GltfWriter)) -> PathBuf {
    let mut w = GltfWriter::default();
    let (p, n, _, i) = quad();
    let pos = w.floats(&p, "VEC3");
    let nor = w.floats(&n, "VEC3");
    let idx = w.indices(&i, indices_bits);
    let mut root = json!({
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": pos, "NORMAL": nor }, "indices": idx }] }],
    });
    edit(&mut root, &mut w);
    w.write(&test_dir(name), name, root)
}

#[test]
fn a_truncated_glb_is_an_error() {
    let bytes = std::fs::read(scenes().join("box/Box.glb")).expect("Box.glb");
    let dir = test_dir("truncated");
    for cut in [11, 20, bytes.len() / 2, bytes.len() - 1] {
        let path = dir.join(format!("cut{cut}.glb"));
        std::fs::write(&path, &bytes[..cut]).expect("write");
        assert_names(&error_of(&path), &path, "not a valid .glb (truncated or corrupt");
    }
}

#[test]
fn a_missing_bin_is_an_error_that_names_it() {
    let dir = test_dir("missing-bin");
    let path = dir.join("Box.gltf");
    std::fs::copy(scenes().join("box/Box.gltf"), &path).expect("copy");
    assert_names(&error_of(&path), &path, "buffer 0 ('Box0.bin') cannot be loaded");
}

#[test]
fn a_missing_image_is_a_warning_and_the_factors_are_used() {
    let dir = test_dir("missing-image");
    for f in ["BoxTextured.gltf", "BoxTextured0.bin"] {
        std::fs::copy(scenes().join("box_textured").join(f), dir.join(f)).expect("copy");
    }
    let loaded = load(dir.join("BoxTextured.gltf")).expect("loads without its image");
    assert!(loaded
        .warnings
        .iter()
        .any(|w| w.contains("'CesiumLogoFlat.png'") && w.contains("could not be loaded")));
    assert!(loaded.scene.materials.iter().all(|m| m.base_color_texture.is_none()));
}

#[test]
fn a_buffer_uri_naming_a_folder_or_a_device_is_an_error_not_a_hang() {
    let path = quad_file("dev-zero", 16, |_, _| {});
    let mut root: Value = serde_json::from_str(&std::fs::read_to_string(&path).expect("read")).expect("json");
    for uri in ["file:///dev/zero", "."] {
        root["buffers"][0]["uri"] = json!(uri);
        std::fs::write(&path, root.to_string()).expect("write");
        assert_names(&error_of(&path), &path, &format!("buffer 0: '{uri}' is not a regular file"));
    }
}

#[test]
fn an_accessor_out_of_range_is_an_error() {
    let path = quad_file("accessor-range", 16, |root, _| root["accessors"] = json!(null));
    // The writer fills accessors in; make POSITION claim more elements than its view holds.
    let mut root: Value = serde_json::from_str(&std::fs::read_to_string(&path).expect("read")).expect("json");
    root["accessors"][0]["count"] = json!(1000);
    std::fs::write(&path, root.to_string()).expect("write");
    assert_names(&error_of(&path), &path, "accessor 0 (POSITION) is out of range");
}

#[test]
fn a_buffer_view_beyond_its_buffer_is_an_error() {
    let path = quad_file("view-range", 16, |_, _| {});
    let mut root: Value = serde_json::from_str(&std::fs::read_to_string(&path).expect("read")).expect("json");
    root["bufferViews"][1]["byteLength"] = json!(100_000);
    std::fs::write(&path, root.to_string()).expect("write");
    assert_names(&error_of(&path), &path, "buffer view 1");
}

#[test]
fn indices_beyond_the_vertex_count_are_an_error() {
    for bits in [8, 16, 32] {
        let path = quad_file(&format!("indices{bits}"), bits, |root, w| {
            let bad = w.indices(&[0, 1, 7], bits);
            root["meshes"][0]["primitives"][0]["indices"] = json!(bad);
        });
        assert_names(&error_of(&path), &path, "index 7 is beyond the vertex count 4");
    }
}

#[test]
fn a_git_lfs_pointer_instead_of_the_bin_is_an_error() {
    // What a repository without git-lfs checks out: the pointer text in place of the data.
    let dir = test_dir("lfs-pointer");
    std::fs::copy(scenes().join("lights_point/LightsPoint.gltf"), dir.join("LightsPoint.gltf"))
        .expect("copy");
    let pointer = "version https://git-lfs.github.com/spec/v1\noid sha256:3e56584aaa453e1c72226646de4af1f777d69f01d497d7a26cf806c8005ea322\nsize 108\n";
    std::fs::write(dir.join("LightsPoint.bin"), pointer).expect("write");
    let path = dir.join("LightsPoint.gltf");
    assert_names(&error_of(&path), &path, "is beyond the vertex count 4");
}

#[test]
fn points_and_lines_are_skipped_with_a_warning() {
    let path = quad_file("points", 16, |root, _| {
        let prim = root["meshes"][0]["primitives"][0].clone();
        let mut points = prim.clone();
        points["mode"] = json!(0);
        let mut lines = prim.clone();
        lines["mode"] = json!(1);
        root["meshes"][0]["primitives"] = json!([prim, points, lines]);
    });
    let loaded = load(&path).expect("loads");
    assert_eq!(loaded.scene.instances.len(), 1, "only the triangles are drawn");
    assert!(
        loaded.warnings.iter().any(|w| w.contains("Points primitives are not drawn")),
        "{:?}",
        loaded.warnings
    );
    assert!(
        loaded.warnings.iter().any(|w| w.contains("Lines primitives are not drawn")),
        "{:?}",
        loaded.warnings
    );
}

#[test]
fn unsupported_required_extensions_are_errors() {
    for (ext, says) in [
        ("KHR_draco_mesh_compression", "Draco mesh compression"),
        ("EXT_meshopt_compression", "meshoptimizer compression"),
        ("KHR_texture_basisu", "KTX2"),
    ] {
        let path = quad_file(ext, 16, |root, _| {
            root["extensionsUsed"] = json!([ext]);
            root["extensionsRequired"] = json!([ext]);
        });
        assert_names(&error_of(&path), &path, &format!("requires the extension {ext} ({says}"));
    }
}

#[test]
fn a_texture_in_an_unknown_format_is_a_warning() {
    let path = quad_file("webp", 16, |root, w| {
        let view = w.image_view(b"RIFF\x10\x00\x00\x00WEBPVP8 not really");
        root["images"] = json!([{ "bufferView": view, "mimeType": "image/webp" }]);
        root["textures"] = json!([{ "source": 0 }]);
        root["materials"] = json!([{ "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } } }]);
        root["meshes"][0]["primitives"][0]["material"] = json!(0);
    });
    let loaded = load(&path).expect("loads");
    assert!(loaded.warnings.iter().any(|w| w.contains("image 0") && w.contains("could not be loaded")));
    assert_eq!(loaded.scene.materials[0].base_color_texture, None);
}

#[test]
fn a_file_that_is_not_gltf_is_an_error() {
    let dir = test_dir("not-gltf");
    let cases: [(&str, Vec<u8>, &str); 4] = [
        ("image.glb", png(2, 2, &[255; 16]), "not a glTF 2.0 file"),
        ("empty.gltf", vec![], "not a glTF 2.0 file"),
        ("object.gltf", b"{}".to_vec(), "not a glTF 2.0 file: the JSON does not parse"),
        ("broken.gltf", b"{\"asset\": {\"version\": \"2.0\"".to_vec(), "the JSON does not parse"),
    ];
    for (name, bytes, says) in cases {
        let path = dir.join(name);
        std::fs::write(&path, bytes).expect("write");
        assert_names(&error_of(&path), &path, says);
    }
}

#[test]
fn a_node_cycle_is_an_error_not_a_hang() {
    let path = quad_file("cycle", 16, |root, _| {
        root["nodes"] = json!([{ "mesh": 0, "children": [1] }, { "children": [0] }]);
    });
    let e = error_of(&path);
    assert!(e.to_string().contains("cycle") || e.to_string().contains("invalid glTF"), "{e}");
}

#[test]
fn every_khr_lights_punctual_type_loads_with_its_node_transform() {
    use ltc_render::LightKind;
    let path = quad_file("lights", 16, |root, _| {
        root["extensionsUsed"] = json!(["KHR_lights_punctual"]);
        root["extensions"] = json!({ "KHR_lights_punctual": { "lights": [
            { "type": "point", "intensity": 20.0, "color": [1.0, 0.5, 0.25], "range": 3.0 },
            { "type": "spot", "name": "Spot", "intensity": 8.0, "spot": { "innerConeAngle": 0.2, "outerConeAngle": 0.5 } },
            { "type": "directional", "name": "Sun", "intensity": 3.0 },
            { "type": "spot", "name": "Default cone", "spot": {} },
            { "type": "spot", "name": "Bad cone", "spot": { "innerConeAngle": 0.9, "outerConeAngle": 0.3 } },
        ] } });
        // Rotated -90 degrees about x: the node's -Z points down (-Y).
        let down = [-std::f32::consts::FRAC_1_SQRT_2, 0.0, 0.0, std::f32::consts::FRAC_1_SQRT_2];
        let light = |i: u32, t: [f32; 3]| json!({ "translation": t, "rotation": down, "extensions": { "KHR_lights_punctual": { "light": i } } });
        root["nodes"] = json!([{ "mesh": 0 }, light(0, [0.0, 0.0, 2.0]), light(1, [0.0, 1.0, 2.0]), light(2, [0.0, 2.0, 2.0]), light(3, [1.0, 1.0, 0.0]), light(4, [2.0, 1.0, 0.0])]);
        root["scenes"] = json!([{ "nodes": [0, 1, 2, 3, 4, 5] }]);
    });
    let loaded = load(&path).expect("loads");
    let l = &loaded.scene.lights;
    assert_eq!(l.len(), 5, "{l:?}");
    assert_eq!(
        (l[0].kind, l[0].position, l[0].intensity, l[0].range),
        (LightKind::Point, glam::Vec3::new(0.0, 0.0, 2.0), 20.0, 3.0)
    );
    assert_eq!(l[1].kind, LightKind::Spot { inner_cone_angle: 0.2, outer_cone_angle: 0.5 });
    assert_eq!((l[1].position, l[1].intensity), (glam::Vec3::new(0.0, 1.0, 2.0), 8.0));
    assert!((l[1].direction - glam::Vec3::NEG_Y).length() < 1e-6, "{:?}", l[1].direction);
    assert_eq!((l[2].kind, l[2].intensity), (LightKind::Directional, 3.0));
    assert!((l[2].direction - glam::Vec3::NEG_Y).length() < 1e-6, "{:?}", l[2].direction);
    // The specification's defaults: inner 0, outer pi/4.
    assert_eq!(
        l[3].kind,
        LightKind::Spot { inner_cone_angle: 0.0, outer_cone_angle: std::f32::consts::FRAC_PI_4 }
    );
    // inner > outer: clamped, with a warning that names the light.
    assert_eq!(l[4].kind, LightKind::Spot { inner_cone_angle: 0.3, outer_cone_angle: 0.3 });
    assert!(loaded.warnings.iter().any(|w| w.contains("'Bad cone'")), "{:?}", loaded.warnings);
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
}

#[test]
fn scenes_with_warnings_render_without_validation_errors() {
    let path = quad_file("render-warnings", 16, |root, w| {
        let view = w.image_view(b"not an image");
        root["images"] = json!([{ "bufferView": view, "mimeType": "image/png" }]);
        root["textures"] = json!([{ "source": 0 }]);
        root["materials"] = json!([{ "normalTexture": { "index": 0 }, "alphaMode": "MASK" }]);
        root["meshes"][0]["primitives"][0]["material"] = json!(0);
        let prim = root["meshes"][0]["primitives"][0].clone();
        let mut points = prim.clone();
        points["mode"] = json!(0);
        root["meshes"][0]["primitives"] = json!([prim, points]);
    });
    let loaded = load(&path).expect("loads");
    assert!(loaded.warnings.len() >= 2, "{:?}", loaded.warnings);
    let gpu = ltc_render::GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let gs = ltc_render::GpuScene::new(&gpu.device, &gpu.queue, &loaded.scene);
    let mut r =
        ltc_render::Renderer::new(&gpu.device, &gpu.queue, (64, 64), wgpu::TextureFormat::Rgba8UnormSrgb)
            .expect("renderer");
    r.set_lights(&gpu.device, &loaded.scene.random_lights(1, 10)).expect("lights");
    r.render(&gpu.device, &gpu.queue, &gs, &loaded.scene.camera, &Default::default()).expect("render");
    let px = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
    assert!(px.iter().any(|p| p[0] > 0.0), "the quad is drawn");
    gpu.check().expect("no validation error");
}

#[test]
fn a_primitive_without_a_whole_triangle_draws_nothing_and_raises_no_validation_error() {
    let path = quad_file("two-indices", 16, |root, w| {
        let two = w.indices(&[0, 1], 16);
        let mut degenerate = root["meshes"][0]["primitives"][0].clone();
        degenerate["indices"] = json!(two);
        root["meshes"] = json!([{ "primitives": [degenerate] }]);
    });
    let loaded = load(&path).expect("loads");
    assert!(loaded.scene.meshes.iter().all(|m| m.indices.is_empty()));
    let gpu = ltc_render::GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let gs = ltc_render::GpuScene::new(&gpu.device, &gpu.queue, &loaded.scene);
    assert_eq!(gs.draw_count(), 0);
    let mut r =
        ltc_render::Renderer::new(&gpu.device, &gpu.queue, (32, 32), wgpu::TextureFormat::Rgba8UnormSrgb)
            .expect("renderer");
    r.render(&gpu.device, &gpu.queue, &gs, &loaded.scene.camera, &Default::default()).expect("render");
    gpu.check().expect("no validation error");
}

#[test]
fn a_scene_built_by_hand_with_bad_texture_data_renders_with_defaults() {
    use ltc_render::scene::{ColorSpace, Sampler, Texture};
    let mut scene = ltc_render::Scene::sphere_grid();
    scene.textures.push(Texture {
        width: 4,
        height: 4,
        rgba8: vec![0; 7],
        color_space: ColorSpace::Srgb,
        sampler: Sampler::default(),
    });
    scene.materials[0].base_color_texture = Some(0); // data too short
    scene.materials[1].normal_texture = Some(5); // no such texture
    assert!(!scene.textures[0].is_valid() && scene.textures[0].mip_chain().is_empty());
    let gpu = ltc_render::GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let gs = ltc_render::GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r =
        ltc_render::Renderer::new(&gpu.device, &gpu.queue, (32, 32), wgpu::TextureFormat::Rgba8UnormSrgb)
            .expect("renderer");
    r.set_lights(&gpu.device, &scene.random_lights(1, 10)).expect("lights");
    r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &Default::default()).expect("render");
    gpu.check().expect("no validation error");
}

/// The fuzz target's body (`fuzz/fuzz_targets/gltf_load.rs`) on seeded mutations of real files:
/// flipped bytes, overwritten words and truncations must give an error or a scene, never a panic.
#[test]
fn seeded_mutations_never_panic() {
    let seeds = [
        std::fs::read(scenes().join("box/Box.glb")).expect("Box.glb"),
        std::fs::read(scenes().join("box/Box.gltf")).expect("Box.gltf"),
        std::fs::read(scenes().join("box_textured/BoxTextured.gltf")).expect("BoxTextured.gltf"),
        std::fs::read(scenes().join("lights_point/LightsPoint.gltf")).expect("LightsPoint.gltf"),
    ];
    // LTC_MUTATIONS runs more (a longer local fuzzing run without cargo-fuzz).
    let count = std::env::var("LTC_MUTATIONS").ok().and_then(|v| v.parse().ok()).unwrap_or(20_000);
    let seed = std::env::var("LTC_MUTATION_SEED").ok().and_then(|v| v.parse().ok()).unwrap_or(0x5eed);
    let mut rng = ltc_render::scene::SplitMix64::new(seed);
    let mut loaded = 0;
    for i in 0..count {
        let mut bytes = seeds[i % seeds.len()].clone();
        for _ in 0..1 + rng.next_u64() % 4 {
            let at = (rng.next_u64() % bytes.len() as u64) as usize;
            match rng.next_u64() % 4 {
                0 => bytes[at] ^= 1 << (rng.next_u64() % 8),
                1 => bytes[at] = b"0123456789-.e,\"{}[]"[(rng.next_u64() % 19) as usize],
                2 => {
                    let word = (rng.next_u64() as u32).to_le_bytes();
                    let end = (at + 4).min(bytes.len());
                    bytes[at..end].copy_from_slice(&word[..end - at]);
                }
                _ => bytes.truncate(at.max(1)),
            }
        }
        let base = scenes().join(["box", "box", "box_textured", "lights_point"][i % seeds.len()]);
        let result = std::panic::catch_unwind(|| load_slice(&bytes, Some(&base), "mutated").is_ok());
        match result {
            Ok(ok) => loaded += usize::from(ok),
            Err(_) => {
                let dump = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("gltf-mutation-{i}.bin"));
                let _ = std::fs::write(&dump, &bytes);
                panic!("mutation {i} panicked; input saved to {}", dump.display());
            }
        }
    }
    assert!(loaded > 0, "some mutations are still valid files");
}

/// A quad lit by `lights` (KHR_lights_punctual JSON), each at its own node (`nodes`: the light
/// nodes' JSON, without the extension, in the lights' order).
fn lit_quad(name: &str, lights: Value, nodes: Vec<Value>) -> PathBuf {
    quad_file(name, 16, |root, _| {
        root["extensionsUsed"] = json!(["KHR_lights_punctual"]);
        root["extensions"] = json!({ "KHR_lights_punctual": { "lights": lights } });
        let mut all = vec![json!({ "mesh": 0 })];
        for (i, mut n) in nodes.into_iter().enumerate() {
            n["extensions"] = json!({ "KHR_lights_punctual": { "light": i } });
            all.push(n);
        }
        root["scenes"] = json!([{ "nodes": (0..all.len()).collect::<Vec<_>>() }]);
        root["nodes"] = Value::Array(all);
    })
}

/// Renders a loaded scene at 64 × 48 in every mode and returns whether every radiance value is
/// finite, and whether any is lit.
fn render_finite(scene: &ltc_render::Scene) -> (bool, bool) {
    let gpu = ltc_render::GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let gs = ltc_render::GpuScene::new(&gpu.device, &gpu.queue, scene);
    let mut r = common::renderer(&gpu, (64, 48));
    r.set_lights(&gpu.device, &scene.lights).expect("the loaded lights are valid");
    let (mut finite, mut lit) = (true, false);
    for mode in [ltc_render::ShadingMode::Ltc, ltc_render::ShadingMode::Brdf] {
        let settings = ltc_render::FrameSettings { mode, ..Default::default() };
        r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings).expect("render");
        let px = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
        finite &= px.iter().all(|p| p.iter().all(|c| c.is_finite()));
        lit |= px.iter().any(|p| p[0] > 0.0);
    }
    gpu.check().expect("no validation error");
    (finite, lit)
}

#[test]
fn a_light_whose_colour_times_intensity_overflows_is_dropped_with_a_warning() {
    let path = lit_quad(
        "light-overflow",
        json!([
            { "type": "point", "name": "Too bright", "color": [1e38, 1e38, 1e38], "intensity": 10.0 },
            { "type": "point", "name": "Fine", "intensity": 10.0 },
        ]),
        vec![json!({ "translation": [0.0, 0.0, 1.0] }), json!({ "translation": [0.5, 0.0, 1.0] })],
    );
    let loaded = load(&path).expect("loads");
    assert_eq!(loaded.scene.lights.len(), 1, "{:?}", loaded.scene.lights);
    assert!(
        loaded.warnings.iter().any(|w| w.contains("'Too bright'")
            && w.contains("colour × intensity is inf")
            && w.contains("not drawn")),
        "{:?}",
        loaded.warnings
    );
    assert_eq!(render_finite(&loaded.scene), (true, true));
}

#[test]
fn out_of_domain_light_values_get_a_warning_each_and_their_correction() {
    let path = lit_quad(
        "light-domains",
        json!([
            { "type": "point", "name": "Zero range", "intensity": 10.0, "range": 0.0 },
            { "type": "point", "name": "Negative range", "intensity": 10.0, "range": -3.0 },
            { "type": "spot", "name": "Wide cone", "intensity": 10.0, "spot": { "outerConeAngle": 3.0 } },
            { "type": "spot", "name": "Negative cone", "intensity": 10.0, "spot": { "innerConeAngle": -0.5, "outerConeAngle": 0.5 } },
        ]),
        vec![json!({ "translation": [0.0, 0.0, 1.0] }); 4],
    );
    let loaded = load(&path).expect("loads");
    let l = &loaded.scene.lights;
    assert_eq!(l.len(), 4);
    assert_eq!((l[0].range, l[1].range), (0.0, 0.0), "drawn unbounded");
    let half_pi = std::f32::consts::FRAC_PI_2;
    assert_eq!(l[2].kind, ltc_render::LightKind::Spot { inner_cone_angle: 0.0, outer_cone_angle: half_pi });
    assert_eq!(l[3].kind, ltc_render::LightKind::Spot { inner_cone_angle: 0.0, outer_cone_angle: 0.5 });
    let says = |name: &str, what: &str| {
        loaded.warnings.iter().filter(|w| w.contains(name) && w.contains(what)).count() == 1
    };
    assert!(says("'Zero range' has range 0", "drawn unbounded"), "{:?}", loaded.warnings);
    assert!(says("'Negative range' has range -3", "drawn unbounded"), "{:?}", loaded.warnings);
    assert!(says("'Wide cone' has cone angles inner 0 and outer 3", "clamped"), "{:?}", loaded.warnings);
    assert!(says("'Negative cone' has cone angles inner -0.5", "clamped"), "{:?}", loaded.warnings);
    assert_eq!(loaded.warnings.len(), 4, "{:?}", loaded.warnings);
}

#[test]
fn a_light_node_whose_translation_overflows_drops_that_light_not_the_file() {
    // 1e39 does not fit an f32: the JSON number reads as infinity.
    let path = lit_quad(
        "light-translation-overflow",
        json!([{ "type": "point", "intensity": 10.0 }, { "type": "point", "intensity": 10.0 }]),
        vec![
            json!({ "name": "Far away", "translation": [1e39, 0.0, 1.0] }),
            json!({ "translation": [0.0, 0.0, 1.0] }),
        ],
    );
    let loaded = load(&path).expect("the rest of the scene loads");
    assert_eq!(loaded.scene.lights.len(), 1);
    assert_eq!(loaded.scene.instances.len(), 1, "the quad is drawn");
    assert!(
        loaded.warnings.iter().any(|w| w.contains("node 1 ('Far away')") && w.contains("not finite")),
        "{:?}",
        loaded.warnings
    );
    assert_eq!(render_finite(&loaded.scene), (true, true));
}

#[test]
fn out_of_domain_cameras_get_a_warning_and_still_show_the_scene() {
    let cases = [
        (json!({ "yfov": 0.8, "znear": 10.0, "zfar": 1.0 }), "has zfar 1 with znear 10"),
        (json!({ "yfov": 0.0, "znear": 0.1 }), "has yfov 0"),
        (json!({ "yfov": -1.0, "znear": 0.1, "zfar": 100.0 }), "has yfov -1"),
        (json!({ "yfov": 0.8, "znear": 0.0, "zfar": 100.0 }), "has znear 0"),
        (json!({ "yfov": 0.8, "znear": 0.1, "aspectRatio": -2.0 }), "has aspectRatio -2"),
    ];
    for (i, (perspective, says)) in cases.into_iter().enumerate() {
        let path = quad_file(&format!("camera-domain-{i}"), 16, |root, _| {
            root["cameras"] = json!([{ "type": "perspective", "name": "Cam", "perspective": perspective }]);
            root["nodes"] = json!([{ "mesh": 0 }, { "camera": 0, "translation": [0.0, 0.0, 3.0] }]);
            root["scenes"] = json!([{ "nodes": [0, 1] }]);
        });
        let loaded = load(&path).expect("loads");
        assert!(
            loaded.warnings.iter().any(|w| w.contains(&format!("camera 'Cam' {says}"))),
            "case {i}: {:?}",
            loaded.warnings
        );
        let c = loaded.scene.camera;
        c.validate().unwrap_or_else(|e| panic!("case {i}: the corrected camera {c:?} is invalid: {e}"));
        let mut scene = loaded.scene;
        scene.lights = vec![ltc_render::Light::point(glam::Vec3::new(0.0, 0.0, 1.0), glam::Vec3::ONE, 5.0)];
        assert_eq!(render_finite(&scene), (true, true), "case {i}: the quad is seen");
    }
}

#[test]
fn an_emission_beyond_the_gbuffer_is_clamped_with_a_warning() {
    let path = quad_file("emissive-overflow", 16, |root, _| {
        root["extensionsUsed"] = json!(["KHR_materials_emissive_strength"]);
        root["materials"] = json!([{ "emissiveFactor": [1.0, 1.0, 1.0],
            "extensions": { "KHR_materials_emissive_strength": { "emissiveStrength": 1e38 } } }]);
        root["meshes"][0]["primitives"][0]["material"] = json!(0);
    });
    let loaded = load(&path).expect("loads");
    assert!(
        loaded.warnings.iter().any(|w| w.contains("material 0") && w.contains("65504")),
        "{:?}",
        loaded.warnings
    );
    assert_eq!(loaded.scene.materials[0].emissive, glam::Vec3::splat(ltc_render::scene::MAX_EMISSIVE));
    assert!(render_finite(&loaded.scene).0);
}
