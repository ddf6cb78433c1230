//! glTF scenes rendered in both modes and compared with committed reference images by FLIP
//! (NVIDIA's perceptual image-difference metric, via `nv-flip`): mean FLIP ≤ 0.01 per image.
//! A failure writes `-actual`, `-reference` and `-difference` (FLIP heat map) PNGs under
//! `target/test-output/`. `LTC_BLESS=1` rewrites the references (review them before committing).
//!
//! The scenes are the third-party files in `tests/scenes/` (see its README for licenses) and
//! one written here that exercises the material features those files lack.

mod common;

use common::gltf_writer::{png, quad, test_dir, GltfWriter};
use glam::Vec3;
use ltc_render::{gltf, FrameSettings, GpuContext, GpuScene, Output, Renderer, Scene, ShadingMode};
use serde_json::json;
use std::path::{Path, PathBuf};

const SIZE: (u32, u32) = (128, 128);
const MAX_MEAN_FLIP: f32 = 0.01;

fn manifest() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn gpu() -> GpuContext {
    GpuContext::new().unwrap_or_else(|e| panic!("{e}"))
}

/// Renders the scene's display image (RGBA8) with its own lights and `random` seeded lights.
fn render(gpu: &GpuContext, scene: &Scene, random: usize, exposure: f32, mode: ShadingMode) -> Vec<u8> {
    let gs = GpuScene::new(&gpu.device, &gpu.queue, scene);
    let mut r =
        Renderer::new(&gpu.device, &gpu.queue, SIZE, wgpu::TextureFormat::Rgba8UnormSrgb).expect("renderer");
    let mut lights = scene.lights.clone();
    lights.extend(scene.random_lights(1, random));
    r.set_lights(&gpu.device, &lights).expect("lights");
    let settings =
        FrameSettings { mode, output: Output { exposure, ..Default::default() }, ..Default::default() };
    r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings).expect("render");
    let px = r.read(&gpu.device, &gpu.queue, ltc_render::frame::DisplayTarget).expect("display");
    gpu.check().expect("no validation error");
    px
}

fn rgb(rgba: &[u8]) -> Vec<u8> {
    rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect()
}

/// Compares with `tests/reference/NAME.png` by mean FLIP.
fn check_reference(name: &str, rgba: &[u8]) {
    let reference = manifest().join("tests/reference").join(format!("{name}.png"));
    if std::env::var_os("LTC_BLESS").is_some() {
        std::fs::create_dir_all(reference.parent().expect("dir")).expect("mkdir");
        ltc_render::output::write_png(&reference, SIZE.0, SIZE.1, rgba).expect("bless");
        return;
    }
    let expected = image::open(&reference)
        .unwrap_or_else(|e| panic!("{}: {e} (LTC_BLESS=1 writes it)", reference.display()))
        .to_rgb8();
    assert_eq!(expected.dimensions(), SIZE, "{name}: reference size");
    let ref_img = nv_flip::FlipImageRgb8::with_data(SIZE.0, SIZE.1, expected.as_raw());
    let test_img = nv_flip::FlipImageRgb8::with_data(SIZE.0, SIZE.1, &rgb(rgba));
    let flip = nv_flip::flip(ref_img, test_img, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mean = nv_flip::FlipPool::from_image(&flip).mean();
    if mean > MAX_MEAN_FLIP {
        let out = manifest().join("../../target/test-output");
        let _ = std::fs::create_dir_all(&out);
        let heat = flip.apply_color_lut(&nv_flip::magma_lut()).to_vec();
        let heat: Vec<u8> = heat.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect();
        let _ = ltc_render::output::write_png(&out.join(format!("{name}-actual.png")), SIZE.0, SIZE.1, rgba);
        let _ =
            ltc_render::output::write_png(&out.join(format!("{name}-difference.png")), SIZE.0, SIZE.1, &heat);
        let _ = std::fs::copy(&reference, out.join(format!("{name}-reference.png")));
        panic!("{name}: mean FLIP {mean:.4} > {MAX_MEAN_FLIP}; wrote {name}-actual/-difference/-reference.png in {}", out.display());
    }
}

fn check_scene(gpu: &GpuContext, name: &str, scene: &Scene, random: usize, exposure: f32) {
    for (mode, tag) in [(ShadingMode::Ltc, "ltc"), (ShadingMode::Brdf, "brdf")] {
        let img = render(gpu, scene, random, exposure, mode);
        assert!(img.chunks_exact(4).any(|p| p[0] > 8 || p[1] > 8 || p[2] > 8), "{name} {tag}: black image");
        check_reference(&format!("{name}-{tag}"), &img);
    }
}

fn load(rel: &str) -> Scene {
    let l = gltf::load(manifest().join("tests/scenes").join(rel)).unwrap_or_else(|e| panic!("{e}"));
    assert!(l.warnings.is_empty(), "{rel}: {:?}", l.warnings);
    l.scene
}

#[test]
fn box_glb_and_gltf_load_alike_and_match_the_reference() {
    let glb = load("box/Box.glb");
    let gltf = load("box/Box.gltf");
    assert_eq!(glb, gltf, "the two containers hold the same scene");
    assert_eq!(glb.meshes[0].indices.len(), 36);
    check_scene(&gpu(), "box", &glb, 60, 1.0);
}

#[test]
fn box_textured_matches_the_reference() {
    let s = load("box_textured/BoxTextured.gltf");
    assert_eq!(s.textures.len(), 1);
    assert_eq!((s.textures[0].width, s.textures[0].height), (211, 211));
    check_scene(&gpu(), "box_textured", &s, 60, 1.0);
}

#[test]
fn lights_point_brings_its_three_lights() {
    let s = load("lights_point/LightsPoint.gltf");
    assert_eq!(s.lights.len(), 3);
    assert!(s.lights.iter().all(|l| l.intensity == 450.0 && l.range == 10.0));
    let red = s.lights.iter().find(|l| l.color.x > 0.0).expect("red light");
    assert!((red.position - Vec3::new(2.0, 1.0, 0.0)).length() < 1e-5);
    check_scene(&gpu(), "lights_point", &s, 0, 0.01);
}

#[test]
fn metal_rough_spheres_match_the_reference() {
    let s = load("metal_rough_spheres_no_textures/MetalRoughSpheresNoTextures.glb");
    let tris: usize = s.instances.iter().map(|i| s.meshes[i.mesh].indices.len() / 3).sum();
    assert!(tris > 1_000_000, "{tris} triangles");
    let b = s.bounds().expect("bounds");
    assert!(b.radius() < 0.01, "a scene about 7 mm across: radius {}", b.radius());
    check_scene(&gpu(), "metal_rough_spheres", &s, 100, 1.0);
}

/// A scene written here with what the third-party files lack: a normal map without tangents
/// (MikkTSpace), metallic-roughness, occlusion and emissive textures with emissive strength,
/// MASK and BLEND, a mirrored single-sided node, a u8-indexed triangle strip without normals,
/// nearest/clamp samplers, a point light and a camera.
fn feature_scene(dir: &Path) -> PathBuf {
    let mut w = GltfWriter::default();
    let (p, n, uv, i) = quad();
    let (pos, nor, tex, idx) =
        (w.floats(&p, "VEC3"), w.floats(&n, "VEC3"), w.floats(&uv, "VEC2"), w.indices(&i, 16));
    let strip = w.indices(&[0, 1, 3, 2], 8);
    let pattern = |f: &dyn Fn(u32, u32) -> [u8; 4]| -> Vec<u8> {
        (0..16 * 16).flat_map(|k| f(k % 16, k / 16)).collect()
    };
    let images = [
        // checker with holes (MASK)
        pattern(&|x, y| if (x / 4 + y / 4) % 2 == 0 { [230, 200, 60, 255] } else { [40, 90, 220, 0] }),
        // normal map: ridges along x
        pattern(&|x, _| {
            let s = ((x as f32 / 16.0) * std::f32::consts::TAU * 2.0).sin() * 0.6;
            let (nx, nz) = (s, (1.0 - s * s).sqrt());
            [((nx * 0.5 + 0.5) * 255.0) as u8, 128, ((nz * 0.5 + 0.5) * 255.0) as u8, 255]
        }),
        // metallic-roughness: G roughness ramp along x, B metallic in the upper half
        pattern(&|x, y| [0, (x * 16) as u8, if y < 8 { 255 } else { 0 }, 255]),
        // occlusion: darker towards the bottom
        pattern(&|_, y| [(255 - y * 12) as u8, 0, 0, 255]),
        // emissive: dots
        pattern(&|x, y| if x % 8 == 3 && y % 8 == 3 { [255, 120, 40, 255] } else { [0, 0, 0, 255] }),
    ];
    let views: Vec<usize> = images.iter().map(|img| w.image_view(&png(16, 16, img))).collect();
    let prim = |material: u32| json!({ "attributes": { "POSITION": pos, "NORMAL": nor, "TEXCOORD_0": tex }, "indices": idx, "material": material });
    let at = |x: f32, y: f32| [x, y, 0.0];
    let node = |mesh: u32, t: [f32; 3], s: [f32; 3]| json!({ "mesh": mesh, "translation": t, "scale": s });
    let root = json!({
        "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_emissive_strength"],
        "extensions": { "KHR_lights_punctual": { "lights": [{ "type": "point", "intensity": 3.0, "color": [1.0, 0.95, 0.9] }] } },
        "scene": 0,
        "scenes": [{ "nodes": [0, 1, 2, 3, 4, 5, 6, 7, 8] }],
        "nodes": [
            node(0, at(-1.1, 0.55), [0.5; 3]),
            node(1, at(0.0, 0.55), [0.5; 3]),
            node(2, at(1.1, 0.55), [0.5; 3]),
            node(3, at(-1.1, -0.55), [-0.5, 0.5, 0.5]),
            node(4, at(0.0, -0.55), [0.5; 3]),
            node(5, at(1.1, -0.55), [0.5; 3]),
            node(3, [0.0, 0.0, -0.3], [2.0, 1.5, 1.0]),
            { "translation": [0.3, 0.4, 1.2], "extensions": { "KHR_lights_punctual": { "light": 0 } } },
            { "translation": [0.0, 0.0, 3.4], "camera": 0 },
        ],
        "cameras": [{ "type": "perspective", "perspective": { "yfov": 0.75, "znear": 0.5, "zfar": 10.0, "aspectRatio": 1.0 } }],
        "meshes": [
            { "primitives": [prim(0)] },
            { "primitives": [prim(1)] },
            { "primitives": [prim(2)] },
            { "primitives": [prim(3)] },
            { "primitives": [{ "attributes": { "POSITION": pos }, "indices": strip, "mode": 5, "material": 3 }] },
            { "primitives": [prim(4)] },
        ],
        "materials": [
            { "pbrMetallicRoughness": { "baseColorFactor": [0.9, 0.9, 0.9, 1.0], "metallicFactor": 1.0, "roughnessFactor": 1.0,
                "metallicRoughnessTexture": { "index": 2 } },
              "normalTexture": { "index": 1, "scale": 1.0 }, "occlusionTexture": { "index": 3, "strength": 1.0 } },
            { "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 }, "metallicFactor": 0.0, "roughnessFactor": 0.5 },
              "alphaMode": "MASK", "alphaCutoff": 0.5, "doubleSided": true },
            { "pbrMetallicRoughness": { "baseColorFactor": [0.2, 0.8, 0.3, 0.5], "metallicFactor": 0.0, "roughnessFactor": 0.3 },
              "alphaMode": "BLEND" },
            { "pbrMetallicRoughness": { "baseColorFactor": [0.7, 0.7, 0.75, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.6 } },
            { "pbrMetallicRoughness": { "baseColorFactor": [0.1, 0.1, 0.1, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.8 },
              "emissiveFactor": [1.0, 1.0, 1.0], "emissiveTexture": { "index": 4 },
              "extensions": { "KHR_materials_emissive_strength": { "emissiveStrength": 4.0 } } },
        ],
        "textures": [
            { "source": 0, "sampler": 0 }, { "source": 1 }, { "source": 2 }, { "source": 3 }, { "source": 4, "sampler": 1 },
        ],
        "samplers": [
            { "magFilter": 9728, "minFilter": 9984, "wrapS": 33071, "wrapT": 33648 },
            { "magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071 },
        ],
        "images": views.iter().map(|&v| json!({ "bufferView": v, "mimeType": "image/png" })).collect::<Vec<_>>(),
    });
    w.write(dir, "features", root)
}

#[test]
fn the_feature_scene_loads_every_feature_and_matches_the_reference() {
    use ltc_render::scene::{ColorSpace, Filter, Wrap};
    let path = feature_scene(&test_dir("features"));
    let loaded = gltf::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let s = loaded.scene;
    // The camera node's camera, not a framed one.
    assert_eq!(s.camera.position, Vec3::new(0.0, 0.0, 3.4));
    assert!((s.camera.fov_y - 0.75).abs() < 1e-6 && s.camera.near == 0.5 && s.camera.far == 10.0);
    assert_eq!(s.lights.len(), 1);
    // Textures: colour spaces by slot, samplers as written.
    let m = &s.materials;
    let tex = |i: Option<usize>| &s.textures[i.expect("texture")];
    assert_eq!(tex(m[1].base_color_texture).color_space, ColorSpace::Srgb);
    assert_eq!(tex(m[0].normal_texture).color_space, ColorSpace::Linear);
    let checker = tex(m[1].base_color_texture).sampler;
    assert_eq!(
        (checker.mag, checker.wrap_u, checker.wrap_v),
        (Filter::Nearest, Wrap::ClampToEdge, Wrap::MirroredRepeat)
    );
    assert_eq!(checker.mipmap, Some(Filter::Nearest));
    assert_eq!(tex(m[4].emissive_texture).sampler.mipmap, None);
    assert_eq!(m[4].emissive, Vec3::splat(4.0), "emissive factor × KHR_materials_emissive_strength");
    assert_eq!(m[1].alpha_mode, ltc_render::AlphaMode::Mask { cutoff: 0.5 });
    assert_eq!(m[2].alpha_mode, ltc_render::AlphaMode::Blend);
    // MikkTSpace tangents on the normal-mapped quad; flat normals on the strip.
    let normal_mapped = &s.meshes[s.instances[0].mesh];
    assert!(normal_mapped
        .vertices
        .iter()
        .all(|v| (Vec3::from_slice(&v.tangent[..3]).length() - 1.0).abs() < 1e-4));
    let strip = &s.meshes[s.instances[4].mesh];
    assert_eq!(strip.indices.len(), 6);
    assert!(strip.vertices.iter().all(|v| v.normal == [0.0, 0.0, 1.0]));
    // The mirrored node keeps its winding: single-sided, it is drawn, facing the camera and lit.
    assert!(s.instances[3].transform.determinant() < 0.0);
    let gpu = gpu();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &s);
    let mut r =
        Renderer::new(&gpu.device, &gpu.queue, SIZE, wgpu::TextureFormat::Rgba8UnormSrgb).expect("renderer");
    r.render(&gpu.device, &gpu.queue, &gs, &s.camera, &FrameSettings::default()).expect("render");
    let g = r.read(&gpu.device, &gpu.queue, ltc_render::frame::GBufferTargets).expect("gbuffer");
    let pixel = |p: Vec3| {
        let c = s.camera.view_proj(1.0).project_point3(p);
        let (x, y) =
            (((c.x * 0.5 + 0.5) * SIZE.0 as f32) as usize, ((0.5 - c.y * 0.5) * SIZE.1 as f32) as usize);
        y * SIZE.0 as usize + x
    };
    let centre = Vec3::new(-1.1, -0.55, 0.0);
    let i = pixel(centre);
    let expected = (centre - s.camera.position).length();
    assert!(
        (g.distance[i] - expected).abs() < 0.02,
        "the quad, not the wall behind: {} vs {expected}",
        g.distance[i]
    );
    assert!(g.normal_roughness[i][2] > 0.99, "facing the camera: {:?}", g.normal_roughness[i]);
    // The mask cuts holes: inside the checker quad about half the pixels see the wall behind.
    let (lo, hi) = (pixel(Vec3::new(-0.4, 0.95, 0.0)), pixel(Vec3::new(0.4, 0.15, 0.0)));
    let (w, quad_distance) = (SIZE.0 as usize, (Vec3::new(0.0, 0.55, 0.0) - s.camera.position).length());
    let inside: Vec<f32> = (lo / w..=hi / w)
        .flat_map(|y| (lo % w..=hi % w).map(move |x| y * w + x))
        .map(|k| g.distance[k])
        .collect();
    let on_quad = inside.iter().filter(|&&d| d < quad_distance + 0.1).count() as f32 / inside.len() as f32;
    assert!((0.35..0.65).contains(&on_quad), "the checker keeps about half its pixels: {on_quad}");
    check_scene(&gpu, "features", &s, 40, 1.0);
}
