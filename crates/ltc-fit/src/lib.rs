//! # ltc-fit
//!
//! The BRDF of the source chapter — GGX D (Eq. 4), height-correlated Smith G2 (Eqs. 7–8),
//! Schlick F (Eq. 6), Burley diffuse (Eqs. 9–10) — and a fitter that turns it into tables of
//! Linearly Transformed Cosines (Heitz et al. 2016) for point lights: M⁻¹, magnitude and
//! Fresnel term, for the specular and the diffuse lobe.
//!
//! - [`brdf`]: the BRDF terms, one function each, with their equation numbers.
//! - [`Ltc`]: the isotropic LTC and its point-light evaluation (Eq. 25 with the 1/π the printed equation drops).
//! - [`fit`]: the fitter (pointwise L1 by default, Heitz's L3 as an option).
//! - [`LtcTable`]: axes, normalization and the lookup the shaders mirror (see [`table`]).
//! - [`io`]: the binary form embedded in the renderer, the EXR and the CSV export.
//! - [`report`]: accuracy against the exact lobes, on and between nodes.
//! - [`form_factor`]: polygons' vector form factors and the horizon-clipped sphere, for area lights.
//!
//! ```
//! use ltc_fit::{embedded_table, Lobe};
//! let spec = embedded_table(Lobe::Specular);
//! let s = spec.lookup(0.5, 0.7);
//! // The point-light lobe of one light in direction l (local frame), scaled by the magnitude.
//! let l = glam::DVec3::new(-0.5, 0.0, 0.8).normalize();
//! let value = s.magnitude * s.ltc.eval(l);
//! assert!(value > 0.0);
//! ```

#![warn(missing_docs)]

pub mod brdf;
pub mod fit;
pub mod form_factor;
pub mod io;
pub mod lobe;
pub mod ltc;
pub mod optimize;
pub mod reference;
pub mod report;
pub mod sampling;
pub mod table;

pub use io::TableError;
pub use ltc::Ltc;
pub use table::{Interpolation, Lobe, LtcSample, LtcTable, TableNode};

/// The committed specular table in binary form (`tables/ggx_specular.ltcb`).
pub const SPECULAR_TABLE_BYTES: &[u8] = include_bytes!("../tables/ggx_specular.ltcb");
/// The committed diffuse table in binary form (`tables/burley_diffuse.ltcb`).
pub const DIFFUSE_TABLE_BYTES: &[u8] = include_bytes!("../tables/burley_diffuse.ltcb");

/// Returns the table the renderer embeds for a lobe.
///
/// ```
/// let t = ltc_fit::embedded_table(ltc_fit::Lobe::Specular);
/// assert_eq!((t.n_roughness(), t.n_theta()), (64, 64));
/// ```
pub fn embedded_table(lobe: Lobe) -> LtcTable {
    let (bytes, name) = match lobe {
        Lobe::Specular => (SPECULAR_TABLE_BYTES, "tables/ggx_specular.ltcb"),
        Lobe::Diffuse => (DIFFUSE_TABLE_BYTES, "tables/burley_diffuse.ltcb"),
    };
    // The embedded files are checked by this crate's tests; a failure here is a build defect.
    io::from_bytes(bytes, name).expect("the embedded LTC table is valid")
}
