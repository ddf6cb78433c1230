// The lighting pass: per pixel, the loops over its lights, one per family of types (the punctual
// types, the area types), each written once and run once per light type with the type's code as
// a constant (the types' own code is in lights/, dispatched by lights/types.wgsl). Get the light,
// test it, add its term: the pipeline-overridable LIGHT_LOOP picks where the lights come from
// (every light of a batch, or the pixel's cluster and every unclustered light) and SHADING_MODE
// (shading.wgsl) what each light adds. The two per-pixel sums are added into the storage buffer
// that the resolve reads.
//
// Composed with the shader def LIGHT_LANES (the renderer's choice for CPU adapters), the
// brute-force loop fetches its lights one per SIMD lane and broadcasts them (the lane fetch).

#import ltc_render::constants::{BATCH_SIZE, LANE_COUNT, LOOP_BRUTE_FORCE, LOOP_CLUSTERED, LIGHT_TYPE_COUNT, LIGHT_CLUSTERED_TYPES, LIGHT_POINT, LIGHT_SPOT, LIGHT_RECT, LIGHT_DISK, LIGHT_SPHERE, LIGHT_TUBE, LIGHT_DIRECTIONAL}
#import ltc_render::frame::{frame, Surface, pixel_surface}
#import ltc_render::lights::{Light, LightShape, LightSample, Sums}
#import ltc_render::clusters::{ClusterGrid, cluster_slot, pixel_cluster}
#import ltc_render::shading::{ShadingPoint, shading_point, shade_light, area_light_loops}
#import ltc_render::lights::types::{punctual_light_at_point, punctual_light_reaches, punctual_light_windowed, area_light_at_point, light_reads_shape, shade_area_light}
#import ltc_render::lights::area::{area_light_reaches, area_light_window}

override LIGHT_LOOP: u32 = LOOP_BRUTE_FORCE;
// Whether the light set has lights of other types than point lights: a pipeline for point
// lights only has none of their loops (nor their registers), so point lights cost what they
// cost before the other types.
override OTHER_LIGHT_TYPES: bool = true;
// Whether the light set has area lights: a pipeline for punctual lights only has none of the
// area lights' loops, whose registers a set of spot and directional lights would otherwise pay.
override AREA_LIGHT_TYPES: bool = true;

// Group 2, the frame's sums, two vec4 per pixel:
// [specular sum (rgb, 0), diffuse sum (rgb, the lights the clustered loop went through: its
// cluster's list and every unclustered light; 0 for brute force)].
@group(2) @binding(0) var<storage, read_write> sums: array<vec4<f32>>;

// Group 3, the light list. The brute-force loop reads one batch per dispatch, bound as a
// uniform array (BATCH_SIZE lights at a dynamic offset into the light buffer): every invocation
// reads the same light, which uniform (constant-cache) loads broadcast. The clustered loop
// reads the cluster lists of light_assign.wgsl and the whole light buffer.
struct Batch {
    // Index of the batch's first light in the whole list (the binding starts there), and how
    // many lights it has.
    first: u32,
    count: u32,
    // The area lights this dispatch shades, [x, y) of each pixel's area lights in type order
    // (counted from its first); the punctual lights, where x is 0. One dispatch shades them all
    // (y = 0xffffffff), except in BRDF mode on a CPU adapter: Mesa's llvmpipe ends every loop of
    // an invocation once its loops have run 65,535 iterations in all, and BRDF mode's quadrature
    // runs n^2 + n + 1 per area light, so the renderer splits a pixel's area lights into windows
    // that stay under it (the clustered loop binds these records too).
    area_window: vec2<u32>,
    // Where each type's lights begin within the batch (its lights are in type order), by type
    // code, followed by where they end (type_begin_at).
    type_begin: array<vec4<u32>, 2>,
    // 1 for the frame's first dispatch (the first batch, or the clustered list, with the first
    // window of the area lights), which writes the sums; 0 for the later ones, which add to them.
    writes: u32,
    // 1 where the dispatch adds the lights it went through to the light-count view's figure: the
    // clustered loop's dispatches and the batches of its wide lights (every pixel shades those).
    counts: u32,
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
// The lights' shape array (lights.wgsl), whole: only the types that read it do
// (brute force at the batch's offset, with the same index for every invocation).
@group(3) @binding(7) var<storage, read> all_shapes: array<LightShape>;

fn pixel_index(p: vec2<u32>) -> u32 {
    return 2u * (p.x + p.y * frame.size.x);
}

// ---- Where a pixel's lights are ----

// Indices [first, end) of a range of light-list entries (light_index).
struct IndexRange {
    first: u32,
    end: u32,
}

// The pixel's lights: a range per light type, by type code.
struct PixelLights {
    ranges: array<IndexRange, LIGHT_TYPE_COUNT>,
}

// Entry k of a type_begin table (Batch, ClusterGrid).
fn type_begin_at(table: array<vec4<u32>, 2>, k: u32) -> u32 {
    return table[k / 4u][k % 4u];
}

// The pixel's lights. Clustered: the cluster's list holds each clustered type's lights in
// type order (light_assign.wgsl), clamped to the list's capacity; the other types' lights are
// read from the light list directly. Brute force: the batch's lights of each type.
fn pixel_lights(p: vec2<u32>, s: Surface) -> PixelLights {
    var lights: PixelLights;
    if LIGHT_LOOP == LOOP_CLUSTERED {
        let depth = dot(s.position - frame.camera_pos.xyz, frame.forward.xyz);
        let c = lanes_cluster(pixel_cluster(frame.cluster_map, p, depth));
        let slots = select(1u, LIGHT_CLUSTERED_TYPES, OTHER_LIGHT_TYPES);
        let cap = grid.limits.x;
        var first = cluster_offsets[cluster_slot(c, 0u, slots)];
        var end = first;
        for (var k = 0u; k < LIGHT_TYPE_COUNT; k++) {
            if k < slots {
                end += cluster_counts[cluster_slot(c, k, slots)];
                lights.ranges[k] = IndexRange(first, min(end, cap));
                first = min(end, cap);
            } else {
                lights.ranges[k] = IndexRange(type_begin_at(grid.type_begin, k), type_begin_at(grid.type_begin, k + 1u));
            }
        }
        return lights;
    }
    let count = min(batch.count, BATCH_SIZE);
    var first = 0u;
    for (var k = 0u; k < LIGHT_TYPE_COUNT; k++) {
        let end = clamp(type_begin_at(batch.type_begin, k + 1u), first, count);
        lights.ranges[k] = IndexRange(first, end);
        first = end;
    }
    return lights;
}

// ---- One light ----

// The light-list index of entry `i` of a range of lights of type `kind`: through the cluster
// index list for a clustered type in the clustered loop, directly otherwise; brute force reads
// the batch window.
fn light_index(i: u32, kind: u32) -> u32 {
    if LIGHT_LOOP == LOOP_CLUSTERED && kind < LIGHT_CLUSTERED_TYPES {
        return cluster_indices[i];
    }
    return i;
}

fn light_record(index: u32) -> Light {
    if LIGHT_LOOP == LOOP_CLUSTERED {
        return all_lights[index];
    }
    return batch_lights[index];
}

// The shape array's entry of light-list entry `index` (brute force: of the batch).
fn shape_at(index: u32) -> LightShape {
    if LIGHT_LOOP == LOOP_CLUSTERED {
        return all_shapes[index];
    }
    return all_shapes[batch.first + index];
}

// The shape entry of a light of a type that reads it; zero for the others.
fn light_shape(index: u32, kind: u32) -> LightShape {
    var shape = LightShape(vec4<f32>(0.0), vec4<f32>(0.0));
    if light_reads_shape(kind) {
        shape = shape_at(index);
    }
    return shape;
}

// A light as the shading point sees it: its record and shape, its geometry there, whether it
// reaches it.
struct LightAtPoint {
    light: Light,
    shape: LightShape,
    sample: LightSample,
    reaches: bool,
}

// Tests a punctual light of type `kind` at the point.
fn test_punctual_light(px: ShadingPoint, light: Light, shape: LightShape, kind: u32) -> LightAtPoint {
    let sample = punctual_light_at_point(kind, px, light, shape);
    return LightAtPoint(light, shape, sample, punctual_light_reaches(kind, sample, light));
}

// The record and shape of entry `i` of a range of lights of type `kind`.
struct LightRecords {
    light: Light,
    shape: LightShape,
}

fn light_records(i: u32, kind: u32) -> LightRecords {
    let index = light_index(i, kind);
    return LightRecords(light_record(index), light_shape(index, kind));
}

// The record and shape of entry `i` of a range of area lights of type `kind`. Where the lanes that
// shade walk the range together (`together`, lanes_walk_together) one lane loads them and hands
// them to the others: llvmpipe loads a storage buffer's value lane by lane at whatever index,
// which for an area light's shape (and in the clustered loop its index and record) cost more than
// its term's arithmetic in the floor mode.
fn area_light_records(i: u32, kind: u32, together: bool) -> LightRecords {
#ifdef LIGHT_LANES
    if together {
        var r = LightRecords(Light(vec4<f32>(0.0), vec4<f32>(0.0)), LightShape(vec4<f32>(0.0), vec4<f32>(0.0)));
        if lane_index == subgroupBroadcastFirst(lane_index) {
            r = light_records(i, kind);
        }
        return LightRecords(
            Light(subgroupBroadcastFirst(r.light.position_range), subgroupBroadcastFirst(r.light.intensity)),
            LightShape(subgroupBroadcastFirst(r.shape.a), subgroupBroadcastFirst(r.shape.b)),
        );
    }
#endif
    return light_records(i, kind);
}

// Gets entry `i` of a range of punctual lights of type `kind` and tests it.
fn get_punctual_light(px: ShadingPoint, i: u32, kind: u32) -> LightAtPoint {
    let r = light_records(i, kind);
    return test_punctual_light(px, r.light, r.shape, kind);
}

// Adds the term of a punctual light that reaches the point, with its window (shading.wgsl).
fn add_punctual_light(px: ShadingPoint, l: LightAtPoint, kind: u32, acc: ptr<function, Sums>) {
    if l.reaches {
        let s = punctual_light_windowed(kind, l.sample, l.light);
        shade_light(px, s, l.light.intensity.xyz, acc);
    }
}

// ---- The loops over one type's lights: one for each family of types (lights/types.wgsl) ----

// Lights are fetched in groups of four: a group's loads issue at once, its lights' geometry and
// tests are computed before any branch, and the loop's own scalar work is shared by the group.
// (Written out rather than as arrays over a counter, which a compiler may keep in memory where it
// does not unroll the loop.) The up to three lights that do not fill a group come first, one at a
// time in a loop of their own: a pixel computes its lights and no others, so one whose cluster
// holds one light pays for one.
const LIGHT_GROUP: u32 = 4u;

// Every light of a range of punctual type `kind` (a constant at each call, so each type's loop
// compiles to its own code).
fn shade_punctual_lights(px: ShadingPoint, lights: IndexRange, kind: u32, acc: ptr<function, Sums>) {
#ifdef LIGHT_LANES
    if lanes_fetch() {
        // Brute force's batch and an unclustered type's lights are the same range in every lane:
        // the subgroup walks it once.
        if LIGHT_LOOP == LOOP_BRUTE_FORCE || kind >= LIGHT_CLUSTERED_TYPES {
            for (var i = lights.first; i < lights.end; i += LANE_COUNT) {
                shade_lane_group(px, i, lights.end, kind, lane_shades, acc);
            }
            return;
        }
        // A clustered type: the subgroup walks each cluster of its covered lanes in turn, the
        // least first, and the lanes of that cluster add its lights (Drobot 2017's wave-uniform
        // walk, cluster by cluster): one walk where the pixels share a cluster, as most
        // neighbours do. Walking a lane's own list instead costs a load per light and lane, and
        // llvmpipe runs a loop as long as its longest lane.
        var todo = lane_shades;
        loop {
            let c = subgroupMin(select(0xffffffffu, lane_cluster, todo));
            if c == 0xffffffffu {
                break;
            }
            // The cluster's range of the type, from a lane of that cluster, whose own range
            // pixel_lights loaded (lanes_cluster): no load of the cluster's count and offset again.
            let mine = todo && lane_cluster == c;
            let holder = subgroupMin(select(LANE_COUNT, lane_index, mine));
            let r = IndexRange(subgroupShuffle(lights.first, holder), subgroupShuffle(lights.end, holder));
            for (var i = r.first; i < r.end; i += LANE_COUNT) {
                shade_lane_group(px, i, r.end, kind, mine, acc);
            }
            todo = todo && lane_cluster != c;
        }
        return;
    }
#endif
    let first = lights.first;
    let grouped = first + (lights.end - min(first, lights.end)) % LIGHT_GROUP;
    // The first light's records are loaded on every path, before both loops, which then reuse
    // the buffers' descriptors of these loads instead of fetching them every iteration; each
    // iteration of the first lights' loop loads the next light's (an index past the range reads
    // another light, or a clamped one, which is not shaded).
    var next = light_records(first, kind);
    for (var i = first; i < grouped; i++) {
        let l = test_punctual_light(px, next.light, next.shape, kind);
        next = light_records(i + 1u, kind);
        add_punctual_light(px, l, kind, acc);
    }
    for (var i = grouped; i < lights.end; i += LIGHT_GROUP) {
        let l0 = get_punctual_light(px, i, kind);
        let l1 = get_punctual_light(px, i + 1u, kind);
        let l2 = get_punctual_light(px, i + 2u, kind);
        let l3 = get_punctual_light(px, i + 3u, kind);
        add_punctual_light(px, l0, kind, acc);
        add_punctual_light(px, l1, kind, acc);
        add_punctual_light(px, l2, kind, acc);
        add_punctual_light(px, l3, kind, acc);
    }
}

// Whether the kernel's dispatches take windows of the pixels' area lights (Batch.area_window): it
// has area lights, and their term loops over cells.
fn windowed_area_lights() -> bool {
    return AREA_LIGHT_TYPES && area_light_loops();
}

// Every light of a range of area type `kind` (a constant at each call) inside the dispatch's
// window (Batch.area_window; `area_first` is where the pixel's area lights begin). An area light's
// term is a loop of its own, many times a punctual light's: its lights are taken one at a time,
// each term in one place of the code, and none is computed for an index past the range. Under the
// lane fetch each covered lane walks its own range.
fn shade_area_lights(px: ShadingPoint, lights: IndexRange, area_first: u32, kind: u32, acc: ptr<function, Sums>) {
#ifdef LIGHT_LANES
    if lanes_fetch() && !lane_shades {
        return;
    }
#endif
    var first = lights.first;
    var end = lights.end;
    if windowed_area_lights() {
        // The range and the window as offsets from area_first, so that no sum overflows.
        let begin = lights.first - area_first;
        let stop = max(lights.end - area_first, begin);
        let lo = clamp(batch.area_window.x, begin, stop);
        first = area_first + lo;
        end = area_first + clamp(batch.area_window.y, lo, stop);
    }
    let together = lanes_walk_together(first, end);
    for (var i = first; i < end; i++) {
        let r = area_light_records(i, kind, together);
        let s = area_light_at_point(kind, px, r.light, r.shape);
        if area_light_reaches(s, r.light) {
            var w = s;
            w.window = area_light_window(s, r.light);
            shade_area_light(kind, px, w, r.light, r.shape, acc);
        }
    }
}

// The lane fetch (LIGHT_LANES). Where the SIMD lanes of a subgroup are the vector lanes of a
// CPU (lavapipe), a light that every invocation reads at the same index is loaded once per lane
// all the same, and one that each reads at its own index costs a gather per lane. There the
// brute-force loop loads LANE_COUNT lights at once, light i + k in lane k, and hands each to
// every lane with subgroupBroadcast: one load per light for the subgroup; so does the clustered
// loop, over each cluster of the subgroup's covered pixels in turn (most subgroups have one;
// Drobot 2017's wave-uniform walk). Every lane takes part, also one whose pixel is not covered or
// not in the cluster walked (it fetches, it adds nothing), so the broadcasts run in uniform
// control flow.
#ifdef LIGHT_LANES
// This invocation's lane, whether its pixel is shaded, and whether the lane fetch is on (a
// subgroup of LANE_COUNT lanes).
var<private> lane_index: u32;
var<private> lane_shades: bool;
var<private> lanes_on: bool;

fn lanes_fetch() -> bool {
    return lanes_on;
}

// Whether a lane takes part in the lane fetch: the fetch is on and some lane of the subgroup
// shades its pixel (`covered`: whether this lane's does). Called by every lane.
fn lanes_wanted(covered: bool) -> bool {
    return subgroupAny(covered) && lanes_on;
}

// Whether `b` holds for every lane of the subgroup, under the lane fetch; else for this lane.
fn lanes_all(b: bool) -> bool {
    if !lanes_fetch() {
        return b;
    }
    return subgroupAll(b);
}

// Whether the lanes that shade (the others have returned) walk the same range of lights, from
// `first` to `end` in each: always in brute force; in the clustered loop, where their pixels share
// a cluster (lanes_cluster), as most neighbours do.
fn lanes_walk_together(first: u32, end: u32) -> bool {
    if !lanes_fetch() {
        return false;
    }
    if LIGHT_LOOP == LOOP_BRUTE_FORCE {
        return true;
    }
    return subgroupAll(first == subgroupBroadcastFirst(first) && end == subgroupBroadcastFirst(end));
}

// This lane's own cluster (the clustered loop), which shade_punctual_lights walks with the others'.
var<private> lane_cluster: u32;

// The cluster whose ranges lane `lane_index` takes (pixel_lights: the area lights' loops, the
// light count and the punctual types' walk, which takes each cluster's ranges from its lanes),
// cluster `c` its pixel's: where every covered lane's pixel is in one cluster, that
// cluster for every lane (an uncovered one included); otherwise its own. Some lane is covered: a
// subgroup with none has returned (lanes_wanted).
fn lanes_cluster(c: u32) -> u32 {
    if !lanes_fetch() {
        return c;
    }
    lane_cluster = c;
    let none = 0xffffffffu;
    let lo = subgroupMin(select(none, c, lane_shades));
    let hi = subgroupMax(select(0u, c, lane_shades));
    return select(c, lo, lo == hi);
}

// The light-list index lane `lane_index` loads for lights i .. i + LANE_COUNT of a range ending
// at `end` (i < end): the batch's (clamped to it), or the cluster list's (clamped to the range).
fn lane_light_index(i: u32, end: u32, kind: u32) -> u32 {
    if LIGHT_LOOP == LOOP_CLUSTERED {
        return light_index(min(i + lane_index, end - 1u), kind);
    }
    return min(i + lane_index, BATCH_SIZE - 1u);
}

// A light handed to every lane by lane `k`: added where it reaches the point (subgroupBroadcast
// takes a constant lane, so the eight calls are written out). The lane fetch serves the
// punctual types, whose shape is its first vec4 (area lights take their own loop).
fn add_lane_light(px: ShadingPoint, light: Light, cone: vec4<f32>, kind: u32, shades: bool, acc: ptr<function, Sums>) {
    var l = test_punctual_light(px, light, LightShape(cone, vec4<f32>(0.0)), kind);
    l.reaches = l.reaches && shades;
    add_punctual_light(px, l, kind, acc);
}

// Lights i .. min(i + LANE_COUNT, end) of a range ending at `end` (i < end), one loaded per
// lane, each broadcast. The range is the subgroup's, so the tests of the lights past its end
// are uniform branches: a group that holds one light computes one.
fn shade_lane_group(px: ShadingPoint, i: u32, end: u32, kind: u32, shades: bool, acc: ptr<function, Sums>) {
    let index = lane_light_index(i, end, kind);
    let m = light_record(index);
    let c = light_shape(index, kind).a;
    add_lane_light(px, Light(subgroupBroadcast(m.position_range, 0u), subgroupBroadcast(m.intensity, 0u)), subgroupBroadcast(c, 0u), kind, shades, acc);
    if i + 1u < end {
        add_lane_light(px, Light(subgroupBroadcast(m.position_range, 1u), subgroupBroadcast(m.intensity, 1u)), subgroupBroadcast(c, 1u), kind, shades, acc);
    }
    if i + 2u < end {
        add_lane_light(px, Light(subgroupBroadcast(m.position_range, 2u), subgroupBroadcast(m.intensity, 2u)), subgroupBroadcast(c, 2u), kind, shades, acc);
    }
    if i + 3u < end {
        add_lane_light(px, Light(subgroupBroadcast(m.position_range, 3u), subgroupBroadcast(m.intensity, 3u)), subgroupBroadcast(c, 3u), kind, shades, acc);
    }
    if i + 4u < end {
        add_lane_light(px, Light(subgroupBroadcast(m.position_range, 4u), subgroupBroadcast(m.intensity, 4u)), subgroupBroadcast(c, 4u), kind, shades, acc);
    }
    if i + 5u < end {
        add_lane_light(px, Light(subgroupBroadcast(m.position_range, 5u), subgroupBroadcast(m.intensity, 5u)), subgroupBroadcast(c, 5u), kind, shades, acc);
    }
    if i + 6u < end {
        add_lane_light(px, Light(subgroupBroadcast(m.position_range, 6u), subgroupBroadcast(m.intensity, 6u)), subgroupBroadcast(c, 6u), kind, shades, acc);
    }
    if i + 7u < end {
        add_lane_light(px, Light(subgroupBroadcast(m.position_range, 7u), subgroupBroadcast(m.intensity, 7u)), subgroupBroadcast(c, 7u), kind, shades, acc);
    }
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
    lanes_on = lanes == LANE_COUNT;
    light_pixel(group.xy * 8u + vec2<u32>(local % 8u, local / 8u));
}
#else
fn lanes_fetch() -> bool {
    return false;
}

fn lanes_cluster(c: u32) -> u32 {
    return c;
}

fn lanes_wanted(covered: bool) -> bool {
    return false;
}

fn lanes_all(b: bool) -> bool {
    return b;
}

fn lanes_walk_together(first: u32, end: u32) -> bool {
    return false;
}

@compute @workgroup_size(8, 8, 1)
fn lighting(@builtin(global_invocation_id) gid: vec3<u32>) {
    light_pixel(gid.xy);
}
#endif

// ---- One pixel ----

// How many lights the pixel's ranges hold: the cluster's list (its clustered types' ranges follow
// each other) and every unclustered light.
fn lights_looped(lights: PixelLights) -> u32 {
    let listed = select(1u, LIGHT_CLUSTERED_TYPES, OTHER_LIGHT_TYPES);
    var looped = lights.ranges[listed - 1u].end - lights.ranges[0].first;
    for (var k = listed; k < LIGHT_TYPE_COUNT; k++) {
        looped += lights.ranges[k].end - lights.ranges[k].first;
    }
    return looped;
}

// One pixel: its lights of every type, added into the frame's sums.
fn light_pixel(p: vec2<u32>) {
    let s = pixel_surface(p);
    // Under the lane fetch a lane whose pixel is not covered still fetches for the others, where
    // the subgroup has any.
    let fetches = lanes_wanted(s.covered);
    if !s.covered && !fetches {
        return;
    }
#ifdef LIGHT_LANES
    lane_shades = s.covered;
#endif
    let lights = pixel_lights(p, s);
    let looped = lights_looped(lights);
    // Whether the dispatch shades the punctual lights (the first window of the area lights; every
    // dispatch of a kernel without windows), and whether its window holds any of the pixel's area
    // lights.
    let punctual = !windowed_area_lights() || batch.area_window.x == 0u;
    let area_first = lights.ranges[LIGHT_RECT].first;
    let in_window = windowed_area_lights() && batch.area_window.x < lights.ranges[LIGHT_TUBE].end - area_first;
    // The clustered loop adds into cleared sums: a pixel whose ranges hold no light adds nothing
    // (its light count is 0 too) and returns before the shading set-up (LTC's table lookups),
    // which it would pay for nothing; so does, in either loop, a pixel with no area light in a
    // later window. Under the lane fetch, a subgroup all of whose lanes have nothing to add
    // (lanes_all: the lanes stay in uniform control flow).
    if (LIGHT_LOOP == LOOP_CLUSTERED || !punctual) && lanes_all(looped == 0u || !(punctual || in_window)) {
        return;
    }
    let px = shading_point(s);
    var acc = Sums(vec3<f32>(0.0), vec3<f32>(0.0));
    // Each type's loop, by its constant code (the list of lights/types.wgsl).
    if punctual {
        shade_punctual_lights(px, lights.ranges[LIGHT_POINT], LIGHT_POINT, &acc);
    }
    if OTHER_LIGHT_TYPES {
        if punctual {
            shade_punctual_lights(px, lights.ranges[LIGHT_SPOT], LIGHT_SPOT, &acc);
        }
        if AREA_LIGHT_TYPES {
            shade_area_lights(px, lights.ranges[LIGHT_RECT], area_first, LIGHT_RECT, &acc);
            shade_area_lights(px, lights.ranges[LIGHT_DISK], area_first, LIGHT_DISK, &acc);
            shade_area_lights(px, lights.ranges[LIGHT_SPHERE], area_first, LIGHT_SPHERE, &acc);
            shade_area_lights(px, lights.ranges[LIGHT_TUBE], area_first, LIGHT_TUBE, &acc);
        }
        if punctual {
            shade_punctual_lights(px, lights.ranges[LIGHT_DIRECTIONAL], LIGHT_DIRECTIONAL, &acc);
        }
    }
#ifdef LIGHT_LANES
    if !s.covered {
        return;
    }
#endif
    // The frame's first dispatch writes the sums; the later ones add to them (brute force: one
    // batch each; the clustered loop: its wide lights' batches), so that a frame of one dispatch
    // never reads them (on a CPU adapter a storage-buffer load is one per lane). The clustered
    // loop adds the number of lights it went through for the light-count view.
    let o = pixel_index(p);
    let tested = select(0.0, f32(looped), batch.counts != 0u && punctual);
    let spec = vec4<f32>(acc.spec, 0.0);
    let diff = vec4<f32>(acc.diff, tested);
    if batch.writes != 0u {
        sums[o] = spec;
        sums[o + 1u] = diff;
    } else {
        sums[o] += spec;
        sums[o + 1u] += diff;
    }
}
