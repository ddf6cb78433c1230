//! Point lights (KHR_lights_punctual's model: intensity in candela, E = I / d²) and seeded
//! random light sets.

use glam::Vec3;

/// A point light.
///
/// ```
/// use ltc_render::PointLight;
/// let l = PointLight { position: glam::Vec3::Y, color: glam::Vec3::ONE, intensity: 10.0, range: 0.0 };
/// assert_eq!(l.irradiance_at(glam::Vec3::new(0.0, -1.0, 0.0)), 2.5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PointLight {
    /// World position.
    pub position: Vec3,
    /// Linear RGB colour.
    pub color: Vec3,
    /// Luminous intensity in candela.
    pub intensity: f32,
    /// Range in metres (0: unbounded). Where it is set, every mode applies [`range_window`].
    pub range: f32,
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

impl PointLight {
    /// The light's range, or for a light without one, the distance where its irradiance falls to
    /// `cutoff`.
    ///
    /// ```
    /// use ltc_render::PointLight;
    /// let l = PointLight { position: glam::Vec3::ZERO, color: glam::Vec3::ONE, intensity: 4.0, range: 0.0 };
    /// assert_eq!(l.effective_range(1.0), 2.0);
    /// ```
    pub fn effective_range(&self, cutoff: f32) -> f32 {
        if self.range > 0.0 {
            return self.range;
        }
        (self.color.max_element() * self.intensity / cutoff.max(f32::MIN_POSITIVE)).max(0.0).sqrt()
    }

    /// The same light with [`PointLight::effective_range`] as its range.
    pub fn with_derived_range(self, cutoff: f32) -> Self {
        Self { range: self.effective_range(cutoff), ..self }
    }

    /// Irradiance I / d² at a point, for a white light (scale by `color` per channel).
    pub fn irradiance_at(&self, p: Vec3) -> f32 {
        self.intensity / (self.position - p).length_squared()
    }
}

/// The range policy of a frame's lights, shared by the CLI and the viewer: which range each
/// light is drawn with.
///
/// ```
/// use ltc_render::{LightLoop, LightRange, PointLight};
/// let l = PointLight { position: glam::Vec3::ZERO, color: glam::Vec3::ONE, intensity: 4.0, range: 0.0 };
/// assert_eq!(LightRange::Own.apply(l, LightLoop::BruteForce).range, 0.0);
/// // A cluster list needs a bounded light: √(4 / 1e-3) ≈ 63 m.
/// assert!((LightRange::Own.apply(l, LightLoop::Clustered).range - 63.2456).abs() < 1e-3);
/// assert_eq!(LightRange::from_metres(2.0).apply(l, LightLoop::Clustered).range, 2.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum LightRange {
    /// Each light keeps its own range (0: unbounded), except that the clustered loop gives a
    /// light without one the range where its irradiance falls to
    /// [`DEFAULT_IRRADIANCE_CUTOFF`] ([`PointLight::with_derived_range`]).
    #[default]
    Own,
    /// Every light gets this range in metres.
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
    pub fn apply(self, light: PointLight, light_loop: crate::LightLoop) -> PointLight {
        match (self, light_loop) {
            (LightRange::Fixed(range), _) => PointLight { range, ..light },
            (LightRange::Own, crate::LightLoop::Clustered) => {
                light.with_derived_range(DEFAULT_IRRADIANCE_CUTOFF)
            }
            (LightRange::Own, crate::LightLoop::BruteForce) => light,
        }
    }
}

/// The GPU layout of a light: 32 bytes (`Light` in `lights.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuPointLight {
    /// xyz position, w range (0: unbounded).
    pub position_range: [f32; 4],
    /// xyz colour × intensity, w 1 / range² (0: unbounded), so the range window needs no
    /// division and no branch.
    pub intensity: [f32; 4],
}

impl From<&PointLight> for GpuPointLight {
    fn from(l: &PointLight) -> Self {
        let i = l.color * l.intensity;
        let inv_range2 = if l.range > 0.0 { 1.0 / (l.range * l.range) } else { 0.0 };
        Self {
            position_range: [l.position.x, l.position.y, l.position.z, l.range],
            intensity: [i.x, i.y, i.z, inv_range2],
        }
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
pub fn random_lights(seed: u64, count: usize, min: Vec3, max: Vec3, intensity: f32) -> Vec<PointLight> {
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
            PointLight { position: min + (max - min) * t, color, intensity, range: 0.0 }
        })
        .collect()
}
