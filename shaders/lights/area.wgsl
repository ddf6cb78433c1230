// What the one-sided planar lights of glTF's draft EXT_lights_area (lights/rect.wgsl,
// lights/disk.wgsl) share: a surface of uniform luminance (colour x intensity in cd/m^2) centred
// at the light's position, spanned by its shape entry's half axes a (shape.a.xyz) and b
// (shape.b.xyz), emitting towards -(a x b), with |a x b|^2 in shape.a.w; the range window on the distance to its centre (docs/method.md,
// §9); and its plane for the clustered loop. CPU twin: crates/ltc-render/src/lights/rect.rs,
// disk.rs and ltc_render::cpu.
#define_import_path ltc_render::lights::area

#import ltc_render::lights::{Light, LightShape, LightSample, out_of_range, range_window}
#import ltc_render::shading::{ShadingPoint, position_sample, sample_height}
#import ltc_render::clusters::{ClusterGrid, FroxelBox, LightVolume}

// The light at the shading point, as the shading mode needs it for its range (the distance to
// its centre), with a window of 1 where it can light the point and 0 where it cannot: a point
// behind the light's plane or in it (within 1e-4 of its distance: the light's own drawn surface,
// whose position carries the G-buffer's rounding), or one whose tangent plane has the whole light
// below it: the light's highest point is n.(c - p) + reach above that plane, `reach` being how far
// its surface extends from its centre along the normal (the type's: |n.a| + |n.b| for a
// rectangle, |(n.a, n.b)| for a disk).
fn area_light_sample(px: ShadingPoint, light: Light, shape: LightShape, reach: f32) -> LightSample {
    let c = light.position_range.xyz;
    var s = position_sample(px, c);
    let to_light = c - px.position;
    let normal = cross(shape.a.xyz, shape.b.xyz);
    let height = dot(to_light, normal);
    let in_front = height > 0.0 && height * height > 1e-8 * shape.a.w * s.dist_sq;
    let top = sample_height(px, s, to_light) + reach;
    s.window = select(0.0, 1.0, in_front && top > 0.0);
    return s;
}

// Whether the light reaches the point: it can light it, and its centre is within its range.
fn area_light_reaches(s: LightSample, light: Light) -> bool {
    return s.window > 0.0 && !out_of_range(s.dist_sq, light.intensity.w);
}

// The light's window where it reaches the point: KHR_lights_punctual's range window, of the
// distance to its centre.
fn area_light_window(s: LightSample, light: Light) -> f32 {
    return s.window * range_window(s.dist_sq, light.intensity.w);
}

// The light's volume for the light assignment: its range sphere around its centre (radius 0:
// unbounded), and its plane in view space: the centre, and the unit normal of the side it does
// not light.
fn area_light_volume(g: ClusterGrid, light: Light, shape: LightShape) -> LightVolume {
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
fn area_light_touches_froxel(f: FroxelBox, v: LightVolume) -> bool {
    let lo = vec3<f32>(f.lo.x, f.lo.y, -f.hi.z);
    let hi = vec3<f32>(f.hi.x, f.hi.y, -f.lo.z);
    let centre = 0.5 * (lo + hi);
    let radius = 0.5 * length(hi - lo) * 1.0001 + 1e-5;
    return dot(centre - v.shape[0].xyz, v.shape[1].xyz) < radius;
}
