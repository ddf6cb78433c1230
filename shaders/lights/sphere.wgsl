// The sphere light: a ball of radius r emitting uniform luminance outwards from its surface
// (docs/method.md, §10); what it shares with the tube is lights/capsule.wgsl. Its sample and its
// term (the shading mode's integral over it: shading.wgsl's shade_sphere_area). CPU twin:
// crates/ltc-render/src/lights/sphere.rs.
//
// Its shape entry: a.w its radius (a.xyz 0).
#define_import_path ltc_render::lights::sphere

#import ltc_render::lights::{Light, LightShape, LightSample, Sums}
#import ltc_render::shading::{ShadingPoint, position_sample, shade_sphere_area}
#import ltc_render::lights::capsule::capsule_light_window

// The light at the shading point: capsule_light_sample's of length 0, whose segment is its
// centre, so that its squared distance to the segment is the sample's (in the pixel's local frame
// in LTC mode: no second one in world space).
fn sphere_light_sample(px: ShadingPoint, light: Light, shape: LightShape) -> LightSample {
    let c = light.position_range.xyz;
    let s = position_sample(px, c);
    let r = shape.a.w;
    return capsule_light_window(px, s, c - px.position, s.dist_sq, r, r);
}

// The term of a light that reaches the point, with its window.
fn shade_sphere_light(px: ShadingPoint, s: LightSample, light: Light, shape: LightShape, acc: ptr<function, Sums>) {
    shade_sphere_area(px, light.position_range.xyz, shape.a.w, light.intensity.xyz * s.window, acc);
}
