//! Every WGSL file composes, validates and specialises through naga_oil and naga, with no GPU:
//! each pass's module with its entry points, each specialisation of the lighting pass's
//! overridable constants, both light fetches.

use ltc_render::shaders::{compose, constants, modules, Entry, LIGHT_LANES, SHADING_MODE_KEY};
use ltc_render::{KernelTypes, LightLoop, ShadingMode};

/// The entry points each pass's pipelines use.
fn entry_points(entry: Entry) -> &'static [&'static str] {
    match entry {
        Entry::Lighting => &["lighting"],
        Entry::LightAssign => &["cluster_count", "cluster_scan", "cluster_fill"],
        Entry::Resolve => &["vs_fullscreen", "fs_resolve"],
        Entry::GBuffer => &["vs_gbuffer", "fs_gbuffer"],
    }
}

fn validator(capabilities: naga::valid::Capabilities) -> naga::valid::Validator {
    let mut v = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), capabilities);
    if capabilities.contains(naga::valid::Capabilities::SUBGROUP) {
        v.subgroup_stages(naga::valid::ShaderStages::COMPUTE)
            .subgroup_operations(naga::valid::SubgroupOperationSet::all());
    }
    v
}

fn validate(
    entry: Entry,
    defs: &[&str],
    capabilities: naga::valid::Capabilities,
) -> (naga::Module, naga::valid::ModuleInfo) {
    let module = compose(entry, defs).unwrap_or_else(|e| panic!("{entry:?} {defs:?}: {e}"));
    let info =
        validator(capabilities).validate(&module).unwrap_or_else(|e| panic!("{entry:?} {defs:?}: {e:?}"));
    (module, info)
}

#[test]
fn every_pass_module_validates_with_its_entry_points() {
    for entry in Entry::ALL {
        let (module, _) = validate(entry, &[], naga::valid::Capabilities::default());
        for e in entry_points(entry) {
            assert!(module.entry_points.iter().any(|p| p.name == *e), "{entry:?}: no entry point `{e}`");
        }
    }
}

/// Every specialisation, for both light fetches: the uniform one with naga's default
/// capabilities (no subgroup operations), the lane fetch with the subgroup capabilities.
#[test]
fn every_lighting_specialisation_validates() {
    let subgroups = naga::valid::Capabilities::SUBGROUP;
    for (defs, capabilities) in
        [(&[][..], naga::valid::Capabilities::default()), (&[LIGHT_LANES][..], subgroups)]
    {
        let (module, info) = validate(Entry::Lighting, defs, capabilities);
        for &light_loop in LightLoop::ALL {
            for &mode in ShadingMode::ALL {
                for types in KernelTypes::ALL {
                    let constants: naga::back::PipelineConstants = [
                        (SHADING_MODE_KEY.to_string(), f64::from(mode.code())),
                        ("LIGHT_LOOP".to_string(), f64::from(light_loop.code())),
                    ]
                    .into_iter()
                    .chain(types.overrides().map(|(k, v)| (k.to_string(), v)))
                    .collect();
                    naga::back::pipeline_constants::process_overrides(&module, &info, None, &constants)
                        .unwrap_or_else(|e| panic!("{defs:?} {mode} / {light_loop}: {e:?}"));
                }
            }
        }
    }
    // Without the subgroup capability the lane fetch does not validate: it is only built for
    // devices that have it.
    let lanes = compose(Entry::Lighting, &[LIGHT_LANES]).expect("composes");
    assert!(validator(naga::valid::Capabilities::default()).validate(&lanes).is_err());
}

/// Every WGSL file of `shaders/` is a module of the crate or a pass's entry, and every module
/// is imported by some other file.
#[test]
fn every_shader_file_is_a_module_or_an_entry_and_every_module_is_imported() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut on_disk = vec![];
    let mut dirs = vec![root.clone()];
    while let Some(dir) = dirs.pop() {
        for e in std::fs::read_dir(&dir).expect("shaders folder").flatten() {
            let path = e.path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|x| x == "wgsl") {
                let rel = path.strip_prefix(&root).expect("inside").to_string_lossy().replace('\\', "/");
                on_disk.push(rel);
            }
        }
    }
    on_disk.sort();
    let mut known: Vec<String> = modules()
        .iter()
        .map(|m| m.file.to_string())
        .chain(Entry::ALL.iter().map(|e| e.file().to_string()))
        .collect();
    known.sort();
    assert_eq!(on_disk, known, "shaders/ and shaders::modules() with the entries differ");
    let texts: Vec<&str> =
        modules().iter().map(|m| m.source).chain(Entry::ALL.iter().map(|e| e.source())).collect();
    for m in modules() {
        let imported = texts.iter().any(|t| {
            t.lines().filter_map(|l| l.trim_start().strip_prefix("#import ")).any(|i| {
                let path = i.split("::{").next().unwrap_or(i).trim();
                path == m.import_path || path.rsplit_once("::").is_some_and(|(p, _)| p == m.import_path)
            })
        });
        assert!(imported, "{} is imported by no file", m.import_path);
    }
}

#[test]
fn no_shader_file_defines_a_shared_constant() {
    let generated = constants();
    for m in modules() {
        for line in generated.lines().filter_map(|l| l.strip_prefix("const ")) {
            let decl = format!("const {}", line.split(':').next().unwrap_or_default());
            assert!(!m.source.contains(&decl), "{} declares `{decl}`, which Rust generates", m.file);
        }
    }
}
