//! The area lights' shapes on the CPU, as the area-light functions of [`crate::cpu`] take them:
//! [`QuadLight`] (a rectangle's corners) and [`DiskLight`] (a disk's centre and radii), with the
//! one-sided test the shaders apply (`shaders/lights/area.wgsl`) and the quadrature's points.

use glam::{DVec3, Vec3};

/// Returns the GPU shape entry of a planar light of orthogonal half axes x, y (`area.wgsl`): x and
/// |x × y|², then y.
pub(super) fn planar_shape((x, y): (Vec3, Vec3)) -> [[f32; 4]; 2] {
    [[x.x, x.y, x.z, x.cross(y).length_squared()], [y.x, y.y, y.z, 0.0]]
}

/// A rectangle light as the area-light functions take it: its corners in
/// world space, counter-clockwise about its own +Z (it emits along −Z, as `EXT_lights_area`
/// lights do), and its luminance in cd/m² (colour × intensity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadLight {
    /// The corners, counter-clockwise about the light's +Z.
    pub corners: [DVec3; 4],
    /// Luminance, cd/m², per channel.
    pub luminance: DVec3,
}

impl QuadLight {
    /// Makes a `width` × `height` rectangle at `centre` with its width along `x_axis` and its
    /// emitting side towards −`z_axis` (both unit, perpendicular).
    ///
    /// ```
    /// use glam::DVec3;
    /// let q = ltc_render::cpu::QuadLight::rectangle(DVec3::Y, DVec3::X, DVec3::Y, 2.0, 1.0, DVec3::ONE);
    /// assert_eq!(q.corners[0], DVec3::new(1.0, 1.0, -0.5));
    /// ```
    pub fn rectangle(
        centre: DVec3,
        x_axis: DVec3,
        z_axis: DVec3,
        width: f64,
        height: f64,
        luminance: DVec3,
    ) -> Self {
        let x = x_axis * (0.5 * width);
        let y = z_axis.cross(x_axis) * (0.5 * height);
        Self { corners: [centre + x + y, centre - x + y, centre - x - y, centre + x - y], luminance }
    }

    /// Returns the centre and the half axes along the width and the height.
    pub fn centre_and_half_axes(&self) -> (DVec3, DVec3, DVec3) {
        let [c0, c1, c2, _] = self.corners;
        ((c0 + c2) * 0.5, (c0 - c1) * 0.5, (c1 - c2) * 0.5)
    }

    /// Tells whether the light can light a point `p` of normal `n`: `p` is in front of its plane
    /// (by more than 1e-4 of its distance to the centre) and some of it is above `p`'s tangent
    /// plane (the twin of `rect_light_sample`'s test).
    pub fn can_light(&self, p: DVec3, n: DVec3) -> bool {
        self.planar().can_light(p, n)
    }

    pub(crate) fn planar(&self) -> Planar {
        let (c, hx, hy) = self.centre_and_half_axes();
        Planar { c, hx, hy, disk: false }
    }
}

/// A disk light as the area-light functions take it: its centre, two orthogonal radii
/// (`radius_x` × `radius_y` along its own +Z; it emits along −Z), and its luminance in cd/m².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiskLight {
    /// The centre.
    pub centre: DVec3,
    /// A radius, along the disk's local +X.
    pub radius_x: DVec3,
    /// The radius along its local +Y, orthogonal to `radius_x`, of the same length.
    pub radius_y: DVec3,
    /// Luminance, cd/m², per channel.
    pub luminance: DVec3,
}

impl DiskLight {
    /// Tells whether the light can light a point `p` of normal `n`: `p` is in front of its plane
    /// (by more than 1e-4 of its distance to the centre) and some of it is above `p`'s tangent
    /// plane (the twin of `disk_light_sample`'s test).
    pub fn can_light(&self, p: DVec3, n: DVec3) -> bool {
        self.planar().can_light(p, n)
    }

    pub(crate) fn planar(&self) -> Planar {
        Planar { c: self.centre, hx: self.radius_x, hy: self.radius_y, disk: true }
    }
}

/// A one-sided planar light's geometry: centre, orthogonal half axes (a rectangle's, or a disk's
/// radii), and which of the two it is.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Planar {
    pub(crate) c: DVec3,
    pub(crate) hx: DVec3,
    pub(crate) hy: DVec3,
    pub(crate) disk: bool,
}

impl Planar {
    /// The twin of `area_light_sample`'s test: in front of the plane, and not wholly below the
    /// tangent plane of `n` (the light's highest point is its reach above its centre along `n`).
    pub(crate) fn can_light(&self, p: DVec3, n: DVec3) -> bool {
        let (to_light, normal) = (self.c - p, self.hx.cross(self.hy));
        let height = to_light.dot(normal);
        let in_front =
            height > 0.0 && height * height > 1e-8 * normal.length_squared() * to_light.length_squared();
        let (nx, ny) = (n.dot(self.hx), n.dot(self.hy));
        let reach = if self.disk { nx.hypot(ny) } else { nx.abs() + ny.abs() };
        in_front && n.dot(to_light) + reach > 0.0
    }

    pub(crate) fn area(&self) -> f64 {
        self.hx.cross(self.hy).length() * if self.disk { std::f64::consts::PI } else { 4.0 }
    }

    /// The light's point at cell (u, w), relative to its centre: the twin of `area_point`.
    pub(crate) fn point(&self, u: f64, w: f64) -> DVec3 {
        let (x, y) = if self.disk { concentric_disk(u, w) } else { (2.0 * u - 1.0, 2.0 * w - 1.0) };
        self.hx * x + self.hy * y
    }

    /// Whether a point of the light's plane, relative to its centre, is on the light.
    pub(crate) fn contains(&self, q: DVec3) -> bool {
        let (x, y) = (q.dot(self.hx) / self.hx.length_squared(), q.dot(self.hy) / self.hy.length_squared());
        if self.disk {
            x * x + y * y <= 1.0
        } else {
            x.abs() <= 1.0 && y.abs() <= 1.0
        }
    }
}

/// Point (x, y) of the unit disk at cell (u, w) of the unit square, by Shirley and Chiu's
/// concentric map: the twin of `concentric_disk`.
fn concentric_disk(u: f64, w: f64) -> (f64, f64) {
    let (a, b) = (2.0 * u - 1.0, 2.0 * w - 1.0);
    if a == 0.0 && b == 0.0 {
        return (0.0, 0.0);
    }
    let quarter = std::f64::consts::FRAC_PI_4;
    let (r, phi) =
        if a.abs() > b.abs() { (a, quarter * (b / a)) } else { (b, 2.0 * quarter - quarter * (a / b)) };
    (r * phi.cos(), r * phi.sin())
}
