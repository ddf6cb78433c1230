//! Seeded random light sets: [`Scene::random_lights`], the same lights on every machine.

use super::{Bounds, Scene};
use crate::lights::{Light, LightMix, LightType};
use glam::Vec3;

/// A small, fast, seeded generator (SplitMix64), so light sets are the same on every machine.
///
/// ```
/// let mut a = ltc_render::scene::SplitMix64::new(7);
/// let x = a.next_f32();
/// assert!((0.0..1.0).contains(&x));
/// assert_eq!(x, ltc_render::scene::SplitMix64::new(7).next_f32());
/// ```
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// Makes a generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Returns the next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Returns a float in [0, 1).
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// `count` point lights at uniform random positions in the box `[min, max]`, with saturated
/// random hues, each of `intensity` candela.
fn random_points(seed: u64, count: usize, (min, max): (Vec3, Vec3), intensity: f32) -> Vec<Light> {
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

/// The unit direction from `from` to a point drawn uniformly in `target` (straight down where
/// they coincide): where a spot or an area light of a random set faces.
fn random_aim(rng: &mut SplitMix64, target: &Bounds, from: Vec3) -> Vec3 {
    let t = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
    let aim = target.min + (target.max - target.min) * t;
    (aim - from).try_normalize().unwrap_or(Vec3::NEG_Y)
}

/// Each type's lights of a random set, from the generator `rng` shared by the types that aim.
fn random_of_type(
    scene: &Scene,
    seed: u64,
    t: LightType,
    mix: &LightMix,
    rng: &mut SplitMix64,
) -> Vec<Light> {
    let (min, max) = scene.light_bounds;
    let local: usize = LightType::ALL.iter().filter(|t| t.is_clustered()).map(|&t| mix[t]).sum();
    let per = if local == 0 { 0.0 } else { scene.light_intensity / local as f32 };
    match t {
        LightType::Point => random_points(seed, mix[t], scene.light_bounds, per),
        LightType::Spot => {
            let target = scene.bounds().unwrap_or(Bounds { min, max });
            random_points(seed ^ 0x0005_b075, mix[t], scene.light_bounds, per)
                .into_iter()
                .map(|l| {
                    let dir = random_aim(rng, &target, l.position);
                    let outer = (20.0 + 30.0 * rng.next_f32()).to_radians();
                    let inner = outer * 0.8 * rng.next_f32();
                    Light::spot(l.position, dir, l.color, l.intensity, inner, outer)
                })
                .collect()
        }
        LightType::Rect => {
            // Its own generator: the other types' lights do not depend on the rectangles'.
            let mut r = SplitMix64::new(seed ^ 0x0000_2ec7);
            let target = scene.bounds().unwrap_or(Bounds { min, max });
            random_points(seed ^ 0x0000_2ec7, mix[t], scene.light_bounds, per)
                .into_iter()
                .map(|l| {
                    let (width, height) = (0.1 + 0.4 * r.next_f32(), 0.1 + 0.4 * r.next_f32());
                    let dir = random_aim(&mut r, &target, l.position);
                    let (u, v) = dir.any_orthonormal_pair();
                    let turn = std::f32::consts::TAU * r.next_f32();
                    let x_axis = u * turn.cos() + v * turn.sin();
                    // L A is the share of intensity a point light would have.
                    Light::rect(
                        l.position,
                        dir,
                        x_axis,
                        width,
                        height,
                        l.color,
                        l.intensity / (width * height),
                    )
                })
                .collect()
        }
        LightType::Disk => {
            // Its own generator, as the rectangles'.
            let mut r = SplitMix64::new(seed ^ 0x0000_d15c);
            let target = scene.bounds().unwrap_or(Bounds { min, max });
            random_points(seed ^ 0x0000_d15c, mix[t], scene.light_bounds, per)
                .into_iter()
                .map(|l| {
                    let radius = 0.05 + 0.2 * r.next_f32();
                    let dir = random_aim(&mut r, &target, l.position);
                    let area = std::f32::consts::PI * radius * radius;
                    Light::disk(l.position, dir, radius, l.color, l.intensity / area)
                })
                .collect()
        }
        LightType::Sphere => {
            // Its own generator, as the rectangles'.
            let mut r = SplitMix64::new(seed ^ 0x05b4_e7e5);
            random_points(seed ^ 0x05b4_e7e5, mix[t], scene.light_bounds, per)
                .into_iter()
                .map(|l| {
                    let radius = 0.05 + 0.2 * r.next_f32();
                    let shown = std::f32::consts::PI * radius * radius;
                    Light::sphere(l.position, radius, l.color, l.intensity / shown)
                })
                .collect()
        }
        LightType::Tube => {
            // Its own generator, as the rectangles'.
            let mut r = SplitMix64::new(seed ^ 0x0007_0be5);
            random_points(seed ^ 0x0007_0be5, mix[t], scene.light_bounds, per)
                .into_iter()
                .map(|l| {
                    let (length, radius) = (0.1 + 0.4 * r.next_f32(), 0.02 + 0.03 * r.next_f32());
                    // A direction uniform on the sphere.
                    let z = 2.0 * r.next_f32() - 1.0;
                    let phi = std::f32::consts::TAU * r.next_f32();
                    let s = (1.0 - z * z).max(0.0).sqrt();
                    let axis = Vec3::new(s * phi.cos(), z, s * phi.sin());
                    let tube = Light::tube(l.position, axis, length, radius, l.color, 1.0);
                    tube.with_intensity(l.intensity / tube.largest_projected_area())
                })
                .collect()
        }
        LightType::Directional => {
            let half_diagonal2 = ((max - min) * 0.5).length_squared().max(1e-12);
            let n = mix[t];
            let sun = if n == 0 { 0.0 } else { scene.light_intensity / half_diagonal2 / n as f32 };
            random_points(seed ^ 0x00d1_7ec7, n, scene.light_bounds, sun)
                .into_iter()
                .map(|l| {
                    let elevation = (30.0 + 45.0 * rng.next_f32()).to_radians();
                    let azimuth = std::f32::consts::TAU * rng.next_f32();
                    let towards = Vec3::new(
                        elevation.cos() * azimuth.cos(),
                        elevation.sin(),
                        elevation.cos() * azimuth.sin(),
                    );
                    Light::directional(-towards, l.color, l.intensity)
                })
                .collect()
        }
    }
}

impl Scene {
    /// Makes a seeded random light set with `mix` lights of each type (a plain count: that many
    /// point lights), in type order. Point and spot lights are placed in
    /// [`Scene::light_bounds`] with saturated random hues, sharing [`Scene::light_intensity`]
    /// (candela), so images stay exposed alike at every count; each spot light is aimed at a
    /// random point of the scene's bounds with an outer cone of 20°–50° and an inner cone of
    /// 0–80 % of it; rectangle lights have sides of 0.1–0.5 m and disk lights diameters of
    /// 0.1–0.5 m, each facing a random point of the scene's bounds (a rectangle turned by a
    /// random angle about that direction); sphere lights have diameters of 0.1–0.5 m; tube
    /// lights lengths of 0.1–0.5 m, radii of 0.02–0.05 m and axes uniform over the sphere; each
    /// area light of the luminance that makes luminance × its largest projected area
    /// ([`Light::largest_projected_area`]) the point lights' share; directional lights shine from above
    /// (30°–75° elevation), sharing an
    /// illuminance of light_intensity / (half the light box's diagonal)² lux. The same seed
    /// gives the same lights; a type's lights do not depend on the count of the types after it.
    ///
    /// ```
    /// use ltc_render::{LightMix, LightType, Scene};
    /// let s = Scene::sphere_grid();
    /// assert_eq!(s.random_lights(1, 500).len(), 500);
    /// let mix = LightMix::of(LightType::Point, 10).with(LightType::Spot, 5).with(LightType::Directional, 1);
    /// let l = s.random_lights(3, mix);
    /// assert_eq!(l.iter().filter(|l| l.kind.light_type() == LightType::Spot).count(), 5);
    /// // Small ranges, for a scene where each light reaches a small part of the view:
    /// let local: Vec<_> = s.random_lights(1, 10).into_iter().map(|l| l.with_range(0.35)).collect();
    /// assert!(local.iter().all(|l| l.range == 0.35));
    /// ```
    pub fn random_lights(&self, seed: u64, mix: impl Into<LightMix>) -> Vec<Light> {
        let mix = mix.into();
        let mut rng = SplitMix64::new(seed ^ 0x5b07_11c4_7a3e_9d21);
        LightType::ALL.into_iter().flat_map(|t| random_of_type(self, seed, t, &mix, &mut rng)).collect()
    }
}
