//! The lights: the record every type shares ([`Light`]), the table of light types
//! ([`LightType`]: one module per type, each beside its WGSL module in `shaders/lights/`), their
//! GPU layout and their JSON names.
//!
//! A light type is [`point`], [`spot`], [`rect`], [`disk`], [`sphere`], [`tube`] or [`directional`]:
//! its constructor, its GPU
//! shape entry, its CPU twin of the shaders' geometry ([`Light::incidence`]) and its entry of the
//! type table (name, WGSL code, whether it is clustered, its WGSL module). Everything else — the
//! light set, the light assignment, the lighting loop, the ISA report, the CLI, the viewer and
//! the sweep — iterates over [`LightType::ALL`].

pub mod area;
pub mod capsule;
pub mod directional;
pub mod disk;
pub mod point;
pub mod rect;
pub mod sphere;
pub mod spot;
pub mod tube;

use glam::{DVec3, Vec3};

pub(crate) use spot::cone_in_domain;

/// The type of a light, with its type's own parameters (KHR_lights_punctual's `type` and `spot`,
/// `EXT_lights_area`'s `rect` and `disk`, and the volume lights `sphere` and `tube`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum LightKind {
    /// A point light ([`point`]): intensity in candela, E = I/d².
    #[default]
    Point,
    /// A spot light ([`spot`]): a point light inside a cone around its direction, with the
    /// specification's smooth angular attenuation between the inner and the outer cone
    /// (radians, 0 ≤ inner ≤ outer ≤ π/2).
    Spot {
        /// Angle from the axis where the falloff begins (glTF default 0).
        inner_cone_angle: f32,
        /// Angle from the axis where the light ends (glTF default π/4).
        outer_cone_angle: f32,
    },
    /// A one-sided rectangle light ([`rect`]) of uniform luminance (cd/m²), centred at the
    /// light's position and emitting along its direction.
    Rect {
        /// Unit world direction of its width, perpendicular to the light's direction.
        x_axis: Vec3,
        /// Width in metres, along `x_axis`.
        width: f32,
        /// Height in metres, along its local +Y (−direction × `x_axis`).
        height: f32,
    },
    /// A one-sided disk light ([`disk`]) of uniform luminance (cd/m²), centred at the light's
    /// position and emitting along its direction.
    Disk {
        /// Radius in metres.
        radius: f32,
    },
    /// A sphere light ([`sphere`]) of uniform luminance (cd/m²) on its whole surface, centred at
    /// the light's position.
    Sphere {
        /// Radius in metres.
        radius: f32,
    },
    /// A tube light ([`tube`]): a capsule of uniform luminance (cd/m²) on its whole surface,
    /// centred at the light's position, its axis along the light's direction.
    Tube {
        /// The cylinder's length in metres, without its caps.
        length: f32,
        /// Radius in metres, of the cylinder and its hemispherical caps.
        radius: f32,
    },
    /// A directional light ([`directional`]): illuminance in lux along its direction, no
    /// distance falloff, no range, no position.
    Directional,
}

impl LightKind {
    /// Returns the light's type, without its parameters.
    pub fn light_type(self) -> LightType {
        match self {
            LightKind::Point => LightType::Point,
            LightKind::Spot { .. } => LightType::Spot,
            LightKind::Rect { .. } => LightType::Rect,
            LightKind::Disk { .. } => LightType::Disk,
            LightKind::Sphere { .. } => LightType::Sphere,
            LightKind::Tube { .. } => LightType::Tube,
            LightKind::Directional => LightType::Directional,
        }
    }
}

/// A light type: the index of [`PerType`] and the order a light set keeps its lights in.
///
/// ```
/// use ltc_render::LightType;
/// let names: Vec<&str> = LightType::ALL.iter().map(|t| t.name()).collect();
/// assert_eq!(names, ["point", "spot", "rect", "disk", "sphere", "tube", "directional"]);
/// assert!(LightType::Spot.is_clustered() && !LightType::Directional.is_clustered());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LightType {
    /// [`point`].
    Point = 0,
    /// [`spot`].
    Spot = 1,
    /// [`rect`].
    Rect = 2,
    /// [`disk`].
    Disk = 3,
    /// [`sphere`].
    Sphere = 4,
    /// [`tube`].
    Tube = 5,
    /// [`directional`].
    Directional = 6,
}

/// What the renderer knows of a light type: the one table that every layer iterates over.
pub(crate) struct LightTypeInfo {
    /// The glTF name (KHR_lights_punctual's, or `EXT_lights_area`'s).
    pub(crate) name: &'static str,
    /// The WGSL constant of the type's code.
    pub(crate) wgsl_code: &'static str,
    /// Whether the clustered loop finds the type's lights through the cluster lists (the
    /// clustered types come first in the type order); the others are in every pixel's loop.
    pub(crate) clustered: bool,
    /// The type's naga_oil module: import path, file in `shaders/` and source.
    pub(crate) wgsl_module: (&'static str, &'static str, &'static str),
    /// The command-line flag of the count of random lights of the type, its default and its
    /// help (`cli::LightArgs`, feature `clap`).
    #[cfg_attr(not(feature = "clap"), allow(dead_code))]
    pub(crate) cli: (&'static str, &'static str, &'static str),
}

/// The type table, in [`LightType`] order.
const TYPES: [LightTypeInfo; LightType::COUNT] =
    [point::TYPE, spot::TYPE, rect::TYPE, disk::TYPE, sphere::TYPE, tube::TYPE, directional::TYPE];

// The clustered types come first in the type order: the cluster lists hold the lights at the
// start of the light list, and the shaders tell a clustered type by its code
// (`kind < LIGHT_CLUSTERED_TYPES`).
const _: () = {
    let mut i = 1;
    while i < TYPES.len() {
        assert!(
            TYPES[i - 1].clustered || !TYPES[i].clustered,
            "a clustered light type after one that is not"
        );
        i += 1;
    }
};

impl LightType {
    /// Every light type, in the order a light set keeps them.
    pub const ALL: [LightType; 7] = [
        LightType::Point,
        LightType::Spot,
        LightType::Rect,
        LightType::Disk,
        LightType::Sphere,
        LightType::Tube,
        LightType::Directional,
    ];

    /// The number of light types.
    pub const COUNT: usize = Self::ALL.len();

    /// Returns the type's place in the order, as its WGSL constant (`LIGHT_POINT`, ...).
    pub fn code(self) -> u32 {
        self as u32
    }

    /// Returns the name of the type: `point`, `spot`, `rect`, `disk`, `sphere`, `tube` or
    /// `directional` (glTF's, where it has one).
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// Finds a type by its glTF name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|t| t.name() == name)
    }

    /// Tells whether the clustered loop finds the type's lights through the cluster lists;
    /// the others (directional lights) are in every pixel's loop.
    pub fn is_clustered(self) -> bool {
        self.info().clustered
    }

    /// Tells whether the type's lights have a direction of their own: a spot's or a
    /// directional light's, a flat light's emitting normal (a tube's axis is its `axis`).
    pub fn has_direction(self) -> bool {
        !matches!(self, LightType::Point | LightType::Sphere | LightType::Tube)
    }

    /// Tells whether the type's lights have an area (luminance in cd/m² as their intensity;
    /// LTC mode integrates over them, BRDF mode samples them).
    pub fn is_area(self) -> bool {
        matches!(self, LightType::Rect | LightType::Disk | LightType::Sphere | LightType::Tube)
    }

    /// Counts the clustered types (they come first in the type order): the cluster lists'
    /// slots per cluster, `LIGHT_CLUSTERED_TYPES` in WGSL.
    pub(crate) fn clustered_count() -> usize {
        Self::ALL.iter().filter(|t| t.is_clustered()).count()
    }

    pub(crate) fn info(self) -> &'static LightTypeInfo {
        &TYPES[self as usize]
    }
}

/// The WGSL codes of the light types (`LIGHT_POINT` = 0, ...), for the generated constants.
pub(crate) fn wgsl_constants() -> impl Iterator<Item = (&'static str, u32)> {
    LightType::ALL.into_iter().map(|t| (t.info().wgsl_code, t.code()))
}

/// One value per light type, indexed by [`LightType`].
///
/// ```
/// use ltc_render::{LightType, PerType};
/// let mix = PerType::of(LightType::Point, 10).with(LightType::Spot, 5);
/// assert_eq!((mix[LightType::Spot], mix.total()), (5, 15));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct PerType<T>([T; LightType::COUNT]);

impl<T: Copy + Default> PerType<T> {
    /// Makes a value for one type, the default for the others.
    pub fn of(light_type: LightType, value: T) -> Self {
        Self::default().with(light_type, value)
    }

    /// Returns the same values with one type's replaced.
    pub fn with(mut self, light_type: LightType, value: T) -> Self {
        self[light_type] = value;
        self
    }

    /// Makes the values from a function of the type.
    pub fn from_fn(f: impl FnMut(LightType) -> T) -> Self {
        Self(LightType::ALL.map(f))
    }

    /// Iterates over the types and their values, in type order.
    pub fn iter(&self) -> impl Iterator<Item = (LightType, T)> + '_ {
        LightType::ALL.into_iter().zip(self.0.iter().copied())
    }
}

impl<T> std::ops::Index<LightType> for PerType<T> {
    type Output = T;
    fn index(&self, t: LightType) -> &T {
        &self.0[t as usize]
    }
}

impl<T> std::ops::IndexMut<LightType> for PerType<T> {
    fn index_mut(&mut self, t: LightType) -> &mut T {
        &mut self.0[t as usize]
    }
}

impl<T: Copy + Default + std::iter::Sum> PerType<T> {
    /// Sums the values of every type.
    pub fn total(&self) -> T {
        self.0.iter().copied().sum()
    }
}

/// How many lights of each type a random light set has ([`crate::Scene::random_lights`]); a
/// plain count is that many point lights.
pub type LightMix = PerType<usize>;

impl From<usize> for PerType<usize> {
    fn from(points: usize) -> Self {
        Self::of(LightType::Point, points)
    }
}

/// Counts the lights of each type.
pub(crate) fn count_types<'a>(lights: impl IntoIterator<Item = &'a Light>) -> PerType<u32> {
    let mut n = PerType::default();
    for l in lights {
        n[l.kind.light_type()] += 1;
    }
    n
}

/// A light of any KHR_lights_punctual or `EXT_lights_area` type.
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
    /// Unit world direction the light points along (spot and directional; an area light's
    /// emitting normal; a glTF light node's −Z); unused by a point light.
    pub direction: Vec3,
    /// Linear RGB colour.
    pub color: Vec3,
    /// Luminous intensity in candela (point, spot), illuminance in lux (directional) or
    /// luminance in cd/m² (an area light).
    pub intensity: f32,
    /// Range in metres (0: unbounded). Where it is set, every mode applies [`range_window`]. A
    /// directional light has none.
    pub range: f32,
}

impl Light {
    /// Returns the same light with a range in metres (ignored by a directional light).
    pub fn with_range(self, range: f32) -> Self {
        Self { range, ..self }
    }

    /// Returns the same light with another intensity (candela, or lux for a directional light).
    ///
    /// ```
    /// use glam::Vec3;
    /// let dim = ltc_render::Light::point(Vec3::ZERO, Vec3::ONE, 50.0).with_intensity(0.3).with_range(0.6);
    /// assert_eq!((dim.intensity, dim.range), (0.3, 0.6));
    /// ```
    pub fn with_intensity(self, intensity: f32) -> Self {
        Self { intensity, ..self }
    }

    /// Tells whether the light is directional (not clustered: every pixel loops over it).
    pub fn is_directional(&self) -> bool {
        self.kind == LightKind::Directional
    }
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
        if !self.is_directional() && !crate::domain::within(self.position, crate::domain::MAX_COORDINATE) {
            return bad("position", vector(self.position), "coordinates within ±1e12 m");
        }
        if self.kind != LightKind::Point
            && !(self.direction.is_finite() && self.direction.length_squared() > 0.0)
        {
            return bad("direction", vector(self.direction), "finite and non-zero");
        }
        match self.kind {
            LightKind::Spot { inner_cone_angle, outer_cone_angle } => {
                spot::validate_cone(inner_cone_angle, outer_cone_angle)?
            }
            LightKind::Rect { x_axis, width, height } => {
                rect::validate(x_axis, width, height, self.direction)?
            }
            LightKind::Disk { radius } | LightKind::Sphere { radius } => validate_size("radius", radius)?,
            LightKind::Tube { length, radius } => {
                validate_size("length", length)?;
                validate_size("radius", radius)?
            }
            LightKind::Point | LightKind::Directional => {}
        }
        Ok(())
    }
}

/// Checks a size in metres (a radius, a tube's length; [`Light::validate`]): finite and ≥ 0.
fn validate_size(quantity: &'static str, metres: f32) -> Result<(), InvalidLight> {
    if metres.is_finite() && metres >= 0.0 {
        return Ok(());
    }
    Err(InvalidLight { quantity, value: metres.to_string(), expected: "a finite number ≥ 0 m" })
}

/// Irradiance below which a light without a range is taken to end (in the units of E = I / d²,
/// i.e. lux for a white light): the derived range is √(I_max / cut-off), I_max the light's
/// brightest channel of colour × intensity (for an area light, of colour × luminance × area, its
/// intensity along its normal, plus its half diagonal).
pub const DEFAULT_IRRADIANCE_CUTOFF: f32 = 1e-3;

/// Computes KHR_lights_punctual's recommended range window, clamp(1 − (d/range)⁴, 0, 1)²; 1 for range 0.
///
/// The CPU twin of `range_window` in `lights.wgsl`.
///
/// ```
/// use ltc_render::lights::range_window;
/// assert_eq!(range_window(4.0, 0.0), 1.0);
/// assert_eq!(range_window(4.0, 2.0), 0.0);
/// assert!((range_window(1.0, 2.0) - (15.0f64 / 16.0).powi(2)).abs() < 1e-12);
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
    /// Returns the light's range, or for a light without one, the distance where its irradiance
    /// falls to `cutoff`; 0 (unbounded) for a directional light.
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
        let r = (self.color.max_element() * self.intensity * self.largest_projected_area()
            / cutoff.max(f32::MIN_POSITIVE))
        .max(0.0)
        .sqrt()
        .min(f32::MAX);
        (r + self.half_extent()).min(f32::MAX)
    }

    /// Returns the light's emitting area in m² (1 for the types without one, whose intensity is
    /// per light rather than per m²).
    ///
    /// ```
    /// use glam::Vec3;
    /// let panel = ltc_render::Light::rect(Vec3::ZERO, Vec3::NEG_Y, Vec3::X, 0.5, 0.2, Vec3::ONE, 1.0);
    /// assert_eq!(panel.area(), 0.1);
    /// ```
    pub fn area(&self) -> f32 {
        match self.kind {
            LightKind::Rect { width, height, .. } => width * height,
            LightKind::Disk { radius } => disk::area(radius) as f32,
            LightKind::Sphere { radius } => 4.0 * std::f32::consts::PI * radius * radius,
            LightKind::Tube { length, radius } => {
                2.0 * std::f32::consts::PI * radius * (length + 2.0 * radius)
            }
            _ => 1.0,
        }
    }

    /// Returns the largest area the light shows from any direction, in m² (1 for the types
    /// without one): its luminance times it is its greatest intensity in candela (a flat light's
    /// area, a sphere's π r², a tube's 2 r ℓ + π r²).
    ///
    /// ```
    /// let bulb = ltc_render::Light::sphere(glam::Vec3::ZERO, 0.5, glam::Vec3::ONE, 1.0);
    /// assert_eq!(bulb.largest_projected_area(), std::f32::consts::PI * 0.25);
    /// ```
    pub fn largest_projected_area(&self) -> f32 {
        match self.kind {
            LightKind::Sphere { radius } => std::f32::consts::PI * radius * radius,
            LightKind::Tube { length, radius } => radius * (2.0 * length + std::f32::consts::PI * radius),
            _ => self.area(),
        }
    }

    /// Returns the same light with its surface scaled by `k` about its position (an area light's
    /// sides; its luminance is kept, so its intensity along its normal grows as k²); a punctual
    /// light is returned as it is.
    ///
    /// ```
    /// use glam::Vec3;
    /// let panel = ltc_render::Light::rect(Vec3::ZERO, Vec3::NEG_Y, Vec3::X, 0.5, 0.2, Vec3::ONE, 1.0);
    /// assert_eq!(panel.with_scaled_size(2.0).area(), 0.4);
    /// ```
    pub fn with_scaled_size(self, k: f32) -> Self {
        let kind = match self.kind {
            LightKind::Rect { x_axis, width, height } => {
                LightKind::Rect { x_axis, width: width * k, height: height * k }
            }
            LightKind::Disk { radius } => LightKind::Disk { radius: radius * k },
            LightKind::Sphere { radius } => LightKind::Sphere { radius: radius * k },
            LightKind::Tube { length, radius } => LightKind::Tube { length: length * k, radius: radius * k },
            other => other,
        };
        Self { kind, ..self }
    }

    /// Returns the distance from the light's position to the farthest point of its surface (0
    /// for a punctual light).
    pub fn half_extent(&self) -> f32 {
        match self.kind {
            LightKind::Rect { width, height, .. } => 0.5 * width.hypot(height),
            LightKind::Disk { radius } | LightKind::Sphere { radius } => radius,
            LightKind::Tube { length, radius } => 0.5 * length + radius,
            _ => 0.0,
        }
    }

    /// Returns a rectangle light as a quad of world-space corners and luminance, for the CPU's
    /// area-light functions ([`crate::cpu::shade_quad_ltc`], [`crate::cpu::shade_quad_brdf`]);
    /// `None` for the other types.
    pub fn quad(&self) -> Option<area::QuadLight> {
        match self.kind {
            LightKind::Rect { x_axis, width, height } => Some(rect::quad(self, x_axis, width, height)),
            _ => None,
        }
    }

    /// Returns a disk light as its centre, radii and luminance, for the CPU's area-light
    /// functions ([`crate::cpu::shade_disk_ltc`], [`crate::cpu::shade_disk_brdf`]); `None` for the
    /// other types.
    pub fn disk_light(&self) -> Option<area::DiskLight> {
        match self.kind {
            LightKind::Disk { radius } => Some(disk::disk(self, radius)),
            _ => None,
        }
    }

    /// Returns a sphere or tube light as the capsule the CPU's area-light functions take
    /// ([`crate::cpu::shade_capsule_ltc`], [`crate::cpu::shade_capsule_brdf`]); `None` for the
    /// other types.
    pub fn capsule(&self) -> Option<capsule::CapsuleLight> {
        match self.kind {
            LightKind::Sphere { radius } => Some(sphere::capsule(self, radius)),
            LightKind::Tube { length, radius } => Some(tube::capsule(self, length, radius)),
            _ => None,
        }
    }

    /// Returns the same light with [`Light::effective_range`] as its range.
    pub fn with_derived_range(self, cutoff: f32) -> Self {
        Self { range: self.effective_range(cutoff), ..self }
    }

    /// Returns what a point `p` receives from the light, in f64: the unit direction from `p` to the
    /// light and the irradiance on a surface facing it, for a white light (scale by `color` per
    /// channel): I/d² times the range window and, for a spot light, the cone's attenuation; the
    /// illuminance for a directional light; for an area light, that of its point-light
    /// equivalent at its centre, L A cos θ′ / d² (a sphere's L π r² / d², a tube's
    /// L (2 r ℓ sin θ + π r²) / d², θ from its axis; nothing inside either), the floor's term (LTC
    /// and BRDF mode integrate over its area instead).
    pub fn incidence(&self, p: DVec3) -> (DVec3, f64) {
        match self.kind {
            LightKind::Point => point::incidence(self, p),
            LightKind::Spot { inner_cone_angle, outer_cone_angle } => {
                spot::incidence(self, p, inner_cone_angle, outer_cone_angle)
            }
            LightKind::Rect { .. } => rect::incidence(self, p, f64::from(self.area())),
            LightKind::Disk { radius } => rect::incidence(self, p, disk::area(radius)),
            LightKind::Sphere { .. } | LightKind::Tube { .. } => capsule::incidence(self, p),
            LightKind::Directional => directional::incidence(self),
        }
    }

    /// Returns the irradiance at a point for a white light (scale by `color` per channel): see
    /// [`Light::incidence`].
    pub fn irradiance_at(&self, p: Vec3) -> f32 {
        self.incidence(p.as_dvec3()).1 as f32
    }
}

/// A light as JSON, in the KHR_lights_punctual vocabulary (`type`, `color`, `intensity`,
/// `range`, `spot.innerConeAngle` / `outerConeAngle`), with its world `position` and `direction`;
/// an area light's `intensity` is its luminance (nits), `direction` its unit emitting normal,
/// a rectangle's size is `x_axis` (unit, along the width), `width` and `height`, a disk's and a
/// sphere's its `radius`, a tube's its `axis` (unit), `length` (without its caps) and `radius`.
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
    #[serde(default, rename = "x_axis", skip_serializing_if = "Option::is_none")]
    x_axis: Option<[f32; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    width: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    height: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    radius: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    axis: Option<[f32; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    length: Option<f32>,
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
        let tube = matches!(l.kind, LightKind::Tube { .. });
        let (x_axis, width, height) = match l.kind {
            LightKind::Rect { x_axis, width, height } => (Some(x_axis.to_array()), Some(width), Some(height)),
            _ => (None, None, None),
        };
        KhrLight {
            kind: l.kind.light_type().name().to_string(),
            color: l.color.to_array(),
            intensity: l.intensity,
            range: (l.range > 0.0 && !directional).then_some(l.range),
            spot,
            position: (!directional).then_some(l.position.to_array()),
            direction: l.kind.light_type().has_direction().then_some(l.direction.to_array()),
            x_axis,
            width,
            height,
            radius: match l.kind {
                LightKind::Disk { radius }
                | LightKind::Sphere { radius }
                | LightKind::Tube { radius, .. } => Some(radius),
                _ => None,
            },
            axis: tube.then_some(l.direction.to_array()),
            length: match l.kind {
                LightKind::Tube { length, .. } => Some(length),
                _ => None,
            },
        }
    }
}

impl TryFrom<KhrLight> for Light {
    type Error = String;
    fn try_from(k: KhrLight) -> Result<Self, String> {
        let position = Vec3::from(k.position.unwrap_or_default());
        let direction = Vec3::from(k.direction.unwrap_or([0.0, 0.0, -1.0]));
        let color = Vec3::from(k.color);
        let Some(light_type) = LightType::from_name(&k.kind) else {
            let names: Vec<&str> = LightType::ALL.iter().map(|t| t.name()).collect();
            return Err(format!("unknown light type `{}` ({})", k.kind, names.join(", ")));
        };
        let light = match light_type {
            LightType::Point => Light::point(position, color, k.intensity),
            LightType::Spot => {
                let s = k
                    .spot
                    .unwrap_or(KhrSpot { inner_cone_angle: 0.0, outer_cone_angle: default_outer_cone() });
                Light::spot(position, direction, color, k.intensity, s.inner_cone_angle, s.outer_cone_angle)
            }
            LightType::Rect => {
                let x_axis = Vec3::from(k.x_axis.unwrap_or([1.0, 0.0, 0.0]));
                let size = |v: Option<f32>, name| v.ok_or(format!("a rect light without its `{name}`"));
                let (width, height) = (size(k.width, "width")?, size(k.height, "height")?);
                Light::rect(position, direction, x_axis, width, height, color, k.intensity)
            }
            LightType::Disk => {
                let radius = k.radius.ok_or("a disk light without its `radius`")?;
                Light::disk(position, direction, radius, color, k.intensity)
            }
            LightType::Sphere => {
                let radius = k.radius.ok_or("a sphere light without its `radius`")?;
                Light::sphere(position, radius, color, k.intensity)
            }
            LightType::Tube => {
                let axis = Vec3::from(k.axis.ok_or("a tube light without its `axis`")?);
                let length = k.length.ok_or("a tube light without its `length`")?;
                let radius = k.radius.ok_or("a tube light without its `radius`")?;
                Light::tube(position, axis, length, radius, color, k.intensity)
            }
            LightType::Directional => return Ok(Light::directional(direction, color, k.intensity)),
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
    /// Makes the policy of a `--light-range` style setting: 0 (or less, or not finite) keeps the
    /// lights' own ranges, a positive number sets them all.
    pub fn from_metres(range: f32) -> Self {
        if range > 0.0 && range.is_finite() {
            LightRange::Fixed(range)
        } else {
            LightRange::Own
        }
    }

    /// Returns the light as the policy draws it in a light loop.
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
/// light set keeps its lights in type order ([`LightType::ALL`]) and the loops know where each
/// type begins. Direction, cone and size are a second array ([`gpu_shape`]), which the point
/// lights' loop never reads.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct GpuLight {
    /// xyz position, w range (0: unbounded).
    pub(crate) position_range: [f32; 4],
    /// xyz colour × intensity (candela, lux for a directional light, cd/m² for an area light),
    /// w 1 / range² (0: unbounded), so the range window needs no division and no branch.
    pub(crate) intensity: [f32; 4],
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

/// The shape entry of a light, beside its [`GpuLight`] (two vec4, the same index; `LightShape`
/// in `lights.wgsl`): the type's own ([`spot`]: the scaled axis and the cone offset, then zero;
/// [`directional`]: the unit direction, then zero; [`rect`]: its two half axes, |a × b|² in the
/// first's w; [`disk`]: two orthogonal radii, the same; [`sphere`]: zero and the radius, then
/// zero; [`tube`]: the half axis h and the radius, then zero and 1/|h|² (0 for a tube too short for
/// f32 to hold |h|², which is then its sphere)); zero for a point light.
pub(crate) fn gpu_shape(l: &Light) -> [[f32; 4]; 2] {
    match l.kind {
        LightKind::Point => [[0.0; 4]; 2],
        LightKind::Spot { inner_cone_angle, outer_cone_angle } => {
            [spot::gpu_cone(l.direction, inner_cone_angle, outer_cone_angle), [0.0; 4]]
        }
        LightKind::Rect { x_axis, width, height } => rect::gpu_shape(l.direction, x_axis, width, height),
        LightKind::Disk { radius } => disk::gpu_shape(l.direction, radius),
        LightKind::Sphere { radius } => [[0.0, 0.0, 0.0, radius], [0.0; 4]],
        LightKind::Tube { length, radius } => {
            let h = tube::half_axis(l.direction, length);
            let hh = h.length_squared();
            // 1/|h|² overflows for |h|² below f32's normal range: such a tube is its sphere.
            let inv_hh = if hh >= f32::MIN_POSITIVE { 1.0 / hh } else { 0.0 };
            [[h.x, h.y, h.z, radius], [0.0, 0.0, 0.0, inv_hh]]
        }
        LightKind::Directional => [directional::gpu_cone(l.direction), [0.0; 4]],
    }
}

/// An area light's surface as the G-buffer pass draws it (`EmitterIn` in `gbuffer.wgsl`): its
/// centre, half axes, and colour × luminance with its shape's code (0 a rectangle, 1 a disk, 2 a
/// capsule: its half axis and its radius in the first half axis' w); `None` for a punctual light.
pub(crate) fn gpu_emitter(l: &Light) -> Option<[[f32; 4]; 4]> {
    let ([x, y], shape) = match l.kind {
        LightKind::Rect { x_axis, width, height } => {
            (rect::gpu_shape(l.direction, x_axis, width, height), 0.0)
        }
        LightKind::Disk { radius } => (disk::gpu_shape(l.direction, radius), 1.0),
        LightKind::Sphere { .. } | LightKind::Tube { .. } => (gpu_shape(l), 2.0),
        _ => return None,
    };
    let lum = l.color * l.intensity;
    Some([[l.position.x, l.position.y, l.position.z, 1.0], x, y, [lum.x, lum.y, lum.z, shape]])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lights_round_trip_through_their_khr_json() {
        let lights = [
            Light::point(Vec3::new(1.0, 2.0, 3.0), Vec3::ONE, 5.0).with_range(2.0),
            Light::spot(Vec3::Y, Vec3::NEG_Y, Vec3::new(1.0, 0.5, 0.25), 8.0, 0.1, 0.6),
            Light::directional(Vec3::NEG_Y, Vec3::ONE, 2.0),
            Light::rect(Vec3::Y, Vec3::NEG_Y, Vec3::Z, 0.5, 0.25, Vec3::ONE, 40.0).with_range(3.0),
            Light::disk(Vec3::X, Vec3::NEG_X, 0.2, Vec3::ONE, 30.0),
            Light::sphere(Vec3::Z, 0.1, Vec3::ONE, 20.0).with_range(4.0),
            Light::tube(Vec3::NEG_Z, Vec3::Y, 0.5, 0.05, Vec3::ONE, 10.0),
        ];
        let json = serde_json::to_value(lights).expect("serialises");
        assert_eq!(json[1]["type"], "spot");
        assert!((json[1]["spot"]["outerConeAngle"].as_f64().expect("a number") - 0.6).abs() < 1e-6);
        assert_eq!(json[0]["range"], 2.0);
        assert!(json[2].get("position").is_none() && json[2].get("range").is_none());
        assert_eq!((json[3]["type"].as_str(), json[3]["width"].as_f64()), (Some("rect"), Some(0.5)));
        assert_eq!(json[3]["x_axis"], serde_json::json!([0.0, 0.0, 1.0]));
        assert_eq!(
            (json[4]["type"].as_str(), json[4]["radius"].as_f64().map(|r| r as f32)),
            (Some("disk"), Some(0.2))
        );
        assert!(json[5].get("direction").is_none() && json[5]["radius"].as_f64().is_some());
        assert_eq!((json[6]["type"].as_str(), json[6]["length"].as_f64()), (Some("tube"), Some(0.5)));
        assert_eq!(json[6]["axis"], serde_json::json!([0.0, 1.0, 0.0]));
        let back: Vec<Light> = serde_json::from_value(json).expect("deserialises");
        assert_eq!(back, lights);
        let bad = serde_json::from_str::<Light>(r#"{"type":"area","color":[1,1,1],"intensity":1}"#);
        assert!(bad.is_err_and(|e| e.to_string().contains("unknown light type `area`")));
    }
}
