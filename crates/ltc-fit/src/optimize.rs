//! Small, deterministic optimizers: a Nelder–Mead simplex minimizer (Lagarias et al. 1998
//! coefficients) and the maximum of a lobe over the plane of incidence.

use glam::DVec3;
use std::f64::consts::{FRAC_PI_2, PI};

/// Minimizes `f` from `x0`, with an initial simplex of `x0 + step[i]·e_i`.
///
/// Stops after `max_evals` evaluations or when the simplex's values agree to `tol`
/// (relative). Returns the best point and its value.
///
/// ```
/// let (x, fx) = ltc_fit::optimize::nelder_mead(
///     |p: &[f64; 2]| (p[0] - 1.0).powi(2) + (p[1] + 2.0).powi(2),
///     [0.0, 0.0], [0.5, 0.5], 2000, 1e-14);
/// assert!((x[0] - 1.0).abs() < 1e-5 && (x[1] + 2.0).abs() < 1e-5 && fx < 1e-9);
/// ```
pub fn nelder_mead<const N: usize>(
    f: impl Fn(&[f64; N]) -> f64,
    x0: [f64; N],
    step: [f64; N],
    max_evals: usize,
    tol: f64,
) -> ([f64; N], f64) {
    let mut pts: Vec<([f64; N], f64)> = Vec::with_capacity(N + 1);
    pts.push((x0, f(&x0)));
    for i in 0..N {
        let mut x = x0;
        x[i] += step[i];
        pts.push((x, f(&x)));
    }
    let mut evals = N + 1;
    let sort = |pts: &mut Vec<([f64; N], f64)>| {
        pts.sort_by(|a, b| a.1.total_cmp(&b.1));
    };
    sort(&mut pts);
    while evals < max_evals {
        let (best, worst) = (pts[0].1, pts[N].1);
        if (worst - best).abs() <= tol * (best.abs() + worst.abs()) + 1e-300 {
            break;
        }
        // Centroid of all but the worst.
        let mut c = [0.0; N];
        for p in &pts[..N] {
            for (ck, pk) in c.iter_mut().zip(&p.0) {
                *ck += pk / N as f64;
            }
        }
        let along = |t: f64| -> [f64; N] {
            let mut x = [0.0; N];
            for k in 0..N {
                x[k] = c[k] + t * (pts[N].0[k] - c[k]);
            }
            x
        };
        let xr = along(-1.0);
        let fr = f(&xr);
        evals += 1;
        if fr < pts[0].1 {
            let xe = along(-2.0);
            let fe = f(&xe);
            evals += 1;
            pts[N] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < pts[N - 1].1 {
            pts[N] = (xr, fr);
        } else {
            let (xc, fc) = if fr < pts[N].1 {
                let x = along(-0.5);
                (x, f(&x))
            } else {
                let x = along(0.5);
                (x, f(&x))
            };
            evals += 1;
            if fc < pts[N].1.min(fr) {
                pts[N] = (xc, fc);
            } else {
                // Shrink towards the best point.
                let b = pts[0].0;
                for p in pts.iter_mut().skip(1) {
                    for (pk, bk) in p.0.iter_mut().zip(&b) {
                        *pk = bk + 0.5 * (*pk - bk);
                    }
                    p.1 = f(&p.0);
                }
                evals += N;
            }
        }
        sort(&mut pts);
    }
    (pts[0].0, pts[0].1)
}

/// Finds the max of `f` over directions l = (sin t, 0, cos t) of the plane of incidence, t in
/// (−90°, 90°): a grid of 8192 angles, then a golden-section search between the best one's
/// neighbours.
pub fn peak_in_plane(f: impl Fn(DVec3) -> f64) -> f64 {
    let n = 8192;
    let h = PI / n as f64;
    let at = |t: f64| f(DVec3::new(t.sin(), 0.0, t.cos()));
    let mut best = (0.0, f64::NEG_INFINITY);
    for i in 0..n {
        let t = -FRAC_PI_2 + (i as f64 + 0.5) * h;
        let v = at(t);
        if v > best.1 {
            best = (t, v);
        }
    }
    let (mut lo, mut hi) = (best.0 - h, best.0 + h);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let (m1, m2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if at(m1) > at(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    best.1.max(at(0.5 * (lo + hi)))
}
