// Point lights, one batch of them per dispatch (group 2). A batch is bound as a uniform array
// (32 KiB at a dynamic offset into the light buffer): every invocation of a loop reads the same
// light, which uniform (constant-cache) loads broadcast.

const BATCH_SIZE: u32 = 1024u;

struct PointLight {
    // xyz position, w range (0: unbounded)
    position_range: vec4<f32>,
    // xyz linear colour times intensity in candela, w unused
    intensity: vec4<f32>,
}

struct Batch {
    // Index of the batch's first light in the whole list (informational; the binding starts there).
    first: u32,
    count: u32,
    _pad0: u32,
    _pad1: u32,
}

@group(2) @binding(0) var<uniform> lights: array<PointLight, BATCH_SIZE>;
@group(2) @binding(1) var<uniform> batch: Batch;
// Per pixel: [specular sum (rgb, 0), diffuse sum (rgb, 0)].
@group(2) @binding(2) var<storage, read_write> sums: array<vec4<f32>>;
