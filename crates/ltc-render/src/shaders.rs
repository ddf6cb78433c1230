//! The WGSL sources, embedded at build time, and the one composer that joins them.
//!
//! Every file of `shaders/` names what it uses with naga_oil's `#import`; the importable ones
//! declare their path with `#define_import_path` ([`MODULES`]). [`composer`] adds them all to
//! a naga_oil [`Composer`], and [`compose`] makes the module of one pass's entry file
//! ([`Entry`]) with its shader defs ([`LIGHT_LANES`]): naga IR that wgpu takes as it is. The
//! constants that Rust and WGSL share (batch size, light types, mode, loop, view, tone-map and
//! alpha-mode codes, the largest half float) are not written in any WGSL file: [`constants`]
//! generates the module `ltc_render::constants` from the Rust definitions.
//!
//! Renderers of their own import the same modules through [`crate::composable`].

use crate::lights::LightType;
use crate::settings::{LightLoop, ShadingMode, ToneMap, View};
use crate::TableSlot;
use naga_oil::compose::{
    ComposableModuleDescriptor, Composer, ComposerError, NagaModuleDescriptor, ShaderDefValue, ShaderLanguage,
};
use std::collections::HashMap;

/// An importable WGSL module of the crate: its naga_oil import path, its file in `shaders/`
/// and its text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModuleSource {
    /// The path shaders `#import`, e.g. `ltc_render::lights::spot`.
    pub import_path: &'static str,
    /// The file, relative to `shaders/`.
    pub file: &'static str,
    /// The WGSL text.
    pub source: &'static str,
}

/// The import path of the generated constants ([`constants`]).
pub const CONSTANTS: &str = "ltc_render::constants";

macro_rules! module {
    ($path:literal, $file:literal) => {
        ModuleSource { import_path: $path, file: $file, source: include_str!(concat!("../shaders/", $file)) }
    };
}

/// The importable modules of `shaders/`, each after those it imports, apart from the generated
/// [`CONSTANTS`] (first) and the light types' own modules, which the type table holds
/// ([`modules`] puts them in their place).
pub const MODULES: [ModuleSource; 11] = [
    module!("ltc_render::brdf", "brdf.wgsl"),
    module!("ltc_render::ltc", "ltc.wgsl"),
    module!("ltc_render::frame", "frame.wgsl"),
    module!("ltc_render::lights", "lights.wgsl"),
    module!("ltc_render::clusters", "clusters.wgsl"),
    module!("ltc_render::capsule", "capsule.wgsl"),
    module!("ltc_render::shading", "shading.wgsl"),
    module!("ltc_render::lights::area", "lights/area.wgsl"),
    module!("ltc_render::lights::capsule", "lights/capsule.wgsl"),
    module!("ltc_render::lights::types", "lights/types.wgsl"),
    module!("ltc_render::tonemap", "tonemap.wgsl"),
];

/// Lists every importable module in the order a composer takes them (each after those it imports):
/// [`MODULES`] with each light type's module ([`LightType::ALL`]) before the type list,
/// `ltc_render::lights::types`. [`CONSTANTS`] is generated and not among them.
///
/// ```
/// let names: Vec<_> = ltc_render::shaders::modules().iter().map(|m| m.import_path).collect();
/// assert!(names.contains(&"ltc_render::lights::spot"));
/// let at = |n: &str| names.iter().position(|m| *m == n);
/// assert!(at("ltc_render::lights::spot") < at("ltc_render::lights::types"));
/// ```
pub fn modules() -> Vec<ModuleSource> {
    let types =
        MODULES.iter().position(|m| m.import_path == "ltc_render::lights::types").unwrap_or(MODULES.len());
    let mut all = MODULES[..types].to_vec();
    for t in LightType::ALL {
        let (import_path, file, source) = t.info().wgsl_module;
        all.push(ModuleSource { import_path, file, source });
    }
    all.extend_from_slice(&MODULES[types..]);
    all
}

/// A shader that naga_oil could not compose, with its report (file, line and the reason).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ComposeError(pub String);

/// A pass's entry file: composed into a module of its own, not imported.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Entry {
    /// The lighting pass (one entry point, `lighting`).
    Lighting,
    /// The light-assignment pass (`cluster_count`, `cluster_scan`, `cluster_fill`).
    LightAssign,
    /// The resolve pass (`vs_fullscreen`, `fs_resolve`).
    Resolve,
    /// The G-buffer pass (`vs_gbuffer`, `fs_gbuffer`).
    GBuffer,
}

impl Entry {
    /// Every entry file.
    pub const ALL: [Entry; 4] = [Entry::Lighting, Entry::LightAssign, Entry::Resolve, Entry::GBuffer];

    /// Returns the entry file, relative to `shaders/`.
    pub fn file(self) -> &'static str {
        match self {
            Entry::Lighting => "lighting.wgsl",
            Entry::LightAssign => "light_assign.wgsl",
            Entry::Resolve => "resolve.wgsl",
            Entry::GBuffer => "gbuffer.wgsl",
        }
    }

    /// Returns the entry file's text.
    pub fn source(self) -> &'static str {
        match self {
            Entry::Lighting => include_str!("../shaders/lighting.wgsl"),
            Entry::LightAssign => include_str!("../shaders/light_assign.wgsl"),
            Entry::Resolve => include_str!("../shaders/resolve.wgsl"),
            Entry::GBuffer => include_str!("../shaders/gbuffer.wgsl"),
        }
    }
}

/// The shader def of the lighting pass's lane fetch: brute-force lights loaded one per SIMD
/// lane and broadcast with subgroup operations, which the renderer chooses for CPU adapters.
pub const LIGHT_LANES: &str = "LIGHT_LANES";

/// The pipeline-constant key of `SHADING_MODE` (shading.wgsl): its `@id`, since naga_oil renames
/// the overrides of an imported module but keeps their ids.
pub const SHADING_MODE_KEY: &str = "0";

/// The pipeline-constant key of `AREA_LIGHT_SAMPLES` (shading.wgsl), BRDF mode's cells per side
/// of an area light: its `@id`.
pub const AREA_LIGHT_SAMPLES_KEY: &str = "1";

/// Returns the module `ltc_render::constants`: the WGSL constants shared with Rust, generated from
/// the Rust definitions.
///
/// ```
/// let c = ltc_render::shaders::constants();
/// assert!(c.starts_with("#define_import_path ltc_render::constants"));
/// assert!(c.contains("const BATCH_SIZE: u32 = 1024u;"));
/// assert!(c.contains("const LIGHT_SPOT: u32 = 1u;"));
/// assert!(c.contains("const MODE_BRDF: u32 = 1u;"));
/// ```
pub fn constants() -> String {
    let mut s = format!("#define_import_path {CONSTANTS}\n");
    s.push_str("// Generated by ltc_render::shaders::constants from the Rust definitions.\n");
    s.push_str(&format!("const HALF_MAX: f32 = {:?};\n", crate::scene::HALF_MAX));
    let mut add = |name: &str, value: u32| s.push_str(&format!("const {name}: u32 = {value}u;\n"));
    add("BATCH_SIZE", crate::frame::BATCH_SIZE);
    add("LANE_COUNT", LANE_COUNT);
    add("CLUSTERS_X", crate::frame::CLUSTERS_X);
    add("CLUSTERS_Y", crate::frame::CLUSTERS_Y);
    add("CLUSTERS_Z", crate::frame::CLUSTERS_Z);
    add("LIGHT_TYPE_COUNT", LightType::COUNT as u32);
    add("LIGHT_CLUSTERED_TYPES", LightType::clustered_count() as u32);
    for (name, value) in crate::lights::wgsl_constants() {
        add(name, value);
    }
    for list in [
        ShadingMode::WGSL_CONSTANTS,
        LightLoop::WGSL_CONSTANTS,
        View::WGSL_CONSTANTS,
        ToneMap::WGSL_CONSTANTS,
        crate::scene::AlphaMode::WGSL_CONSTANTS,
        crate::scene::TEXTURE_FLAGS,
    ] {
        for &(name, value) in list {
            add(name, value);
        }
    }
    s
}

/// Lanes per subgroup that the lane fetch needs (the shaders' `LANE_COUNT`).
pub(crate) const LANE_COUNT: u32 = 8;

fn descriptor<'a>(
    m: &ModuleSource,
    source: &'a str,
    defs: &HashMap<String, ShaderDefValue>,
) -> ComposableModuleDescriptor<'a> {
    ComposableModuleDescriptor {
        source,
        file_path: m.file,
        language: ShaderLanguage::Wgsl,
        as_name: Some(m.import_path.to_string()),
        additional_imports: &[],
        shader_defs: defs.clone(),
    }
}

/// Adds every module of the crate to `composer` ([`CONSTANTS`] and [`modules`]), with the LTC
/// tables' binding at `slot`; shaders composed after it can `#import` any of them.
pub fn add_modules(composer: &mut Composer, slot: TableSlot) -> Result<(), Box<ComposerError>> {
    let defs: HashMap<String, ShaderDefValue> =
        slot.shader_defs().into_iter().map(|(k, v)| (k.to_string(), ShaderDefValue::UInt(v))).collect();
    let generated = constants();
    let constants_module = ModuleSource { import_path: CONSTANTS, file: "constants.wgsl", source: "" };
    composer.add_composable_module(descriptor(&constants_module, &generated, &defs)).map_err(Box::new)?;
    for m in modules() {
        composer.add_composable_module(descriptor(&m, m.source, &defs)).map_err(Box::new)?;
    }
    Ok(())
}

/// Makes a composer holding every module of the crate with the tables at `slot`. Validation is
/// wgpu's (the device's capabilities decide what a module may use), so the composer checks
/// none.
pub fn composer(slot: TableSlot) -> Result<Composer, Box<ComposerError>> {
    let mut composer = Composer::non_validating();
    add_modules(&mut composer, slot)?;
    Ok(composer)
}

/// Composes the module of a pass's entry file with shader defs (`#ifdef NAME` blocks kept for
/// the names in `defs`), the tables at the renderer's slot ([`TableSlot::RENDERER`]).
///
/// ```
/// use ltc_render::shaders::{compose, Entry, LIGHT_LANES};
/// let m = compose(Entry::GBuffer, &[])?;
/// assert!(m.entry_points.iter().any(|e| e.name == "fs_gbuffer"));
/// # Ok::<(), ltc_render::shaders::ComposeError>(())
/// ```
pub fn compose(entry: Entry, defs: &[&str]) -> Result<naga::Module, ComposeError> {
    let mut composer = Composer::non_validating();
    add_modules(&mut composer, TableSlot::RENDERER).map_err(|e| ComposeError(e.emit_to_string(&composer)))?;
    composer
        .make_naga_module(NagaModuleDescriptor {
            source: entry.source(),
            file_path: entry.file(),
            shader_defs: defs.iter().map(|d| (d.to_string(), ShaderDefValue::Bool(true))).collect(),
            ..Default::default()
        })
        .map_err(|e| ComposeError(e.emit_to_string(&composer)))
}

/// Composes as [`compose`] does and writes the module back as WGSL (naga's writer), for reading or
/// for tools that take text.
///
/// ```
/// use ltc_render::shaders::{compose_wgsl, Entry, LIGHT_LANES};
/// assert!(!compose_wgsl(Entry::Lighting, &[])?.contains("subgroupBroadcast("));
/// assert!(compose_wgsl(Entry::Lighting, &[LIGHT_LANES])?.contains("subgroupBroadcast("));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn compose_wgsl(entry: Entry, defs: &[&str]) -> Result<String, Box<dyn std::error::Error>> {
    let module = compose(entry, defs)?;
    let info =
        naga::valid::Validator::new(naga::valid::ValidationFlags::empty(), naga::valid::Capabilities::all())
            .validate(&module)?;
    Ok(naga::back::wgsl::write_string(&module, &info, naga::back::wgsl::WriterFlags::empty())?)
}

/// The checks wgpu adds to the crate's own shaders: bounds checks on every access, but no
/// iteration counter in every loop (`force_loop_bounding`). Each loop of these shaders ends by
/// construction: the light loops run to a count bounded by the batch size or the cluster list's
/// capacity, the light assignment over a light's box of clusters, the prefix sum over the grid,
/// and the lighting's inner loops over a constant group size. The counter costs the light loop
/// about a third of its scalar instructions (see the `isa-report` crate).
pub const RUNTIME_CHECKS: wgpu::ShaderRuntimeChecks =
    wgpu::ShaderRuntimeChecks { force_loop_bounding: false, ..wgpu::ShaderRuntimeChecks::checked() };

/// The shader module of a pass on `device`. The crate's own shaders always compose (the tests
/// compose every entry with every def); a failure is a bug of this crate, reported as a panic.
pub(crate) fn module(device: &wgpu::Device, entry: Entry, defs: &[&str]) -> wgpu::ShaderModule {
    let module = compose(entry, defs).unwrap_or_else(|e| {
        panic!("ltc-render's {} does not compose (a bug of ltc-render): {e}", entry.file())
    });
    let desc = wgpu::ShaderModuleDescriptor {
        label: Some(entry.file()),
        source: wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(module)),
    };
    // SAFETY: the modules are the crate's own WGSL (never user input), every loop in them is
    // bounded (see RUNTIME_CHECKS), and bounds checks stay on.
    unsafe { device.create_shader_module_trusted(desc, RUNTIME_CHECKS) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A composed module and naga's layout of its types.
    fn layout_of(entry: Entry) -> (naga::Module, naga::proc::Layouter) {
        let module = compose(entry, &[]).unwrap_or_else(|e| panic!("{entry:?}: {e}"));
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).expect("layout");
        (module, layouter)
    }

    /// Whether a type name of a composed module is `name` (naga_oil decorates imported names
    /// with their module).
    fn is_named(type_name: &str, name: &str) -> bool {
        type_name == name
            || type_name.strip_prefix(name).is_some_and(|rest| rest.starts_with("X_naga_oil_mod_X"))
    }

    /// Size, alignment-padded, and member offsets of a WGSL struct by name.
    fn wgsl_struct(entry: Entry, name: &str) -> (u32, Vec<(String, u32)>) {
        let (module, layouter) = layout_of(entry);
        let (h, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref().is_some_and(|n| is_named(n, name)))
            .unwrap_or_else(|| panic!("{entry:?}: no struct {name}"));
        let naga::TypeInner::Struct { members, .. } = &ty.inner else { panic!("{name} is not a struct") };
        let offsets = members.iter().map(|m| (m.name.clone().unwrap_or_default(), m.offset)).collect();
        (layouter[h].size, offsets)
    }

    /// Asserts that a Rust `repr(C)` struct and a WGSL struct have the same size and the same
    /// members at the same offsets, in order.
    macro_rules! mirrors {
        ($rust:ty, $entry:expr, $wgsl:literal, [$($field:ident),+ $(,)?]) => {{
            let (size, members) = wgsl_struct($entry, $wgsl);
            assert_eq!(std::mem::size_of::<$rust>() as u32, size, "size of {} vs {}", stringify!($rust), $wgsl);
            let rust: Vec<(String, u32)> =
                vec![$((stringify!($field).to_string(), std::mem::offset_of!($rust, $field) as u32)),+];
            assert_eq!(rust, members, "members of {} vs {}", stringify!($rust), $wgsl);
        }};
    }

    #[test]
    fn rust_structs_have_the_layout_of_the_wgsl_structs_they_mirror() {
        use crate::frame::{BatchUniform, ClusterStatsRaw, FrameUniform, GridUniform, ResolveUniform};
        use crate::passes::CameraUniform;
        use Entry::{GBuffer, LightAssign, Lighting, Resolve};
        mirrors!(FrameUniform, Lighting, "Frame", [camera_pos, forward, right, up, size, cluster_map]);
        mirrors!(crate::lights::GpuLight, Lighting, "Light", [position_range, intensity]);
        mirrors!(BatchUniform, Lighting, "Batch", [first, count, area_window, type_begin, writes, counts]);
        mirrors!(GridUniform, Lighting, "ClusterGrid", [dims, view, proj, limits, slicing, type_begin]);
        mirrors!(GridUniform, LightAssign, "ClusterGrid", [dims, view, proj, limits, slicing, type_begin]);
        mirrors!(ClusterStatsRaw, LightAssign, "ClusterStats", [total, max_count, overflow, capacity]);
        // The wide lights' bits right after the grid in its buffer (LightSet::upload_grid).
        let (_, members) = wgsl_struct(LightAssign, "AssignGrid");
        let grid = std::mem::size_of::<GridUniform>() as u32;
        assert_eq!(members, [("grid".to_string(), 0), ("wide".to_string(), grid)]);
        // The tables' header.
        let (size, members) = wgsl_struct(Lighting, "LtcTables");
        assert_eq!(size as usize, std::mem::size_of::<crate::tables::LtcTablesHeader>());
        assert_eq!(
            members,
            [
                ("dims".to_string(), std::mem::offset_of!(crate::tables::LtcTablesHeader, dims) as u32),
                ("params".to_string(), std::mem::offset_of!(crate::tables::LtcTablesHeader, params) as u32),
                (
                    "form_factor".to_string(),
                    std::mem::offset_of!(crate::tables::LtcTablesHeader, form_factor) as u32
                ),
            ]
        );
        mirrors!(ResolveUniform, Resolve, "Resolve", [flags, params]);
        mirrors!(CameraUniform, GBuffer, "Camera", [view_proj, position, forward]);
        mirrors!(
            crate::scene::MaterialUniform,
            GBuffer,
            "MaterialUniform",
            [base_color, emissive_roughness, params, flags, uv]
        );
    }

    #[test]
    fn a_layout_mismatch_is_caught() {
        // The check itself can fail: a struct with one member too few.
        #[repr(C)]
        struct Short {
            camera_pos: [f32; 4],
        }
        let r = std::panic::catch_unwind(|| mirrors!(Short, Entry::Lighting, "Frame", [camera_pos]));
        assert!(r.is_err());
    }

    #[test]
    fn every_entry_composes_with_the_tables_at_the_renderers_slot() {
        for entry in Entry::ALL {
            compose(entry, &[]).unwrap_or_else(|e| panic!("{entry:?}: {e}"));
        }
        let lighting = compose(Entry::Lighting, &[]).expect("composes");
        let slot = TableSlot::RENDERER;
        let tables = lighting
            .global_variables
            .iter()
            .find(|(_, g)| g.name.as_deref().is_some_and(|n| is_named(n, "ltc_tables")))
            .and_then(|(_, g)| g.binding);
        assert_eq!(tables, Some(naga::ResourceBinding { group: slot.group, binding: slot.binding }));
    }

    /// No struct member of a module ends in a digit (`d2`, `f0`): naga_oil 0.23 loses such a
    /// member of a struct imported from another module ("invalid field accessor").
    #[test]
    fn no_struct_member_ends_in_a_digit() {
        for m in modules() {
            for line in m.source.lines().map(str::trim_start) {
                let Some((name, _)) = line.split_once(": ") else { continue };
                let member = name.chars().all(|c| c.is_alphanumeric() || c == '_') && !line.starts_with("//");
                let ends_in_digit = name.chars().last().is_some_and(|c| c.is_ascii_digit());
                assert!(!(member && ends_in_digit && line.ends_with(',')), "{}: member `{name}`", m.file);
            }
        }
    }

    /// Every constant a WGSL file declares, and every one [`constants`] generates, is used by
    /// some shader.
    #[test]
    fn no_wgsl_constant_is_unused() {
        let texts: Vec<&str> =
            modules().iter().map(|m| m.source).chain(Entry::ALL.iter().map(|e| e.source())).collect();
        // Uses, not imports: an imported constant that nothing uses counts as unused.
        let all = texts
            .iter()
            .flat_map(|t| t.lines())
            .filter(|l| !l.trim_start().starts_with("#import"))
            .collect::<Vec<_>>()
            .join("\n");
        let words: Vec<&str> = all.split(|c: char| !(c.is_alphanumeric() || c == '_')).collect();
        let generated = constants();
        let declared = texts
            .iter()
            .flat_map(|text| text.lines())
            .chain(generated.lines())
            .filter_map(|l| l.trim_start().strip_prefix("const "))
            .filter_map(|l| l.split(':').next())
            .map(str::trim)
            .collect::<Vec<_>>();
        assert!(declared.len() > 20, "{declared:?}");
        for name in declared {
            let uses = words.iter().filter(|w| **w == name).count();
            let own_declaration = usize::from(!generated.contains(&format!("const {name}:")));
            assert!(uses > own_declaration, "WGSL constant {name} is never used");
        }
    }
}
