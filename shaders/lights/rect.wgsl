// The rectangle light of glTF's draft EXT_lights_area: a one-sided rectangle of uniform
// luminance (colour x intensity in cd/m^2) emitting towards its local -Z, with the range window
// on the distance to its centre (docs/method.md, §9). Its geometry at a shading point, its term
// (the shading mode's integral over it: shading.wgsl's shade_rect_area) and its plane for
// the clustered loop. CPU twin: crates/ltc-render/src/lights/rect.rs.
//
// Its shape entry: a.xyz its half axis along the width (local +X), b.xyz along the height
// (local +Y); a x b points along its local +Z, away from the side it lights.
#define_import_path ltc_render::lights::rect

#import ltc_render::lights::{Light, LightShape, LightSample, Sums, out_of_range, range_window}
#import ltc_render::shading::{ShadingPoint, position_sample, shade_rect_area}
#import ltc_render::clusters::{ClusterGrid, FroxelBox, LightVolume}

// The light at the shading point, as the shading mode needs it for its range (the distance to
// its centre), with a window of 1 where it can light the point and 0 where it cannot: a point
// behind the light's plane or in it (within 1e-4 of its distance: the light's own drawn surface,
// whose position carries the G-buffer's rounding), or one whose tangent plane has the whole light
// below it (its lowest corner is n.(c - p) - |n.a| - |n.b| above the plane).
fn rect_light_sample(px: ShadingPoint, light: Light, shape: LightShape) -> LightSample {
    let c = light.position_range.xyz;
    var s = position_sample(px, c);
    let to_light = c - px.position;
    let normal = cross(shape.a.xyz, shape.b.xyz);
    let height = dot(to_light, normal);
    let in_front = height > 0.0 && height * height > 1e-8 * dot(normal, normal) * dot(to_light, to_light);
    let top = dot(px.n, to_light) + abs(dot(px.n, shape.a.xyz)) + abs(dot(px.n, shape.b.xyz));
    s.window = select(0.0, 1.0, in_front && top > 0.0);
    return s;
}

// Whether the light reaches the point: it can light it, and its centre is within its range.
fn rect_light_reaches(s: LightSample, light: Light) -> bool {
    return s.window > 0.0 && !out_of_range(s.dist_sq, light.intensity.w);
}

// The light's window where it reaches the point: KHR_lights_punctual's range window, of the
// distance to its centre.
fn rect_light_window(s: LightSample, light: Light) -> f32 {
    return s.window * range_window(s.dist_sq, light.intensity.w);
}

// The term of a light that reaches the point, with its window.
fn shade_rect_light(px: ShadingPoint, s: LightSample, light: Light, shape: LightShape, acc: ptr<function, Sums>) {
    shade_rect_area(px, light.position_range.xyz, shape.a.xyz, shape.b.xyz, light.intensity.xyz * s.window, acc);
}

// The light's volume for the light assignment: its range sphere around its centre (radius 0:
// unbounded), and its plane in view space: the centre, and the unit normal of the side it does
// not light.
fn rect_light_volume(g: ClusterGrid, light: Light, shape: LightShape) -> LightVolume {
    var v: LightVolume;
    v.bound = light.position_range;
    // A light of zero size has no normal (and lights nothing): z is then 0.
    let n = cross(shape.a.xyz, shape.b.xyz);
    let z = n * inverseSqrt(max(dot(n, n), 1e-30));
    v.shape[0] = vec4<f32>((g.view * vec4<f32>(light.position_range.xyz, 1.0)).xyz, 0.0);
    v.shape[1] = vec4<f32>((g.view * vec4<f32>(z, 0.0)).xyz, 0.0);
    return v;
}

// Whether some of a froxel is in front of the light's plane: its bounding sphere is not
// entirely on the side the light does not light (conservative).
fn rect_light_touches_froxel(f: FroxelBox, v: LightVolume) -> bool {
    let lo = vec3<f32>(f.lo.x, f.lo.y, -f.hi.z);
    let hi = vec3<f32>(f.hi.x, f.hi.y, -f.lo.z);
    let centre = 0.5 * (lo + hi);
    let radius = 0.5 * length(hi - lo) * 1.0001 + 1e-5;
    return dot(centre - v.shape[0].xyz, v.shape[1].xyz) < radius;
}
