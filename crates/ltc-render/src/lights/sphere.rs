//! The sphere light: a ball of radius r emitting uniform luminance (cd/m², colour × intensity)
//! outwards from its whole surface, beside `shaders/lights/sphere.wgsl` (what it shares with the
//! tube is `shaders/lights/capsule.wgsl`). LTC mode integrates both lobes over the disk of its
//! silhouette (`docs/method.md`, §10); BRDF mode integrates the exact BRDF over the cone it
//! subtends. Seen from afar it is the point light of L π r² candela.

use super::capsule::CapsuleLight;
use super::{Light, LightKind, LightTypeInfo};
use glam::Vec3;

/// The sphere light's entry of the type table.
pub(super) const TYPE: LightTypeInfo = LightTypeInfo {
    name: "sphere",
    wgsl_code: "LIGHT_SPHERE",
    clustered: true,
    wgsl_module: ("ltc_render::lights::sphere", "lights/sphere.wgsl", include_str!("../../shaders/lights/sphere.wgsl")),
    cli: (
        "sphere-lights",
        "0",
        "Number of random sphere lights (0.05-0.25 m radii; they share the random lights' total intensity with the point, spot and other area lights)",
    ),
};

impl Light {
    /// Makes a sphere light of `radius` metres centred at `position`, of `luminance` cd/m² on
    /// its whole surface, without a range.
    ///
    /// ```
    /// use glam::Vec3;
    /// use ltc_render::{Light, LightKind};
    /// let bulb = Light::sphere(Vec3::Y, 0.1, Vec3::ONE, 100.0);
    /// assert_eq!(bulb.kind, LightKind::Sphere { radius: 0.1 });
    /// // Far away it is a point light of L π r² candela: 100 π 0.01 / 10².
    /// let e = bulb.irradiance_at(Vec3::new(0.0, -9.0, 0.0));
    /// assert!((e - std::f32::consts::PI * 0.01).abs() < 1e-6);
    /// ```
    pub fn sphere(position: Vec3, radius: f32, color: Vec3, luminance: f32) -> Self {
        Self {
            kind: LightKind::Sphere { radius },
            position,
            direction: Vec3::NEG_Z,
            color,
            intensity: luminance,
            range: 0.0,
        }
    }
}

/// The light as the CPU's area-light functions take it: a capsule of length 0.
pub(super) fn capsule(light: &Light, radius: f32) -> CapsuleLight {
    CapsuleLight {
        centre: light.position.as_dvec3(),
        half_axis: glam::DVec3::ZERO,
        radius: f64::from(radius),
        luminance: (light.color * light.intensity).as_dvec3(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sphere_light_lights_every_side_and_is_validated() {
        let l = Light::sphere(Vec3::Y, 0.25, Vec3::ONE, 3.0);
        assert!(l.validate().is_ok());
        for p in [Vec3::ZERO, Vec3::new(0.0, 2.0, 0.0), Vec3::new(3.0, 1.0, 0.0)] {
            assert!(l.irradiance_at(p) > 0.0, "lit at {p}");
        }
        assert_eq!(l.irradiance_at(Vec3::new(0.0, 1.1, 0.0)), 0.0, "nothing inside");
        let bad = Light { kind: LightKind::Sphere { radius: -1.0 }, ..l };
        assert!(bad.validate().unwrap_err().to_string().contains("radius"));
    }
}
