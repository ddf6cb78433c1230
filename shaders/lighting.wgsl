// The lighting pass: per pixel, the loop over the lights, written once and run once per light
// type (point, spot, directional). The pipeline-overridable LIGHT_LOOP picks where the lights
// come from (every light of a batch, or the pixel's cluster and every directional light) and
// SHADING_MODE (shading.wgsl) what each light adds. The two per-pixel sums are added into
// the storage buffer that the resolve reads.
//
// Composed with the def LIGHT_LANES (CPU adapters, shaders.rs), the brute-force loop fetches its
// lights one per SIMD lane and broadcasts them (the lane fetch below).

override LIGHT_LOOP: u32 = LOOP_BRUTE_FORCE;
// Whether the light set has spot or directional lights: a pipeline for point lights only has
// neither loop (nor their registers), so point lights cost what they cost before the other types.
override OTHER_LIGHT_TYPES: bool = true;

// Group 2, the frame's sums, two vec4 per pixel:
// [specular sum (rgb, 0), diffuse sum (rgb, lights in the pixel's cluster, or 0)].
@group(2) @binding(0) var<storage, read_write> sums: array<vec4<f32>>;

// Group 3, the light list. The brute-force loop reads one batch per dispatch, bound as a
// uniform array (BATCH_SIZE lights at a dynamic offset into the light buffer): every invocation
// reads the same light, which uniform (constant-cache) loads broadcast. The clustered loop
// reads the cluster lists of light_assign.wgsl and the whole light buffer.
struct Batch {
    // Index of the batch's first light in the whole list (the binding starts there).
    first: u32,
    count: u32,
    // Where the batch's spot lights and directional lights begin, within the batch: its
    // lights are in type order.
    spot_begin: u32,
    directional_begin: u32,
}

@group(3) @binding(0) var<uniform> batch_lights: array<Light, BATCH_SIZE>;
@group(3) @binding(1) var<uniform> batch: Batch;
// Read as storage: lavapipe (Mesa 22.3) re-specialises a shader on uniform values that decide
// its loops, at every dispatch, keeping each copy; the light ranges come from it.
@group(3) @binding(2) var<storage, read> grid: ClusterGrid;
@group(3) @binding(3) var<storage, read> all_lights: array<Light>;
@group(3) @binding(4) var<storage, read> cluster_counts: array<u32>;
@group(3) @binding(5) var<storage, read> cluster_offsets: array<u32>;
@group(3) @binding(6) var<storage, read> cluster_indices: array<u32>;
// The lights' direction array (lights.wgsl), whole: only spot and directional lights read it
// (brute force at the batch's offset, with the same index for every invocation).
@group(3) @binding(7) var<storage, read> all_cones: array<vec4<f32>>;

fn pixel_index(p: vec2<u32>) -> u32 {
    return 2u * (p.x + p.y * frame.size.x);
}

// The pixel's lights: for each type, indices [first, end) of `light_at`.
struct LightRange {
    first: u32,
    end: u32,
}

struct PixelLights {
    points: LightRange,
    spots: LightRange,
    directionals: LightRange,
}

fn pixel_lights(p: vec2<u32>, s: Surface) -> PixelLights {
    if LIGHT_LOOP == LOOP_CLUSTERED {
        let depth = dot(s.position - frame.camera_pos.xyz, frame.forward.xyz);
        let c = pixel_cluster(grid, p, depth);
        let first = cluster_offsets[cluster_slot(c, false, OTHER_LIGHT_TYPES)];
        let spots = first + cluster_counts[cluster_slot(c, false, OTHER_LIGHT_TYPES)];
        var end = spots;
        if OTHER_LIGHT_TYPES {
            end += cluster_counts[cluster_slot(c, true, true)];
        }
        let cap = grid.limits.x;
        // The directional lights follow the clustered ones in the light list, read directly.
        let d = grid.dims.w;
        return PixelLights(
            LightRange(first, min(spots, cap)),
            LightRange(min(spots, cap), min(end, cap)),
            LightRange(d, d + grid.lights.z),
        );
    }
    let count = min(batch.count, BATCH_SIZE);
    let spot_begin = min(batch.spot_begin, count);
    let directional_begin = clamp(batch.directional_begin, spot_begin, count);
    return PixelLights(
        LightRange(0u, spot_begin),
        LightRange(spot_begin, directional_begin),
        LightRange(directional_begin, count),
    );
}

// The light-list index of entry `i` of a range: through the cluster index list (`listed`) or
// directly; brute force reads the batch window.
fn light_index(i: u32, listed: bool) -> u32 {
    if LIGHT_LOOP == LOOP_CLUSTERED && listed {
        return cluster_indices[i];
    }
    return i;
}

fn light_at(index: u32) -> Light {
    if LIGHT_LOOP == LOOP_CLUSTERED {
        return all_lights[index];
    }
    return batch_lights[index];
}

// The direction and cone of a spot or directional light (lights.wgsl).
fn cone_at(index: u32) -> vec4<f32> {
    if LIGHT_LOOP == LOOP_CLUSTERED {
        return all_cones[index];
    }
    return all_cones[batch.first + index];
}

// The geometry of a light of type `kind` at the point, with its cone's attenuation in the window
// for a spot light and a window of 1 for a directional one.
fn sample_light(px: ShadingPoint, light: Light, cone: vec4<f32>, kind: u32) -> LightSample {
    if kind == LIGHT_DIRECTIONAL {
        return direction_sample(px, cone.xyz);
    }
    var s = light_sample(px, light.position_range.xyz);
    if kind == LIGHT_SPOT {
        s.window = spot_attenuation(cone, px.position - light.position_range.xyz, inverseSqrt(s.d2));
    }
    return s;
}

// Whether a light reaches the point: in front of its horizon (the LTC lobe leaks below it; a
// light within LTC_HORIZON_MIN of the tangent plane is not shaded, so no term is inf or NaN),
// within its range window, and for a spot light inside its outer cone.
fn reaches(s: LightSample, light: Light, kind: u32) -> bool {
    let lit = s.n_dot_l > LTC_HORIZON_MIN && !out_of_range(s.d2, light.intensity.w);
    if kind == LIGHT_SPOT {
        return lit && s.window > 0.0;
    }
    return lit;
}

// The term of a light that reaches the point, with its range window.
fn add_reached(px: ShadingPoint, s: LightSample, light: Light, kind: u32, acc: ptr<function, Sums>) {
    var w = s;
    if kind == LIGHT_POINT {
        w.window = range_window(s.d2, light.intensity.w);
    } else if kind == LIGHT_SPOT {
        w.window = s.window * range_window(s.d2, light.intensity.w);
    }
    shade_light(px, w, light.intensity.xyz, acc);
}

// A light fetched for the loop: the record, its geometry at the point and whether it reaches it.
struct Fetched {
    light: Light,
    sample: LightSample,
    reached: bool,
}

// The cone of light-list entry `index` for a light of type `kind` (a point light has none).
fn cone_of(index: u32, kind: u32) -> vec4<f32> {
    var cone = vec4<f32>(0.0);
    if kind != LIGHT_POINT {
        cone = cone_at(index);
    }
    return cone;
}

// A light's record and cone, with its geometry at the point and whether it reaches it.
fn sampled(px: ShadingPoint, light: Light, cone: vec4<f32>, kind: u32) -> Fetched {
    let sample = sample_light(px, light, cone, kind);
    return Fetched(light, sample, reaches(sample, light, kind));
}

// Entry `i` of a range of lights of type `kind`.
fn fetch(px: ShadingPoint, i: u32, kind: u32, listed: bool) -> Fetched {
    let index = light_index(i, listed);
    return sampled(px, light_at(index), cone_of(index, kind), kind);
}

fn add_fetched(px: ShadingPoint, f: Fetched, kind: u32, acc: ptr<function, Sums>) {
    if f.reached {
        add_reached(px, f.sample, f.light, kind, acc);
    }
}

// Lights fetched together, four at a time: the group's loads issue at once, its lights'
// geometry and tests are computed before any branch, and the loop's own scalar work is shared
// by the group. (Written out rather than as arrays over a counter, which a compiler may keep
// in memory where it does not unroll the loop.)
const LIGHT_GROUP: u32 = 4u;

// The loop over one type's lights, written once; called with a constant `kind`, so each type's
// loop compiles to its own code. The lights that do not fill a group come first, as a group of
// three without a loop: their records are loaded and their geometry computed whether or not the
// range holds them (an index past the range reads another light, or a clamped one, which is
// not added), so those loads come before the loop and the loop reuses their buffer's
// descriptor instead of reloading it every iteration.
fn shade_lights(px: ShadingPoint, lights: LightRange, kind: u32, listed: bool, acc: ptr<function, Sums>) {
#ifdef LIGHT_LANES
    if lanes_fetch() {
        for (var i = lights.first; i < lights.end; i += LANE_COUNT) {
            shade_lane_group(px, i, lights.end, kind, acc);
        }
        return;
    }
#endif
    let first = lights.first;
    let rest = (lights.end - min(first, lights.end)) % LIGHT_GROUP;
    var f0 = fetch(px, first, kind, listed);
    var f1 = fetch(px, first + 1u, kind, listed);
    var f2 = fetch(px, first + 2u, kind, listed);
    f0.reached = f0.reached && rest > 0u;
    f1.reached = f1.reached && rest > 1u;
    f2.reached = f2.reached && rest > 2u;
    add_fetched(px, f0, kind, acc);
    add_fetched(px, f1, kind, acc);
    add_fetched(px, f2, kind, acc);
    for (var i = first + rest; i < lights.end; i += LIGHT_GROUP) {
        let f0 = fetch(px, i, kind, listed);
        let f1 = fetch(px, i + 1u, kind, listed);
        let f2 = fetch(px, i + 2u, kind, listed);
        let f3 = fetch(px, i + 3u, kind, listed);
        add_fetched(px, f0, kind, acc);
        add_fetched(px, f1, kind, acc);
        add_fetched(px, f2, kind, acc);
        add_fetched(px, f3, kind, acc);
    }
}

// The lane fetch (LIGHT_LANES). Where the SIMD lanes of a subgroup are the vector lanes of a
// CPU (lavapipe), a light that every invocation reads at the same index is loaded once per lane
// all the same. There the brute-force loop loads LANE_COUNT lights at once, light i + k in lane
// k, and hands each to every lane with subgroupBroadcast: one load per light for the subgroup.
// Every lane takes part, also one whose pixel is not covered (it fetches, it adds nothing), so
// the broadcasts run in uniform control flow.
#ifdef LIGHT_LANES
// This invocation's lane, whether its pixel is shaded, and whether the lane fetch is on (brute
// force, and a subgroup of LANE_COUNT lanes).
var<private> lane_index: u32;
var<private> lane_shades: bool;
var<private> lanes_on: bool;

fn lanes_fetch() -> bool {
    return lanes_on;
}

// One light handed to every lane: added where it is in the range and reaches the point.
fn add_lane_light(px: ShadingPoint, light: Light, cone: vec4<f32>, in_range: bool, kind: u32, acc: ptr<function, Sums>) {
    var f = sampled(px, light, cone, kind);
    f.reached = f.reached && in_range && lane_shades;
    add_fetched(px, f, kind, acc);
}

// Lights i .. i + LANE_COUNT of a range ending at `end`, one loaded per lane, each broadcast
// (subgroupBroadcast takes a constant lane, so the eight are written out).
fn shade_lane_group(px: ShadingPoint, i: u32, end: u32, kind: u32, acc: ptr<function, Sums>) {
    let index = min(i + lane_index, BATCH_SIZE - 1u);
    let m = light_at(index);
    let c = cone_of(index, kind);
    add_lane_light(px, Light(subgroupBroadcast(m.position_range, 0u), subgroupBroadcast(m.intensity, 0u)), subgroupBroadcast(c, 0u), i < end, kind, acc);
    add_lane_light(px, Light(subgroupBroadcast(m.position_range, 1u), subgroupBroadcast(m.intensity, 1u)), subgroupBroadcast(c, 1u), i + 1u < end, kind, acc);
    add_lane_light(px, Light(subgroupBroadcast(m.position_range, 2u), subgroupBroadcast(m.intensity, 2u)), subgroupBroadcast(c, 2u), i + 2u < end, kind, acc);
    add_lane_light(px, Light(subgroupBroadcast(m.position_range, 3u), subgroupBroadcast(m.intensity, 3u)), subgroupBroadcast(c, 3u), i + 3u < end, kind, acc);
    add_lane_light(px, Light(subgroupBroadcast(m.position_range, 4u), subgroupBroadcast(m.intensity, 4u)), subgroupBroadcast(c, 4u), i + 4u < end, kind, acc);
    add_lane_light(px, Light(subgroupBroadcast(m.position_range, 5u), subgroupBroadcast(m.intensity, 5u)), subgroupBroadcast(c, 5u), i + 5u < end, kind, acc);
    add_lane_light(px, Light(subgroupBroadcast(m.position_range, 6u), subgroupBroadcast(m.intensity, 6u)), subgroupBroadcast(c, 6u), i + 6u < end, kind, acc);
    add_lane_light(px, Light(subgroupBroadcast(m.position_range, 7u), subgroupBroadcast(m.intensity, 7u)), subgroupBroadcast(c, 7u), i + 7u < end, kind, acc);
}

// An 8 x 8 tile of pixels per workgroup, as without the lane fetch, in one dimension (the
// subgroup builtins need a one-dimensional workgroup).
@compute @workgroup_size(64, 1, 1)
fn lighting(
    @builtin(workgroup_id) group: vec3<u32>,
    @builtin(local_invocation_index) local: u32,
    @builtin(subgroup_invocation_id) lane: u32,
    @builtin(subgroup_size) lanes: u32,
) {
    lane_index = lane;
    lanes_on = LIGHT_LOOP == LOOP_BRUTE_FORCE && lanes == LANE_COUNT;
    light_pixel(group.xy * 8u + vec2<u32>(local % 8u, local / 8u));
}
#else
fn lanes_fetch() -> bool {
    return false;
}

@compute @workgroup_size(8, 8, 1)
fn lighting(@builtin(global_invocation_id) gid: vec3<u32>) {
    light_pixel(gid.xy);
}
#endif

// One pixel: its lights of every type, added into the frame's sums.
fn light_pixel(p: vec2<u32>) {
    let s = pixel_surface(p);
    // Under the lane fetch a lane whose pixel is not covered still fetches for the others.
    if !s.covered && !lanes_fetch() {
        return;
    }
#ifdef LIGHT_LANES
    lane_shades = s.covered;
#endif
    let lights = pixel_lights(p, s);
    let px = shading_point(s);
    var acc = Sums(vec3<f32>(0.0), vec3<f32>(0.0));
    shade_lights(px, lights.points, LIGHT_POINT, true, &acc);
    if OTHER_LIGHT_TYPES {
        shade_lights(px, lights.spots, LIGHT_SPOT, true, &acc);
        shade_lights(px, lights.directionals, LIGHT_DIRECTIONAL, false, &acc);
    }
#ifdef LIGHT_LANES
    if !s.covered {
        return;
    }
#endif
    // Brute force adds one batch per dispatch; the clustered loop adds once into cleared sums.
    let o = pixel_index(p);
    let looped = lights.directionals.end - lights.directionals.first + lights.spots.end - lights.points.first;
    let tested = select(0.0, f32(looped), LIGHT_LOOP == LOOP_CLUSTERED);
    sums[o] += vec4<f32>(acc.spec, 0.0);
    sums[o + 1u] += vec4<f32>(acc.diff, tested);
}
