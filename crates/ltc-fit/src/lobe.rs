//! The exact lobe at one (roughness, view angle) node: what the fitter fits and the report
//! measures against, with its importance sampling and its magnitude integrals.

use crate::brdf::{diffuse_lobe, local_view, pow5_one_minus, specular_lobe};
use crate::sampling::{
    hammersley, pdf_cosine, pdf_ggx_reflection, pdf_uniform, sample_cosine, sample_ggx_reflection,
    sample_uniform,
};
use crate::table::Lobe;
use glam::DVec3;

/// The lobe at one node, as the fitter sees it.
#[derive(Clone, Copy, Debug)]
pub struct Target {
    /// Which lobe.
    pub lobe: Lobe,
    /// Perceptual roughness.
    pub roughness: f64,
    /// α (with the floor applied).
    pub alpha: f64,
    /// Local view direction (sinθ, 0, cosθ).
    pub view: DVec3,
}

impl Target {
    /// Makes the target at a roughness and view cosine.
    pub fn new(lobe: Lobe, roughness: f64, cos_theta: f64, alpha_min: f64) -> Self {
        let r = roughness.clamp(0.0, 1.0);
        Self { lobe, roughness: r, alpha: (r * r).max(alpha_min), view: local_view(cos_theta) }
    }

    /// Returns the lobe's value in direction `l` (0 below the horizon).
    pub fn eval(&self, l: DVec3) -> f64 {
        match self.lobe {
            Lobe::Specular => specular_lobe(self.view, l, self.alpha),
            Lobe::Diffuse => diffuse_lobe(self.view, l, self.roughness),
        }
    }

    /// Draws a direction by importance sampling of the lobe (GGX reflection or cosine).
    pub fn sample(&self, u: (f64, f64)) -> DVec3 {
        match self.lobe {
            Lobe::Specular => sample_ggx_reflection(self.view, self.alpha, u),
            Lobe::Diffuse => sample_cosine(u),
        }
    }

    /// Returns the density of [`Target::sample`].
    pub fn pdf(&self, l: DVec3) -> f64 {
        match self.lobe {
            Lobe::Specular => pdf_ggx_reflection(self.view, l, self.alpha),
            Lobe::Diffuse => pdf_cosine(l),
        }
    }

    /// Factor applied to row 2 of M⁻¹ in the fit's parameters (α for specular, 1 for diffuse),
    /// so that all four parameters stay of order one at every roughness.
    pub(crate) fn row2_scale(&self) -> f64 {
        match self.lobe {
            Lobe::Specular => self.alpha,
            Lobe::Diffuse => 1.0,
        }
    }

    /// Estimates the magnitude and Fresnel integrals over the upper hemisphere, by importance
    /// sampling of the lobe mixed with uniform directions (which keep the estimate converging at
    /// grazing views, where reflected directions pile up at the horizon): (∫B, ∫B·(1 − v·h)⁵) for
    /// specular, (∫(f_d/c)(n·l), 0) for diffuse.
    pub fn magnitudes(&self, n: u32) -> (f64, f64) {
        let set = SampleSet::new(self, n);
        let (mut m, mut f) = (0.0, 0.0);
        for i in 0..set.x.len() {
            let b = set.weight[i] * set.target[i];
            m += b;
            if self.lobe == Lobe::Specular {
                let l = DVec3::new(set.x[i], set.y2[i].sqrt(), set.z[i]);
                f += b * pow5_one_minus(self.view.dot((self.view + l).normalize_or_zero()));
            }
        }
        (m, f)
    }
}

/// A fixed set of upper-hemisphere directions with estimator weights and target values.
pub(crate) struct SampleSet {
    pub(crate) x: Vec<f64>,
    pub(crate) y2: Vec<f64>,
    pub(crate) z: Vec<f64>,
    pub(crate) weight: Vec<f64>,
    pub(crate) target: Vec<f64>,
}

impl SampleSet {
    /// 3/4 of the directions importance-sample the target, 1/4 are uniform (a defensive mixture,
    /// so that an LTC lobe that strays from the target is still seen).
    pub(crate) fn new(t: &Target, n: u32) -> Self {
        let n_main = n * 3 / 4;
        let n_uni = n - n_main;
        let (c_main, c_uni) = (f64::from(n_main) / f64::from(n), f64::from(n_uni) / f64::from(n));
        let mut s = SampleSet { x: vec![], y2: vec![], z: vec![], weight: vec![], target: vec![] };
        let dirs = (0..n_main)
            .map(|i| t.sample(hammersley(i, n_main, (0.0, 0.0))))
            .chain((0..n_uni).map(|i| sample_uniform(hammersley(i, n_uni, (0.5, 0.5)))));
        for l in dirs {
            if l.z <= 0.0 {
                continue;
            }
            let p = c_main * t.pdf(l) + c_uni * pdf_uniform(l);
            if p <= 0.0 {
                continue;
            }
            s.x.push(l.x);
            s.y2.push(l.y * l.y);
            s.z.push(l.z);
            s.weight.push(1.0 / (f64::from(n) * p));
            s.target.push(t.eval(l));
        }
        s
    }
}
