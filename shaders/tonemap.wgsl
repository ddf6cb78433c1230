// Named tone maps for the display target (TONEMAP_* codes: ltc_render::ToneMap). No bindings.
#define_import_path ltc_render::tonemap

#import ltc_render::constants::{TONEMAP_REINHARD, TONEMAP_ACES, TONEMAP_CLAMP}

// Reinhard 2002, x / (1 + x), per channel.
fn tonemap_reinhard(x: vec3<f32>) -> vec3<f32> {
    return x / (vec3<f32>(1.0) + x);
}

// Narkowicz 2015's fit of the ACES filmic curve.
fn tonemap_aces(x: vec3<f32>) -> vec3<f32> {
    let a = 2.51;
    let b = 0.03;
    let c = 2.43;
    let d = 0.59;
    let e = 0.14;
    return clamp((x * (a * x + b)) / (x * (c * x + d) + e), vec3<f32>(0.0), vec3<f32>(1.0));
}

fn tonemap(x: vec3<f32>, op: u32) -> vec3<f32> {
    switch op {
        case TONEMAP_REINHARD: { return tonemap_reinhard(x); }
        case TONEMAP_ACES: { return tonemap_aces(x); }
        case TONEMAP_CLAMP, default: { return clamp(x, vec3<f32>(0.0), vec3<f32>(1.0)); }
    }
}
