//! The disk light of glTF's draft `EXT_lights_area`: a one-sided disk of uniform luminance
//! (cd/m², colour × intensity) emitting towards its local −Z, beside `shaders/lights/disk.wgsl`
//! (its reach at a shading point and its term; what the planar lights share is
//! `shaders/lights/area.wgsl`). LTC mode takes the vector form factor of the ellipse each lobe's
//! M⁻¹ makes of it (`docs/method.md`, §9); BRDF mode integrates the exact BRDF over it by the
//! same quadrature as a rectangle's, its cells on the disk by the concentric map.

use super::area::{self, DiskLight};
use super::{rect, Light, LightKind, LightTypeInfo};
use glam::Vec3;

/// The disk light's entry of the type table.
pub(super) const TYPE: LightTypeInfo = LightTypeInfo {
    name: "disk",
    wgsl_code: "LIGHT_DISK",
    clustered: true,
    wgsl_module: ("ltc_render::lights::disk", "lights/disk.wgsl", include_str!("../../shaders/lights/disk.wgsl")),
    cli: (
        "disk-lights",
        "0",
        "Number of random disk lights (0.05-0.25 m radii, each facing a random point of the scene; they share the random lights' total intensity with the point, spot and rectangle lights)",
    ),
};

impl Light {
    /// Makes a one-sided disk light of `radius` metres centred at `position`, emitting along
    /// `direction` (its local −Z), of `luminance` cd/m², without a range.
    ///
    /// ```
    /// use glam::Vec3;
    /// use ltc_render::{Light, LightKind};
    /// let disk = Light::disk(Vec3::Y, Vec3::NEG_Y, 0.1, Vec3::ONE, 100.0);
    /// assert_eq!(disk.kind, LightKind::Disk { radius: 0.1 });
    /// // Far away it is a point light of L A cos(θ') candela: 100 π 0.01 / 10².
    /// let e = disk.irradiance_at(Vec3::new(0.0, -9.0, 0.0));
    /// assert!((e - std::f32::consts::PI * 0.01).abs() < 1e-6);
    /// ```
    pub fn disk(position: Vec3, direction: Vec3, radius: f32, color: Vec3, luminance: f32) -> Self {
        let direction = direction.normalize_or(Vec3::NEG_Z);
        Self {
            kind: LightKind::Disk { radius },
            position,
            direction,
            color,
            intensity: luminance,
            range: 0.0,
        }
    }
}

/// Two orthogonal radii of the disk in world space, x × y along its +Z (−direction).
pub(super) fn radii(direction: Vec3, radius: f32) -> (Vec3, Vec3) {
    let x_axis = direction.any_orthonormal_vector();
    rect::half_axes(direction, x_axis, 2.0 * radius, 2.0 * radius)
}

/// The GPU shape entry of a disk light: two orthogonal radii and |x × y|² (`disk.wgsl`).
pub(super) fn gpu_shape(direction: Vec3, radius: f32) -> [[f32; 4]; 2] {
    area::planar_shape(radii(direction, radius))
}

/// The light as the CPU's area-light functions take it.
pub(super) fn disk(light: &Light, radius: f32) -> DiskLight {
    let (x, y) = radii(light.direction, radius);
    DiskLight {
        centre: light.position.as_dvec3(),
        radius_x: x.as_dvec3(),
        radius_y: y.as_dvec3(),
        luminance: (light.color * light.intensity).as_dvec3(),
    }
}

/// The area of a disk of `radius`.
pub(super) fn area(radius: f32) -> f64 {
    std::f64::consts::PI * f64::from(radius) * f64::from(radius)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disk_light_is_one_sided_and_validated() {
        let l = Light::disk(Vec3::Y, Vec3::new(0.0, -2.0, 0.0), 0.25, Vec3::ONE, 3.0);
        assert!((l.direction - Vec3::NEG_Y).length() < 1e-6);
        let (x, y) = radii(l.direction, 0.25);
        assert!((x.length() - 0.25).abs() < 1e-6 && x.dot(y).abs() < 1e-6);
        assert!((x.cross(y).normalize() + l.direction).length() < 1e-6, "x × y is its +Z");
        assert!(l.validate().is_ok());
        assert!(l.irradiance_at(Vec3::ZERO) > 0.0);
        assert_eq!(l.irradiance_at(Vec3::new(0.0, 2.0, 0.0)), 0.0);
        let bad = Light { kind: LightKind::Disk { radius: f32::NAN }, ..l };
        assert!(bad.validate().unwrap_err().to_string().contains("radius"));
    }
}
