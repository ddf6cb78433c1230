//! The lights with a volume on the CPU, as the area-light functions of [`crate::cpu`] take them:
//! [`CapsuleLight`], a segment swept by a ball (a sphere light's segment has length 0), with the
//! test the shaders apply (`shaders/lights/capsule.wgsl`), its equal-area cells and where a ray
//! meets it.

use super::{range_window, Light};
use glam::DVec3;

/// A sphere or tube light as the area-light functions take it: the capsule of points within
/// `radius` of the segment `centre` ± `half_axis`, emitting `luminance` cd/m² outwards from its
/// surface.
///
/// ```
/// use glam::DVec3;
/// let tube = ltc_render::cpu::CapsuleLight { centre: DVec3::ZERO, half_axis: DVec3::X, radius: 0.1, luminance: DVec3::ONE };
/// assert!(tube.can_light(DVec3::new(0.5, -1.0, 0.0), DVec3::Y));
/// assert!(!tube.can_light(DVec3::new(0.5, -0.05, 0.0), DVec3::Y), "inside");
/// assert!(!tube.can_light(DVec3::new(0.5, -1.0, 0.0), DVec3::NEG_Y), "below the horizon");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapsuleLight {
    /// The centre.
    pub centre: DVec3,
    /// Half the cylinder's axis: its unit axis times half its length (zero for a sphere).
    pub half_axis: DVec3,
    /// The radius.
    pub radius: f64,
    /// Luminance, cd/m², per channel.
    pub luminance: DVec3,
}

impl CapsuleLight {
    /// Tells whether the light can light a point `p` of normal `n`: `p` is outside it (by more
    /// than 1e-3 of its radius) and some of it is above `p`'s tangent plane (the twin of
    /// `capsule_light_window`'s test).
    pub fn can_light(&self, p: DVec3, n: DVec3) -> bool {
        let to_light = self.centre - p;
        let h = self.half_axis;
        let along = (-to_light.dot(h) / h.length_squared().max(1e-30)).clamp(-1.0, 1.0);
        let q = to_light + h * along;
        let top = n.dot(to_light) + n.dot(h).abs() + self.radius;
        q.length_squared() > self.radius * self.radius * 1.002 && top > 0.0
    }

    /// Returns the area of its surface, 4 π r (|h| + r).
    pub fn area(&self) -> f64 {
        4.0 * std::f64::consts::PI * self.radius * (self.half_axis.length() + self.radius)
    }

    /// The unit axis and the two unit vectors across it (the twin of `brdf_tube_light`'s).
    pub(crate) fn frame(&self) -> (DVec3, DVec3, DVec3) {
        let hl = self.half_axis.length();
        let a = if hl > 0.0 { self.half_axis / hl } else { DVec3::Z };
        let t = orthonormal(a);
        (a, t, a.cross(t))
    }

    /// The surface's point at cell (u, v) and its outward normal: the axial coordinate uniform
    /// over the whole length and the angle uniform, equal areas by Archimedes' hat-box theorem
    /// (the twin of `capsule_point`).
    pub(crate) fn point(&self, u: f64, v: f64) -> (DVec3, DVec3) {
        let (a, t, b) = self.frame();
        let (hl, r) = (self.half_axis.length(), self.radius);
        let z = (2.0 * u - 1.0) * (hl + r);
        let phi = 2.0 * std::f64::consts::PI * v;
        let around = t * phi.cos() + b * phi.sin();
        let end = z.clamp(-hl, hl);
        let zc = z - end;
        let normal = a * (zc / r) + around * ((r * r - zc * zc).max(0.0).sqrt() / r);
        (self.centre + a * end + normal * r, normal)
    }

    /// The distance along the unit ray `o` + t `d` to where it first meets the capsule from
    /// outside, with the outward normal there (the twin of `ray_enters_capsule`).
    pub(crate) fn ray_enters(&self, o: DVec3, d: DVec3) -> Option<(f64, DVec3)> {
        let (c, h, r) = (self.centre, self.half_axis, self.radius);
        let mut best = f64::INFINITY;
        let hh = h.length_squared();
        let oc = o - c;
        let dh = d.dot(h);
        let a = hh - dh * dh;
        if a > 1e-9 * hh {
            let b = hh * d.dot(oc) - oc.dot(h) * dh;
            let cq = hh * (oc.length_squared() - r * r) - oc.dot(h) * oc.dot(h);
            let disc = b * b - a * cq;
            if disc >= 0.0 {
                let t = (-b - disc.sqrt()) / a;
                if t > 0.0 && (oc + d * t).dot(h).abs() <= hh {
                    best = t;
                }
            }
        }
        for end in [c - h, c + h] {
            let oe = o - end;
            let b = d.dot(oe);
            let disc = b * b - (oe.length_squared() - r * r);
            if disc >= 0.0 {
                let t = -b - disc.sqrt();
                if t > 0.0 {
                    best = best.min(t);
                }
            }
        }
        if !best.is_finite() {
            return None;
        }
        let hit = o + d * best - c;
        let (axis, _, _) = self.frame();
        let along = hit.dot(axis).clamp(-h.length(), h.length());
        Some((best, (hit - axis * along).normalize()))
    }
}

/// Returns a unit vector orthogonal to the unit `w` (Duff et al. 2017), the first of the basis
/// (t, w × t), as `ltc_orthonormal` in `ltc.wgsl`: the CPU's one copy, for the cells of spheres
/// and tubes here and for `cpu`'s local frame and BRDF samples.
pub(crate) fn orthonormal(w: DVec3) -> DVec3 {
    let sign = if w.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (sign + w.z);
    let b = w.x * w.y * a;
    DVec3::new(1.0 + sign * w.x * w.x * a, sign * b, -sign * w.x)
}

/// A sphere's or a tube's point-light equivalent at its centre ([`Light::incidence`]): the unit
/// direction to it and L (4 r |h| sin θ + π r²) / d² with its range window, θ between the
/// direction and its axis; nothing inside it.
pub(super) fn incidence(light: &Light, p: DVec3) -> (DVec3, f64) {
    let Some(c) = light.capsule() else { return (DVec3::ZERO, 0.0) };
    let d = c.centre - p;
    let d2 = d.length_squared();
    let along = (-d.dot(c.half_axis) / c.half_axis.length_squared().max(1e-30)).clamp(-1.0, 1.0);
    if d2 <= 0.0 || (d + c.half_axis * along).length_squared() <= c.radius * c.radius {
        return (DVec3::ZERO, 0.0);
    }
    let l = d / d2.sqrt();
    let r = c.radius;
    let projected = 4.0 * r * l.cross(c.half_axis).length() + std::f64::consts::PI * r * r;
    let e = f64::from(light.intensity) * projected / d2 * range_window(d2, f64::from(light.range));
    (l, e)
}
