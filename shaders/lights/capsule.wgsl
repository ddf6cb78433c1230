// What the lights with a volume share (lights/sphere.wgsl, lights/tube.wgsl): a capsule, the
// points within its radius of a segment (a sphere's of length 0), emitting uniform luminance
// (colour x intensity in cd/m^2) outwards from its whole surface (docs/method.md, §10); the range
// window of the distance to its centre; its range sphere for the clustered loop (that of a point
// light). CPU twin: crates/ltc-render/src/lights/sphere.rs, tube.rs and ltc_render::cpu.
//
// Their shape entry: a.xyz the half axis (the cylinder's half length along its axis; 0 for a
// sphere), a.w the radius.
#define_import_path ltc_render::lights::capsule

#import ltc_render::lights::{Light, LightShape, LightSample}
#import ltc_render::shading::{ShadingPoint, position_sample, sample_height}

// The light at the shading point, as the shading mode needs it for its range (the distance to
// its centre), with a window of 1 where it can light the point and 0 where it cannot: a point
// inside it or on it (within 1e-3 of its radius: the light's own drawn surface, whose position
// carries the G-buffer's rounding; an outward emitter lights nothing inside), or one whose
// tangent plane has the whole light below it: its highest point along n is n.(c - p) + |n.h| + r.
// `inv_hh` is 1 / |h|^2 (0 for a sphere).
fn capsule_light_sample(px: ShadingPoint, light: Light, half_axis: vec3<f32>, inv_hh: f32, radius: f32) -> LightSample {
    let c = light.position_range.xyz;
    var s = position_sample(px, c);
    let to_light = c - px.position;
    // The nearest point of the segment, relative to the shading point.
    let along = clamp(-dot(to_light, half_axis) * inv_hh, -1.0, 1.0);
    let q = to_light + half_axis * along;
    let outside = dot(q, q) > radius * radius * 1.002;
    let top = sample_height(px, s, to_light) + abs(dot(px.n, half_axis)) + radius;
    s.window = select(0.0, 1.0, outside && top > 0.0);
    return s;
}
