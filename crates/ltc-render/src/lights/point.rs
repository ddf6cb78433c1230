//! The point light of KHR_lights_punctual: intensity in candela, E = I/d², beside
//! `shaders/lights/point.wgsl` (its geometry at a shading point and its culling sphere).

use super::{range_window, Light, LightKind, LightTypeInfo};
use glam::{DVec3, Vec3};

/// The point light's entry of the type table.
pub(super) const TYPE: LightTypeInfo = LightTypeInfo {
    name: "point",
    wgsl_code: "LIGHT_POINT",
    clustered: true,
    wgsl_module: (
        "ltc_render::lights::point",
        "lights/point.wgsl",
        include_str!("../../shaders/lights/point.wgsl"),
    ),
    cli: ("lights", "100", "Number of random point lights"),
};

impl Light {
    /// Makes a point light without a range.
    ///
    /// ```
    /// let l = ltc_render::Light::point(glam::Vec3::Y, glam::Vec3::ONE, 10.0);
    /// assert_eq!(l.irradiance_at(glam::Vec3::new(0.0, -1.0, 0.0)), 2.5);
    /// ```
    pub fn point(position: Vec3, color: Vec3, intensity: f32) -> Self {
        Self { kind: LightKind::Point, position, direction: Vec3::NEG_Z, color, intensity, range: 0.0 }
    }
}

/// The CPU twin of `point_light_sample` and `point_light_window`: the unit direction from `p`
/// to the light and the irradiance I/d² times the range window, for a white light; nothing at
/// the light itself.
pub(super) fn incidence(light: &Light, p: DVec3) -> (DVec3, f64) {
    let d = light.position.as_dvec3() - p;
    let d2 = d.length_squared();
    if d2 <= 0.0 {
        // At the light itself: no direction, and no surface faces it (the shaders skip it).
        return (DVec3::ZERO, 0.0);
    }
    let e = f64::from(light.intensity) / d2 * range_window(d2, f64::from(light.range));
    (d / d2.sqrt(), e)
}
