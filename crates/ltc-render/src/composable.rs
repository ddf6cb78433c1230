//! The crate's WGSL modules for another renderer's shaders, through [`naga_oil`] (Bevy's shader
//! composer): [`add_to`] adds every one of them to a composer, the same modules the crate's own
//! passes are composed from ([`crate::shaders::modules`]).
//!
//! | module | what it holds |
//! |---|---|
//! | `ltc_render::constants` | the constants shared with Rust (light types, modes, batch size) |
//! | `ltc_render::brdf` | GGX D, height-correlated Smith G2, Schlick F, Burley diffuse |
//! | `ltc_render::ltc` | the LTC tables' binding, lookup and evaluation (below) |
//! | `ltc_render::frame` | the frame uniform and the G-buffer (group 0), a pixel's surface |
//! | `ltc_render::lights` | the light record, a light at a shading point, the range window |
//! | `ltc_render::lights::point`, `::spot`, `::directional` | each type's geometry and culling |
//! | `ltc_render::lights::types` | the type list: a light's functions by its type code |
//! | `ltc_render::clusters` | the froxel grid and its culling tests |
//! | `ltc_render::shading` | the per-light terms in the LTC, exact-BRDF and floor modes |
//! | `ltc_render::tonemap` | the display tone maps |
//!
//! Most renderers need `ltc_render::ltc` alone, with their own light loop. It is
//! `shaders/ltc.wgsl` and declares two bindings, the tables' storage buffer and their nodes'
//! texture ([`crate::LtcGpuTables`]), at the [`TableSlot`] the caller picks (its binding and the
//! one after it), and these functions:
//!
//! | function | what it is |
//! |---|---|
//! | `ltc_pixel(p, n, v, roughness) -> LtcPixel` | per-pixel set-up: local frame, both M⁻¹ looked up |
//! | `ltc_point_light(px, light_position) -> vec2<f32>` | one unbounded point light's (specular, diffuse) weights of Eq. 27, 0 below the horizon |
//! | `ltc_light_local(px, light_position) -> vec3<f32>` | the vector to a light in the local frame (z = n·L) |
//! | `ltc_light_weights(px, l, k) -> vec2<f32>` | Eq. 27 for a local vector `l` and a scale `k` (distance × attenuation, or 1 for a unit direction) |
//! | `ltc_resolve(n, v, roughness, f0) -> LtcResolve` | the per-pixel factors that turn the sums into radiance |
//! | `ltc_quad_weights(px, centre, half_x, half_y) -> vec2<f32>` | a rectangle light's (specular, diffuse) weights, both lobes' integrals horizon-clipped, for a point in front of it (`docs/method.md` §9) |
//! | `ltc_quad_integral(m, c, half_x, half_y) -> f32` | one lobe's integral over a rectangle in the local frame |
//! | `ltc_disk_weights(px, centre, radius_x, radius_y) -> vec2<f32>` | a disk light's (specular, diffuse) weights, for a point in front of it |
//! | `ltc_disk_integral(m, c, a, b) -> f32` | one lobe's integral over an ellipse (conjugate half axes a, b) in the local frame |
//! | `ltc_quad_form_factor(m, c, half_x, half_y)`, `ltc_disk_form_factor(m, c, a, b) -> vec3<f32>` | the same shapes' vector form factors before the horizon: a shape made of parts adds them, then clips once |
//! | `ltc_horizon_clipped(f) -> f32` | the clamped cosine's integral above the horizon of a shape of vector form factor `f` |
//! | `ltc_specular`, `ltc_diffuse`, `ltc_det` | the table lookup (α-factored bilinear) and |M⁻¹| |
//!
//! Roughness is glTF's perceptual roughness (α = roughness²). With the sums
//! `S_spec = Σ I_i w_i.x` and `S_diff = Σ I_i w_i.y` over the lights (I_i colour × intensity in
//! candela), the radiance is `r.specular * S_spec + diffuse_color * r.diffuse * S_diff` for
//! `r = ltc_resolve(...)` and `diffuse_color = base_color * (1 - metallic)`.
//!
//! ```
//! use ltc_render::composable::{self, naga_oil::compose::{Composer, NagaModuleDescriptor}};
//! let mut composer = Composer::default();
//! composable::add_to(&mut composer, ltc_render::TableSlot { group: 2, binding: 0 })?;
//! let module = composer.make_naga_module(NagaModuleDescriptor {
//!     source: "#import ltc_render::ltc as ltc
//!         @fragment fn main(@location(0) p: vec3<f32>, @location(1) n: vec3<f32>) -> @location(0) vec4<f32> {
//!             let v = vec3<f32>(0.0, 0.0, 1.0);
//!             let px = ltc::ltc_pixel(p, n, v, 0.5);
//!             let w = ltc::ltc_point_light(px, vec3<f32>(0.0, 2.0, 0.0));
//!             let r = ltc::ltc_resolve(n, v, 0.5, vec3<f32>(0.04));
//!             return vec4<f32>(r.specular * w.x + r.diffuse * w.y, 1.0);
//!         }",
//!     file_path: "my_shader.wgsl",
//!     ..Default::default()
//! })?;
//! assert_eq!(module.entry_points.len(), 1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::TableSlot;
use std::collections::HashMap;

/// The naga_oil this module is built for (0.23, with naga 30 as wgpu 30 uses it).
pub use naga_oil;
use naga_oil::compose::{
    ComposableModuleDescriptor, Composer, ComposerError, ShaderDefValue, ShaderLanguage,
};

/// The module's import path: `#import ltc_render::ltc` (or `ltc_render::ltc::{ltc_pixel, ...}`).
pub const MODULE_NAME: &str = "ltc_render::ltc";

/// The module's WGSL text (`shaders/ltc.wgsl`).
pub const SOURCE: &str = include_str!("../shaders/ltc.wgsl");

/// The file path naga_oil reports errors against.
pub const FILE_PATH: &str = "ltc_render/shaders/ltc.wgsl";

/// Returns the shader defs that place the tables' binding at `slot`, as naga_oil takes them.
///
/// ```
/// use ltc_render::composable::{naga_oil::compose::ShaderDefValue, shader_defs};
/// let defs = shader_defs(ltc_render::TableSlot { group: 3, binding: 1 });
/// assert_eq!(defs["LTC_TABLES_GROUP"], ShaderDefValue::UInt(3));
/// ```
pub fn shader_defs(slot: TableSlot) -> HashMap<String, ShaderDefValue> {
    slot.shader_defs()
        .into_iter()
        .map(|(name, value)| (name.to_string(), ShaderDefValue::UInt(value)))
        .collect()
}

/// Returns the module's descriptor, with the tables at `slot`.
///
/// ```
/// let d = ltc_render::composable::module_descriptor(ltc_render::TableSlot::RENDERER);
/// assert!(d.source.contains("#define_import_path ltc_render::ltc"));
/// ```
pub fn module_descriptor(slot: TableSlot) -> ComposableModuleDescriptor<'static> {
    ComposableModuleDescriptor {
        source: SOURCE,
        file_path: FILE_PATH,
        language: ShaderLanguage::Wgsl,
        as_name: None,
        additional_imports: &[],
        shader_defs: shader_defs(slot),
    }
}

/// Adds every module of the crate to `composer`, with the tables at `slot`; shaders composed
/// after it can `#import ltc_render::ltc` or any other of them.
///
/// ```
/// let mut composer = ltc_render::composable::naga_oil::compose::Composer::default();
/// ltc_render::composable::add_to(&mut composer, ltc_render::TableSlot { group: 0, binding: 7 })?;
/// assert!(composer.contains_module(ltc_render::composable::MODULE_NAME));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn add_to(composer: &mut Composer, slot: TableSlot) -> Result<(), Box<ComposerError>> {
    crate::shaders::add_modules(composer, slot)
}

#[cfg(test)]
mod tests {
    use super::*;
    use naga_oil::compose::NagaModuleDescriptor;

    /// A shader of another renderer: its own bindings in groups 0 and 1 and a light loop that
    /// calls the module.
    const HOST: &str = "
#import ltc_render::ltc as ltc
struct Light { position: vec4<f32>, color: vec4<f32> }
@group(0) @binding(0) var<uniform> view_position: vec4<f32>;
@group(0) @binding(1) var<storage, read> lights: array<Light>;
@group(0) @binding(2) var albedo: texture_2d<f32>;
@group(1) @binding(0) var<uniform> roughness: vec4<f32>;
@fragment
fn fs(@builtin(position) frag: vec4<f32>, @location(0) p: vec3<f32>, @location(1) n: vec3<f32>) -> @location(0) vec4<f32> {
    let v = normalize(view_position.xyz - p);
    let base = textureLoad(albedo, vec2<u32>(frag.xy), 0).rgb;
    let px = ltc::ltc_pixel(p, n, v, roughness.x);
    var s = vec2<f32>(0.0);
    for (var i = 0u; i < arrayLength(&lights); i++) {
        s += lights[i].color.r * ltc::ltc_point_light(px, lights[i].position.xyz);
    }
    let r = ltc::ltc_resolve(n, v, roughness.x, vec3<f32>(0.04));
    return vec4<f32>(r.specular * s.x + base * r.diffuse * s.y, 1.0);
}";

    /// The host composed with the module's tables at `slot`, validated, and every resource
    /// binding of the result, by variable name (naga_oil decorates the module's names).
    fn compose_at(slot: TableSlot) -> Vec<(String, u32, u32)> {
        let mut composer = Composer::default();
        add_to(&mut composer, slot).unwrap_or_else(|e| panic!("{}", e.emit_to_string(&composer)));
        let module = composer
            .make_naga_module(NagaModuleDescriptor {
                source: HOST,
                file_path: "host.wgsl",
                ..Default::default()
            })
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&composer)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(&module)
        .expect("the composed module validates");
        let mut out: Vec<(String, u32, u32)> = module
            .global_variables
            .iter()
            .filter_map(|(_, g)| g.binding.map(|b| (g.name.clone().unwrap_or_default(), b.group, b.binding)))
            .collect();
        out.sort_by_key(|(_, g, b)| (*g, *b));
        out
    }

    fn tables_binding(bindings: &[(String, u32, u32)]) -> (u32, u32) {
        let found: Vec<_> = bindings.iter().filter(|(n, _, _)| n.starts_with("ltc_tables")).collect();
        assert_eq!(found.len(), 1, "{bindings:?}");
        (found[0].1, found[0].2)
    }

    #[test]
    fn the_tables_go_where_the_caller_puts_them_beside_its_own_bindings() {
        // In each of the host's groups, after its bindings, and in a group of their own.
        for slot in [
            TableSlot { group: 0, binding: 3 },
            TableSlot { group: 1, binding: 1 },
            TableSlot { group: 2, binding: 7 },
        ] {
            let bindings = compose_at(slot);
            assert_eq!(tables_binding(&bindings), (slot.group, slot.binding), "{bindings:?}");
            // The module adds two bindings, the nodes' after the tables', and moves none of the
            // host's.
            assert_eq!(bindings.len(), 6, "{bindings:?}");
            let nodes =
                bindings.iter().find(|(n, _, _)| n.starts_with("ltc_nodes")).map(|(_, g, b)| (*g, *b));
            assert_eq!(nodes, Some((slot.group, slot.binding + 1)), "{bindings:?}");
            for (name, group, binding) in
                [("view_position", 0, 0), ("lights", 0, 1), ("albedo", 0, 2), ("roughness", 1, 0)]
            {
                assert!(bindings.contains(&(name.to_string(), group, binding)), "{name} moved: {bindings:?}");
            }
        }
    }

    #[test]
    fn a_slot_that_collides_with_the_hosts_binding_is_refused_by_validation() {
        // The slot is a real parameter: put on the host's own binding, the composer's validation
        // refuses the shader.
        let mut composer = Composer::default();
        add_to(&mut composer, TableSlot { group: 0, binding: 1 }).expect("adds");
        let r = composer.make_naga_module(NagaModuleDescriptor {
            source: HOST,
            file_path: "host.wgsl",
            ..Default::default()
        });
        let e = r.expect_err("two variables at (0, 1) composed");
        assert!(e.emit_to_string(&composer).contains("conflict"), "{}", e.emit_to_string(&composer));
    }

    #[test]
    fn every_module_declares_the_path_it_is_added_under() {
        assert!(SOURCE.contains(&format!("#define_import_path {MODULE_NAME}\n")));
        for m in crate::shaders::modules() {
            let declared = m.source.lines().find_map(|l| l.strip_prefix("#define_import_path "));
            assert_eq!(declared, Some(m.import_path), "{}", m.file);
        }
        let mut composer = Composer::default();
        add_to(&mut composer, TableSlot::RENDERER).expect("adds");
        for m in crate::shaders::modules() {
            assert!(composer.contains_module(m.import_path), "{}", m.import_path);
        }
        assert!(composer.contains_module(crate::shaders::CONSTANTS));
    }
}
