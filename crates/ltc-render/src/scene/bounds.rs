//! Axis-aligned bounds, and a camera framed from them.

use super::Camera;
use glam::{Mat4, Vec3};

/// An axis-aligned box in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Smallest corner.
    pub min: Vec3,
    /// Largest corner.
    pub max: Vec3,
}

impl Bounds {
    /// Returns the bounds of some points; `None` if there are none or one is not finite.
    ///
    /// ```
    /// use glam::Vec3;
    /// let b = ltc_render::scene::Bounds::of_points([Vec3::ZERO, Vec3::ONE]).unwrap();
    /// assert_eq!(b.max, Vec3::ONE);
    /// ```
    pub fn of_points(points: impl IntoIterator<Item = Vec3>) -> Option<Self> {
        let mut it = points.into_iter();
        let first = it.next()?;
        let mut b = Bounds { min: first, max: first };
        for p in it {
            b.min = b.min.min(p);
            b.max = b.max.max(p);
        }
        (b.min.is_finite() && b.max.is_finite()).then_some(b)
    }

    /// Returns the union of two boxes.
    pub fn union(self, o: Bounds) -> Bounds {
        Bounds { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    /// Returns the box around this one's eight corners after a transform.
    pub fn transformed(&self, m: Mat4) -> Bounds {
        let corners = (0..8).map(|i| {
            let pick = |bit: u32, lo: f32, hi: f32| if i & bit == 0 { lo } else { hi };
            m.transform_point3(Vec3::new(
                pick(1, self.min.x, self.max.x),
                pick(2, self.min.y, self.max.y),
                pick(4, self.min.z, self.max.z),
            ))
        });
        Bounds::of_points(corners).unwrap_or(*self)
    }

    /// Returns the centre.
    pub fn center(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }

    /// Returns the edge lengths.
    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }

    /// Returns the radius of the bounding sphere (half the diagonal), at least 1e-6 of the largest
    /// coordinate and at least [`Bounds::MIN_RADIUS`], so that a flat, point-like or sub-micrometre
    /// scene still gets a camera whose distances an f32 holds.
    pub fn radius(&self) -> f32 {
        let scale = self.min.abs().max(self.max.abs()).max_element();
        (0.5 * self.size().length()).max(scale * 1e-6).max(Self::MIN_RADIUS)
    }

    /// The smallest radius a scene is framed with: one micrometre.
    pub const MIN_RADIUS: f32 = 1e-6;

    /// Makes a camera that sees the whole bounding sphere at a vertical field of view, from the
    /// front (+z) and above, with near and far planes around the sphere (tight, since the clusters'
    /// depth slices span them).
    ///
    /// ```
    /// use glam::Vec3;
    /// let b = ltc_render::scene::Bounds { min: Vec3::splat(-0.001), max: Vec3::splat(0.001) };
    /// let c = b.framing_camera(45f32.to_radians());
    /// assert!(c.position.length() < 0.01 && c.near > 0.0);
    /// ```
    pub fn framing_camera(&self, fov_y: f32) -> Camera {
        let r = self.radius();
        let distance = r / (0.5 * fov_y).sin() * 1.05;
        let dir = Vec3::new(0.0, 0.55, 1.0).normalize();
        Camera {
            position: self.center() + dir * distance,
            target: self.center(),
            fov_y,
            near: (distance - r).max(0.0) * 0.5 + r * 0.02,
            far: distance + 2.0 * r,
            projection: crate::scene::Projection::Perspective,
        }
    }
}
