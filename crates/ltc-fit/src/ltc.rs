//! The isotropic linearly transformed cosine (Heitz et al. 2016; chapter Eqs. 12–18, 25).

use glam::DVec3;
use std::f64::consts::PI;

/// An isotropic LTC, stored as its inverse matrix M⁻¹ in the form of Eq. 13, normalized so that
/// the middle element is 1:
///
/// ```text
///        | m00  0  m02 |
/// M⁻¹ =  |  0   1   0  |      acting on column vectors in the frame n = +z, v = (sinθ, 0, cosθ).
///        | m20  0  m22 |
/// ```
///
/// M⁻¹ is scale invariant (kM⁻¹ is the same lobe), so this normalization loses nothing.
///
/// ```
/// use ltc_fit::Ltc;
/// use glam::DVec3;
/// // The identity is the clamped cosine D_c(ω) = max(0, z)/π (Eq. 12).
/// let d = Ltc::IDENTITY.eval(DVec3::Z);
/// assert!((d - 1.0 / std::f64::consts::PI).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ltc {
    /// Row 0, column 0 of M⁻¹.
    pub m00: f64,
    /// Row 0, column 2 of M⁻¹.
    pub m02: f64,
    /// Row 2, column 0 of M⁻¹.
    pub m20: f64,
    /// Row 2, column 2 of M⁻¹.
    pub m22: f64,
}

impl Ltc {
    /// M⁻¹ = I: the clamped cosine itself.
    pub const IDENTITY: Ltc = Ltc { m00: 1.0, m02: 0.0, m20: 0.0, m22: 1.0 };

    /// Returns the nine entries of M⁻¹, row-major: `[m00, m01, m02, m10, m11, m12, m20, m21, m22]`.
    ///
    /// ```
    /// assert_eq!(ltc_fit::Ltc::IDENTITY.inverse_rows()[4], 1.0);
    /// ```
    pub fn inverse_rows(&self) -> [f64; 9] {
        [self.m00, 0.0, self.m02, 0.0, 1.0, 0.0, self.m20, 0.0, self.m22]
    }

    /// Returns |M⁻¹|, the Jacobian factor of Eq. 18.
    ///
    /// ```
    /// assert_eq!(ltc_fit::Ltc::IDENTITY.det_inverse(), 1.0);
    /// ```
    pub fn det_inverse(&self) -> f64 {
        self.m00 * self.m22 - self.m02 * self.m20
    }

    /// Tells whether M⁻¹ is a valid, orientation-preserving, finite transform.
    pub fn is_valid(&self) -> bool {
        let d = self.det_inverse();
        d.is_finite() && d > 0.0 && [self.m00, self.m02, self.m20, self.m22].iter().all(|x| x.is_finite())
    }

    /// Returns w = M⁻¹ ω.
    pub fn transform_inverse(&self, w: DVec3) -> DVec3 {
        DVec3::new(self.m00 * w.x + self.m02 * w.z, w.y, self.m20 * w.x + self.m22 * w.z)
    }

    /// Evaluates the point-light LTC lobe of Eq. 25 with the 1/π that Eq. 23 drops
    /// (docs/method.md, §6):
    /// D_o(ω) = max(0, w.z) · |M⁻¹| / (π (w·w)²), w = M⁻¹ω, for a unit direction ω.
    /// It integrates to 1 over the sphere.
    ///
    /// ```
    /// use ltc_fit::Ltc;
    /// let ltc = Ltc { m00: 2.0, m02: 0.3, m20: -0.1, m22: 0.5 };
    /// assert_eq!(ltc.eval(glam::DVec3::NEG_Z), 0.0);
    /// ```
    pub fn eval(&self, omega: DVec3) -> f64 {
        let w = self.transform_inverse(omega);
        if w.z <= 0.0 {
            return 0.0;
        }
        let ww = w.length_squared();
        w.z * self.det_inverse() / (PI * ww * ww)
    }

    /// Maps a direction of the clamped cosine to the lobe (Eq. 16): ω = normalize(M ω_c).
    pub fn transform_forward(&self, wc: DVec3) -> DVec3 {
        let det = self.det_inverse();
        // Inverse of the xz block [[m00, m02], [m20, m22]]; the y row of M is 1.
        let x = (self.m22 * wc.x - self.m02 * wc.z) / det;
        let z = (-self.m20 * wc.x + self.m00 * wc.z) / det;
        DVec3::new(x, wc.y, z).normalize_or_zero()
    }

    /// Integrates the lobe over a convex planar polygon seen from the shading point (Heitz et al. 2016,
    /// §5; the chapter's Eq. 18 with the lobe's support), exactly: ∫ D_o(ω) dω over the
    /// directions towards the polygon that lie above the surface (z > 0). `vertices` are the
    /// polygon's corners relative to the shading point, in the lobe's frame (t1, t2, n), ordered
    /// counter-clockwise about the light's own +Z, the side it does not emit towards
    /// (`EXT_lights_area` lights emit along −Z): its local corners (+x, +y), (−x, +y), (−x, −y),
    /// (+x, −y). The polygon is clipped to the surface's horizon, transformed by M⁻¹ (so the
    /// integral is the clamped cosine's over the transformed polygon) and clipped to that cosine's
    /// support, and the clamped cosine's integral is Lambert's edge sum ([`lambert_edge_sum`]). A
    /// point behind the polygon's plane (where the sum is negative) gets 0: the light is
    /// one-sided. The reference the shaders' form ([`Ltc::integrate_polygon_clipless`]) is
    /// measured against.
    ///
    /// ```
    /// use glam::DVec3;
    /// use ltc_fit::Ltc;
    /// // A large square above the point: nearly all of the clamped cosine's hemisphere.
    /// let h = 1e-3;
    /// let square = [DVec3::new(1.0, 1.0, h), DVec3::new(-1.0, 1.0, h), DVec3::new(-1.0, -1.0, h), DVec3::new(1.0, -1.0, h)];
    /// assert!((Ltc::IDENTITY.integrate_polygon(&square) - 1.0).abs() < 1e-2);
    /// // Below the horizon: nothing.
    /// let below = square.map(|v| DVec3::new(v.x, v.y, -1.0));
    /// assert_eq!(Ltc::IDENTITY.integrate_polygon(&below), 0.0);
    /// ```
    pub fn integrate_polygon(&self, vertices: &[DVec3]) -> f64 {
        let above = clip_to_upper_half_space(vertices.iter().copied());
        let transformed = above.into_iter().map(|v| self.transform_inverse(v));
        let clipped = clip_to_upper_half_space(transformed);
        lambert_edge_sum(&clipped).max(0.0)
    }

    /// Integrates the lobe over a convex planar polygon as the shaders do (`ltc_quad_integral`,
    /// `docs/method.md` §9): the vector form factor F of the polygon transformed by M⁻¹
    /// ([`crate::form_factor::polygon_vector_form_factor`]), horizon-clipped as the sphere of the
    /// same F ([`crate::form_factor::FormFactorTable::horizon_clipped`]) instead of by clipping the
    /// polygon. `vertices` as for [`Ltc::integrate_polygon`]; the point must be in front of the
    /// polygon (the caller's test: from behind, F is reversed, not zero).
    ///
    /// ```
    /// use glam::DVec3;
    /// use ltc_fit::{form_factor::FormFactorTable, Ltc};
    /// let t = FormFactorTable::new(32);
    /// let q = [DVec3::new(1.0, 1.0, 0.5), DVec3::new(-1.0, 1.0, 0.5), DVec3::new(-1.0, -1.0, 0.5), DVec3::new(1.0, -1.0, 0.5)];
    /// let exact = Ltc::IDENTITY.integrate_polygon(&q);
    /// assert!((Ltc::IDENTITY.integrate_polygon_clipless(&q, &t) - exact).abs() < 2e-3 * exact);
    /// ```
    pub fn integrate_polygon_clipless(
        &self,
        vertices: &[DVec3],
        table: &crate::form_factor::FormFactorTable,
    ) -> f64 {
        table.horizon_clipped(self.polygon_form_factor(vertices))
    }

    /// Returns the vector form factor of a polygon transformed by M⁻¹ (`ltc_quad_form_factor`
    /// in `ltc.wgsl`): what [`Ltc::integrate_polygon_clipless`] clips to the horizon, and what a
    /// shape made of parts adds up before it clips (a tube light's cylinder and caps).
    pub fn polygon_form_factor(&self, vertices: &[DVec3]) -> DVec3 {
        let transformed: Vec<DVec3> = vertices.iter().map(|&v| self.transform_inverse(v)).collect();
        crate::form_factor::polygon_vector_form_factor(&transformed)
    }

    /// Integrates the lobe over an ellipse as the shaders do (`ltc_disk_integral`,
    /// `docs/method.md` §9): the vector form factor of the ellipse transformed by M⁻¹
    /// ([`crate::form_factor::ellipse_vector_form_factor`]), horizon-clipped as the sphere of the
    /// same F. `centre`, `a` and `b` (conjugate half axes: a disk's orthogonal radii) relative to
    /// the shading point in the lobe's frame; the point must be in front of the ellipse (the
    /// caller's test).
    ///
    /// ```
    /// use glam::DVec3;
    /// use ltc_fit::{form_factor::FormFactorTable, Ltc};
    /// // A disk of radius 1 m, 1 m above the point, facing it: form factor 1/2.
    /// let t = FormFactorTable::new(32);
    /// let i = Ltc::IDENTITY.integrate_ellipse_clipless(DVec3::Z, DVec3::X, DVec3::Y, &t);
    /// assert!((i - 0.5).abs() < 1e-6);
    /// ```
    pub fn integrate_ellipse_clipless(
        &self,
        centre: DVec3,
        a: DVec3,
        b: DVec3,
        table: &crate::form_factor::FormFactorTable,
    ) -> f64 {
        table.horizon_clipped(self.ellipse_form_factor(centre, a, b))
    }

    /// Returns the vector form factor of an ellipse transformed by M⁻¹ (`ltc_disk_form_factor` in
    /// `ltc.wgsl`): what [`Ltc::integrate_ellipse_clipless`] clips to the horizon.
    pub fn ellipse_form_factor(&self, centre: DVec3, a: DVec3, b: DVec3) -> DVec3 {
        let (c, a, b) =
            (self.transform_inverse(centre), self.transform_inverse(a), self.transform_inverse(b));
        crate::form_factor::ellipse_vector_form_factor(c, a, b)
    }

    /// Finds the max of `eval` over directions in the plane of incidence (y = 0), by a grid and a
    /// golden-section refinement: the peak of the lobe, used by the accuracy report.
    pub fn peak_in_plane(&self) -> f64 {
        crate::optimize::peak_in_plane(|l| self.eval(l))
    }
}

/// Returns the part z ≥ 0 of a planar polygon (Sutherland–Hodgman against the plane z = 0): at most
/// one vertex more than it had, in the same order.
pub fn clip_to_upper_half_space(vertices: impl IntoIterator<Item = DVec3>) -> Vec<DVec3> {
    let v: Vec<DVec3> = vertices.into_iter().collect();
    let mut out = Vec::with_capacity(v.len() + 1);
    for (i, &a) in v.iter().enumerate() {
        let b = v[(i + 1) % v.len()];
        if a.z >= 0.0 {
            out.push(a);
        }
        if (a.z >= 0.0) != (b.z >= 0.0) {
            // The edge crosses the plane: where z = 0.
            let t = a.z / (a.z - b.z);
            let mut x = a + (b - a) * t;
            x.z = 0.0;
            out.push(x);
        }
    }
    out
}

/// Returns the clamped cosine's integral over a polygon above the plane z = 0 (all its vertices
/// z ≥ 0): Lambert's 1/(2π) Σ θᵢⱼ (vᵢ × vⱼ / |vᵢ × vⱼ|)·ẑ over its edges, θᵢⱼ the angle
/// between v̂ᵢ and v̂ⱼ, taken as atan2(|v̂ᵢ × v̂ⱼ|, v̂ᵢ·v̂ⱼ) (accurate for the short edges of a
/// small or distant light, where an arccosine of the dot product is not); signed by the polygon's
/// orientation (positive counter-clockwise about +z seen from above). The CPU twin of
/// the vector form of `ltc.wgsl` ([`crate::form_factor::polygon_vector_form_factor`]'s z where
/// the polygon is above the plane), exactly.
pub fn lambert_edge_sum(vertices: &[DVec3]) -> f64 {
    if vertices.len() < 3 {
        return 0.0;
    }
    let mut sum = 0.0;
    for (i, a) in vertices.iter().enumerate() {
        let b = vertices[(i + 1) % vertices.len()];
        let (a, b) = (a.normalize_or_zero(), b.normalize_or_zero());
        let c = a.cross(b);
        let len = c.length();
        // θ / sin θ → 1 as the edge shrinks.
        let theta_over_sin = if len > 1e-12 { len.atan2(a.dot(b)) / len } else { 1.0 };
        sum += theta_over_sin * c.z;
    }
    sum / (2.0 * PI)
}
