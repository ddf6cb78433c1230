//! The lights of KHR_lights_punctual — point, spot and directional (intensity in candela, E = I/d²,
//! or illuminance in lux) — and seeded random light sets.

use glam::{DVec3, Vec3};

/// The type of a light, with its type's own parameters (KHR_lights_punctual's `type` and `spot`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum LightKind {
    /// A point light: intensity in candela, E = I/d².
    #[default]
    Point,
    /// A spot light: a point light inside a cone around its direction, with the specification's
    /// smooth angular attenuation between the inner and the outer cone (radians,
    /// 0 ≤ inner ≤ outer ≤ π/2).
    Spot {
        /// Angle from the axis where the falloff begins (glTF default 0).
        inner_cone_angle: f32,
        /// Angle from the axis where the light ends (glTF default π/4).
        outer_cone_angle: f32,
    },
    /// A directional light: illuminance in lux along its direction, no distance falloff, no
    /// range, no position.
    Directional,
}

/// The WGSL codes of the light types (the order a light set keeps them in).
pub(crate) const LIGHT_KIND_CONSTANTS: &[(&str, u32)] =
    &[("LIGHT_POINT", 0), ("LIGHT_SPOT", 1), ("LIGHT_DIRECTIONAL", 2)];

impl LightKind {
    /// The type's place in a light set's order, as `LIGHT_POINT`, `LIGHT_SPOT` and
    /// `LIGHT_DIRECTIONAL` in WGSL: 0, 1, 2.
    pub fn code(self) -> u32 {
        match self {
            LightKind::Point => 0,
            LightKind::Spot { .. } => 1,
            LightKind::Directional => 2,
        }
    }

    /// The KHR_lights_punctual name of the type: `point`, `spot` or `directional`.
    pub fn name(self) -> &'static str {
        match self {
            LightKind::Point => "point",
            LightKind::Spot { .. } => "spot",
            LightKind::Directional => "directional",
        }
    }
}

/// A light of any KHR_lights_punctual type.
///
/// ```
/// use glam::Vec3;
/// use ltc_render::Light;
/// let point = Light::point(Vec3::Y, Vec3::ONE, 10.0);
/// assert_eq!(point.irradiance_at(Vec3::new(0.0, -1.0, 0.0)), 2.5);
/// // A spot light pointing down lights the point below it, not one beside it.
/// let spot = Light::spot(Vec3::Y, -Vec3::Y, Vec3::ONE, 10.0, 0.2, 0.4);
/// assert_eq!(spot.irradiance_at(Vec3::ZERO), 10.0);
/// assert_eq!(spot.irradiance_at(Vec3::new(5.0, 0.0, 0.0)), 0.0);
/// let sun = Light::directional(Vec3::new(0.0, -1.0, 0.0), Vec3::ONE, 3.0);
/// assert_eq!(sun.irradiance_at(Vec3::new(7.0, 1.0, 2.0)), 3.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(into = "KhrLight", try_from = "KhrLight")]
pub struct Light {
    /// Type and type parameters.
    pub kind: LightKind,
    /// World position (unused by a directional light).
    pub position: Vec3,
    /// Unit world direction the light points along (spot and directional; a glTF light node's
    /// −Z); unused by a point light.
    pub direction: Vec3,
    /// Linear RGB colour.
    pub color: Vec3,
    /// Luminous intensity in candela (point, spot) or illuminance in lux (directional).
    pub intensity: f32,
    /// Range in metres (0: unbounded). Where it is set, every mode applies [`range_window`]. A
    /// directional light has none.
    pub range: f32,
}

impl Light {
    /// A point light without a range.
    pub fn point(position: Vec3, color: Vec3, intensity: f32) -> Self {
        Self { kind: LightKind::Point, position, direction: Vec3::NEG_Z, color, intensity, range: 0.0 }
    }

    /// A spot light without a range, pointing along `direction` (normalised here), with its
    /// cone angles in radians (clamped to 0 ≤ inner ≤ outer ≤ π/2; a NaN angle is kept, and
    /// [`Light::validate`] refuses it).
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

    /// A directional light shining along `direction` (normalised here), of `illuminance` lux.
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

    /// The same light with a range in metres (ignored by a directional light).
    pub fn with_range(self, range: f32) -> Self {
        Self { range, ..self }
    }

    /// Whether the light is directional (not clustered: every pixel loops over it).
    pub fn is_directional(&self) -> bool {
        self.kind == LightKind::Directional
    }
}

/// Whether spot cone angles (radians) lie in KHR_lights_punctual's domain,
/// 0 ≤ inner ≤ outer ≤ π/2 (NaN and infinities do not).
pub(crate) fn cone_in_domain(inner: f32, outer: f32) -> bool {
    0.0 <= inner && inner <= outer && outer <= std::f32::consts::FRAC_PI_2
}

/// A light value outside the domain the renderer shades: which quantity, its value, and what
/// is expected.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("its {quantity} is {value} ({expected} expected)")]
pub struct InvalidLight {
    /// The quantity, e.g. `intensity` or `colour × intensity`.
    pub quantity: &'static str,
    /// Its value as given.
    pub value: String,
    /// The domain, in words.
    pub expected: &'static str,
}

impl Light {
    /// Checks that the light is one the renderer can shade without an infinite or NaN pixel:
    /// every number finite; a position within ±[`crate::scene::MAX_COORDINATE`]; colour and
    /// intensity ≥ 0 and their product finite in every channel;
    /// range ≥ 0; a spot or directional light with a non-zero direction; spot cone angles
    /// within 0 ≤ inner ≤ outer ≤ π/2. [`crate::Renderer::set_lights`] and
    /// [`crate::Renderer::update_lights`] refuse a light that fails it.
    ///
    /// ```
    /// use glam::Vec3;
    /// use ltc_render::Light;
    /// assert!(Light::point(Vec3::ZERO, Vec3::ONE, 10.0).validate().is_ok());
    /// let e = Light::point(Vec3::ZERO, Vec3::splat(1e38), 10.0).validate().unwrap_err();
    /// assert_eq!(e.to_string(), "its colour × intensity is inf (finite expected)");
    /// ```
    pub fn validate(&self) -> Result<(), InvalidLight> {
        let bad = |quantity, value: String, expected| Err(InvalidLight { quantity, value, expected });
        let vector = |v: Vec3| format!("[{}, {}, {}]", v.x, v.y, v.z);
        if !(self.intensity.is_finite() && self.intensity >= 0.0) {
            return bad("intensity", self.intensity.to_string(), "a finite number ≥ 0");
        }
        if !(self.color.is_finite() && self.color.min_element() >= 0.0) {
            return bad("colour", vector(self.color), "finite channels ≥ 0");
        }
        let product = self.color * self.intensity;
        if !product.is_finite() {
            return bad("colour × intensity", product.max_element().to_string(), "finite");
        }
        if !(self.range.is_finite() && self.range >= 0.0) {
            return bad("range", self.range.to_string(), "a finite number ≥ 0 (0: unbounded)");
        }
        if !self.is_directional() && !crate::scene::within(self.position, crate::scene::MAX_COORDINATE) {
            return bad("position", vector(self.position), "coordinates within ±1e12 m");
        }
        if self.kind != LightKind::Point
            && !(self.direction.is_finite() && self.direction.length_squared() > 0.0)
        {
            return bad("direction", vector(self.direction), "finite and non-zero");
        }
        if let LightKind::Spot { inner_cone_angle: inner, outer_cone_angle: outer } = self.kind {
            if !cone_in_domain(inner, outer) {
                return bad(
                    "cone (inner, outer)",
                    format!("({inner}, {outer})"),
                    "0 ≤ inner ≤ outer ≤ π/2 radians",
                );
            }
        }
        Ok(())
    }
}

/// The KHR_lights_punctual angular attenuation of a spot light (the specification's
/// implementation note): with s = 1 / max(0.001, cos inner − cos outer) and o = −cos outer · s,
/// clamp(cos θ · s + o, 0, 1)², θ the angle between the light's direction and the direction from
/// the light to the point. The GPU stores s·direction and o (`Light.spot` in `lights.wgsl`).
///
/// ```
/// let (s, o) = ltc_render::spot_scale_offset(0.2, 0.4);
/// assert_eq!(ltc_render::spot_attenuation(1.0, s, o), 1.0);
/// assert_eq!(ltc_render::spot_attenuation(0.4f64.cos() - 1e-6, s, o), 0.0);
/// ```
pub fn spot_attenuation(cos_theta: f64, scale: f64, offset: f64) -> f64 {
    let a = (cos_theta * scale + offset).clamp(0.0, 1.0);
    a * a
}

/// The cone scale s and offset o of [`spot_attenuation`] for cone angles in radians.
pub fn spot_scale_offset(inner: f32, outer: f32) -> (f64, f64) {
    let (ci, co) = (f64::from(inner).cos(), f64::from(outer).cos());
    let scale = 1.0 / (ci - co).max(0.001);
    (scale, -co * scale)
}

/// Irradiance below which a light without a range is taken to end (in the units of E = I / d²,
/// i.e. lux for a white light): the derived range is √(I_max / cut-off), I_max the light's
/// brightest channel of colour × intensity.
pub const DEFAULT_IRRADIANCE_CUTOFF: f32 = 1e-3;

/// KHR_lights_punctual's recommended range window, clamp(1 − (d/range)⁴, 0, 1)²; 1 for range 0.
///
/// ```
/// assert_eq!(ltc_render::range_window(4.0, 0.0), 1.0);
/// assert_eq!(ltc_render::range_window(4.0, 2.0), 0.0);
/// assert!((ltc_render::range_window(1.0, 2.0) - (15.0f64 / 16.0).powi(2)).abs() < 1e-12);
/// ```
pub fn range_window(d2: f64, range: f64) -> f64 {
    if range <= 0.0 {
        return 1.0;
    }
    let r2 = d2 / (range * range);
    let f = (1.0 - r2 * r2).clamp(0.0, 1.0);
    f * f
}

impl Light {
    /// The light's range, or for a light without one, the distance where its irradiance falls to
    /// `cutoff`; 0 (unbounded) for a directional light.
    ///
    /// ```
    /// let l = ltc_render::Light::point(glam::Vec3::ZERO, glam::Vec3::ONE, 4.0);
    /// assert_eq!(l.effective_range(1.0), 2.0);
    /// ```
    pub fn effective_range(&self, cutoff: f32) -> f32 {
        if self.is_directional() {
            return 0.0;
        }
        if self.range > 0.0 {
            return self.range;
        }
        // Finite for every valid light (colour × intensity finite, a cut-off near 0 aside).
        (self.color.max_element() * self.intensity / cutoff.max(f32::MIN_POSITIVE))
            .max(0.0)
            .sqrt()
            .min(f32::MAX)
    }

    /// The same light with [`Light::effective_range`] as its range.
    pub fn with_derived_range(self, cutoff: f32) -> Self {
        Self { range: self.effective_range(cutoff), ..self }
    }

    /// What a point `p` receives from the light, in f64: the unit direction from `p` to the
    /// light and the irradiance on a surface facing it, for a white light (scale by `color` per
    /// channel): I/d² times the range window and, for a spot light, the cone's attenuation; the
    /// illuminance for a directional light.
    pub fn incidence(&self, p: DVec3) -> (DVec3, f64) {
        let intensity = f64::from(self.intensity);
        if self.is_directional() {
            return (-self.direction.as_dvec3().normalize_or_zero(), intensity);
        }
        let d = self.position.as_dvec3() - p;
        let d2 = d.length_squared();
        if d2 <= 0.0 {
            // At the light itself: no direction, and no surface faces it (the shaders skip it).
            return (DVec3::ZERO, 0.0);
        }
        let w = d / d2.sqrt();
        let mut e = intensity / d2 * range_window(d2, f64::from(self.range));
        if let LightKind::Spot { inner_cone_angle, outer_cone_angle } = self.kind {
            let (scale, offset) = spot_scale_offset(inner_cone_angle, outer_cone_angle);
            e *= spot_attenuation(-w.dot(self.direction.as_dvec3().normalize_or_zero()), scale, offset);
        }
        (w, e)
    }

    /// Irradiance at a point for a white light (scale by `color` per channel): see
    /// [`Light::incidence`].
    pub fn irradiance_at(&self, p: Vec3) -> f32 {
        self.incidence(p.as_dvec3()).1 as f32
    }
}

/// A light as JSON, in the KHR_lights_punctual vocabulary (`type`, `color`, `intensity`,
/// `range`, `spot.innerConeAngle` / `outerConeAngle`), with its world `position` and `direction`.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
struct KhrLight {
    #[serde(rename = "type")]
    kind: String,
    color: [f32; 3],
    intensity: f32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    range: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    spot: Option<KhrSpot>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    position: Option<[f32; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    direction: Option<[f32; 3]>,
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
struct KhrSpot {
    #[serde(default)]
    inner_cone_angle: f32,
    #[serde(default = "default_outer_cone")]
    outer_cone_angle: f32,
}

fn default_outer_cone() -> f32 {
    std::f32::consts::FRAC_PI_4
}

impl From<Light> for KhrLight {
    fn from(l: Light) -> Self {
        let spot = match l.kind {
            LightKind::Spot { inner_cone_angle, outer_cone_angle } => {
                Some(KhrSpot { inner_cone_angle, outer_cone_angle })
            }
            _ => None,
        };
        let directional = l.is_directional();
        KhrLight {
            kind: l.kind.name().to_string(),
            color: l.color.to_array(),
            intensity: l.intensity,
            range: (l.range > 0.0 && !directional).then_some(l.range),
            spot,
            position: (!directional).then_some(l.position.to_array()),
            direction: (l.kind != LightKind::Point).then_some(l.direction.to_array()),
        }
    }
}

impl TryFrom<KhrLight> for Light {
    type Error = String;
    fn try_from(k: KhrLight) -> Result<Self, String> {
        let position = Vec3::from(k.position.unwrap_or_default());
        let direction = Vec3::from(k.direction.unwrap_or([0.0, 0.0, -1.0]));
        let color = Vec3::from(k.color);
        let light = match k.kind.as_str() {
            "point" => Light::point(position, color, k.intensity),
            "spot" => {
                let s = k
                    .spot
                    .unwrap_or(KhrSpot { inner_cone_angle: 0.0, outer_cone_angle: default_outer_cone() });
                Light::spot(position, direction, color, k.intensity, s.inner_cone_angle, s.outer_cone_angle)
            }
            "directional" => return Ok(Light::directional(direction, color, k.intensity)),
            other => return Err(format!("unknown light type `{other}` (point, spot or directional)")),
        };
        Ok(light.with_range(k.range.unwrap_or(0.0)))
    }
}

/// The range policy of a frame's lights, shared by the CLI and the viewer: which range each
/// light is drawn with.
///
/// ```
/// use ltc_render::{Light, LightLoop, LightRange};
/// let l = Light::point(glam::Vec3::ZERO, glam::Vec3::ONE, 4.0);
/// assert_eq!(LightRange::Own.apply(l, LightLoop::BruteForce).range, 0.0);
/// // A cluster list needs a bounded light: √(4 / 1e-3) ≈ 63 m.
/// assert!((LightRange::Own.apply(l, LightLoop::Clustered).range - 63.2456).abs() < 1e-3);
/// assert_eq!(LightRange::from_metres(2.0).apply(l, LightLoop::Clustered).range, 2.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum LightRange {
    /// Each light keeps its own range (0: unbounded), except that the clustered loop gives a
    /// point or spot light without one the range where its irradiance falls to
    /// [`DEFAULT_IRRADIANCE_CUTOFF`] ([`Light::with_derived_range`]).
    #[default]
    Own,
    /// Every point and spot light gets this range in metres.
    Fixed(f32),
}

impl LightRange {
    /// The policy of a `--light-range` style setting: 0 (or less, or not finite) keeps the
    /// lights' own ranges, a positive number sets them all.
    pub fn from_metres(range: f32) -> Self {
        if range > 0.0 && range.is_finite() {
            LightRange::Fixed(range)
        } else {
            LightRange::Own
        }
    }

    /// A light as the policy draws it in a light loop.
    pub fn apply(self, light: Light, light_loop: crate::LightLoop) -> Light {
        match (self, light_loop) {
            (_, _) if light.is_directional() => light,
            (LightRange::Fixed(range), _) => Light { range, ..light },
            (LightRange::Own, crate::LightLoop::Clustered) => {
                light.with_derived_range(DEFAULT_IRRADIANCE_CUTOFF)
            }
            (LightRange::Own, crate::LightLoop::BruteForce) => light,
        }
    }
}

/// The GPU layout of a light: 32 bytes (`Light` in `lights.wgsl`). The type is not stored: a
/// light set keeps its lights in type order (points, spots, directionals) and the loops know
/// where each type begins. Direction and cone are a second array ([`GpuLightCone`]), which the
/// point lights' loop never reads.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuLight {
    /// xyz position, w range (0: unbounded).
    pub position_range: [f32; 4],
    /// xyz colour × intensity (candela, or lux for a directional light), w 1 / range² (0:
    /// unbounded), so the range window needs no division and no branch.
    pub intensity: [f32; 4],
}

/// The direction and cone of a light, beside its [`GpuLight`] (16 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuLightCone {
    /// Spot: xyz the direction times the cone scale s, w the cone offset o
    /// ([`spot_attenuation`]); directional: xyz the unit direction; point: zero.
    pub cone: [f32; 4],
}

impl From<&Light> for GpuLight {
    fn from(l: &Light) -> Self {
        let i = l.color * l.intensity;
        let bounded = l.range > 0.0 && !l.is_directional();
        let range = if bounded { l.range } else { 0.0 };
        // Finite for every range: a range whose square underflows gets f32::MAX (the light reaches
        // no point), one whose square overflows 0 (unbounded, as it is at any distance an f32 holds).
        let inv_range2 = if bounded { (1.0 / (l.range * l.range)).min(f32::MAX) } else { 0.0 };
        Self {
            position_range: [l.position.x, l.position.y, l.position.z, range],
            intensity: [i.x, i.y, i.z, inv_range2],
        }
    }
}

impl From<&Light> for GpuLightCone {
    fn from(l: &Light) -> Self {
        let d = l.direction.normalize_or_zero();
        let cone = match l.kind {
            LightKind::Point => [0.0; 4],
            LightKind::Spot { inner_cone_angle, outer_cone_angle } => {
                let (scale, offset) = spot_scale_offset(inner_cone_angle, outer_cone_angle);
                let s = d * scale as f32;
                [s.x, s.y, s.z, offset as f32]
            }
            LightKind::Directional => [d.x, d.y, d.z, 0.0],
        };
        Self { cone }
    }
}

/// A small, fast, seeded generator (SplitMix64), so light sets are the same on every machine.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// A float in [0, 1).
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// `count` lights at uniform random positions in the box `[min, max]`, with saturated random
/// hues, each of `intensity` candela; the same seed gives the same lights.
///
/// ```
/// let a = ltc_render::random_lights(7, 100, glam::Vec3::ZERO, glam::Vec3::ONE, 5.0);
/// assert_eq!(a.len(), 100);
/// assert_eq!(a, ltc_render::random_lights(7, 100, glam::Vec3::ZERO, glam::Vec3::ONE, 5.0));
/// ```
pub fn random_lights(seed: u64, count: usize, min: Vec3, max: Vec3, intensity: f32) -> Vec<Light> {
    let mut rng = SplitMix64::new(seed);
    (0..count)
        .map(|_| {
            let t = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
            let hue = rng.next_f32() * 6.0;
            let color = Vec3::new(
                ((hue - 3.0).abs() - 1.0).clamp(0.0, 1.0),
                (2.0 - (hue - 2.0).abs()).clamp(0.0, 1.0),
                (2.0 - (hue - 4.0).abs()).clamp(0.0, 1.0),
            );
            // Keep every light bright: mix a quarter of white into the hue.
            let color = color * 0.75 + Vec3::splat(0.25);
            Light::point(min + (max - min) * t, color, intensity)
        })
        .collect()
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
        let (scale, offset) = spot_scale_offset(0.2, 0.4);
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

    #[test]
    fn a_directional_light_has_no_falloff_no_range_and_shines_along_its_direction() {
        let sun = Light::directional(Vec3::new(0.0, -2.0, 0.0), Vec3::ONE, 4.0).with_range(3.0);
        for p in [DVec3::ZERO, DVec3::new(100.0, -50.0, 7.0)] {
            assert_eq!(sun.incidence(p), (DVec3::Y, 4.0));
        }
        let gpu = GpuLight::from(&sun);
        assert_eq!(gpu.position_range[3], 0.0, "no range on the GPU either");
        assert_eq!(gpu.intensity[3], 0.0);
        assert_eq!(GpuLightCone::from(&sun).cone, [0.0, -1.0, 0.0, 0.0]);
        assert_eq!(LightRange::Fixed(2.0).apply(sun, crate::LightLoop::Clustered), sun);
        assert_eq!(sun.effective_range(1e-3), 0.0);
    }

    #[test]
    fn lights_round_trip_through_their_khr_json() {
        let lights = [
            Light::point(Vec3::new(1.0, 2.0, 3.0), Vec3::ONE, 5.0).with_range(2.0),
            Light::spot(Vec3::Y, Vec3::NEG_Y, Vec3::new(1.0, 0.5, 0.25), 8.0, 0.1, 0.6),
            Light::directional(Vec3::NEG_Y, Vec3::ONE, 2.0),
        ];
        let json = serde_json::to_value(lights).expect("serialises");
        assert_eq!(json[1]["type"], "spot");
        assert!((json[1]["spot"]["outerConeAngle"].as_f64().expect("a number") - 0.6).abs() < 1e-6);
        assert_eq!(json[0]["range"], 2.0);
        assert!(json[2].get("position").is_none() && json[2].get("range").is_none());
        let back: Vec<Light> = serde_json::from_value(json).expect("deserialises");
        assert_eq!(back, lights);
        let bad = serde_json::from_str::<Light>(r#"{"type":"area","color":[1,1,1],"intensity":1}"#);
        assert!(bad.is_err_and(|e| e.to_string().contains("unknown light type `area`")));
    }
}
