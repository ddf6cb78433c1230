//! What a frame does: the shading mode, the light loop and the output, as one [`FrameSettings`].
//!
//! Each enum has one name per value ([`ShadingMode::name`], `FromStr`), shared by the CLI, the
//! viewer and the reports, and one code ([`ShadingMode::code`]) that the shaders see through the
//! constants of [`crate::shaders::constants`].

use std::str::FromStr;

/// An unknown name given to one of the settings' `FromStr`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{given}` is not a {what} (expected one of: {expected})")]
pub struct UnknownName {
    /// What was being parsed (`shading mode`, …).
    pub what: &'static str,
    /// The name given.
    pub given: String,
    /// The names accepted, comma-separated.
    pub expected: String,
}

/// One enum of names: `ALL`, `name`, `FromStr`, and a `clap::ValueEnum` with the `clap` feature.
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $ty:ident, $what:literal {
            $($(#[$vmeta:meta])* $variant:ident = ($name:literal, $code:literal, $konst:literal)),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
        #[serde(rename_all = "kebab-case")]
        pub enum $ty {
            $($(#[$vmeta])* $variant),+
        }

        impl $ty {
            /// Every value, in code order.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];

            /// Returns the value's name, as the CLI, the viewer and the reports spell it.
            pub fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name),+
                }
            }

            /// Returns the code the shaders compare against (see [`crate::shaders::constants`]).
            pub fn code(self) -> u32 {
                match self {
                    $($ty::$variant => $code),+
                }
            }

            /// The WGSL constant holding each value's code, by value.
            pub(crate) const WGSL_CONSTANTS: &'static [(&'static str, u32)] = &[$(($konst, $code)),+];
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl FromStr for $ty {
            type Err = UnknownName;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                Self::ALL.iter().copied().find(|v| v.name() == s).ok_or_else(|| UnknownName {
                    what: $what,
                    given: s.to_string(),
                    expected: Self::ALL.iter().map(|v| v.name()).collect::<Vec<_>>().join(", "),
                })
            }
        }

        #[cfg(feature = "clap")]
        impl clap::ValueEnum for $ty {
            fn value_variants<'a>() -> &'a [Self] {
                Self::ALL
            }
            fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
                Some(clap::builder::PossibleValue::new(self.name()))
            }
        }
    };
}

named_enum! {
    /// How the lighting pass shades each light.
    ///
    /// ```
    /// use ltc_render::ShadingMode;
    /// assert_eq!("brdf".parse::<ShadingMode>(), Ok(ShadingMode::Brdf));
    /// assert_eq!(ShadingMode::Ltc.name(), "ltc");
    /// ```
    ShadingMode, "shading mode" {
        /// Linearly transformed cosines: the factored sums of Eq. 27.
        #[default]
        Ltc = ("ltc", 0, "MODE_LTC"),
        /// The exact BRDF per light (Eq. 28).
        Brdf = ("brdf", 1, "MODE_BRDF"),
        /// Only Σ E·max(n·l, 0): the cost floor of a light loop.
        Floor = ("floor", 2, "MODE_FLOOR"),
    }
}

named_enum! {
    /// How the lighting pass finds the lights of a pixel.
    ///
    /// ```
    /// use ltc_render::LightLoop;
    /// assert_eq!("clustered".parse::<LightLoop>(), Ok(LightLoop::Clustered));
    /// ```
    LightLoop, "light loop" {
        /// Every light at every pixel (the chapter's loop), in batches of
        /// [`crate::frame::BATCH_SIZE`] lights per dispatch.
        #[default]
        BruteForce = ("brute-force", 0, "LOOP_BRUTE_FORCE"),
        /// Only the lights of the pixel's view-space cluster: a light-assignment pass builds the
        /// cluster lists first (32 × 18 × 48 froxels).
        Clustered = ("clustered", 1, "LOOP_CLUSTERED"),
    }
}

named_enum! {
    /// Which part of the radiance the resolve writes.
    ///
    /// ```
    /// assert_eq!(ltc_render::View::LightCount.name(), "light-count");
    /// ```
    View, "view" {
        /// Specular + diffuse + emissive.
        #[default]
        Full = ("full", 0, "VIEW_FULL"),
        /// The specular lobe alone.
        Specular = ("specular", 1, "VIEW_SPECULAR"),
        /// The diffuse lobe alone.
        Diffuse = ("diffuse", 2, "VIEW_DIFFUSE"),
        /// Lights in each pixel's cluster as a heat map (clustered loop only; black otherwise):
        /// black at 0, through red and yellow, to white at [`Output::heat_scale`] lights.
        LightCount = ("light-count", 3, "VIEW_LIGHT_COUNT"),
    }
}

named_enum! {
    /// A named tone map for the display target.
    ///
    /// ```
    /// assert_eq!("aces".parse::<ltc_render::ToneMap>(), Ok(ltc_render::ToneMap::Aces));
    /// ```
    ToneMap, "tone map" {
        /// Clamp to [0, 1].
        Clamp = ("clamp", 0, "TONEMAP_CLAMP"),
        /// Reinhard, x / (1 + x).
        Reinhard = ("reinhard", 1, "TONEMAP_REINHARD"),
        /// Narkowicz's fit of the ACES filmic curve.
        #[default]
        Aces = ("aces", 2, "TONEMAP_ACES"),
    }
}

/// What the resolve writes: the view, the exposure and the tone map of the display target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output {
    /// Which lobe to write.
    pub view: View,
    /// Tone map of the display target.
    pub tone_map: ToneMap,
    /// Linear exposure scale applied before the tone map.
    pub exposure: f32,
    /// Light count shown as white by [`View::LightCount`].
    pub heat_scale: f32,
}

impl Default for Output {
    fn default() -> Self {
        Self { view: View::default(), tone_map: ToneMap::default(), exposure: 1.0, heat_scale: 64.0 }
    }
}

impl Output {
    /// Checks that the exposure is finite and ≥ 0 and the light-count scale finite and > 0
    /// ([`crate::Renderer::render`] refuses other values).
    ///
    /// ```
    /// let o = ltc_render::Output { exposure: f32::NAN, ..Default::default() };
    /// assert!(o.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), String> {
        if !(self.exposure.is_finite() && self.exposure >= 0.0) {
            return Err(format!("the exposure {} must be a finite number ≥ 0", self.exposure));
        }
        if !(self.heat_scale.is_finite() && self.heat_scale > 0.0) {
            return Err(format!("the light-count scale {} must be a finite number > 0", self.heat_scale));
        }
        Ok(())
    }
}

/// Everything that decides what one frame computes and shows.
///
/// ```
/// use ltc_render::{FrameSettings, LightLoop, ShadingMode, View};
/// let mut s = FrameSettings { mode: ShadingMode::Brdf, light_loop: LightLoop::Clustered, ..Default::default() };
/// s.output.view = View::Specular;
/// assert_eq!(s.output.exposure, 1.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FrameSettings {
    /// How each light is shaded.
    pub mode: ShadingMode,
    /// Brute force or clustered light loop.
    pub light_loop: LightLoop,
    /// What the resolve writes.
    pub output: Output,
    /// Leaves the area lights' own surfaces out of the frame (by default each is drawn, its
    /// luminance as emissive: a scene lit by a panel shows the panel).
    pub hide_emitters: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_codes_are_their_index() {
        fn check<T: Copy + PartialEq + std::fmt::Debug + FromStr>(
            all: &[T],
            name: fn(T) -> &'static str,
            code: fn(T) -> u32,
        ) where
            T::Err: std::fmt::Debug,
        {
            for (i, &v) in all.iter().enumerate() {
                assert_eq!(name(v).parse::<T>().expect("parses"), v);
                assert_eq!(code(v) as usize, i);
            }
        }
        check(ShadingMode::ALL, ShadingMode::name, ShadingMode::code);
        check(LightLoop::ALL, LightLoop::name, LightLoop::code);
        check(View::ALL, View::name, View::code);
        check(ToneMap::ALL, ToneMap::name, ToneMap::code);
        let e = "phong".parse::<ShadingMode>().unwrap_err();
        assert_eq!(e.to_string(), "`phong` is not a shading mode (expected one of: ltc, brdf, floor)");
    }
}
