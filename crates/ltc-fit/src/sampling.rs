//! Deterministic quasi-random direction sets for the fitter and the accuracy report.
//!
//! Every lobe here is symmetric under y → −y, so samplers draw only the half space y ≥ 0 and
//! return the *full-domain* density: then `mean(f / pdf)` still estimates the integral over the
//! whole upper hemisphere.

use crate::brdf::d_ggx;
use glam::DVec3;
use std::f64::consts::PI;

/// Returns the Van der Corput radical inverse in base 2.
pub fn radical_inverse_2(i: u32) -> f64 {
    f64::from(i.reverse_bits()) * (1.0 / 4_294_967_296.0)
}

/// Returns the i-th point of an n-point Hammersley set, shifted by `offset` (a Cranley–Patterson
/// rotation, so that independent sets can be drawn).
pub fn hammersley(i: u32, n: u32, offset: (f64, f64)) -> (f64, f64) {
    let u = ((f64::from(i) + 0.5) / f64::from(n) + offset.0).fract();
    let v = (radical_inverse_2(i) + offset.1).fract();
    (u, v)
}

/// A direction of the half space y ≥ 0 for azimuth parameter `u` in [0, 1).
fn azimuth(u: f64) -> (f64, f64) {
    let phi = PI * u;
    (phi.cos(), phi.sin())
}

/// Draws a cosine-weighted hemisphere sample; density cosθ/π.
pub fn sample_cosine(u: (f64, f64)) -> DVec3 {
    let r = u.0.sqrt();
    let (c, s) = azimuth(u.1);
    DVec3::new(r * c, r * s, (1.0 - u.0).max(0.0).sqrt())
}

/// Returns the density of [`sample_cosine`].
pub fn pdf_cosine(l: DVec3) -> f64 {
    l.z.max(0.0) / PI
}

/// Draws a uniform hemisphere sample; density 1/(2π).
pub fn sample_uniform(u: (f64, f64)) -> DVec3 {
    let z = u.0;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (c, s) = azimuth(u.1);
    DVec3::new(r * c, r * s, z)
}

/// Returns the density of [`sample_uniform`] on the upper hemisphere.
pub fn pdf_uniform(l: DVec3) -> f64 {
    if l.z > 0.0 {
        0.5 / PI
    } else {
        0.0
    }
}

/// Draws a GGX half vector with density D(h)(n·h) and reflects `v` about it: l = 2(v·h)h − v.
/// May fall below the horizon (then the caller drops it; it still counts in n).
pub fn sample_ggx_reflection(v: DVec3, alpha: f64, u: (f64, f64)) -> DVec3 {
    // tan²θh = α² u / (1 − u) inverts the GGX CDF.
    let t2 = alpha * alpha * u.0 / (1.0 - u.0).max(1e-300);
    let cos_h = 1.0 / (1.0 + t2).sqrt();
    let sin_h = (1.0 - cos_h * cos_h).max(0.0).sqrt();
    let (c, s) = azimuth(u.1);
    let h = DVec3::new(sin_h * c, sin_h * s, cos_h);
    2.0 * v.dot(h) * h - v
}

/// Returns the density of [`sample_ggx_reflection`]: D(h)(n·h) / (4 v·h).
pub fn pdf_ggx_reflection(v: DVec3, l: DVec3, alpha: f64) -> f64 {
    let h = (v + l).normalize_or_zero();
    let vh = v.dot(h);
    if vh <= 0.0 || h.z <= 0.0 {
        return 0.0;
    }
    d_ggx(h.z, alpha) * h.z / (4.0 * vh)
}
