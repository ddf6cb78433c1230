// Bindings of the brute-force loop (group 2): one batch of lights per dispatch, bound as a
// uniform array (32 KiB at a dynamic offset into the light buffer). Every invocation of the loop
// reads the same light, which uniform (constant-cache) loads broadcast.

const BATCH_SIZE: u32 = 1024u;

struct Batch {
    // Index of the batch's first light in the whole list (the binding starts there).
    first: u32,
    count: u32,
    _pad0: u32,
    _pad1: u32,
}

@group(2) @binding(0) var<uniform> lights: array<Light, BATCH_SIZE>;
@group(2) @binding(1) var<uniform> batch: Batch;
// Per pixel: [specular sum (rgb, 0), diffuse sum (rgb, lights in the pixel's cluster or 0)].
@group(2) @binding(2) var<storage, read_write> sums: array<vec4<f32>>;
