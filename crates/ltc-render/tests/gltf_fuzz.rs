//! A structural fuzzer beside the byte mutations of `gltf_bad_input.rs`: seeded random glTF
//! documents built as JSON — random hierarchies of random depth and width with cycles, shared
//! and self children; extreme numbers (and numbers that overflow f32, or the products that
//! overflow after the node transform or colour × intensity) for lights, cameras, materials and
//! texture transforms; accessors at their limits — each packed as a GLB. Every one must load
//! with a clean one-line error, or load and render with finite, non-negative pixels and no GPU
//! validation error; never a panic, an abort or a hang.
//!
//! `LTC_STRUCTURAL_FUZZ=N` runs N documents (default 2000), `LTC_STRUCTURAL_FUZZ_SEED` another
//! seed; a failing document is written to the target dir as `gltf-structural-N.glb`.

mod common;

use common::gltf_writer::{png, GltfWriter};
use ltc_render::scene::SplitMix64;
use ltc_render::{FrameSettings, GpuContext, GpuScene, LightLoop, LightRange, ShadingMode};
use serde_json::{json, Value};
use std::path::Path;

struct Gen(SplitMix64);

impl Gen {
    fn below(&mut self, n: usize) -> usize {
        (self.0.next_u64() % n.max(1) as u64) as usize
    }

    fn chance(&mut self, p: f32) -> bool {
        self.0.next_f32() < p
    }

    /// A number: usually ordinary, often one of the hostile values (1e39 and -1e39 overflow
    /// f32 when read).
    fn number(&mut self, ordinary: (f64, f64)) -> f64 {
        const HOSTILE: [f64; 14] =
            [0.0, -0.0, 1.0, -1.0, 1e-45, 1e-30, 1e-6, 1e6, 1e12, 1e20, 1e30, 3.4e38, 1e39, -1e39];
        if self.chance(0.3) {
            HOSTILE[self.below(HOSTILE.len())]
        } else {
            ordinary.0 + (ordinary.1 - ordinary.0) * f64::from(self.0.next_f32())
        }
    }

    fn numbers(&mut self, n: usize, ordinary: (f64, f64)) -> Value {
        Value::Array((0..n).map(|_| json!(self.number(ordinary))).collect())
    }

    /// Sets `key` of `object` to `value` most of the time (glTF's default otherwise).
    fn maybe(&mut self, object: &mut Value, key: &str, value: impl FnOnce(&mut Gen) -> Value) {
        if self.chance(0.7) {
            object[key] = value(self);
        }
    }
}

/// A random document and its binary chunk.
fn document(g: &mut Gen) -> (Value, Vec<u8>) {
    let mut w = GltfWriter::default();
    let mut meshes = vec![];
    for _ in 0..1 + g.below(3) {
        // A quad at a random scale (up to what overflows f32 after the node transform).
        let s = [1.0, 1.0, 1.0, 1e-30, 1e12, 1e20, 3e38][g.below(7)] as f32;
        let p: Vec<f32> =
            [-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0].iter().map(|x| x * s).collect();
        let pos = w.floats(&p, "VEC3");
        let nor = w.floats(&[0.0, 0.0, 1.0].repeat(4), "VEC3");
        let uv = w.floats(&[0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0], "VEC2");
        let indices: Vec<u32> = match g.below(12) {
            0 => vec![],                    // no triangle
            1 => vec![0, 1, 2, 0, 2, 3, 3], // a stray index
            2 => vec![0, 0, 0],             // degenerate
            _ => vec![0, 1, 2, 0, 2, 3],
        };
        let idx = w.indices(&indices, [8, 16, 32][g.below(3)]);
        let mut attributes = json!({ "POSITION": pos });
        g.maybe(&mut attributes, "NORMAL", |_| json!(nor));
        g.maybe(&mut attributes, "TEXCOORD_0", |_| json!(uv));
        let mut prim = json!({ "attributes": attributes, "indices": idx });
        g.maybe(&mut prim, "material", |g| json!(g.below(3)));
        meshes.push(json!({ "primitives": [prim] }));
    }
    // Accessors at their limits: a count of 0, a count past the view, an offset at its end.
    for a in w.accessors.iter_mut() {
        if g.chance(0.02) {
            a["count"] = json!([0, 1, 1 << 30][g.below(3)]);
        }
        if g.chance(0.01) {
            a["byteOffset"] = json!([4, 48, 1 << 20][g.below(3)]);
        }
    }
    let image = w.image_view(&png(2, 2, &[200; 16]));
    let n_nodes = 1 + g.below(40);
    let mut nodes = vec![];
    for i in 0..n_nodes {
        let mut node = json!({});
        if g.chance(0.5) {
            let past_the_end = usize::from(g.chance(0.005));
            node["mesh"] = json!(g.below(meshes.len() + past_the_end));
        }
        if g.chance(0.8) {
            g.maybe(&mut node, "translation", |g| g.numbers(3, (-2.0, 2.0)));
            g.maybe(&mut node, "scale", |g| g.numbers(3, (0.5, 2.0)));
            if g.chance(0.5) {
                node["rotation"] = g.numbers(4, (-1.0, 1.0));
            }
        } else {
            node["matrix"] = g.numbers(16, (-1.0, 1.0));
        }
        let mut children = vec![];
        for _ in 0..g.below(4) {
            // Mostly a tree (later nodes), sometimes any node: shared children, cycles, itself.
            let c = if g.chance(0.97) && i + 1 < n_nodes {
                i + 1 + g.below(n_nodes - i - 1)
            } else {
                g.below(n_nodes)
            };
            children.push(c);
        }
        if !children.is_empty() {
            node["children"] = json!(children);
        }
        if g.chance(0.3) {
            node["extensions"] = json!({ "KHR_lights_punctual": { "light": g.below(4) } });
        }
        if g.chance(0.1) {
            node["camera"] = json!(g.below(2));
        }
        nodes.push(node);
    }
    let mut lights = vec![];
    for _ in 0..4 {
        let kind = ["point", "spot", "directional"][g.below(3)];
        let mut l = json!({ "type": kind });
        g.maybe(&mut l, "color", |g| g.numbers(3, (0.0, 1.0)));
        g.maybe(&mut l, "intensity", |g| json!(g.number((0.0, 50.0))));
        if g.chance(0.5) {
            l["range"] = json!(g.number((0.1, 10.0)));
        }
        if kind == "spot" {
            let mut spot = json!({});
            g.maybe(&mut spot, "innerConeAngle", |g| json!(g.number((0.0, 0.5))));
            g.maybe(&mut spot, "outerConeAngle", |g| json!(g.number((0.5, 1.5))));
            l["spot"] = spot;
        }
        lights.push(l);
    }
    let mut cameras = vec![];
    for _ in 0..2 {
        if g.chance(0.7) {
            let mut p = json!({ "yfov": g.number((0.3, 1.5)), "znear": g.number((0.01, 1.0)) });
            g.maybe(&mut p, "zfar", |g| json!(g.number((10.0, 100.0))));
            g.maybe(&mut p, "aspectRatio", |g| json!(g.number((0.5, 2.0))));
            cameras.push(json!({ "type": "perspective", "perspective": p }));
        } else {
            let o = json!({ "xmag": g.number((0.5, 5.0)), "ymag": g.number((0.5, 5.0)),
                            "znear": g.number((0.0, 1.0)), "zfar": g.number((10.0, 100.0)) });
            cameras.push(json!({ "type": "orthographic", "orthographic": o }));
        }
    }
    let mut materials = vec![];
    for _ in 0..3 {
        let transform = |g: &mut Gen| {
            let mut t = json!({});
            g.maybe(&mut t, "offset", |g| g.numbers(2, (-1.0, 1.0)));
            g.maybe(&mut t, "rotation", |g| json!(g.number((-3.0, 3.0))));
            g.maybe(&mut t, "scale", |g| g.numbers(2, (0.5, 2.0)));
            g.maybe(&mut t, "texCoord", |g| json!(g.below(3)));
            t
        };
        let mut pbr = json!({});
        g.maybe(&mut pbr, "baseColorFactor", |g| g.numbers(4, (0.0, 1.0)));
        g.maybe(&mut pbr, "metallicFactor", |g| json!(g.number((0.0, 1.0))));
        g.maybe(&mut pbr, "roughnessFactor", |g| json!(g.number((0.0, 1.0))));
        if g.chance(0.5) {
            pbr["baseColorTexture"] = json!({ "index": 0, "texCoord": g.below(3),
                "extensions": { "KHR_texture_transform": transform(g) } });
        }
        let mut m = json!({ "pbrMetallicRoughness": pbr });
        g.maybe(&mut m, "emissiveFactor", |g| g.numbers(3, (0.0, 1.0)));
        if g.chance(0.4) {
            m["extensions"] =
                json!({ "KHR_materials_emissive_strength": { "emissiveStrength": g.number((0.0, 10.0)) } });
        }
        if g.chance(0.3) {
            m["normalTexture"] = json!({ "index": 0, "scale": g.number((0.0, 2.0)) });
        }
        if g.chance(0.2) {
            m["alphaMode"] = json!(["MASK", "BLEND", "OPAQUE"][g.below(3)]);
            m["alphaCutoff"] = json!(g.number((0.0, 1.0)));
        }
        materials.push(m);
    }
    let roots: Vec<usize> = (0..n_nodes).filter(|_| g.chance(0.3)).chain([0]).collect();
    let mut root = json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "nodes": roots }],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "cameras": cameras,
        "images": [{ "bufferView": image, "mimeType": "image/png" }],
        "textures": [{ "source": 0 }],
        "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_texture_transform"],
        "extensions": { "KHR_lights_punctual": { "lights": lights } },
    });
    root["buffers"] = json!([{ "byteLength": w.bin.len() }]);
    root["bufferViews"] = Value::Array(w.views.clone());
    root["accessors"] = Value::Array(w.accessors.clone());
    (root, w.bin)
}

/// A GLB container of a JSON document and its binary chunk.
fn glb(json: &Value, bin: &[u8]) -> Vec<u8> {
    let mut text = json.to_string().into_bytes();
    while !text.len().is_multiple_of(4) {
        text.push(b' ');
    }
    let mut bin = bin.to_vec();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + text.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

#[test]
fn random_documents_load_and_render_finite_pixels_or_give_one_clean_error() {
    let count = std::env::var("LTC_STRUCTURAL_FUZZ").ok().and_then(|v| v.parse().ok()).unwrap_or(2000);
    let seed =
        std::env::var("LTC_STRUCTURAL_FUZZ_SEED").ok().and_then(|v| v.parse().ok()).unwrap_or(0x5eed_2020);
    let gpu = GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let mut r = common::renderer(&gpu, (16, 16));
    let mut g = Gen(SplitMix64::new(seed));
    let (mut rendered, mut refused) = (0, 0);
    for i in 0..count {
        let (json, bin) = document(&mut g);
        let bytes = glb(&json, &bin);
        let keep = |why: &str| -> ! {
            let dump = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("gltf-structural-{i}.glb"));
            let _ = std::fs::write(&dump, &bytes);
            panic!("document {i}: {why}; saved to {}", dump.display());
        };
        let loaded =
            match std::panic::catch_unwind(|| ltc_render::gltf::load_slice(&bytes, None, "random.glb")) {
                Err(_) => keep("the loader panicked"),
                Ok(Err(e)) => {
                    let message = e.to_string();
                    if !message.starts_with("random.glb: ") || message.contains('\n') {
                        keep(&format!("the error is not one line naming the file: {message:?}"));
                    }
                    if std::env::var_os("LTC_FUZZ_VERBOSE").is_some() {
                        eprintln!("refused: {message}");
                    }
                    refused += 1;
                    continue;
                }
                Ok(Ok(loaded)) => loaded,
            };
        let scene = loaded.scene;
        let light_loop = [LightLoop::BruteForce, LightLoop::Clustered][i % 2];
        let mode = [ShadingMode::Ltc, ShadingMode::Brdf, ShadingMode::Floor][(i / 2) % 3];
        let lights: Vec<_> = scene
            .lights
            .iter()
            .copied()
            .chain(scene.random_lights(i as u64, 3))
            .map(|l| LightRange::Own.apply(l, light_loop))
            .collect();
        if let Err(e) = r.set_lights(&gpu.device, &lights) {
            keep(&format!("the loaded scene's lights are refused: {e}"));
        }
        let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
        let settings = FrameSettings { mode, light_loop, ..Default::default() };
        if let Err(e) = r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &settings) {
            keep(&format!("the loaded scene does not render: {e}"));
        }
        let image = r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance");
        if let Some((k, p)) =
            image.iter().enumerate().find(|(_, p)| p[..3].iter().any(|c| !c.is_finite() || *c < 0.0))
        {
            keep(&format!("{mode:?} {light_loop:?}: pixel {k} is {p:?}"));
        }
        if let Err(e) = gpu.check() {
            keep(&format!("GPU validation error: {e}"));
        }
        rendered += 1;
    }
    eprintln!("{count} documents: {rendered} rendered, {refused} refused");
    assert!(rendered > count / 2 && refused > count / 20, "{rendered} rendered, {refused} refused");
}
