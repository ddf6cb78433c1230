//! Form factors for area lights (`docs/method.md`, §9): the vector form factor of a polygon, and
//! the horizon-clipped form factor of a sphere, tabulated for the shaders ([`FormFactorTable`]).
//!
//! A polygon's vector form factor F = 1/(2π) Σ θᵢⱼ (vᵢ × vⱼ)/|vᵢ × vⱼ| (Lambert; Heitz et al. 2016,
//! Eq. 11 as a vector) gives the clamped cosine's integral over the polygon where it lies above
//! the horizon, F·ẑ. Where it crosses the horizon, the integral over its part above it is taken
//! as that of the sphere with the same vector form factor — a cap of sin²σ = |F| around F — whose
//! clipped integral has a closed form (Hill and Heitz 2016's "horizon-clipped sphere"): no
//! polygon clipping, and the same function serves every shape whose vector form factor is known.

use glam::DVec3;
use std::f64::consts::PI;

/// Returns θ / (2π sin θ) for the angle θ between two unit vectors of dot product `x`, by the half
/// angle φ = θ/2: θ / sin θ = (φ / sin φ) / cos φ, and φ / sin φ is smooth in t = cos φ =
/// √((1 + x)/2) over [0, 1] (every θ in [0, π]), a polynomial of degree 5 in t fitted here for the
/// least relative error and exact at t = 1 (so a small light's form factor has none). One
/// reciprocal square root gives t and 1/t, and no branch separates the edges narrower and wider
/// than a right angle (Hill and Heitz 2016 split them, with a rational fit of relative error
/// 2 × 10⁻³; this is two orders of magnitude more accurate, which a light near the horizon needs,
/// where the edges' terms of F·ẑ cancel). Its relative error is below 2 × 10⁻⁵ over every angle
/// (tested); the shaders' `ltc_theta_over_two_pi_sin` computes it the same way.
///
/// ```
/// let exact = |x: f64| x.acos() / (2.0 * std::f64::consts::PI * (1.0 - x * x).sqrt());
/// for x in [-0.9, -0.3, 0.2, 0.7, 0.999] {
///     let r = ltc_fit::form_factor::theta_over_two_pi_sin(x) / exact(x);
///     assert!((r - 1.0).abs() < 2e-5, "{x}: {r}");
/// }
/// assert!((ltc_fit::form_factor::theta_over_two_pi_sin(1.0) - 0.5 / std::f64::consts::PI).abs() < 1e-8);
/// ```
pub fn theta_over_two_pi_sin(x: f64) -> f64 {
    // θ / sin θ = (φ / sin φ) / cos φ for φ = θ / 2, and φ / sin φ as a polynomial in t = cos φ.
    let u = (0.5 * x + 0.5).clamp(0.0, 1.0).max(2.5e-8);
    let t = u.sqrt();
    let v = 0.249995466
        + t * (-0.158819105 + t * (0.120801617 + t * (-0.085673100 + t * (0.043194518 - 0.010344451 * t))));
    v / t
}

/// Returns one edge's term of a polygon's vector form factor, for unit vertices a → b:
/// (a × b) θ / (2π sin θ) ([`theta_over_two_pi_sin`]).
pub fn edge_vector(a: DVec3, b: DVec3) -> DVec3 {
    a.cross(b) * theta_over_two_pi_sin(a.dot(b))
}

/// Returns the vector form factor of a polygon seen from the origin (its vertices in order;
/// they need not be unit): the sum of its edges' [`edge_vector`]s. Its z is the clamped
/// cosine's integral over the polygon where the polygon lies above the plane z = 0; its length
/// is at most 1.
///
/// ```
/// use glam::DVec3;
/// // A small square straight above: F points up, |F| its solid angle / π.
/// let h = 10.0;
/// let q = [DVec3::new(1.0, 1.0, h), DVec3::new(-1.0, 1.0, h), DVec3::new(-1.0, -1.0, h), DVec3::new(1.0, -1.0, h)];
/// let f = ltc_fit::form_factor::polygon_vector_form_factor(&q);
/// assert!((f.z - 4.0 / (std::f64::consts::PI * h * h)).abs() < 2e-4 && f.x.abs() < 1e-12);
/// ```
pub fn polygon_vector_form_factor(vertices: &[DVec3]) -> DVec3 {
    let unit: Vec<DVec3> = vertices.iter().map(|v| v.normalize_or_zero()).collect();
    (0..unit.len()).map(|i| edge_vector(unit[i], unit[(i + 1) % unit.len()])).sum()
}

/// Returns the vector form factor of a parallelogram seen from the origin, as the shaders form it
/// (`ltc_quad_integral`): centre `c`, half axes `x` and `y`, corners c + x + y, c − x + y,
/// c − x − y, c + x − y in that order. The corners' squared lengths and their neighbours' dot
/// products are sums of the six dot products of c, x, y; the edges' cross products are sums of
/// c × x, c × y and x × y, so F = 2 [(w₂ − w₀) c × x + (w₃ − w₁) c × y + (w₀ + w₁ + w₂ + w₃) x × y]
/// for the edge weights wᵢ = θ / (2π sin θ) / (|vᵢ||vᵢ₊₁|). No corner is formed, so a small or
/// distant light keeps the floating point's relative precision.
///
/// ```
/// use glam::DVec3;
/// use ltc_fit::form_factor::{parallelogram_vector_form_factor, polygon_vector_form_factor};
/// let (c, x, y) = (DVec3::new(0.3, -0.2, 1.0), DVec3::new(0.4, 0.1, 0.0), DVec3::new(0.0, 0.3, 0.2));
/// let corners = [c + x + y, c - x + y, c - x - y, c + x - y];
/// let d = parallelogram_vector_form_factor(c, x, y) - polygon_vector_form_factor(&corners);
/// assert!(d.length() < 1e-12);
/// ```
pub fn parallelogram_vector_form_factor(c: DVec3, x: DVec3, y: DVec3) -> DVec3 {
    let (cc, xx, yy) = (c.dot(c), x.dot(x), y.dot(y));
    let (cx, cy, xy) = (c.dot(x), c.dot(y), x.dot(y));
    let s = cc + xx + yy;
    let (a, b) = (cx + xy, cx - xy);
    let n = [s + 2.0 * (a + cy), s + 2.0 * (cy - a), s - 2.0 * (b + cy), s + 2.0 * (b - cy)];
    let (p, q) = (cc + yy - xx, cc + xx - yy);
    let dots = [p + 2.0 * cy, q - 2.0 * cx, p - 2.0 * cy, q + 2.0 * cx];
    let w: [f64; 4] = std::array::from_fn(|i| {
        let r = 1.0 / (n[i].max(1e-300).sqrt() * n[(i + 1) % 4].max(1e-300).sqrt());
        theta_over_two_pi_sin(dots[i] * r) * r
    });
    2.0 * (c.cross(x) * (w[2] - w[0]) + c.cross(y) * (w[3] - w[1]) + x.cross(y) * (w[0] + w[1] + w[2] + w[3]))
}

/// Returns the vector form factor of an ellipse seen from the origin: centre `c`, and half axes
/// `a`, `b` (conjugate: the ellipse is c + a s + b t for s² + t² ≤ 1; a disk's two orthogonal
/// radii, or their images under a linear map). The cone from the origin over an ellipse is
/// elliptical; its vector form factor lies along the cone's axis, of length
/// L₁L₂ / √((1 + L₁²)(1 + L₂²)) for the tangents L₁, L₂ of its half angles (Heitz and Hill 2017),
/// the exact form factor of the cone towards its axis. Both come from the eigen-decomposition of
/// the cone's dual conic P = a aᵀ + b bᵀ − c cᵀ (the inverse of the cone's quadric up to a
/// factor; no inversion, no cubic's discriminant): its negative eigenvalue μ₃ and that one's
/// eigenvector (the axis), with μ₁μ₂ = det P / μ₃ = −(a·(b × c))² / μ₃ and
/// (μ₁ − μ₃)(μ₂ − μ₃) = p′(μ₃) for P's characteristic polynomial p, so that
/// |F| = √(μ₁μ₂ / ((μ₁ − μ₃)(μ₂ − μ₃))) keeps its relative precision for a tiny ellipse, whose μ₁ and
/// μ₂ are many orders below μ₃. Zero for an ellipse seen edge-on. F points into the cone from
/// either side of the ellipse: which side the origin is on, for a one-sided light, is the
/// caller's test.
///
/// ```
/// use glam::DVec3;
/// // A disk of radius r facing the origin from distance d: |F| = r² / (r² + d²), along +z.
/// let (r, d) = (0.5, 2.0);
/// let f = ltc_fit::form_factor::ellipse_vector_form_factor(DVec3::new(0.0, 0.0, d), DVec3::X * r, DVec3::Y * r);
/// assert!((f - DVec3::Z * (r * r / (r * r + d * d))).length() < 1e-12);
/// ```
pub fn ellipse_vector_form_factor(c: DVec3, a: DVec3, b: DVec3) -> DVec3 {
    // Scaled to a unit centre, as the shaders do (F does not change).
    let k = 1.0 / c.length().max(1e-300);
    let (c, a, b) = (c * k, a * k, b * k);
    // P = a aᵀ + b bᵀ − c cᵀ, symmetric: diagonal (xx, yy, zz), off-diagonal (xy, xz, yz).
    let outer = |v: DVec3| (v * v, DVec3::new(v.x * v.y, v.x * v.z, v.y * v.z));
    let ((da, oa), (db, ob), (dc, oc)) = (outer(a), outer(b), outer(c));
    dual_conic_vector_form_factor(da + db - dc, oa + ob - oc, c, a.dot(b.cross(c)))
}

/// Returns the vector form factor of the elliptical cone whose dual conic P has the diagonal `d`
/// and the off-diagonal `o` = (xy, xz, yz), for a centre `c` inside it and `det_m` =
/// a·(b × c), the determinant of its half axes and centre ((det_m)² = −det P): the part of
/// [`ellipse_vector_form_factor`] after P, for callers that write P directly (a sphere's cone,
/// `ltc_sphere_axis` in `ltc.wgsl`). Entries of P of order 1 (a centre of unit length).
///
/// ```
/// use glam::DVec3;
/// use ltc_fit::form_factor::{dual_conic_vector_form_factor, ellipse_vector_form_factor};
/// // A disk of radius 1/2 facing the origin at unit distance: P = diag(1/4, 1/4, -1).
/// let f = dual_conic_vector_form_factor(DVec3::new(0.25, 0.25, -1.0), DVec3::ZERO, DVec3::Z, 0.25);
/// let g = ellipse_vector_form_factor(DVec3::Z, DVec3::X * 0.5, DVec3::Y * 0.5);
/// assert!((f - g).length() < 1e-12);
/// ```
pub fn dual_conic_vector_form_factor(d: DVec3, o: DVec3, c: DVec3, det_m: f64) -> DVec3 {
    let mu = smallest_symmetric_eigenvalue(d, o);
    if det_m == 0.0 || mu >= 0.0 {
        return DVec3::ZERO;
    }
    // The axis, adj(P − μI) c, and p′(μ) = tr adj(P − μI).
    let (axis, slope) = symmetric_adjugate(d - DVec3::splat(mu), o, c);
    let f = (-(det_m * det_m) / mu / slope).max(0.0).sqrt().min(1.0);
    axis.normalize_or_zero() * f
}

/// The smallest eigenvalue of the symmetric matrix of diagonal `d` and off-diagonal
/// `o` = (xy, xz, yz), by the trigonometric solution of its characteristic cubic (Smith 1961),
/// its argument clamped into [−1, 1] so that rounding never makes it NaN; with the exact
/// arccosine and cosine, where the shaders take [`cos_third_arccos`]'s polynomial.
pub(crate) fn smallest_symmetric_eigenvalue(d: DVec3, o: DVec3) -> f64 {
    let q = (d.x + d.y + d.z) / 3.0;
    let s = d - DVec3::splat(q);
    let p2 = (s.length_squared() + 2.0 * o.length_squared()) / 6.0;
    if p2 <= 0.0 {
        return q;
    }
    let p = p2.sqrt();
    // det((P − qI) / p) / 2.
    let (bx, by, bz, bxy, bxz, byz) = (s.x / p, s.y / p, s.z / p, o.x / p, o.y / p, o.z / p);
    let det = bx * (by * bz - byz * byz) - bxy * (bxy * bz - byz * bxz) + bxz * (bxy * byz - by * bxz);
    q + 2.0 * p * ((0.5 * det).clamp(-1.0, 1.0).acos() / 3.0 + 2.0 * PI / 3.0).cos()
}

/// Returns cos(arccos(x) / 3 + 2π / 3), the smallest root of 4y³ − 3y = x, for x in [−1, 1]
/// (clamped): a polynomial of degree 6 in √(1 − x) (the root's branch point is x = 1, where two
/// roots meet), fitted here for the least absolute error, exact at x = 1 and within 1.6 × 10⁻⁷
/// over [−1, 1] (tested); the shaders' `ltc_cos_third_arccos` is the same polynomial, with no
/// arccosine or cosine.
///
/// ```
/// use std::f64::consts::PI;
/// for x in [-1.0f64, -0.5, 0.0, 0.3, 0.9, 1.0] {
///     let exact = (x.acos() / 3.0 + 2.0 * PI / 3.0).cos();
///     assert!((ltc_fit::form_factor::cos_third_arccos(x) - exact).abs() < 2e-7);
/// }
/// ```
pub fn cos_third_arccos(x: f64) -> f64 {
    let s = (1.0 - x).clamp(0.0, 2.0).sqrt();
    -0.5 + s
        * (-0.408240583
            + s * (0.055438825
                + s * (-0.018297802 + s * (0.006726583 + s * (-0.001932781 + s * 0.000280376)))))
}

/// For the symmetric matrix A of diagonal `d` and off-diagonal `o`: adj(A) t, and the trace of
/// adj(A). Where A is singular, of rank 2 with positive nonzero eigenvalues, adj(A) = λ₁λ₂ v vᵀ
/// for its unit null vector v, so adj(A) t points along v on the side of `t`; for A = P − μI the
/// trace is p′(μ), the slope of P's characteristic polynomial (d/dλ det(λI − P) = tr adj(λI − P)).
pub(crate) fn symmetric_adjugate(d: DVec3, o: DVec3, t: DVec3) -> (DVec3, f64) {
    let a00 = d.y * d.z - o.z * o.z;
    let a11 = d.x * d.z - o.y * o.y;
    let a22 = d.x * d.y - o.x * o.x;
    let a01 = o.y * o.z - o.x * d.z;
    let a02 = o.x * o.z - o.y * d.y;
    let a12 = o.x * o.y - d.x * o.z;
    let v = DVec3::new(
        a00 * t.x + a01 * t.y + a02 * t.z,
        a01 * t.x + a11 * t.y + a12 * t.z,
        a02 * t.x + a12 * t.y + a22 * t.z,
    );
    (v, a00 + a11 + a22)
}

/// Returns the clamped cosine's integral over the part above the plane z = 0 of a spherical cap
/// of half angle σ, sin²σ = `f` (its form factor, 0 ≤ f ≤ 1), whose axis is at `cos_theta` from
/// +z; divided by π, so that a cap wholly above the plane gives f cos θ. The closed form of the
/// clipped cap (Snyder 1996; as written by Lagarde and de Rousiers 2014, §4.7.2).
///
/// ```
/// use ltc_fit::form_factor::clipped_sphere_form_factor as ff;
/// assert!((ff(0.25, 0.9) - 0.225).abs() < 1e-12);   // wholly above: f cos θ
/// assert_eq!(ff(0.25, -0.9), 0.0);                   // wholly below
/// assert!(ff(0.25, 0.0) > 0.0 && ff(0.25, 0.0) < 0.25); // half of it above
/// ```
pub fn clipped_sphere_form_factor(f: f64, cos_theta: f64) -> f64 {
    let f = f.clamp(0.0, 1.0);
    let c = cos_theta.clamp(-1.0, 1.0);
    if f <= 0.0 {
        return 0.0;
    }
    if c * c > f {
        // Wholly above (c > 0) or wholly below the plane.
        return if c > 0.0 { f * c } else { 0.0 };
    }
    if f >= 1.0 {
        // A hemisphere of directions around the axis (the limit x → 0 below).
        return 0.5 * (1.0 + c);
    }
    let sin_theta = (1.0 - c * c).max(0.0).sqrt();
    let x = (1.0 / f - 1.0).sqrt();
    let y = (-x * c / sin_theta.max(1e-300)).clamp(-1.0, 1.0);
    let s = sin_theta * (1.0 - y * y).max(0.0).sqrt();
    let pi_times = (c * y.acos() - x * s) * f + s.atan2(x);
    (pi_times / PI).clamp(0.0, 1.0)
}

/// Nodes per axis of [`FormFactorTable::new`]'s default, the renderer's table.
pub const FORM_FACTOR_TABLE_SIZE: usize = 32;

/// [`clipped_sphere_form_factor`] over f on an n × n grid of nodes, u = (cos θ + 1)/2 along one
/// axis and v = 1 − √(1 − f) along the other, both 0..=1, bilinear between them; a lookup is f
/// times it. Over f it is cos θ wherever the cap is wholly above the plane and 0 wherever it is
/// wholly below, which the interpolation keeps exactly (so a small light's form factor has no
/// table error); v spreads the nodes where the function steepens, as the cap nears a hemisphere.
/// Each cell is stored as the four values at its corners, so that a lookup is one vec4 load on
/// the GPU (`ltc_horizon_clipped` in `ltc.wgsl`). Its largest error is under 3 × 10⁻³ of the
/// hemisphere (tested).
///
/// ```
/// use ltc_fit::form_factor::{clipped_sphere_form_factor, FormFactorTable};
/// let t = FormFactorTable::new(32);
/// assert!((t.lookup(0.3, 0.8) - 0.24).abs() < 1e-6);
/// assert!((t.lookup(0.3, 0.1) - clipped_sphere_form_factor(0.3, 0.1)).abs() < 2e-3);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct FormFactorTable {
    n: usize,
    cells: Vec<[f32; 4]>,
}

impl FormFactorTable {
    /// Tabulates the clipped sphere on `n` × `n` nodes (n ≥ 2).
    pub fn new(n: usize) -> Self {
        let n = n.max(2);
        let node = |i: usize, j: usize| {
            let (u, v) = (i as f64 / (n - 1) as f64, j as f64 / (n - 1) as f64);
            let (f, c) = (1.0 - (1.0 - v) * (1.0 - v), 2.0 * u - 1.0);
            let over_f = if f > 0.0 { clipped_sphere_form_factor(f, c) / f } else { c.max(0.0) };
            over_f as f32
        };
        let mut cells = Vec::with_capacity((n - 1) * (n - 1));
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                cells.push([node(i, j), node(i + 1, j), node(i, j + 1), node(i + 1, j + 1)]);
            }
        }
        Self { n, cells }
    }

    /// Returns the table the renderer uploads ([`FORM_FACTOR_TABLE_SIZE`] nodes per axis), made
    /// once per process.
    pub fn renderer() -> &'static FormFactorTable {
        static TABLE: std::sync::OnceLock<FormFactorTable> = std::sync::OnceLock::new();
        TABLE.get_or_init(|| FormFactorTable::new(FORM_FACTOR_TABLE_SIZE))
    }

    /// Returns the nodes per axis.
    pub fn size(&self) -> usize {
        self.n
    }

    /// Returns the cells, row by row (v), each as its corners' values over f, at (u, v),
    /// (u + 1, v), (u, v + 1), (u + 1, v + 1): the GPU layout.
    pub fn cells(&self) -> &[[f32; 4]] {
        &self.cells
    }

    /// Looks up the clipped form factor of a sphere of form factor `f` whose axis is at
    /// `cos_theta` from +z, bilinearly: the CPU twin of `ltc_horizon_clipped`.
    pub fn lookup(&self, f: f64, cos_theta: f64) -> f64 {
        let last = (self.n - 1) as f64;
        let f = f.clamp(0.0, 1.0);
        let u = ((cos_theta.clamp(-1.0, 1.0) + 1.0) * 0.5 * last).clamp(0.0, last);
        let v = ((1.0 - (1.0 - f).sqrt()) * last).clamp(0.0, last);
        let (i, j) = ((u.floor() as usize).min(self.n - 2), (v.floor() as usize).min(self.n - 2));
        let (fu, fv) = (u - i as f64, v - j as f64);
        let c = self.cells[i + (self.n - 1) * j].map(f64::from);
        let lo = c[0] + (c[1] - c[0]) * fu;
        let hi = c[2] + (c[3] - c[2]) * fu;
        f * (lo + (hi - lo) * fv)
    }

    /// Returns the clamped cosine's integral over the part above z = 0 of a shape of vector form
    /// factor `f`, as that of the sphere with the same vector form factor: the lookup at |F| and
    /// F.z / |F| (0 for F = 0).
    pub fn horizon_clipped(&self, f: DVec3) -> f64 {
        let len = f.length();
        if len <= 0.0 {
            return 0.0;
        }
        self.lookup(len, f.z / len)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fit_of_the_cubic_root_is_within_its_stated_error() {
        let worst = (0..=100_000)
            .map(|i| -1.0 + 2.0 * i as f64 / 100_000.0)
            .map(|x| (cos_third_arccos(x) - (x.acos() / 3.0 + 2.0 * PI / 3.0).cos()).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1.62e-7, "{worst}");
        assert_eq!(cos_third_arccos(1.0), -0.5);
        assert_eq!(cos_third_arccos(1.5), -0.5);
    }

    #[test]
    fn the_parallelogram_form_is_the_polygon_form() {
        let cases = [
            (DVec3::new(0.3, -0.2, 1.0), DVec3::new(0.4, 0.1, 0.0), DVec3::new(0.0, 0.3, 0.2)),
            // Crossing the horizon, the point under one corner, edges wider than 90 degrees.
            (DVec3::new(0.1, 0.0, 0.05), DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 1.0, -0.3)),
            (DVec3::new(-0.9, -0.9, 0.2), DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 1.0, 0.0)),
        ];
        for (c, x, y) in cases {
            let corners = [c + x + y, c - x + y, c - x - y, c + x - y];
            let a = parallelogram_vector_form_factor(c, x, y);
            let b = polygon_vector_form_factor(&corners);
            assert!((a - b).length() <= 1e-9 * b.length(), "{c} {x} {y}: {a} against {b}");
        }
        // Tiny and far, 1 mm at 1 km, where the polygon's form loses digits to the cross products
        // of nearly equal corners: a patch's solid angle / pi along the direction to it.
        let (c, x, y) =
            (DVec3::new(300.0, 200.0, 900.0), DVec3::new(5e-4, 0.0, 0.0), DVec3::new(0.0, 4e-4, 1e-4));
        let u = c.normalize();
        let patch = u * (4.0 * x.cross(y)).dot(u).abs() / (PI * c.length_squared());
        let a = parallelogram_vector_form_factor(c, x, y);
        // Within the fit's value at x = 1, 1/(2 pi) to 1.2e-8 (its nine-digit coefficients).
        assert!((a - patch).length() <= 3e-8 * patch.length(), "{a} against {patch}");
    }

    #[test]
    fn the_clipped_cap_is_the_numerical_integral_of_the_clamped_cosine() {
        for (f, c) in [(0.3f64, 0.2f64), (0.1, -0.1), (0.5, 0.0), (0.05, 0.9), (0.9, -0.5), (0.99, 0.3)] {
            let sigma = f64::sqrt(f).asin();
            let axis = DVec3::new((1.0 - c * c).sqrt(), 0.0, c);
            let (u, w) = axis.any_orthonormal_pair();
            let n = 600;
            let mut sum = 0.0;
            for i in 0..n {
                for j in 0..n {
                    // Uniform in solid angle over the cap.
                    let ct = 1.0 - (1.0 - sigma.cos()) * (i as f64 + 0.5) / n as f64;
                    let phi = 2.0 * PI * (j as f64 + 0.5) / n as f64;
                    let st = (1.0 - ct * ct).sqrt();
                    sum += (axis * ct + u * (st * phi.cos()) + w * (st * phi.sin())).z.max(0.0);
                }
            }
            let solid_angle = 2.0 * PI * (1.0 - sigma.cos());
            let numeric = sum / (n * n) as f64 * solid_angle / PI;
            let closed = clipped_sphere_form_factor(f, c);
            assert!((numeric - closed).abs() < 1e-5, "f {f}, cos {c}: {closed} vs {numeric}");
        }
    }

    #[test]
    fn an_ellipse_s_form_factor_is_its_numerical_integral() {
        // Ellipses from linear maps of a disk: tilted, off-axis, stretched, tiny, near.
        let cases = [
            (DVec3::new(0.3, -0.2, 1.5), DVec3::new(0.4, 0.1, 0.0), DVec3::new(-0.05, 0.3, 0.2)),
            (DVec3::new(1.2, 0.4, 0.6), DVec3::new(0.2, 0.0, -0.3), DVec3::new(0.0, 0.5, 0.1)),
            (DVec3::new(0.0, 0.0, 0.3), DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 2.0, 0.5)),
            (DVec3::new(0.5, 1.0, 2.0), DVec3::new(1e-3, 0.0, 0.0), DVec3::new(0.0, 0.0, 1e-3)),
        ];
        for (c, a, b) in cases {
            let f = ellipse_vector_form_factor(c, a, b);
            // (1/π) ∫ ω dω over the ellipse's solid angle, by the midpoint rule in polar
            // coordinates over the unit disk: dω = |a × b| cos θ' / d² dA, dA = ρ dρ dφ.
            let (n, nrm) = (800, a.cross(b));
            let mut num = DVec3::ZERO;
            for i in 0..n {
                for j in 0..n {
                    let rho = (i as f64 + 0.5) / n as f64;
                    let phi = 2.0 * PI * (j as f64 + 0.5) / n as f64;
                    let p = c + a * (rho * phi.cos()) + b * (rho * phi.sin());
                    let d2 = p.length_squared();
                    let w = p / d2.sqrt();
                    num += w * (nrm.dot(w).abs() / d2 * rho);
                }
            }
            let num = num * (2.0 * PI / (n * n) as f64) / PI;
            assert!((f - num).length() < 1e-4 * num.length(), "{c} {a} {b}: {f} vs {num}");
        }
        // A tiny ellipse is its point limit, F = ĉ |(a × b)·ĉ| / d², to f64's precision.
        let (c, a, b) = (DVec3::new(0.5, 1.0, 2.0), DVec3::new(1e-6, 0.0, 0.0), DVec3::new(0.0, 3e-7, 1e-6));
        let limit = c.normalize() * (a.cross(b).dot(c.normalize()).abs() / c.length_squared());
        let f = ellipse_vector_form_factor(c, a, b);
        assert!((f - limit).length() < 1e-6 * limit.length(), "{f} vs {limit}");
    }

    #[test]
    fn the_fit_of_theta_over_sin_is_within_its_stated_error() {
        let mut worst: f64 = 0.0;
        for k in 0..=20_000 {
            let x = -0.9999 + 1.9998 * f64::from(k) / 20_000.0;
            let exact = x.acos() / (2.0 * PI * (1.0 - x * x).sqrt());
            worst = worst.max((theta_over_two_pi_sin(x) / exact - 1.0).abs());
        }
        assert!(worst < 2e-5, "worst relative error {worst}");
    }

    #[test]
    fn the_table_matches_the_closed_form_between_its_nodes() {
        let t = FormFactorTable::new(FORM_FACTOR_TABLE_SIZE);
        let mut worst: f64 = 0.0;
        for i in 0..=200 {
            for j in 0..=200 {
                let (c, f) = (-1.0 + 2.0 * f64::from(i) / 200.0, f64::from(j) / 200.0);
                worst = worst.max((t.lookup(f, c) - clipped_sphere_form_factor(f, c)).abs());
            }
        }
        assert!(worst < 3e-3, "worst absolute error {worst}");
        // A small light, wholly above the horizon: no table error.
        assert!((t.lookup(1e-6, 0.4) / 4e-7 - 1.0).abs() < 1e-6);
    }
}
