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
// its centre), with a window of 1 where it can light the point and 0 where it cannot
// (capsule_light_window). `inv_hh` is 1 / |h|^2 (0 for a sphere).
fn capsule_light_sample(px: ShadingPoint, light: Light, half_axis: vec3<f32>, inv_hh: f32, radius: f32) -> LightSample {
    let c = light.position_range.xyz;
    let s = position_sample(px, c);
    let to_light = c - px.position;
    // The nearest point of the segment, relative to the shading point.
    let along = clamp(-dot(to_light, half_axis) * inv_hh, -1.0, 1.0);
    let q = to_light + half_axis * along;
    return capsule_light_window(px, s, to_light, dot(q, q), abs(dot(px.n, half_axis)) + radius, radius);
}

// The sample s of a capsule at `to_light` from the point, with its window: 0 for a point inside
// it or on it (its squared distance to the segment q_sq within 1e-3 of its radius: the light's own
// drawn surface, whose position carries the G-buffer's rounding; an outward emitter lights
// nothing inside), or one whose tangent plane has the whole light below it: its highest point
// along n is n.(c - p) + reach, reach = |n.h| + r.
fn capsule_light_window(px: ShadingPoint, s: LightSample, to_light: vec3<f32>, q_sq: f32, reach: f32, radius: f32) -> LightSample {
    var out = s;
    // q_sq > 1.002 r^2, written so that r^2 is the one a sphere's term forms.
    let outside = q_sq * (1.0 / 1.002) > radius * radius;
    let top = sample_height(px, s, to_light) + reach;
    out.window = select(0.0, 1.0, outside && top > 0.0);
    return out;
}
