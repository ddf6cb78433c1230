//! The directional light of KHR_lights_punctual: illuminance in lux along its direction, no
//! distance falloff, no range, no position; beside `shaders/lights/directional.wgsl` (its
//! geometry at a shading point). Not clustered: every pixel's loop runs over every one.

use super::{Light, LightKind, LightTypeInfo};
use glam::{DVec3, Vec3};

/// The directional light's entry of the type table.
pub(super) const TYPE: LightTypeInfo = LightTypeInfo {
    name: "directional",
    wgsl_code: "LIGHT_DIRECTIONAL",
    clustered: false,
    wgsl_module: (
        "ltc_render::lights::directional",
        "lights/directional.wgsl",
        include_str!("../../shaders/lights/directional.wgsl"),
    ),
    cli: (
        "directional-lights",
        "0",
        "Number of random directional lights, shining down from 30 to 75 degrees of elevation",
    ),
};

impl Light {
    /// Makes a directional light shining along `direction` (normalised here), of
    /// `illuminance` lux.
    ///
    /// ```
    /// let sun = ltc_render::Light::directional(glam::Vec3::NEG_Y, glam::Vec3::ONE, 3.0);
    /// assert_eq!(sun.irradiance_at(glam::Vec3::new(7.0, 1.0, 2.0)), 3.0);
    /// ```
    pub fn directional(direction: Vec3, color: Vec3, illuminance: f32) -> Self {
        let direction = direction.normalize_or(Vec3::NEG_Y);
        Self {
            kind: LightKind::Directional,
            position: Vec3::ZERO,
            direction,
            color,
            intensity: illuminance,
            range: 0.0,
        }
    }
}

/// The GPU direction entry of a directional light: xyz the unit direction it shines along.
pub(super) fn gpu_cone(direction: Vec3) -> [f32; 4] {
    let d = direction.normalize_or_zero();
    [d.x, d.y, d.z, 0.0]
}

/// The CPU twin of `directional_light_sample`: the direction towards the light and its
/// illuminance, the same at every point.
pub(super) fn incidence(light: &Light) -> (DVec3, f64) {
    (-light.direction.as_dvec3().normalize_or_zero(), f64::from(light.intensity))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lights::GpuLight;

    #[test]
    fn a_directional_light_has_no_falloff_no_range_and_shines_along_its_direction() {
        let sun = Light::directional(Vec3::new(0.0, -2.0, 0.0), Vec3::ONE, 4.0).with_range(3.0);
        for p in [DVec3::ZERO, DVec3::new(100.0, -50.0, 7.0)] {
            assert_eq!(sun.incidence(p), (DVec3::Y, 4.0));
        }
        let gpu = GpuLight::from(&sun);
        assert_eq!(gpu.position_range[3], 0.0, "no range on the GPU either");
        assert_eq!(gpu.intensity[3], 0.0);
        assert_eq!(crate::lights::gpu_shape(&sun)[0], [0.0, -1.0, 0.0, 0.0]);
        assert_eq!(crate::LightRange::Fixed(2.0).apply(sun, crate::LightLoop::Clustered), sun);
        assert_eq!(sun.effective_range(1e-3), 0.0);
    }
}
