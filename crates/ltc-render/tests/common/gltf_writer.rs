//! A small glTF writer for tests: the project writes its own well-formed and malformed files.

#![allow(dead_code)]

use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// Accumulates a binary buffer with its views and accessors.
#[derive(Default)]
pub struct GltfWriter {
    pub bin: Vec<u8>,
    pub views: Vec<Value>,
    pub accessors: Vec<Value>,
}

impl GltfWriter {
    fn push_view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.views.push(json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() }));
        self.bin.extend_from_slice(bytes);
        self.views.len() - 1
    }

    /// A float accessor of `kind` ("VEC2", "VEC3", "VEC4"); POSITION gets min/max.
    pub fn floats(&mut self, data: &[f32], kind: &str) -> usize {
        let n = match kind {
            "VEC2" => 2,
            "VEC3" => 3,
            "VEC4" => 4,
            _ => 1,
        };
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.push_view(&bytes);
        let mut min = vec![f32::INFINITY; n];
        let mut max = vec![f32::NEG_INFINITY; n];
        for c in data.chunks(n) {
            for k in 0..n {
                min[k] = min[k].min(c[k]);
                max[k] = max[k].max(c[k]);
            }
        }
        self.accessors.push(json!({
            "bufferView": view, "componentType": 5126, "count": data.len() / n, "type": kind,
            "min": min, "max": max
        }));
        self.accessors.len() - 1
    }

    /// An index accessor in u8, u16 or u32 (`bits`).
    pub fn indices(&mut self, data: &[u32], bits: u32) -> usize {
        let (bytes, ty): (Vec<u8>, u32) = match bits {
            8 => (data.iter().map(|&i| i as u8).collect(), 5121),
            16 => (data.iter().flat_map(|&i| (i as u16).to_le_bytes()).collect(), 5123),
            _ => (data.iter().flat_map(|&i| i.to_le_bytes()).collect(), 5125),
        };
        let view = self.push_view(&bytes);
        self.accessors
            .push(json!({ "bufferView": view, "componentType": ty, "count": data.len(), "type": "SCALAR" }));
        self.accessors.len() - 1
    }

    /// An image stored in a buffer view, with its MIME type.
    pub fn image_view(&mut self, bytes: &[u8]) -> usize {
        self.push_view(bytes)
    }

    /// Writes `name.gltf` and `name.bin` in `dir` (the root's buffers, bufferViews and
    /// accessors are filled in here) and returns the .gltf path.
    pub fn write(&self, dir: &Path, name: &str, mut root: Value) -> PathBuf {
        std::fs::create_dir_all(dir).expect("test dir");
        let bin = format!("{name}.bin");
        std::fs::write(dir.join(&bin), &self.bin).expect("write bin");
        root["asset"] = json!({ "version": "2.0", "generator": "ltc-render tests" });
        root["buffers"] = json!([{ "uri": bin, "byteLength": self.bin.len() }]);
        root["bufferViews"] = Value::Array(self.views.clone());
        root["accessors"] = Value::Array(self.accessors.clone());
        let path = dir.join(format!("{name}.gltf"));
        std::fs::write(&path, serde_json::to_string_pretty(&root).expect("json")).expect("write gltf");
        path
    }
}

/// A PNG in memory.
pub fn png(width: u32, height: u32, rgba: &[u8]) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    image::write_buffer_with_format(
        &mut out,
        rgba,
        width,
        height,
        image::ExtendedColorType::Rgba8,
        image::ImageFormat::Png,
    )
    .expect("encode png");
    out.into_inner()
}

/// A unit quad in the xy-plane facing +z: positions, normals, uvs, indices (CCW seen from +z).
pub fn quad() -> (Vec<f32>, Vec<f32>, Vec<f32>, Vec<u32>) {
    let p = vec![-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0];
    let n = [0.0, 0.0, 1.0].repeat(4);
    let uv = vec![0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
    (p, n, uv, vec![0, 1, 2, 0, 2, 3])
}

/// A directory under the target dir for one test's files.
pub fn test_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("gltf-tests").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("test dir");
    d
}
