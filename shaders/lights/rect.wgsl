// The rectangle light of glTF's draft EXT_lights_area: a one-sided rectangle of uniform
// luminance emitting towards its local -Z (docs/method.md, §9); what the planar lights share is
// lights/area.wgsl. Its reach along a normal and its term (the shading mode's integral over it:
// shading.wgsl's shade_rect_area). CPU twin: crates/ltc-render/src/lights/rect.rs.
//
// Its shape entry: a.xyz its half axis along the width (local +X), b.xyz along the height
// (local +Y); a x b points along its local +Z, away from the side it lights; a.w is |a x b|^2.
#define_import_path ltc_render::lights::rect

#import ltc_render::lights::{Light, LightShape, LightSample, Sums}
#import ltc_render::shading::{ShadingPoint, shade_rect_area}
#import ltc_render::lights::area::area_light_sample

// The light at the shading point (area_light_sample): its corners reach |n.a| + |n.b| from its
// centre along n.
fn rect_light_sample(px: ShadingPoint, light: Light, shape: LightShape) -> LightSample {
    let reach = abs(dot(px.n, shape.a.xyz)) + abs(dot(px.n, shape.b.xyz));
    return area_light_sample(px, light, shape, reach);
}

// The term of a light that reaches the point, with its window.
fn shade_rect_light(px: ShadingPoint, s: LightSample, light: Light, shape: LightShape, acc: ptr<function, Sums>) {
    shade_rect_area(px, light.position_range.xyz, shape.a.xyz, shape.b.xyz, light.intensity.xyz * s.window, acc);
}
