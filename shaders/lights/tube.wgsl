// The tube light: a capsule, a cylinder of length l and radius r with hemispherical caps,
// emitting uniform luminance outwards from its whole surface (docs/method.md, §10); what it
// shares with the sphere is lights/capsule.wgsl. Its sample and its term (the shading mode's
// integral over it: shading.wgsl's shade_tube_area). CPU twin: crates/ltc-render/src/lights/tube.rs.
//
// Its shape entry: a.xyz its half axis (unit axis times l / 2), a.w its radius, b.w 1 / |a.xyz|^2
// (0 for a tube of length 0).
#define_import_path ltc_render::lights::tube

#import ltc_render::lights::{Light, LightShape, LightSample, Sums}
#import ltc_render::shading::{ShadingPoint, shade_tube_area}
#import ltc_render::lights::capsule::capsule_light_sample

// The light at the shading point (capsule_light_sample).
fn tube_light_sample(px: ShadingPoint, light: Light, shape: LightShape) -> LightSample {
    return capsule_light_sample(px, light, shape.a.xyz, shape.b.w, shape.a.w);
}

// The term of a light that reaches the point, with its window.
fn shade_tube_light(px: ShadingPoint, s: LightSample, light: Light, shape: LightShape, acc: ptr<function, Sums>) {
    shade_tube_area(px, light.position_range.xyz, shape.a.xyz, shape.a.w, light.intensity.xyz * s.window, acc);
}
