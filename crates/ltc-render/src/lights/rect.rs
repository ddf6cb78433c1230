//! The rectangle light of glTF's draft `EXT_lights_area`: a one-sided rectangle of uniform
//! luminance (cd/m², colour × intensity) emitting towards its local −Z, beside
//! `shaders/lights/rect.wgsl` (its geometry at a shading point, its term in each mode and its
//! plane test for the clustered loop). LTC mode integrates both lobes over it in closed form
//! (`docs/method.md`, §9); BRDF mode integrates the exact BRDF over its area by the midpoint rule
//! on n × n cells ([`DEFAULT_AREA_SAMPLES`]), the reference.

use super::area::{self, QuadLight};
use super::{range_window, InvalidLight, Light, LightKind, LightTypeInfo};
use glam::{DVec3, Vec3};

/// The rectangle light's entry of the type table.
pub(super) const TYPE: LightTypeInfo = LightTypeInfo {
    name: "rect",
    wgsl_code: "LIGHT_RECT",
    clustered: true,
    wgsl_module: ("ltc_render::lights::rect", "lights/rect.wgsl", include_str!("../../shaders/lights/rect.wgsl")),
    cli: (
        "rect-lights",
        "0",
        "Number of random rectangle lights (0.1-0.5 m sides, each facing a random point of the scene; they share the random lights' total intensity with the point, spot and disk lights)",
    ),
};

/// The cells per side of BRDF mode's midpoint rule over an area light (n × n cells), unless set
/// otherwise ([`crate::Renderer::set_area_light_samples`]).
pub const DEFAULT_AREA_SAMPLES: u32 = 8;

impl Light {
    /// Makes a one-sided `width` × `height` rectangle light (metres) centred at `position`,
    /// emitting along `direction` (its local −Z), its width along `x_axis` (made perpendicular
    /// to `direction` here), of `luminance` cd/m², without a range.
    ///
    /// ```
    /// use glam::Vec3;
    /// use ltc_render::{Light, LightKind};
    /// let panel = Light::rect(Vec3::Y, Vec3::NEG_Y, Vec3::X, 0.5, 0.25, Vec3::ONE, 100.0);
    /// assert_eq!(panel.kind, LightKind::Rect { x_axis: Vec3::X, width: 0.5, height: 0.25 });
    /// // Far away it is a point light of L A cos(θ') candela: 100 × 0.125 / 10².
    /// assert!((panel.irradiance_at(Vec3::new(0.0, -9.0, 0.0)) - 0.125).abs() < 1e-6);
    /// ```
    pub fn rect(
        position: Vec3,
        direction: Vec3,
        x_axis: Vec3,
        width: f32,
        height: f32,
        color: Vec3,
        luminance: f32,
    ) -> Self {
        let direction = direction.normalize_or(Vec3::NEG_Z);
        let x_axis =
            (x_axis - direction * direction.dot(x_axis)).normalize_or(direction.any_orthonormal_vector());
        Self {
            kind: LightKind::Rect { x_axis, width, height },
            position,
            direction,
            color,
            intensity: luminance,
            range: 0.0,
        }
    }
}

/// Checks a rectangle light's size ([`Light::validate`]): finite sides ≥ 0 and a unit x axis
/// perpendicular to the direction.
pub(super) fn validate(x_axis: Vec3, width: f32, height: f32, direction: Vec3) -> Result<(), InvalidLight> {
    if !(width.is_finite() && width >= 0.0 && height.is_finite() && height >= 0.0) {
        return Err(InvalidLight {
            quantity: "size (width, height)",
            value: format!("({width}, {height})"),
            expected: "finite sides ≥ 0 m",
        });
    }
    let unit = x_axis.is_finite() && (x_axis.length() - 1.0).abs() < 1e-3;
    if !unit || x_axis.dot(direction.normalize_or_zero()).abs() > 1e-3 {
        return Err(InvalidLight {
            quantity: "x axis",
            value: format!("[{}, {}, {}]", x_axis.x, x_axis.y, x_axis.z),
            expected: "a unit vector perpendicular to the direction",
        });
    }
    Ok(())
}

/// The light's half axes in world space: along its width (x) and its height (y = z × x, z = −
/// direction, so that x, y, z is right-handed and the light emits along −z).
pub(super) fn half_axes(direction: Vec3, x_axis: Vec3, width: f32, height: f32) -> (Vec3, Vec3) {
    let z = -direction;
    (x_axis * (0.5 * width), z.cross(x_axis) * (0.5 * height))
}

/// The GPU shape entry of a rectangle light: its two half axes and |x × y|² (`rect.wgsl`).
pub(super) fn gpu_shape(direction: Vec3, x_axis: Vec3, width: f32, height: f32) -> [[f32; 4]; 2] {
    area::planar_shape(half_axes(direction, x_axis, width, height))
}

/// The light as the CPU's area-light functions take it.
pub(super) fn quad(light: &Light, x_axis: Vec3, width: f32, height: f32) -> QuadLight {
    let luminance = (light.color * light.intensity).as_dvec3();
    QuadLight::rectangle(
        light.position.as_dvec3(),
        x_axis.as_dvec3(),
        -light.direction.as_dvec3(),
        f64::from(width),
        f64::from(height),
        luminance,
    )
}

/// The area light's point-light equivalent at `p` (the CPU twin of the floor's term in
/// `shade_area`, shading.wgsl): the unit direction to its centre and L A cos θ′ / d², θ′ the angle from
/// its emitting normal, times the range window; nothing behind it.
pub(super) fn incidence(light: &Light, p: DVec3, area: f64) -> (DVec3, f64) {
    let d = light.position.as_dvec3() - p;
    let d2 = d.length_squared();
    if d2 <= 0.0 {
        return (DVec3::ZERO, 0.0);
    }
    let l = d / d2.sqrt();
    let facing = light.direction.as_dvec3().normalize_or_zero().dot(-l).max(0.0);
    let e = f64::from(light.intensity) * area * facing / d2 * range_window(d2, f64::from(light.range));
    (l, e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rectangle_light_has_right_handed_axes_and_emits_along_its_direction() {
        let l = Light::rect(Vec3::Y, Vec3::NEG_Y, Vec3::new(1.0, 0.5, 0.0), 2.0, 1.0, Vec3::ONE, 3.0);
        let LightKind::Rect { x_axis, .. } = l.kind else { panic!("a rect") };
        assert!((x_axis - Vec3::X).length() < 1e-6, "made perpendicular to the direction");
        let (x, y) = half_axes(l.direction, x_axis, 2.0, 1.0);
        assert!((x.cross(y).normalize() + l.direction).length() < 1e-6, "x × y is its +Z");
        assert!(l.validate().is_ok());
        // Lit below, dark above (one-sided).
        assert!(l.irradiance_at(Vec3::ZERO) > 0.0);
        assert_eq!(l.irradiance_at(Vec3::new(0.0, 2.0, 0.0)), 0.0);
        let bad = Light { kind: LightKind::Rect { x_axis: Vec3::Y, width: 1.0, height: 1.0 }, ..l };
        assert!(bad.validate().unwrap_err().to_string().contains("x axis"));
        let bad = Light { kind: LightKind::Rect { x_axis: Vec3::X, width: -1.0, height: 1.0 }, ..l };
        assert!(bad.validate().unwrap_err().to_string().contains("size"));
    }
}
