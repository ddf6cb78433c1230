// The directional light of KHR_lights_punctual: colour x illuminance in lux along a direction,
// no falloff, no range (docs/method.md, §4). Its geometry at a shading point in each mode; not
// clustered, so it has no volume. CPU twin: crates/ltc-render/src/lights/directional.rs.
//
// Its shape entry's first vec4: xyz the unit direction it shines along.
#define_import_path ltc_render::lights::directional

#import ltc_render::lights::{Light, LightShape, LightSample, out_of_range}
#import ltc_render::shading::{ShadingPoint, direction_sample}
#import ltc_render::ltc::LTC_HORIZON_MIN

// The light at the shading point: its direction as a light at distance 1, so that the point
// light's terms give E = illuminance; its window is 1.
fn directional_light_sample(px: ShadingPoint, shape: LightShape) -> LightSample {
    return direction_sample(px, shape.a.xyz);
}

// Whether the light reaches the point: in front of its horizon. Its range test always passes
// (a directional light has none: 1 / range^2 is 0), and is kept for what it reads: with the
// record's intensity read before the branch, a group's four records load together, one wait per
// group; without it the compiler moves that load into each light's branch, one wait per light
// (the ISA report's scalar-memory waits), for one VALU instruction saved.
fn directional_light_reaches(s: LightSample, light: Light) -> bool {
    return s.n_dot_l > LTC_HORIZON_MIN && !out_of_range(s.dist_sq, light.intensity.w);
}
