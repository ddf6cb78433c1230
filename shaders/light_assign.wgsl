// The light-assignment pass: three dispatches that build exact per-cluster light lists of the
// point and spot lights (the directional lights are not clustered), each cluster's list its
// point lights then its spot lights (cluster_slot).
//   1. cluster_count (one invocation per light): +1 on every cluster of the light's box;
//   2. cluster_scan (one workgroup): exclusive prefix sum of the counts -> offsets, and the
//      total, the largest count and a copy of the offsets as fill cursors;
//   3. cluster_fill (one invocation per light): each light writes its index into its clusters.
// If the total exceeds the index list's capacity, nothing past it is written and stats.overflow
// is set; the renderer reads the stats back, grows the list and renders the frame again.

struct ClusterStats {
    total: atomic<u32>,
    max_count: atomic<u32>,
    overflow: atomic<u32>,
    capacity: u32,
}

// Read as storage, as in lighting.wgsl (loop bounds from uniforms make lavapipe re-specialise
// the shader at every dispatch).
@group(0) @binding(0) var<storage, read> grid: ClusterGrid;
@group(0) @binding(1) var<storage, read> all_lights: array<Light>;
@group(0) @binding(2) var<storage, read_write> counts: array<atomic<u32>>;
@group(0) @binding(3) var<storage, read_write> offsets: array<u32>;
@group(0) @binding(4) var<storage, read_write> cursors: array<atomic<u32>>;
@group(0) @binding(5) var<storage, read_write> indices: array<u32>;
@group(0) @binding(6) var<storage, read_write> stats: ClusterStats;
@group(0) @binding(7) var<storage, read> all_cones: array<vec4<f32>>;

// Whether the light set has other lights than point lights (as OTHER_LIGHT_TYPES in
// lighting.wgsl): the pipelines for point lights only have no cone code and one list slot per
// cluster.
override OTHER_LIGHT_TYPES: bool = true;

// Visits every cluster light `i` (a point or spot light) reaches: counts it (pass 1) or writes
// it (pass 3), in the cluster's slot of its type. A spot light's clusters are those its cone can
// reach: inside the box of the cone's bounding sphere, touched by that sphere and by the cone.
fn assign_light(i: u32, fill: bool) {
    // One copy of the grid for the whole visit (read from storage once, not per froxel).
    let g = grid;
    if i >= g.dims.w {
        return;
    }
    let light = all_lights[i];
    let is_spot = OTHER_LIGHT_TYPES && i >= g.lights.x;
    var centre = light.position_range.xyz;
    var r = light.position_range.w;
    var cone: SpotCone;
    if is_spot {
        cone = spot_cone(g, light, all_cones[i]);
        if r > 0.0 {
            centre = cone.bound.xyz;
            r = cone.bound.w;
        }
    }
    let b = light_cluster_box(g, centre, r);
    if !b.valid {
        return;
    }
    let c = (g.view * vec4<f32>(centre, 1.0)).xyz;
    for (var z = b.lo.z; z <= b.hi.z; z++) {
        for (var y = b.lo.y; y <= b.hi.y; y++) {
            for (var x = b.lo.x; x <= b.hi.x; x++) {
                let f = froxel_box(g, x, y, z);
                if r > 0.0 && !sphere_touches_froxel(f, c, r) {
                    continue;
                }
                if is_spot && !cone_touches_froxel(f, cone) {
                    continue;
                }
                let slot = cluster_slot(cluster_index(g, x, y, z), is_spot, OTHER_LIGHT_TYPES);
                if !fill {
                    atomicAdd(&counts[slot], 1u);
                    continue;
                }
                let at = atomicAdd(&cursors[slot], 1u);
                if at < stats.capacity {
                    indices[at] = i;
                } else {
                    atomicStore(&stats.overflow, 1u);
                }
            }
        }
    }
}

@compute @workgroup_size(64, 1, 1)
fn cluster_count(@builtin(global_invocation_id) gid: vec3<u32>) {
    assign_light(gid.x, false);
}

const SCAN_THREADS: u32 = 256u;
var<workgroup> partial: array<u32, SCAN_THREADS>;

@compute @workgroup_size(256, 1, 1)
fn cluster_scan(@builtin(local_invocation_id) lid: vec3<u32>) {
    // Whole clusters per thread (both slots), so `largest` is a cluster's total.
    let clusters = grid_cluster_count(grid);
    let per = (clusters + SCAN_THREADS - 1u) / SCAN_THREADS;
    let slots = select(1u, 2u, OTHER_LIGHT_TYPES);
    let start = slots * lid.x * per;
    let end = min(start + slots * per, slots * clusters);
    var sum = 0u;
    var largest = 0u;
    for (var i = start; i < end; i += slots) {
        let c = atomicLoad(&counts[i]) + select(0u, atomicLoad(&counts[i + 1u]), OTHER_LIGHT_TYPES);
        sum += c;
        largest = max(largest, c);
    }
    partial[lid.x] = sum;
    workgroupBarrier();
    // Hillis-Steele inclusive scan of the per-thread sums.
    for (var step = 1u; step < SCAN_THREADS; step = step * 2u) {
        var v = 0u;
        if lid.x >= step {
            v = partial[lid.x - step];
        }
        workgroupBarrier();
        partial[lid.x] += v;
        workgroupBarrier();
    }
    var running = partial[lid.x] - sum;
    for (var i = start; i < end; i++) {
        offsets[i] = running;
        atomicStore(&cursors[i], running);
        running += atomicLoad(&counts[i]);
    }
    atomicMax(&stats.max_count, largest);
    if lid.x == SCAN_THREADS - 1u {
        atomicStore(&stats.total, partial[lid.x]);
    }
}

@compute @workgroup_size(64, 1, 1)
fn cluster_fill(@builtin(global_invocation_id) gid: vec3<u32>) {
    assign_light(gid.x, true);
}
