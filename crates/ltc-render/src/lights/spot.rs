//! The spot light of KHR_lights_punctual: a point light inside a cone around its direction,
//! with the specification's smooth angular attenuation, beside `shaders/lights/spot.wgsl` (its
//! geometry at a shading point and its cone test for the clustered loop).

use super::{point, InvalidLight, Light, LightKind, LightTypeInfo};
use glam::{DVec3, Vec3};

/// The spot light's entry of the type table.
pub(super) const TYPE: LightTypeInfo = LightTypeInfo {
    name: "spot",
    wgsl_code: "LIGHT_SPOT",
    clustered: true,
    wgsl_module: ("ltc_render::lights::spot", "lights/spot.wgsl", include_str!("../../shaders/lights/spot.wgsl")),
    cli: ("spot-lights", "0", "Number of random spot lights, each aimed at a random point of the scene (they share the random lights' total intensity with the point lights)"),
};

impl Light {
    /// Makes a spot light without a range, pointing along `direction` (normalised here), with
    /// its cone angles in radians (clamped to 0 ≤ inner ≤ outer ≤ π/2; a NaN angle is kept,
    /// and [`Light::validate`] refuses it).
    ///
    /// ```
    /// use glam::Vec3;
    /// // A spot light pointing down lights the point below it, not one beside it.
    /// let spot = ltc_render::Light::spot(Vec3::Y, -Vec3::Y, Vec3::ONE, 10.0, 0.2, 0.4);
    /// assert_eq!(spot.irradiance_at(Vec3::ZERO), 10.0);
    /// assert_eq!(spot.irradiance_at(Vec3::new(5.0, 0.0, 0.0)), 0.0);
    /// ```
    pub fn spot(
        position: Vec3,
        direction: Vec3,
        color: Vec3,
        intensity: f32,
        inner: f32,
        outer: f32,
    ) -> Self {
        // A NaN angle stays NaN (clamp passes it through), for validate to name.
        let outer = outer.clamp(0.0, std::f32::consts::FRAC_PI_2);
        let inner = if outer.is_nan() { inner } else { inner.clamp(0.0, outer) };
        let kind = LightKind::Spot { inner_cone_angle: inner, outer_cone_angle: outer };
        Self { kind, position, direction: direction.normalize_or(Vec3::NEG_Z), color, intensity, range: 0.0 }
    }
}

/// Checks whether spot cone angles (radians) lie in KHR_lights_punctual's domain,
/// 0 ≤ inner ≤ outer ≤ π/2 (NaN and infinities do not).
pub(crate) fn cone_in_domain(inner: f32, outer: f32) -> bool {
    0.0 <= inner && inner <= outer && outer <= std::f32::consts::FRAC_PI_2
}

/// Checks a spot light's cone ([`Light::validate`]).
pub(super) fn validate_cone(inner: f32, outer: f32) -> Result<(), InvalidLight> {
    if cone_in_domain(inner, outer) {
        return Ok(());
    }
    Err(InvalidLight {
        quantity: "cone (inner, outer)",
        value: format!("({inner}, {outer})"),
        expected: "0 ≤ inner ≤ outer ≤ π/2 radians",
    })
}

/// Computes KHR_lights_punctual's angular attenuation of a spot light (the specification's
/// implementation note): clamp(cos θ · s + o, 0, 1)², θ the angle between the light's
/// direction and the direction from the light to the point ([`scale_offset`] gives s and o).
/// The CPU twin of `spot_attenuation` in `spot.wgsl`.
///
/// ```
/// use ltc_render::lights::spot;
/// let (s, o) = spot::scale_offset(0.2, 0.4);
/// assert_eq!(spot::attenuation(1.0, s, o), 1.0);
/// assert_eq!(spot::attenuation(0.4f64.cos() - 1e-6, s, o), 0.0);
/// ```
pub fn attenuation(cos_theta: f64, scale: f64, offset: f64) -> f64 {
    let a = (cos_theta * scale + offset).clamp(0.0, 1.0);
    a * a
}

/// Computes the cone scale s = 1 / max(0.001, cos inner − cos outer) and offset
/// o = −cos outer · s of [`attenuation`] for cone angles in radians.
pub fn scale_offset(inner: f32, outer: f32) -> (f64, f64) {
    let (ci, co) = (f64::from(inner).cos(), f64::from(outer).cos());
    let scale = 1.0 / (ci - co).max(0.001);
    (scale, -co * scale)
}

/// The GPU cone of a spot light (its direction entry, `lights/spot.wgsl`): xyz the
/// direction times the cone scale s, w the cone offset o.
pub(super) fn gpu_cone(direction: Vec3, inner: f32, outer: f32) -> [f32; 4] {
    let (scale, offset) = scale_offset(inner, outer);
    let s = direction.normalize_or_zero() * scale as f32;
    [s.x, s.y, s.z, offset as f32]
}

/// The CPU twin of `spot_light_sample` and `spot_light_window`: a point light's incidence
/// times the cone's attenuation.
pub(super) fn incidence(light: &Light, p: DVec3, inner: f32, outer: f32) -> (DVec3, f64) {
    let (w, e) = point::incidence(light, p);
    let (scale, offset) = scale_offset(inner, outer);
    (w, e * attenuation(-w.dot(light.direction.as_dvec3().normalize_or_zero()), scale, offset))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spot_cone_follows_the_specification_at_its_edges() {
        let spot =
            |inner: f32, outer: f32| Light::spot(Vec3::ZERO, Vec3::NEG_Y, Vec3::ONE, 1.0, inner, outer);
        let at = |l: &Light, angle: f64| l.incidence(DVec3::new(angle.sin(), -angle.cos(), 0.0)).1;
        let s = spot(0.2, 0.4);
        // Full inside the inner cone, zero outside the outer one, smooth and squared between.
        assert_eq!(at(&s, 0.0), 1.0);
        assert_eq!(at(&s, 0.19), 1.0);
        assert_eq!(at(&s, 0.41), 0.0);
        let (scale, offset) = scale_offset(0.2, 0.4);
        let mid = ((0.3f64.cos() * scale + offset).clamp(0.0, 1.0)).powi(2);
        assert!((at(&s, 0.3) - mid).abs() < 1e-12 && mid > 0.0 && mid < 1.0);
        // inner = outer: a hard edge (the specification's 0.001 floor on cos inner - cos outer).
        let hard = spot(0.3, 0.3);
        assert_eq!(at(&hard, 0.29), 1.0);
        assert_eq!(at(&hard, 0.31), 0.0);
        // inner > outer is clamped to inner = outer.
        assert_eq!(spot(0.5, 0.3).kind, LightKind::Spot { inner_cone_angle: 0.3, outer_cone_angle: 0.3 });
        // At the apex: no direction, no light, and no NaN.
        assert_eq!(s.incidence(DVec3::ZERO), (DVec3::ZERO, 0.0));
        // Behind the light: nothing.
        assert_eq!(s.incidence(DVec3::new(0.0, 1.0, 0.0)).1, 0.0);
    }
}
