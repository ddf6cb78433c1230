//! The microfacet BRDF of the chapter (Eqs. 2–10), one function per term.
//!
//! Conventions, shared with the WGSL twins in `shaders/brdf.wgsl`:
//! - `roughness` is the perceptual roughness r (glTF `roughnessFactor`); α = max(r², [`ALPHA_MIN`]).
//! - cosines are clamped by the caller's geometry: a term returns 0 where its χ⁺ factor is 0,
//!   and never NaN or infinity, for any r in [0, 1] and any cosine in [-1, 1].

use glam::DVec3;
use std::f64::consts::PI;

/// Smallest α the model uses. r = 0 would make D a Dirac delta; α = 1e-4 (r = 0.01) keeps the
/// peak of D at 1/(πα²) ≈ 3.2e7, well inside f32 range on the GPU.
pub const ALPHA_MIN: f64 = 1e-4;

/// Returns α = max(r², `ALPHA_MIN`): the perceptual-to-linear roughness remapping
/// (docs/method.md, §1).
///
/// ```
/// assert_eq!(ltc_fit::brdf::alpha_from_roughness(0.5), 0.25);
/// assert_eq!(ltc_fit::brdf::alpha_from_roughness(0.0), ltc_fit::brdf::ALPHA_MIN);
/// ```
pub fn alpha_from_roughness(roughness: f64) -> f64 {
    let r = roughness.clamp(0.0, 1.0);
    (r * r).max(ALPHA_MIN)
}

/// Returns (1 − x)⁵, written out so that it rounds the same way in every build.
pub fn pow5_one_minus(x: f64) -> f64 {
    let m = (1.0 - x).clamp(0.0, 1.0);
    let m2 = m * m;
    m2 * m2 * m
}

/// Returns the GGX / Trowbridge-Reitz normal distribution — Walter et al. 2007; chapter Eq. 4
/// (χ⁺ of Eq. 5). D(h) = α² / (π ((n·h)²(α² − 1) + 1)²).
///
/// ```
/// use ltc_fit::brdf::d_ggx;
/// // At h = n the peak is 1/(πα²).
/// assert!((d_ggx(1.0, 0.5) - 1.0 / (std::f64::consts::PI * 0.25)).abs() < 1e-12);
/// ```
pub fn d_ggx(n_dot_h: f64, alpha: f64) -> f64 {
    if n_dot_h <= 0.0 {
        return 0.0;
    }
    let a2 = alpha * alpha;
    let c = n_dot_h.min(1.0);
    let k = c * c * (a2 - 1.0) + 1.0;
    a2 / (PI * k * k)
}

/// Computes Smith Λ for GGX — chapter Eq. 8: Λ(m) = (−1 + √(1 + α² tan²θm)) / 2.
/// Returns +∞ on the horizon (θm = 90°), where G2 goes to 0.
///
/// ```
/// assert_eq!(ltc_fit::brdf::smith_lambda(1.0, 0.3), 0.0);
/// ```
pub fn smith_lambda(cos_theta: f64, alpha: f64) -> f64 {
    if cos_theta <= 0.0 {
        return f64::INFINITY;
    }
    let c = cos_theta.min(1.0);
    let c2 = c * c;
    let a2 = alpha * alpha;
    // √(1 + α² tan²θ) = √(c² + α²(1 − c²)) / c, stable near c = 1.
    ((c2 + a2 * (1.0 - c2)).sqrt() / c - 1.0) * 0.5
}

/// Computes the height-correlated Smith masking-shadowing — Heitz 2014; chapter Eq. 7:
/// G2 = χ⁺(v·h) χ⁺(l·h) / (1 + Λ(v) + Λ(l)), evaluated in the form
/// 2 (n·v)(n·l) / ((n·l)√((n·v)² + α²(1−(n·v)²)) + (n·v)√((n·l)² + α²(1−(n·l)²))),
/// which is algebraically the same and has no 0·∞ on the horizon.
///
/// ```
/// let g = ltc_fit::brdf::smith_g2_height_correlated(0.5, 0.7, 0.4);
/// assert!(g > 0.0 && g <= 1.0);
/// ```
pub fn smith_g2_height_correlated(n_dot_v: f64, n_dot_l: f64, alpha: f64) -> f64 {
    if n_dot_v <= 0.0 || n_dot_l <= 0.0 {
        return 0.0;
    }
    let (cv, cl) = (n_dot_v.min(1.0), n_dot_l.min(1.0));
    let a2 = alpha * alpha;
    let sv = (cv * cv + a2 * (1.0 - cv * cv)).sqrt();
    let sl = (cl * cl + a2 * (1.0 - cl * cl)).sqrt();
    (2.0 * cv * cl / (cl * sv + cv * sl)).min(1.0)
}

/// Returns the visibility term V = G2 / (4 (n·v)(n·l)) of Eq. 2
/// (Filament's `V_SmithGGXCorrelated`):
/// 0.5 / ((n·l)√((n·v)² + α²(1−(n·v)²)) + (n·v)√((n·l)² + α²(1−(n·l)²))).
///
/// ```
/// use ltc_fit::brdf::{smith_g2_height_correlated, visibility_smith_ggx_correlated};
/// let (v, l, a) = (0.6, 0.8, 0.3);
/// let g = smith_g2_height_correlated(v, l, a);
/// assert!((visibility_smith_ggx_correlated(v, l, a) - g / (4.0 * v * l)).abs() < 1e-12);
/// ```
pub fn visibility_smith_ggx_correlated(n_dot_v: f64, n_dot_l: f64, alpha: f64) -> f64 {
    if n_dot_v <= 0.0 || n_dot_l <= 0.0 {
        return 0.0;
    }
    let (cv, cl) = (n_dot_v.min(1.0), n_dot_l.min(1.0));
    let a2 = alpha * alpha;
    let sv = (cv * cv + a2 * (1.0 - cv * cv)).sqrt();
    let sl = (cl * cl + a2 * (1.0 - cl * cl)).sqrt();
    0.5 / (cl * sv + cv * sl)
}

/// Returns Schlick's Fresnel approximation — Schlick 1994; chapter Eq. 6 (with the 5th power on
/// (1 − v·h); docs/method.md, §6): F = F0 + (1 − F0)(1 − v·h)⁵.
///
/// ```
/// use glam::DVec3;
/// let f = ltc_fit::brdf::fresnel_schlick(DVec3::splat(0.04), 1.0);
/// assert!((f.x - 0.04).abs() < 1e-12);
/// ```
pub fn fresnel_schlick(f0: DVec3, v_dot_h: f64) -> DVec3 {
    f0 + (DVec3::ONE - f0) * pow5_one_minus(v_dot_h)
}

/// Returns Burley's retro-reflection term — Burley 2012; chapter Eq. 10 with the perceptual
/// roughness r (as Burley and Unity use it; the chapter's α is an erratum):
/// F_D90 = 0.5 + 2 r (l·h)².
///
/// ```
/// assert_eq!(ltc_fit::brdf::burley_f90(1.0, 1.0), 2.5);
/// ```
pub fn burley_f90(roughness: f64, l_dot_h: f64) -> f64 {
    0.5 + 2.0 * roughness.clamp(0.0, 1.0) * l_dot_h * l_dot_h
}

/// Returns Burley ("Disney") diffuse divided by the diffuse colour c — chapter Eq. 9:
/// f_d / c = (1/π)(1 + (F_D90 − 1)(1 − n·l)⁵)(1 + (F_D90 − 1)(1 − n·v)⁵).
///
/// ```
/// // A smooth surface seen and lit head-on is Lambertian: 1/π.
/// let f = ltc_fit::brdf::diffuse_burley(1.0, 1.0, 1.0, 0.0);
/// assert!((f - std::f64::consts::FRAC_1_PI).abs() < 1e-12);
/// ```
pub fn diffuse_burley(n_dot_v: f64, n_dot_l: f64, l_dot_h: f64, roughness: f64) -> f64 {
    if n_dot_v <= 0.0 || n_dot_l <= 0.0 {
        return 0.0;
    }
    let f90 = burley_f90(roughness, l_dot_h);
    let light = 1.0 + (f90 - 1.0) * pow5_one_minus(n_dot_l);
    let view = 1.0 + (f90 - 1.0) * pow5_one_minus(n_dot_v);
    light * view / PI
}

/// A glTF metallic-roughness material, the inputs of Eq. 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Linear base colour.
    pub base_color: DVec3,
    /// glTF `metallicFactor`, in [0, 1].
    pub metallic: f64,
    /// Perceptual roughness r (glTF `roughnessFactor`), in [0, 1].
    pub roughness: f64,
}

impl Material {
    /// Returns the diffuse colour c = baseColor · (1 − metallic) (docs/method.md, §1).
    ///
    /// ```
    /// use glam::DVec3;
    /// let m = ltc_fit::brdf::Material { base_color: DVec3::ONE, metallic: 1.0, roughness: 0.5 };
    /// assert_eq!(m.diffuse_color(), DVec3::ZERO);
    /// ```
    pub fn diffuse_color(&self) -> DVec3 {
        self.base_color * (1.0 - self.metallic.clamp(0.0, 1.0))
    }

    /// Returns the reflectance at normal incidence F0 = mix(0.04, baseColor, metallic).
    ///
    /// ```
    /// use glam::DVec3;
    /// let m = ltc_fit::brdf::Material { base_color: DVec3::ONE, metallic: 0.0, roughness: 0.5 };
    /// assert!((m.f0().x - 0.04).abs() < 1e-12);
    /// ```
    pub fn f0(&self) -> DVec3 {
        DVec3::splat(0.04).lerp(self.base_color, self.metallic.clamp(0.0, 1.0))
    }

    /// Returns α of this material's roughness.
    pub fn alpha(&self) -> f64 {
        alpha_from_roughness(self.roughness)
    }
}

/// Returns the specular microfacet term of Eq. 2, D·F·G2 / (4 (n·v)(n·l)), as RGB.
/// `n`, `v`, `l` are unit.
///
/// ```
/// use glam::DVec3;
/// use ltc_fit::brdf::{specular_microfacet, Material};
/// let m = Material { base_color: DVec3::ONE, metallic: 1.0, roughness: 0.5 };
/// let f = specular_microfacet(DVec3::Z, DVec3::Z, DVec3::Z, &m);
/// assert!(f.x > 0.0 && f.x.is_finite());
/// ```
pub fn specular_microfacet(n: DVec3, v: DVec3, l: DVec3, material: &Material) -> DVec3 {
    let (nv, nl) = (n.dot(v), n.dot(l));
    if nv <= 0.0 || nl <= 0.0 {
        return DVec3::ZERO;
    }
    let h = (v + l).normalize_or_zero();
    let alpha = material.alpha();
    let d = d_ggx(n.dot(h), alpha);
    let vis = visibility_smith_ggx_correlated(nv, nl, alpha);
    fresnel_schlick(material.f0(), v.dot(h).max(0.0)) * (d * vis)
}

/// Evaluates the full BRDF of Eq. 2: f_r = c·(f_d/c) + D·F·G2 / (4 (n·v)(n·l)), as RGB.
///
/// ```
/// use glam::DVec3;
/// use ltc_fit::brdf::{brdf, Material};
/// let m = Material { base_color: DVec3::splat(0.5), metallic: 0.0, roughness: 0.7 };
/// let l = DVec3::new(0.3, 0.1, 0.9).normalize();
/// let v = DVec3::new(-0.2, 0.4, 0.8).normalize();
/// assert!((brdf(DVec3::Z, v, l, &m) - brdf(DVec3::Z, l, v, &m)).abs().max_element() < 1e-12);
/// ```
pub fn brdf(n: DVec3, v: DVec3, l: DVec3, material: &Material) -> DVec3 {
    let (nv, nl) = (n.dot(v), n.dot(l));
    if nv <= 0.0 || nl <= 0.0 {
        return DVec3::ZERO;
    }
    let h = (v + l).normalize_or_zero();
    let fd = diffuse_burley(nv, nl, l.dot(h).max(0.0), material.roughness);
    material.diffuse_color() * fd + specular_microfacet(n, v, l, material)
}

/// Returns the cosine-weighted specular lobe with F = 1 — chapter Eq. 11 with F = 1:
/// B_s(l) = D·G2 / (4 (n·v)(n·l)) · (n·l) = D·G2 / (4 n·v), in the local frame n = +z.
/// This is the function the specular LTC is fitted to.
///
/// ```
/// use glam::DVec3;
/// let v = DVec3::new(0.5f64.sin(), 0.0, 0.5f64.cos());
/// let mirror = DVec3::new(-v.x, 0.0, v.z);
/// assert!(ltc_fit::brdf::specular_lobe(v, mirror, 0.1) > 1.0);
/// ```
pub fn specular_lobe(v: DVec3, l: DVec3, alpha: f64) -> f64 {
    if v.z <= 0.0 || l.z <= 0.0 {
        return 0.0;
    }
    let h = (v + l).normalize_or_zero();
    d_ggx(h.z, alpha) * smith_g2_height_correlated(v.z, l.z, alpha) / (4.0 * v.z)
}

/// Returns the cosine-weighted Burley lobe divided by c: (f_d / c)·(n·l), in the local frame
/// n = +z. This is the function the diffuse LTC is fitted to.
///
/// ```
/// use glam::DVec3;
/// let f = ltc_fit::brdf::diffuse_lobe(DVec3::Z, DVec3::Z, 0.5);
/// assert!(f > 0.0);
/// ```
pub fn diffuse_lobe(v: DVec3, l: DVec3, roughness: f64) -> f64 {
    if v.z <= 0.0 || l.z <= 0.0 {
        return 0.0;
    }
    let h = (v + l).normalize_or_zero();
    diffuse_burley(v.z, l.z, l.dot(h).max(0.0), roughness) * l.z
}

/// Returns the view direction of the local frame for a view cosine: v = (sinθ, 0, cosθ)
/// (docs/method.md, §3).
///
/// ```
/// let v = ltc_fit::brdf::local_view(1.0);
/// assert_eq!(v, glam::DVec3::Z);
/// ```
pub fn local_view(cos_theta: f64) -> DVec3 {
    let c = cos_theta.clamp(0.0, 1.0);
    DVec3::new((1.0 - c * c).max(0.0).sqrt(), 0.0, c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lobe::Target;
    use crate::table::Lobe;

    const ROUGHNESS: [f64; 8] = [0.0, 0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 1.0];

    fn dir(theta: f64, phi: f64) -> DVec3 {
        DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos())
    }

    /// ∫ D(h)(n·h) dω_h over the hemisphere, by a midpoint rule in θh remapped so the grid
    /// follows the lobe (θh = atan(α tan(sπ/2))).
    fn projected_ndf_integral(alpha: f64) -> f64 {
        let n = 20000;
        let mut sum = 0.0;
        for i in 0..n {
            let s = (i as f64 + 0.5) / n as f64;
            let ts = (s * std::f64::consts::FRAC_PI_2).tan();
            let th = (alpha * ts).atan();
            let dth = alpha * std::f64::consts::FRAC_PI_2 * (1.0 + ts * ts)
                / (1.0 + alpha * alpha * ts * ts)
                / n as f64;
            sum += d_ggx(th.cos(), alpha) * th.cos() * th.sin() * dth * 2.0 * PI;
        }
        sum
    }

    #[test]
    fn ggx_ndf_is_normalized() {
        for alpha in [ALPHA_MIN, 1e-3, 0.01, 0.1, 0.3, 0.6, 1.0] {
            let i = projected_ndf_integral(alpha);
            assert!((i - 1.0).abs() < 1e-4, "∫D(h)(n·h)dh = {i} for α = {alpha}");
        }
    }

    #[test]
    fn rough_albedo_at_normal_incidence_is_one_minus_ln2() {
        let t = Target::new(Lobe::Specular, 1.0, 1.0, ALPHA_MIN);
        let (quadrature, _) = crate::report::magnitudes_by_quadrature(&t, 1024);
        let (sampled, _) = t.magnitudes(65536);
        let exact = 1.0 - 2f64.ln();
        assert!((quadrature - exact).abs() < 0.002, "quadrature albedo {quadrature} vs {exact}");
        assert!((sampled - exact).abs() < 0.002, "sampled albedo {sampled} vs {exact}");
    }

    #[test]
    fn brdf_is_reciprocal() {
        for &r in &ROUGHNESS {
            for metallic in [0.0, 0.5, 1.0] {
                let m = Material { base_color: DVec3::new(0.9, 0.5, 0.2), metallic, roughness: r };
                for i in 0..40 {
                    let v = dir(0.03 + 1.5 * (i as f64 / 40.0), 0.7 * i as f64);
                    let l = dir(1.5 * ((i * 7 % 40) as f64 / 40.0) + 0.02, 2.1 * i as f64 + 0.3);
                    let (a, b) = (brdf(DVec3::Z, v, l, &m), brdf(DVec3::Z, l, v, &m));
                    let tol = 1e-9 * a.max_element().max(1.0);
                    assert!((a - b).abs().max_element() <= tol, "f(l,v) = {a} ≠ f(v,l) = {b} at r = {r}");
                }
            }
        }
    }

    #[test]
    fn g2_is_at_most_one() {
        for &r in &ROUGHNESS {
            let a = alpha_from_roughness(r);
            for i in 0..=100 {
                for j in 0..=100 {
                    let g = smith_g2_height_correlated(i as f64 / 100.0, j as f64 / 100.0, a);
                    assert!((0.0..=1.0).contains(&g), "G2 = {g}");
                }
            }
        }
    }

    #[test]
    fn specular_albedo_is_at_most_one_everywhere() {
        for &r in &ROUGHNESS {
            for t in 0..=18 {
                let c = (t as f64 * 5.0).to_radians().cos().max(1e-3);
                let target = Target::new(Lobe::Specular, r, c, ALPHA_MIN);
                let (albedo, fresnel) = crate::report::magnitudes_by_quadrature(&target, 512);
                assert!(albedo <= 1.0 + 1e-3, "specular albedo {albedo} > 1 at r = {r}, θ = {}°", t * 5);
                assert!(fresnel <= albedo, "f_D > n_D");
            }
        }
    }

    #[test]
    fn no_nan_or_infinity_on_the_domain() {
        let angles: Vec<f64> = (0..=36).map(|i| (i as f64 * 2.5).to_radians()).collect();
        for &r in &ROUGHNESS {
            let a = alpha_from_roughness(r);
            for &tv in &angles {
                for &tl in &angles {
                    let (v, l) = (dir(tv, 0.0), dir(tl, 2.0));
                    let m = Material { base_color: DVec3::ONE, metallic: 0.5, roughness: r };
                    let values = [
                        d_ggx(l.z, a),
                        smith_lambda(v.z, a).min(1e300),
                        smith_g2_height_correlated(v.z, l.z, a),
                        visibility_smith_ggx_correlated(v.z, l.z, a),
                        diffuse_burley(v.z, l.z, v.dot(l).abs(), r),
                        specular_lobe(v, l, a),
                        diffuse_lobe(v, l, r),
                    ];
                    assert!(values.iter().all(|x| x.is_finite()), "non-finite term at r={r} θv={tv} θl={tl}");
                    let f = brdf(DVec3::Z, v, l, &m);
                    assert!(f.is_finite(), "f_r non-finite at r={r} θv={tv} θl={tl}");
                }
            }
        }
        // Exactly on the horizon, and the mirror direction of a grazing view at r = 0.
        let h = DVec3::X;
        assert_eq!(specular_lobe(h, DVec3::Z, ALPHA_MIN), 0.0);
        assert_eq!(
            brdf(DVec3::Z, DVec3::Z, h, &Material { base_color: DVec3::ONE, metallic: 0.0, roughness: 0.0 }),
            DVec3::ZERO
        );
        let v = dir(89.9f64.to_radians(), 0.0);
        assert!(specular_lobe(v, DVec3::new(-v.x, 0.0, v.z), ALPHA_MIN).is_finite());
    }
}
