//! The numbers the renderer shades: the largest coordinate and the largest half float, checked
//! where values enter (lights, cameras, the glTF loader) so that every pixel stays finite.

use glam::Vec3;

/// The largest finite half float, 65504: what the G-buffer's emission and the radiance
/// fallback target hold (`HALF_MAX` in WGSL, generated from this).
pub const HALF_MAX: f32 = half::f16::MAX.to_f32_const();

/// The largest world coordinate, in metres, of what the renderer shades: lights and surfaces
/// within ±1e12 m of the origin. Beyond it squared distances and the LTC's |M⁻¹ L|² leave what
/// an f32 holds; the glTF loader drops what lies beyond, with a warning, and
/// [`crate::Light::validate`] refuses a light there.
pub const MAX_COORDINATE: f32 = 1e12;

/// Whether every coordinate of `p` is finite and within ±`max`.
pub(crate) fn within(p: Vec3, max: f32) -> bool {
    p.is_finite() && p.abs().max_element() <= max
}
