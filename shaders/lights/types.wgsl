// The light types, listed once for the shaders (Rust: LightType in crates/ltc-render/src/lights):
// each function hands a light to its type's module in lights/ by its LIGHT_* code. The loops call
// them with a constant code, so each type's loop compiles to its own module's code only.
#define_import_path ltc_render::lights::types

#import ltc_render::constants::{LIGHT_POINT, LIGHT_SPOT, LIGHT_RECT, LIGHT_DISK, LIGHT_SPHERE, LIGHT_TUBE, LIGHT_DIRECTIONAL}
#import ltc_render::lights::{Light, LightShape, LightSample, Sums}
#import ltc_render::shading::ShadingPoint
#import ltc_render::clusters::{ClusterGrid, FroxelBox, LightVolume}
#import ltc_render::lights::point::{point_light_sample, point_light_reaches, point_light_window, point_light_volume}
#import ltc_render::lights::spot::{spot_light_sample, spot_light_reaches, spot_light_window, spot_light_volume, spot_light_touches_froxel}
#import ltc_render::lights::area::{area_light_volume, area_light_touches_froxel}
#import ltc_render::lights::rect::{rect_light_sample, shade_rect_light}
#import ltc_render::lights::disk::{disk_light_sample, shade_disk_light}
#import ltc_render::lights::sphere::{sphere_light_sample, shade_sphere_light}
#import ltc_render::lights::tube::{tube_light_sample, shade_tube_light}
#import ltc_render::lights::directional::{directional_light_sample, directional_light_reaches}

// Whether lights of the type read their shape entry (the array beside the lights).
fn light_reads_shape(kind: u32) -> bool {
    return kind != LIGHT_POINT;
}

// The types come in two families, each with its own functions below and its own loop in
// lighting.wgsl: the punctual lights (point, spot, directional), whose term is the shading mode's
// shade_light, and the area lights (rect, disk, sphere, tube), whose term is an integral over the
// light (shade_area_light). A loop calls its family's functions only: a compiler that inlines
// every call before it folds the constant code (Mesa's) then never copies one family's code into
// the other's loop, and each pipeline compiles in a fraction of the time.

// A punctual light at the shading point, as the shading mode needs it: for the types with a cone,
// its attenuation is the window so far.
fn punctual_light_at_point(kind: u32, px: ShadingPoint, light: Light, shape: LightShape) -> LightSample {
    if kind == LIGHT_SPOT {
        return spot_light_sample(px, light, shape);
    }
    if kind == LIGHT_DIRECTIONAL {
        return directional_light_sample(px, shape);
    }
    return point_light_sample(px, light);
}

// Whether a punctual light reaches the shading point.
fn punctual_light_reaches(kind: u32, s: LightSample, light: Light) -> bool {
    if kind == LIGHT_SPOT {
        return spot_light_reaches(s, light);
    }
    if kind == LIGHT_DIRECTIONAL {
        return directional_light_reaches(s, light);
    }
    return point_light_reaches(s, light);
}

// A reaching punctual light's sample with its final window.
fn punctual_light_windowed(kind: u32, s: LightSample, light: Light) -> LightSample {
    var w = s;
    if kind == LIGHT_SPOT {
        w.window = spot_light_window(s, light);
    } else if kind == LIGHT_POINT {
        w.window = point_light_window(s, light);
    }
    return w;
}

// An area light at the shading point, as the shading mode needs it, with whether it can light
// the point as its window so far.
fn area_light_at_point(kind: u32, px: ShadingPoint, light: Light, shape: LightShape) -> LightSample {
    if kind == LIGHT_RECT {
        return rect_light_sample(px, light, shape);
    }
    if kind == LIGHT_DISK {
        return disk_light_sample(px, light, shape);
    }
    if kind == LIGHT_SPHERE {
        return sphere_light_sample(px, light, shape);
    }
    return tube_light_sample(px, light, shape);
}

// The term of a reaching area light (area_light_reaches; with area_light_window), into the sums.
fn shade_area_light(kind: u32, px: ShadingPoint, s: LightSample, light: Light, shape: LightShape, acc: ptr<function, Sums>) {
    if kind == LIGHT_RECT {
        shade_rect_light(px, s, light, shape, acc);
    } else if kind == LIGHT_DISK {
        shade_disk_light(px, s, light, shape, acc);
    } else if kind == LIGHT_SPHERE {
        shade_sphere_light(px, s, light, shape, acc);
    } else if kind == LIGHT_TUBE {
        shade_tube_light(px, s, light, shape, acc);
    }
}

// A clustered light's volume for the light assignment.
fn light_volume(kind: u32, g: ClusterGrid, light: Light, shape: LightShape) -> LightVolume {
    switch kind {
        case LIGHT_SPOT: { return spot_light_volume(g, light, shape); }
        case LIGHT_RECT, LIGHT_DISK: { return area_light_volume(g, light, shape); }
        case LIGHT_POINT, LIGHT_SPHERE, LIGHT_TUBE, default: { return point_light_volume(light); }
    }
}

// Whether a clustered light's own shape, inside its bounding sphere, can reach a froxel.
fn light_touches_froxel(kind: u32, f: FroxelBox, v: LightVolume) -> bool {
    switch kind {
        case LIGHT_SPOT: { return spot_light_touches_froxel(f, v); }
        case LIGHT_RECT, LIGHT_DISK: { return area_light_touches_froxel(f, v); }
        case LIGHT_POINT, LIGHT_SPHERE, LIGHT_TUBE, default: { return true; }
    }
}
