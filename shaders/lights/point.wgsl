// The point light of KHR_lights_punctual: colour x intensity in candela, E = I/d^2, with the
// range window (docs/method.md, §4). Its geometry at a shading point in each mode and its volume
// for the clustered loop. CPU twin: crates/ltc-render/src/lights/point.rs.
#define_import_path ltc_render::lights::point

#import ltc_render::lights::{Light, LightSample, out_of_range, range_window}
#import ltc_render::shading::{ShadingPoint, position_sample}
#import ltc_render::clusters::LightVolume
#import ltc_render::ltc::LTC_HORIZON_MIN

// The light at the shading point, as the shading mode needs it (its window is set once it is
// known to reach the point).
fn point_light_sample(px: ShadingPoint, light: Light) -> LightSample {
    return position_sample(px, light.position_range.xyz);
}

// Whether the light reaches the point: in front of its horizon (the LTC lobe leaks below it; a
// light within LTC_HORIZON_MIN of the tangent plane is not shaded, so no term is inf or NaN)
// and within its range.
fn point_light_reaches(s: LightSample, light: Light) -> bool {
    return s.n_dot_l > LTC_HORIZON_MIN && !out_of_range(s.dist_sq, light.intensity.w);
}

// The light's window where it reaches the point: KHR_lights_punctual's range window.
fn point_light_window(s: LightSample, light: Light) -> f32 {
    return range_window(s.dist_sq, light.intensity.w);
}

// The light's volume for the light assignment: its range sphere (radius 0: unbounded).
fn point_light_volume(light: Light) -> LightVolume {
    var v: LightVolume;
    v.bound = light.position_range;
    return v;
}
