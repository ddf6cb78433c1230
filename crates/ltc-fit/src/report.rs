//! Accuracy of a table as point lights see it: relL1 and peak ratio against the exact lobe,
//! on the nodes and between them, and an independent integral of the magnitudes.

use crate::lobe::Target;
use crate::optimize::peak_in_plane;
use crate::sampling::{hammersley, pdf_uniform, sample_uniform};
use crate::table::{Lobe, LtcSample, LtcTable};
use glam::DVec3;
use std::f64::consts::{FRAC_PI_2, PI};

/// Returns relL1 = ∫|n·D_LTC − B| / ∫B over the upper hemisphere, estimated with multiple
/// importance sampling of the target lobe, the LTC lobe and uniform directions (`n` of each), with
/// point sets independent of the fitter's.
///
/// ```
/// use ltc_fit::{lobe::Target, report::rel_l1, Lobe, Ltc, LtcSample};
/// // A cosine lobe against the Burley lobe of a smooth surface seen head-on: a few percent.
/// let t = Target::new(Lobe::Diffuse, 0.0, 1.0, 1e-4);
/// let (m, _) = t.magnitudes(8192);
/// let e = rel_l1(&t, &LtcSample { ltc: Ltc::IDENTITY, magnitude: m, fresnel: 0.0 }, 2048);
/// assert!(e > 0.0 && e < 0.1);
/// ```
pub fn rel_l1(target: &Target, sample: &LtcSample, n: u32) -> f64 {
    let ltc = sample.ltc;
    if !ltc.is_valid() {
        return f64::INFINITY;
    }
    let (mut num, mut den) = (0.0, 0.0);
    let third = 1.0 / 3.0;
    let mut add = |l: DVec3| {
        if l.z <= 0.0 {
            return;
        }
        let p = third * (target.pdf(l) + ltc.eval(l) + pdf_uniform(l));
        if p <= 0.0 {
            return;
        }
        let b = target.eval(l);
        let g = sample.magnitude * ltc.eval(l);
        num += (g - b).abs() / p;
        den += b / p;
    };
    for i in 0..n {
        add(target.sample(hammersley(i, n, (0.329, 0.127))));
        add(ltc.transform_forward(crate::sampling::sample_cosine(hammersley(i, n, (0.713, 0.541)))));
        add(sample_uniform(hammersley(i, n, (0.157, 0.883))));
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

/// Returns the peak of n·D_LTC over the peak of the exact lobe, in the plane of incidence.
pub fn peak_ratio(target: &Target, sample: &LtcSample) -> f64 {
    let ltc = sample.ltc;
    let g = sample.magnitude * peak_in_plane(|l| ltc.eval(l));
    let b = peak_in_plane(|l| target.eval(l));
    g / b
}

/// Computes the magnitude integrals by a quadrature that shares nothing with the fitter's
/// estimator: a midpoint rule over the half vector's spherical coordinates (specular, with the
/// polar angle remapped by θh = atan(α tan(sπ/2)) so the grid follows the lobe) or over the light
/// direction's (μ = cosθ, φ) (diffuse), `n × n` points.
pub fn magnitudes_by_quadrature(target: &Target, n: usize) -> (f64, f64) {
    let v = target.view;
    let (mut m, mut f) = (0.0, 0.0);
    let dphi = PI / n as f64; // half space y ≥ 0, doubled below
    for i in 0..n {
        let s = (i as f64 + 0.5) / n as f64;
        match target.lobe {
            Lobe::Specular => {
                let a = target.alpha;
                let tan_s = (s * FRAC_PI_2).tan();
                let th = (a * tan_s).atan();
                // dθh/ds
                let sec2 = 1.0 + tan_s * tan_s;
                let dth = a * FRAC_PI_2 * sec2 / (1.0 + a * a * tan_s * tan_s) / n as f64;
                for j in 0..n {
                    let phi = (j as f64 + 0.5) * dphi;
                    let h = DVec3::new(th.sin() * phi.cos(), th.sin() * phi.sin(), th.cos());
                    let vh = v.dot(h);
                    if vh <= 0.0 {
                        continue;
                    }
                    let l = 2.0 * vh * h - v;
                    let b = target.eval(l);
                    // dl = 4 (v·h) dh
                    let w = b * 4.0 * vh * th.sin() * dth * dphi * 2.0;
                    m += w;
                    f += w * crate::brdf::pow5_one_minus(vh);
                }
            }
            Lobe::Diffuse => {
                let mu = s;
                let st = (1.0 - mu * mu).max(0.0).sqrt();
                for j in 0..n {
                    let phi = (j as f64 + 0.5) * dphi;
                    let l = DVec3::new(st * phi.cos(), st * phi.sin(), mu);
                    m += target.eval(l) * (1.0 / n as f64) * dphi * 2.0;
                }
            }
        }
    }
    (m, f)
}

/// Accuracy at one point of the (roughness, view) domain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointError {
    /// Perceptual roughness.
    pub roughness: f64,
    /// View cosine.
    pub cos_theta: f64,
    /// Whether the point is a node of the table (else it lies between nodes).
    pub at_node: bool,
    /// relL1 of the interpolated lobe.
    pub rel_l1: f64,
    /// Peak of the interpolated lobe over the exact peak.
    pub peak_ratio: f64,
}

/// Lists points on the nodes and half-way between them (in table coordinates), restricted to a
/// roughness range and a maximum view angle in degrees.
pub fn evaluation_points(
    table: &LtcTable,
    roughness: (f64, f64),
    max_theta_deg: f64,
) -> Vec<(f64, f64, bool)> {
    let (nr, nt) = (table.n_roughness(), table.n_theta());
    let mut pts = vec![];
    let cos_max = max_theta_deg.to_radians().cos();
    for ti in 0..=2 * (nt - 1) {
        let x = ti as f64 / (2 * (nt - 1)) as f64;
        let c = (1.0 - x * x).max(crate::table::COS_THETA_MIN);
        if c < cos_max - 1e-12 {
            continue;
        }
        for ai in 0..=2 * (nr - 1) {
            let r = ai as f64 / (2 * (nr - 1)) as f64;
            if r < roughness.0 - 1e-12 || r > roughness.1 + 1e-12 {
                continue;
            }
            pts.push((r, c, ai % 2 == 0 && ti % 2 == 0));
        }
    }
    pts
}

/// Evaluates a table at points (roughness, cosθ, at_node), in parallel.
pub fn evaluate(table: &LtcTable, points: &[(f64, f64, bool)], samples: u32) -> Vec<PointError> {
    use rayon::prelude::*;
    points
        .par_iter()
        .map(|&(r, c, at_node)| {
            let target = Target::new(table.lobe(), r, c, table.alpha_min());
            let s = table.lookup(r, c);
            PointError {
                roughness: r,
                cos_theta: c,
                at_node,
                rel_l1: rel_l1(&target, &s, samples),
                peak_ratio: peak_ratio(&target, &s),
            }
        })
        .collect()
}

/// Mean, median, 90th percentile and max of a set of values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Arithmetic mean.
    pub mean: f64,
    /// 50th percentile.
    pub median: f64,
    /// 90th percentile.
    pub p90: f64,
    /// Largest value.
    pub max: f64,
}

/// Computes summary statistics; NaN in the input is treated as +∞.
///
/// ```
/// let s = ltc_fit::report::summarize(&[1.0, 2.0, 3.0, 4.0]);
/// assert_eq!(s.max, 4.0);
/// assert_eq!(s.mean, 2.5);
/// ```
pub fn summarize(values: &[f64]) -> Summary {
    let mut v: Vec<f64> = values.iter().map(|x| if x.is_nan() { f64::INFINITY } else { *x }).collect();
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return Summary { mean: 0.0, median: 0.0, p90: 0.0, max: 0.0 };
    }
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    Summary { mean: v.iter().sum::<f64>() / v.len() as f64, median: q(0.5), p90: q(0.9), max: v[v.len() - 1] }
}

/// Writes a heat map of a per-point value over the table's node grid: one cell per point of
/// [`evaluation_points`] on the full domain, roughness along x, view index along y, each cell
/// `scale` pixels wide, colours from black (0) through red and yellow to white (`max`).
pub fn heat_map(
    errors: &[PointError],
    table: &LtcTable,
    value: impl Fn(&PointError) -> f64,
    max: f64,
    scale: u32,
) -> image::RgbImage {
    let (nr, nt) = (2 * (table.n_roughness() - 1) + 1, 2 * (table.n_theta() - 1) + 1);
    let mut img = image::RgbImage::new(nr as u32 * scale, nt as u32 * scale);
    for e in errors {
        let ai = (e.roughness * (nr - 1) as f64).round() as u32;
        let x = (1.0 - e.cos_theta).max(0.0).sqrt();
        let ti = (x * (nt - 1) as f64).round() as u32;
        let t = (value(e) / max).clamp(0.0, 1.0);
        let px = image::Rgb([
            (255.0 * (3.0 * t).min(1.0)) as u8,
            (255.0 * (3.0 * t - 1.0).clamp(0.0, 1.0)) as u8,
            (255.0 * (3.0 * t - 2.0).clamp(0.0, 1.0)) as u8,
        ]);
        for dy in 0..scale {
            for dx in 0..scale {
                img.put_pixel(ai * scale + dx, ti * scale + dy, px);
            }
        }
    }
    img
}
