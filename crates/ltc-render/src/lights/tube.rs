//! The tube light: a capsule — a cylinder of length ℓ and radius r with hemispherical caps —
//! emitting uniform luminance (cd/m², colour × intensity) outwards from its whole surface,
//! beside `shaders/lights/tube.wgsl` (what it shares with the sphere is
//! `shaders/lights/capsule.wgsl`). LTC mode integrates both lobes over its silhouette: the
//! rectangle that the cylinder subtends and half of each cap's sphere (`docs/method.md`, §10);
//! BRDF mode integrates the exact BRDF over its visible surface.

use super::capsule::CapsuleLight;
use super::{Light, LightKind, LightTypeInfo};
use glam::Vec3;

/// The tube light's entry of the type table.
pub(super) const TYPE: LightTypeInfo = LightTypeInfo {
    name: "tube",
    wgsl_code: "LIGHT_TUBE",
    clustered: true,
    wgsl_module: ("ltc_render::lights::tube", "lights/tube.wgsl", include_str!("../../shaders/lights/tube.wgsl")),
    cli: (
        "tube-lights",
        "0",
        "Number of random tube lights (0.1-0.5 m long, 0.02-0.05 m radii, random axes; they share the random lights' total intensity with the point, spot and other area lights)",
    ),
};

impl Light {
    /// Makes a tube light centred at `position`: a cylinder of `length` metres along `axis`
    /// (made unit here) and of `radius` metres with hemispherical caps, of `luminance` cd/m²
    /// on its whole surface, without a range. Its axis is the light's `direction`.
    ///
    /// ```
    /// use glam::Vec3;
    /// use ltc_render::{Light, LightKind};
    /// let tube = Light::tube(Vec3::Y, Vec3::new(2.0, 0.0, 0.0), 1.0, 0.05, Vec3::ONE, 100.0);
    /// assert_eq!(tube.kind, LightKind::Tube { length: 1.0, radius: 0.05 });
    /// assert_eq!(tube.direction, Vec3::X);
    /// // Far away, across its axis, it is a point light of L (2 r ℓ + π r²) candela.
    /// let e = tube.irradiance_at(Vec3::new(0.0, -99.0, 0.0));
    /// let want = 100.0 * (0.1 + std::f32::consts::PI * 0.0025) / 1e4;
    /// assert!((e - want).abs() < 1e-6 * want);
    /// ```
    pub fn tube(position: Vec3, axis: Vec3, length: f32, radius: f32, color: Vec3, luminance: f32) -> Self {
        Self {
            kind: LightKind::Tube { length, radius },
            position,
            direction: axis.normalize_or(Vec3::X),
            color,
            intensity: luminance,
            range: 0.0,
        }
    }
}

/// The half axis: the unit axis times half the length.
pub(super) fn half_axis(axis: Vec3, length: f32) -> Vec3 {
    axis.normalize_or_zero() * (0.5 * length)
}

/// The light as the CPU's area-light functions take it.
pub(super) fn capsule(light: &Light, length: f32, radius: f32) -> CapsuleLight {
    CapsuleLight {
        centre: light.position.as_dvec3(),
        half_axis: half_axis(light.direction, length).as_dvec3(),
        radius: f64::from(radius),
        luminance: (light.color * light.intensity).as_dvec3(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tube_light_is_dim_along_its_axis_and_validated() {
        let l = Light::tube(Vec3::ZERO, Vec3::X, 1.0, 0.05, Vec3::ONE, 3.0);
        assert!(l.validate().is_ok());
        // Along its axis it shows its caps only, π r²; across it 2 r ℓ + π r² in all.
        let (along, across) =
            (l.irradiance_at(Vec3::new(10.0, 0.0, 0.0)), l.irradiance_at(Vec3::new(0.0, 10.0, 0.0)));
        let cap = std::f32::consts::PI * 0.0025;
        assert!((across / along - (0.1 + cap) / cap).abs() < 1e-3 * across / along);
        assert_eq!(l.irradiance_at(Vec3::new(0.5, 0.0, 0.0)), 0.0, "nothing inside");
        let bad = Light { kind: LightKind::Tube { length: f32::INFINITY, radius: 0.1 }, ..l };
        assert!(bad.validate().unwrap_err().to_string().contains("length"));
    }
}
