// Point lights in a storage buffer, and the batch of them one dispatch adds (group 2).

struct PointLight {
    // xyz position, w range (0: unbounded)
    position_range: vec4<f32>,
    // xyz linear colour times intensity in candela, w unused
    intensity: vec4<f32>,
}

struct Batch {
    first: u32,
    count: u32,
    _pad0: u32,
    _pad1: u32,
}

@group(2) @binding(0) var<storage, read> lights: array<PointLight>;
@group(2) @binding(1) var<uniform> batch: Batch;
// Per pixel: [specular sum (rgb, 0), diffuse sum (rgb, 0)].
@group(2) @binding(2) var<storage, read_write> sums: array<vec4<f32>>;
