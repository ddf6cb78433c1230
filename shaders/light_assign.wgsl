// The light-assignment pass: three dispatches that build exact per-cluster light lists of the
// lights of the clustered types (lights/types.wgsl; directional lights are not clustered) but the
// frame's wide lights, each cluster's list its lights of each type in type order (cluster_slot).
//   1. cluster_count (one invocation per light): +1 on every cluster of the light's box;
//   2. cluster_scan (one workgroup): exclusive prefix sum of the counts -> offsets, and the
//      total, the largest count and a copy of the offsets as fill cursors;
//   3. cluster_fill (one invocation per light): each light writes its index into its clusters.
// If the total exceeds the index list's capacity, nothing past it is written and stats.overflow
// is set; the renderer reads the stats back, grows the list and renders the frame again.

#import ltc_render::constants::LIGHT_CLUSTERED_TYPES
#import ltc_render::lights::{Light, LightShape}
#import ltc_render::clusters::{ClusterGrid, cluster_slot, cluster_index, grid_cluster_count, light_cluster_box, froxel_box, sphere_touches_froxel}
#import ltc_render::lights::types::{light_reads_shape, light_volume, light_touches_froxel}

struct ClusterStats {
    total: atomic<u32>,
    max_count: atomic<u32>,
    overflow: atomic<u32>,
    capacity: u32,
}

// Read as storage, as in lighting.wgsl (loop bounds from uniforms make lavapipe re-specialise
// the shader at every dispatch).
// The grid, followed by one bit per clustered light, set for the frame's wide lights: those whose
// box of clusters covers most of the grid, which the lighting pass shades at every pixel instead
// of through the lists (frame/wide_lights.rs).
struct AssignGrid {
    grid: ClusterGrid,
    wide: array<u32>,
}

@group(0) @binding(0) var<storage, read> assign_grid: AssignGrid;
@group(0) @binding(1) var<storage, read> all_lights: array<Light>;
@group(0) @binding(2) var<storage, read_write> counts: array<atomic<u32>>;
@group(0) @binding(3) var<storage, read_write> offsets: array<u32>;
@group(0) @binding(4) var<storage, read_write> cursors: array<atomic<u32>>;
@group(0) @binding(5) var<storage, read_write> indices: array<u32>;
@group(0) @binding(6) var<storage, read_write> stats: ClusterStats;
@group(0) @binding(7) var<storage, read> all_shapes: array<LightShape>;

// Whether the light set has lights of other types than point lights (as OTHER_LIGHT_TYPES in
// lighting.wgsl): the pipelines for point lights only have no other type's code and one list
// slot per cluster.
override OTHER_LIGHT_TYPES: bool = true;

// List slots per cluster: one per clustered light type.
fn slots_per_cluster() -> u32 {
    return select(1u, LIGHT_CLUSTERED_TYPES, OTHER_LIGHT_TYPES);
}

// The type of clustered light `i` (the light list is in type order).
fn clustered_type_of(g: ClusterGrid, i: u32) -> u32 {
    var kind = 0u;
    for (var k = 1u; k < slots_per_cluster(); k++) {
        if i >= g.type_begin[k / 4u][k % 4u] {
            kind = k;
        }
    }
    return kind;
}

// Visits every cluster that clustered light `i` reaches: counts it (pass 1) or writes it (pass
// 3), in the cluster's slot of its type. The light's clusters are those inside the box of its
// volume's bounding sphere that the sphere touches and, for a type with a shape of its own
// (a spot light's cone), that the shape touches (lights/types.wgsl).
fn assign_light(i: u32, fill: bool) {
    // One copy of the grid for the whole visit (read from storage once, not per froxel).
    let g = assign_grid.grid;
    if i >= g.dims.w || (assign_grid.wide[i / 32u] & (1u << (i % 32u))) != 0u {
        return;
    }
    let kind = clustered_type_of(g, i);
    let light = all_lights[i];
    var shape = LightShape(vec4<f32>(0.0), vec4<f32>(0.0));
    if light_reads_shape(kind) {
        shape = all_shapes[i];
    }
    let volume = light_volume(kind, g, light, shape);
    let centre = volume.bound.xyz;
    let r = volume.bound.w;
    let b = light_cluster_box(g, centre, r);
    if !b.valid {
        return;
    }
    let c = (g.view * vec4<f32>(centre, 1.0)).xyz;
    let slots = slots_per_cluster();
    for (var z = b.lo.z; z <= b.hi.z; z++) {
        for (var y = b.lo.y; y <= b.hi.y; y++) {
            for (var x = b.lo.x; x <= b.hi.x; x++) {
                let f = froxel_box(g, x, y, z);
                if r > 0.0 && !sphere_touches_froxel(f, c, r) {
                    continue;
                }
                if !light_touches_froxel(kind, f, volume) {
                    continue;
                }
                let slot = cluster_slot(cluster_index(g, x, y, z), kind, slots);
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
    // Whole clusters per thread (every slot), so `largest` is a cluster's total.
    let clusters = grid_cluster_count(assign_grid.grid);
    let per = (clusters + SCAN_THREADS - 1u) / SCAN_THREADS;
    let slots = slots_per_cluster();
    let start = slots * lid.x * per;
    let end = min(start + slots * per, slots * clusters);
    var sum = 0u;
    var largest = 0u;
    for (var i = start; i < end; i += slots) {
        var c = 0u;
        for (var k = 0u; k < slots; k++) {
            c += atomicLoad(&counts[i + k]);
        }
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
