// The lights of KHR_lights_punctual (point, spot, directional: colour, intensity in candela or
// illuminance in lux, optional range, spot cones) as the shaders see them, the range window and
// the spot attenuation (docs/method.md, §4). No bindings.
//
// A light's type is not stored: a light set keeps its lights in type order (LIGHT_POINT,
// LIGHT_SPOT, LIGHT_DIRECTIONAL) and each loop runs over one type's range of indices. What a
// point light does not need, the direction and the spot cone, is a second array beside the
// lights (one vec4 per light, same index), which the point lights' loop never reads.

struct Light {
    // xyz position, w range (0: unbounded), for the light assignment
    position_range: vec4<f32>,
    // xyz linear colour times intensity (candela; lux for a directional light), w 1 / range^2
    // (0: unbounded)
    intensity: vec4<f32>,
}

// The direction array's entry of a light ("cone"): spot: xyz the direction it points along
// times the cone scale s, w the cone offset o; directional: xyz the unit direction it shines
// along; point: unused.

// A light as one shading point sees it. `l` is L = p_light - p, in world space or in the
// point's local frame (t1, t2, n), whichever the shading mode uses; d2 = L.L; n_dot_l is n.L
// (unnormalized, or for unit L where inv_d is set, 1/|L|), and the range window.
struct LightSample {
    l: vec3<f32>,
    d2: f32,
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

// KHR_lights_punctual's spot attenuation, clamp(cos(theta) s + o, 0, 1)^2, for the vector from
// the light to the point and its inverse length; theta is the angle from the spot's axis.
fn spot_attenuation(cone: vec4<f32>, to_point: vec3<f32>, inv_d: f32) -> f32 {
    let a = clamp(dot(cone.xyz, to_point) * inv_d + cone.w, 0.0, 1.0);
    return a * a;
}
