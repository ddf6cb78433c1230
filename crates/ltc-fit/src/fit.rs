//! The fitter: one isotropic LTC per (roughness, view angle) node.
//!
//! For each node the objective is the error of `magnitude · D_LTC` against the target lobe over
//! the upper hemisphere (so the horizon cut that the renderer applies is part of the fit):
//! - [`Objective::PointL1`] (default): ∫|n·D_LTC − B| dω, the error a point light sees;
//! - [`Objective::AreaL3`]: ∫|n·D_LTC − B|³ dω, Heitz et al.'s objective for area lights.
//!
//! The integral is a fixed quasi-Monte Carlo estimate (importance sampling of the target lobe,
//! mixed with uniform directions), minimized by Nelder–Mead over the four entries of M⁻¹.
//! The fit marches from rough to smooth along each view-angle row, each node starting from its
//! rougher neighbour; the rough column is fitted first, marching in θ. Rows run in parallel
//! (rayon) and are collected in order, so the result does not depend on the thread count.

use crate::lobe::{SampleSet, Target};
use crate::ltc::Ltc;
use crate::optimize::nelder_mead;
use crate::table::{cos_theta_of_index, Lobe, LtcTable, TableNode, DEFAULT_ALPHA_MIN};
use rayon::prelude::*;
use std::f64::consts::PI;

/// The error measure a fit minimizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Objective {
    /// ∫|n·D_LTC − B| over the upper hemisphere: the point-light error (default).
    PointL1,
    /// ∫|n·D_LTC − B|³ over the upper hemisphere: Heitz et al. 2016's area-light objective.
    AreaL3,
}

/// Settings of a table fit.
#[derive(Clone, Debug, PartialEq)]
pub struct FitConfig {
    /// Nodes along the roughness axis (default 64).
    pub n_roughness: usize,
    /// Nodes along the view-angle axis (default 64).
    pub n_theta: usize,
    /// The error measure (default [`Objective::PointL1`]).
    pub objective: Objective,
    /// Directions in each node's objective estimate (default 4096).
    pub samples: u32,
    /// Directions in each node's magnitude integrals (default 32768).
    pub magnitude_samples: u32,
    /// The α floor (default [`crate::brdf::ALPHA_MIN`]).
    pub alpha_min: f64,
}

impl Default for FitConfig {
    fn default() -> Self {
        Self {
            n_roughness: 64,
            n_theta: 64,
            objective: Objective::PointL1,
            samples: 4096,
            magnitude_samples: 32768,
            alpha_min: DEFAULT_ALPHA_MIN,
        }
    }
}

/// The objective for an LTC scaled by `magnitude`, over a node's sample set.
fn objective_error(set: &SampleSet, ltc: &Ltc, magnitude: f64, objective: Objective) -> f64 {
    // The physical branch: the normal lies inside the lobe's support (m22 > 0). A second
    // minimum with m22 < 0 hides its surplus below the horizon; it fits a node as well but
    // cannot be interpolated with its neighbours.
    if !ltc.is_valid() || ltc.m22 <= 0.0 {
        return 1e300;
    }
    let k = magnitude * ltc.det_inverse() / PI;
    let mut e = 0.0;
    for i in 0..set.x.len() {
        let wx = ltc.m00 * set.x[i] + ltc.m02 * set.z[i];
        let wz = ltc.m20 * set.x[i] + ltc.m22 * set.z[i];
        let g = if wz > 0.0 {
            let ww = wx * wx + set.y2[i] + wz * wz;
            k * wz / (ww * ww)
        } else {
            0.0
        };
        let d = (g - set.target[i]).abs();
        e += set.weight[i]
            * match objective {
                Objective::PointL1 => d,
                Objective::AreaL3 => d * d * d,
            };
    }
    e
}

fn ltc_from_params(p: &[f64; 4], row2: f64) -> Ltc {
    Ltc { m00: p[0], m02: p[1], m20: p[2] * row2, m22: p[3] * row2 }
}

fn params_from_ltc(l: &Ltc, row2: f64) -> [f64; 4] {
    [l.m00, l.m02, l.m20 / row2, l.m22 / row2]
}

/// Fits one node, starting from `init` (an LTC, usually the neighbour's).
///
/// ```
/// use ltc_fit::{fit::{fit_node, FitConfig}, lobe::Target, Lobe, Ltc};
/// let cfg = FitConfig { samples: 1024, magnitude_samples: 4096, ..FitConfig::default() };
/// let t = Target::new(Lobe::Specular, 1.0, 1.0, cfg.alpha_min);
/// let node = fit_node(&t, Ltc::IDENTITY, &cfg);
/// assert!((node.magnitude - (1.0 - 2f64.ln())).abs() < 0.01);
/// ```
pub fn fit_node(target: &Target, init: Ltc, config: &FitConfig) -> TableNode {
    let (magnitude, fresnel) = target.magnitudes(config.magnitude_samples);
    let set = SampleSet::new(target, config.samples);
    let row2 = target.row2_scale();
    let f = |p: &[f64; 4]| objective_error(&set, &ltc_from_params(p, row2), magnitude, config.objective);
    let mut x = params_from_ltc(&init, row2);
    let mut fx = f(&x);
    // Restarts from the best point with a fresh simplex guard against early collapse.
    for (scale, max_evals) in [(0.1, 800), (0.05, 300), (0.02, 200)] {
        let step = x.map(|v| scale * v.abs().max(0.1));
        let (xn, fnew) = nelder_mead(f, x, step, max_evals, 1e-8);
        if fnew <= fx {
            x = xn;
            fx = fnew;
        }
    }
    TableNode { ltc: ltc_from_params(&x, row2), magnitude, fresnel }
}

/// Fits rows `rows` (view-angle indices) of a table; returns each row's nodes, rough to smooth
/// order reversed back to `a = 0..n_roughness`. Used by [`fit_table`] and by the tests that
/// re-fit a sample of the committed table.
pub fn fit_rows(
    lobe: Lobe,
    config: &FitConfig,
    rows: &[usize],
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<Vec<TableNode>> {
    let (nr, nt) = (config.n_roughness, config.n_theta);
    let a_last = nr - 1;
    let max_row = rows.iter().copied().max().unwrap_or(0).min(nt - 1);
    // The rough column, marching in θ from normal incidence.
    let mut column = Vec::with_capacity(max_row + 1);
    let mut init = match lobe {
        Lobe::Specular => Ltc { m00: 1.0, m02: 0.0, m20: 0.0, m22: 1.0 },
        Lobe::Diffuse => Ltc::IDENTITY,
    };
    for t in 0..=max_row {
        let target = Target::new(lobe, 1.0, cos_theta_of_index(t, nt), config.alpha_min);
        let node = fit_node(&target, init, config);
        init = node.ltc;
        column.push(node);
        progress(1);
    }
    rows.par_iter()
        .map(|&t| {
            let mut row = vec![column[t]; nr];
            let mut prev = (column[t].ltc, Target::new(lobe, 1.0, 0.0, config.alpha_min).row2_scale());
            for a in (0..a_last).rev() {
                let r = a as f64 / a_last as f64;
                let target = Target::new(lobe, r, cos_theta_of_index(t, nt), config.alpha_min);
                // Start from the rougher neighbour's shape: same parameters, row 2 rescaled to
                // this node's α.
                let k = target.row2_scale() / prev.1;
                let init = Ltc { m20: prev.0.m20 * k, m22: prev.0.m22 * k, ..prev.0 };
                let node = fit_node(&target, init, config);
                prev = (node.ltc, target.row2_scale());
                row[a] = node;
                progress(1);
            }
            row
        })
        .collect()
}

/// Fits a whole table. `progress` is called with the number of nodes finished since its last
/// call, from any thread.
pub fn fit_table(lobe: Lobe, config: &FitConfig, progress: &(dyn Fn(usize) + Sync)) -> LtcTable {
    let rows: Vec<usize> = (0..config.n_theta).collect();
    let fitted = fit_rows(lobe, config, &rows, progress);
    let nodes: Vec<TableNode> = fitted.into_iter().flatten().collect();
    LtcTable::from_nodes(
        lobe,
        config.n_roughness,
        config.n_theta,
        config.alpha_min,
        lobe.default_interpolation(),
        &nodes,
    )
}
