// The clustered accumulation pass: per pixel, loop over the lights of the pixel's cluster only,
// with the same per-light terms as the brute-force loop. Composed after frame.wgsl, brdf.wgsl,
// ltc.wgsl, lights.wgsl, shading.wgsl and clusters.wgsl. The pixel's cluster light count goes
// to the diffuse sum's w, for the light-count debug view.

@group(2) @binding(0) var<uniform> grid: ClusterGrid;
@group(2) @binding(1) var<storage, read> all_lights: array<Light>;
@group(2) @binding(2) var<storage, read> counts: array<u32>;
@group(2) @binding(3) var<storage, read> offsets: array<u32>;
@group(2) @binding(4) var<storage, read> indices: array<u32>;
@group(2) @binding(5) var<storage, read_write> sums: array<vec4<f32>>;

struct ClusterRange {
    first: u32,
    end: u32,
}

fn surface_cluster(p: vec2<u32>, s: Surface) -> ClusterRange {
    let depth = dot(s.position - frame.camera_pos.xyz, frame.forward.xyz);
    let c = pixel_cluster(grid, p, depth);
    let first = offsets[c];
    return ClusterRange(first, min(first + counts[c], grid.limits.x));
}

fn store_clustered(p: vec2<u32>, acc: Sums, lights_tested: u32) {
    let o = pixel_index(p);
    sums[o] = vec4<f32>(acc.spec, 0.0);
    sums[o + 1u] = vec4<f32>(acc.diff, f32(lights_tested));
}

@compute @workgroup_size(8, 8, 1)
fn clustered_ltc(@builtin(global_invocation_id) gid: vec3<u32>) {
    let p = gid.xy;
    let s = pixel_surface(p);
    if !s.covered {
        return;
    }
    let r = surface_cluster(p, s);
    let px = ltc_pixel(s);
    var acc = Sums(vec3<f32>(0.0), vec3<f32>(0.0));
    for (var i = r.first; i < r.end; i++) {
        ltc_add_light(px, all_lights[indices[i]], &acc);
    }
    store_clustered(p, acc, r.end - r.first);
}

@compute @workgroup_size(8, 8, 1)
fn clustered_brdf(@builtin(global_invocation_id) gid: vec3<u32>) {
    let p = gid.xy;
    let s = pixel_surface(p);
    if !s.covered {
        return;
    }
    let r = surface_cluster(p, s);
    let px = brdf_pixel(s);
    var acc = Sums(vec3<f32>(0.0), vec3<f32>(0.0));
    for (var i = r.first; i < r.end; i++) {
        brdf_add_light(px, all_lights[indices[i]], &acc);
    }
    store_clustered(p, acc, r.end - r.first);
}

@compute @workgroup_size(8, 8, 1)
fn clustered_floor(@builtin(global_invocation_id) gid: vec3<u32>) {
    let p = gid.xy;
    let s = pixel_surface(p);
    if !s.covered {
        return;
    }
    let r = surface_cluster(p, s);
    var acc = Sums(vec3<f32>(0.0), vec3<f32>(0.0));
    for (var i = r.first; i < r.end; i++) {
        floor_add_light(s.position, s.normal, all_lights[indices[i]], &acc);
    }
    store_clustered(p, acc, r.end - r.first);
}
