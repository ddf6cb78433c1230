// The spot light of KHR_lights_punctual: a point light inside a cone around its direction, with
// the specification's smooth angular attenuation (docs/method.md, §4). Its geometry at a shading
// point in each mode and its cone for the clustered loop. CPU twin:
// crates/ltc-render/src/lights/spot.rs.
//
// Its shape entry's first vec4 (its "cone"): xyz the direction it points along times the cone
// scale s = 1 / max(0.001, cos inner - cos outer), w the cone offset o = -cos(outer) s.
#define_import_path ltc_render::lights::spot

#import ltc_render::lights::{Light, LightShape, LightSample, out_of_range, range_window}
#import ltc_render::shading::{ShadingPoint, position_sample}
#import ltc_render::clusters::{ClusterGrid, FroxelBox, LightVolume}
#import ltc_render::ltc::LTC_HORIZON_MIN

// KHR_lights_punctual's spot attenuation, clamp(cos(theta) s + o, 0, 1)^2, for the vector from
// the light to the point and its inverse length; theta is the angle from the spot's axis.
fn spot_attenuation(cone: vec4<f32>, to_point: vec3<f32>, inv_d: f32) -> f32 {
    let a = clamp(dot(cone.xyz, to_point) * inv_d + cone.w, 0.0, 1.0);
    return a * a;
}

// The light at the shading point, as the shading mode needs it, with its cone's attenuation as
// the window.
fn spot_light_sample(px: ShadingPoint, light: Light, shape: LightShape) -> LightSample {
    let cone = shape.a;
    var s = position_sample(px, light.position_range.xyz);
    s.window = spot_attenuation(cone, px.position - light.position_range.xyz, inverseSqrt(s.dist_sq));
    return s;
}

// Whether the light reaches the point: in front of its horizon, within its range and inside its
// outer cone.
fn spot_light_reaches(s: LightSample, light: Light) -> bool {
    return s.n_dot_l > LTC_HORIZON_MIN && !out_of_range(s.dist_sq, light.intensity.w) && s.window > 0.0;
}

// The light's window where it reaches the point: the cone's attenuation times the range window.
fn spot_light_window(s: LightSample, light: Light) -> f32 {
    return s.window * range_window(s.dist_sq, light.intensity.w);
}

// The light's volume for the light assignment: the bounding sphere of the lit region (the cone
// cut by the range sphere), and the cone.
fn spot_light_volume(g: ClusterGrid, light: Light, shape: LightShape) -> LightVolume {
    let cone = shape.a;
    var v: LightVolume;
    let scale = length(cone.xyz);
    let axis = cone.xyz / scale;
    // o = -cos(outer) s.
    let cos_outer = clamp(-cone.w / scale, 0.0, 1.0);
    let sin_outer = sqrt(max(1.0 - cos_outer * cos_outer, 0.0));
    let r = light.position_range.w;
    v.bound = light.position_range;
    if r > 0.0 {
        // The smallest sphere around the cone of slant length r: through the apex and the
        // cap's rim for a narrow cone (outer <= 45 degrees), around the cap's disc for a wide
        // one; both hold the spherical cap too.
        if cos_outer >= 0.70710678 {
            let radius = r / (2.0 * cos_outer);
            v.bound = vec4<f32>(light.position_range.xyz + axis * radius, radius);
        } else {
            v.bound = vec4<f32>(light.position_range.xyz + axis * (r * cos_outer), r * sin_outer);
        }
    }
    // The cone in view space: apex and range, unit axis and cos(outer).
    v.shape[0] = vec4<f32>((g.view * vec4<f32>(light.position_range.xyz, 1.0)).xyz, r);
    v.shape[1] = vec4<f32>((g.view * vec4<f32>(axis, 0.0)).xyz, cos_outer);
    return v;
}

// Whether the light's cone can reach a froxel: the froxel's bounding sphere against the cone
// (the sphere-cone test of Wronski 2016, conservative), past the apex and within the range.
fn spot_light_touches_froxel(f: FroxelBox, v: LightVolume) -> bool {
    let apex = v.shape[0].xyz;
    let range = v.shape[0].w;
    let axis = v.shape[1].xyz;
    let cos_outer = v.shape[1].w;
    let sin_outer = sqrt(max(1.0 - cos_outer * cos_outer, 0.0));
    // Back to view space (z negative in front of the camera).
    let lo = vec3<f32>(f.lo.x, f.lo.y, -f.hi.z);
    let hi = vec3<f32>(f.hi.x, f.hi.y, -f.lo.z);
    let centre = 0.5 * (lo + hi);
    let radius = 0.5 * length(hi - lo) * 1.0001 + 1e-5;
    let d = centre - apex;
    let d2 = dot(d, d);
    let along = dot(d, axis);
    let across = sqrt(max(d2 - along * along, 0.0));
    // The distance from the sphere's centre to the cone's side (negative inside).
    let to_side = cos_outer * across - along * sin_outer;
    let beyond = range > 0.0 && along > radius + range;
    return !(to_side > radius || beyond || along < -radius);
}
