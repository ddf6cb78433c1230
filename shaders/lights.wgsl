// What every light type shares (docs/method.md, §4): the record as the shaders see it, a light
// as one shading point sees it, the two sums and the range window. Each type's own geometry is
// its module in lights/ (point, spot, rect, disk, sphere, tube, directional). No bindings. CPU twin:
// crates/ltc-render/src/lights/mod.rs.
//
// A light's type is not stored: a light set keeps its lights in type order (the LIGHT_* codes)
// and each loop runs over one type's range of indices. What a point light does not need, the
// direction, the spot cone, an area light's size, is a second array beside the lights (one
// LightShape per light, same index), which the point lights' loop never reads.
#define_import_path ltc_render::lights

struct Light {
    // xyz position, w range (0: unbounded), for the light assignment
    position_range: vec4<f32>,
    // xyz linear colour times intensity (candela; lux for a directional light), w 1 / range^2
    // (0: unbounded)
    intensity: vec4<f32>,
}

// The shape array's entry of a light, two vec4, is its type's own (lights/spot.wgsl: its cone;
// lights/directional.wgsl: its direction; lights/rect.wgsl and disk.wgsl: its half axes or radii,
// lights/area.wgsl; lights/sphere.wgsl and tube.wgsl: its half axis, radius and 1 / |h|^2,
// lights/capsule.wgsl); a point light has none.
struct LightShape {
    a: vec4<f32>,
    b: vec4<f32>,
}

// A light as one shading point sees it. `l` is L = p_light - p, in world space or in the
// point's local frame (t1, t2, n), whichever the shading mode uses; dist_sq = L.L; n_dot_l is n.L
// (unnormalized, or for unit L where inv_d is set, 1/|L|), and the range window.
// (No member name ends in a digit: naga_oil 0.23 then fails to find the member of a struct
// imported from another module, "invalid field accessor".)
struct LightSample {
    l: vec3<f32>,
    dist_sq: f32,
    n_dot_l: f32,
    inv_d: f32,
    window: f32,
}

struct Sums {
    spec: vec3<f32>,
    diff: vec3<f32>,
}

// Whether a point at squared distance d2 is beyond a light's range (its window is 0 there), so
// the per-light terms can be skipped; inv_range2 = 1 / range^2, 0 without a range.
fn out_of_range(d2: f32, inv_range2: f32) -> bool {
    return d2 * inv_range2 >= 1.0;
}

// KHR_lights_punctual's recommended window: clamp(1 - (d/range)^4, 0, 1)^2; 1 without a range
// (inv_range2 = 0), with no branch.
fn range_window(d2: f32, inv_range2: f32) -> f32 {
    let x = d2 * inv_range2;
    let f = clamp(1.0 - x * x, 0.0, 1.0);
    return f * f;
}
