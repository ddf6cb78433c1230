// BRDF terms of the chapter (Eqs. 4-10), one function each; CPU twins in ltc-fit/src/brdf.rs.
// Roughness r is perceptual, alpha = max(r^2, ALPHA_MIN). No bindings.
#define_import_path ltc_render::brdf

const PI: f32 = 3.14159265358979;
const ALPHA_MIN: f32 = 1e-4;

fn alpha_from_roughness(roughness: f32) -> f32 {
    let r = clamp(roughness, 0.0, 1.0);
    return max(r * r, ALPHA_MIN);
}

// (1 - x)^5, written out.
fn pow5_one_minus(x: f32) -> f32 {
    let m = clamp(1.0 - x, 0.0, 1.0);
    let m2 = m * m;
    return m2 * m2 * m;
}

// GGX / Trowbridge-Reitz NDF - Walter et al. 2007; chapter Eq. 4.
// Written with |n x h|^2 = 1 - (n.h)^2 (Filament), which keeps f32 precision near the peak.
fn d_ggx(n_dot_h: f32, n_cross_h: vec3<f32>, alpha: f32) -> f32 {
    let one_minus_nh2 = dot(n_cross_h, n_cross_h);
    let a = n_dot_h * alpha;
    let k = alpha / (one_minus_nh2 + a * a);
    return k * k * (1.0 / PI);
}

// Visibility G2 / (4 (n.v)(n.l)) with height-correlated Smith G2 - Heitz 2014; chapter Eqs. 7-8.
fn v_smith_ggx_correlated(n_dot_v: f32, n_dot_l: f32, alpha: f32) -> f32 {
    let a2 = alpha * alpha;
    let sv = sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
    let sl = sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
    return 0.5 / (n_dot_l * sv + n_dot_v * sl);
}

// Schlick's Fresnel - Schlick 1994; chapter Eq. 6 (5th power on (1 - v.h)).
fn fresnel_schlick(f0: vec3<f32>, v_dot_h: f32) -> vec3<f32> {
    return f0 + (vec3<f32>(1.0) - f0) * pow5_one_minus(v_dot_h);
}

// Burley's F_D90 - Burley 2012; chapter Eq. 10, with the perceptual roughness.
fn burley_f90(roughness: f32, l_dot_h: f32) -> f32 {
    return 0.5 + 2.0 * roughness * l_dot_h * l_dot_h;
}

// Burley diffuse divided by the diffuse colour - chapter Eq. 9.
fn diffuse_burley(n_dot_v: f32, n_dot_l: f32, l_dot_h: f32, roughness: f32) -> f32 {
    let f90 = burley_f90(roughness, l_dot_h);
    let light = 1.0 + (f90 - 1.0) * pow5_one_minus(n_dot_l);
    let view = 1.0 + (f90 - 1.0) * pow5_one_minus(n_dot_v);
    return light * view * (1.0 / PI);
}
