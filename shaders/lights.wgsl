// Point lights (KHR_lights_punctual: colour, intensity in candela, optional range) as the
// shaders see them, and the range window. No bindings.

struct Light {
    // xyz position, w range (0: unbounded)
    position_range: vec4<f32>,
    // xyz linear colour times intensity in candela, w unused
    intensity: vec4<f32>,
}

// A light as one shading point sees it, once it reaches the point: L = p_light - p
// (unnormalized), d2 = L.L, n.L (unnormalized, > 0) and the range window.
struct LightSample {
    l: vec3<f32>,
    d2: f32,
    n_dot_l: f32,
    window: f32,
}

struct Sums {
    spec: vec3<f32>,
    diff: vec3<f32>,
}

// Whether a point at squared distance d2 is beyond a light's range (its window is 0 there), so
// the per-light terms can be skipped.
fn out_of_range(d2: f32, range: f32) -> bool {
    return range > 0.0 && d2 >= range * range;
}

// KHR_lights_punctual's recommended window: clamp(1 - (d/range)^4, 0, 1)^2; 1 without a range.
fn range_window(d2: f32, range: f32) -> f32 {
    if range <= 0.0 {
        return 1.0;
    }
    let r2 = d2 / (range * range);
    let f = clamp(1.0 - r2 * r2, 0.0, 1.0);
    return f * f;
}

