//! glTF documents with large node hierarchies, written as JSON text (a `data:` URI buffer, so
//! each is one string): for the hierarchy tests and the `gltf_load` bench.

/// A quad mesh (positions only) as a glTF JSON prefix: buffers, views, accessors, meshes, in a
/// `data:` URI so the file is one string.
fn quad_parts() -> String {
    let positions: [f32; 12] = [-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0];
    let indices: [u16; 6] = [0, 1, 2, 0, 2, 3];
    let mut bin: Vec<u8> = positions.iter().flat_map(|x| x.to_le_bytes()).collect();
    bin.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    format!(
        r#""buffers":[{{"byteLength":{len},"uri":"data:application/octet-stream;base64,{data}"}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":12}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[-1,-1,0],"max":[1,1,0]}},
{{"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],"#,
        len = bin.len(),
        data = base64(&bin)
    )
}

fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in bytes.chunks(3) {
        let n = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..4 {
            s.push(if k <= c.len() { A[(n >> (18 - 6 * k) & 63) as usize] as char } else { '=' });
        }
    }
    s
}

/// A chain of `depth` nodes, each the only child of the one before and each moved 1e-5 m along
/// +x; the deepest holds the quad and a point light.
pub fn chain(depth: usize) -> String {
    let mut s = String::with_capacity(depth * 56 + 1024);
    s.push_str(r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"#);
    s.push_str(&quad_parts());
    s.push_str(r#""extensionsUsed":["KHR_lights_punctual"],"extensions":{"KHR_lights_punctual":{"lights":[{"type":"point","intensity":5}]}},"nodes":["#);
    for i in 0..depth {
        if i + 1 < depth {
            s.push_str(&format!(r#"{{"translation":[1e-5,0,0],"children":[{}]}},"#, i + 1));
        } else {
            s.push_str(
                r#"{"translation":[1e-5,0,0],"mesh":0,"extensions":{"KHR_lights_punctual":{"light":0}}}"#,
            );
        }
    }
    s.push_str("]}");
    s
}

/// A root with `width - 1` children, the first of which holds the quad.
pub fn wide(width: usize) -> String {
    let mut s = String::with_capacity(width * 12 + 1024);
    s.push_str(r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"#);
    s.push_str(&quad_parts());
    s.push_str(r#""nodes":[{"children":["#);
    for i in 1..width {
        s.push_str(&i.to_string());
        s.push(if i + 1 < width { ',' } else { ']' });
    }
    s.push_str(r#"},{"mesh":0}"#);
    for _ in 2..width {
        s.push_str(",{}");
    }
    s.push_str("]}");
    s
}
