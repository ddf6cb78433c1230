//! Every WGSL file parses and validates through naga, with no GPU: each file with the files it
//! needs, each pass's composed module with its entry points, and each specialisation of the
//! lighting pass's overridable constants.

use ltc_render::shaders::{
    compose, compose_with, constants, files_of, GBUFFER, LIGHTING, LIGHT_ASSIGN, LIGHT_LANES, MODULES,
    RESOLVE,
};
use ltc_render::{LightLoop, ShadingMode};

/// Each pass's entry file and the entry points its pipelines use.
const PASSES: [(&str, &[&str]); 4] = [
    (LIGHTING, &["lighting"]),
    (LIGHT_ASSIGN, &["cluster_count", "cluster_scan", "cluster_fill"]),
    (RESOLVE, &["vs_fullscreen", "fs_resolve"]),
    (GBUFFER, &["vs_gbuffer", "fs_gbuffer"]),
];

fn validate(name: &str, src: &str) -> (naga::Module, naga::valid::ModuleInfo) {
    validate_with(name, src, naga::valid::Capabilities::default())
}

fn validate_with(
    name: &str,
    src: &str,
    capabilities: naga::valid::Capabilities,
) -> (naga::Module, naga::valid::ModuleInfo) {
    let module =
        naga::front::wgsl::parse_str(src).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(src)));
    let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), capabilities)
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(src)));
    (module, info)
}

#[test]
fn every_file_validates_with_what_it_needs() {
    for (name, _, _) in MODULES {
        validate(name, &compose(name).expect("composes"));
    }
}

#[test]
fn every_pass_module_has_its_entry_points() {
    for (entry, points) in PASSES {
        let (module, _) = validate(entry, &compose(entry).expect("composes"));
        for e in points {
            assert!(module.entry_points.iter().any(|p| p.name == *e), "{entry}: no entry point `{e}`");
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
        let (module, info) =
            validate_with(LIGHTING, &compose_with(LIGHTING, defs).expect("composes"), capabilities);
        for &light_loop in LightLoop::ALL {
            for &mode in ShadingMode::ALL {
                for others in [false, true] {
                    let constants: naga::back::PipelineConstants = [
                        ("SHADING_MODE".to_string(), f64::from(mode.code())),
                        ("LIGHT_LOOP".to_string(), f64::from(light_loop.code())),
                        ("OTHER_LIGHT_TYPES".to_string(), f64::from(u8::from(others))),
                    ]
                    .into_iter()
                    .collect();
                    naga::back::pipeline_constants::process_overrides(&module, &info, None, &constants)
                        .unwrap_or_else(|e| panic!("{defs:?} {mode} / {light_loop}: {e:?}"));
                }
            }
        }
    }
    // Without the subgroup capability the lane fetch does not validate: it is only built for
    // devices that have it.
    let lanes = compose_with(LIGHTING, &[LIGHT_LANES]).expect("composes");
    let module = naga::front::wgsl::parse_str(&lanes).expect("parses");
    let mut plain = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    );
    assert!(plain.validate(&module).is_err());
}

#[test]
fn every_shader_file_is_in_the_module_table_and_used_by_a_pass() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
        .expect("shaders folder")
        .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
        .filter(|n| n.ends_with(".wgsl"))
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = MODULES.iter().map(|(n, _, _)| n.to_string()).collect();
    listed.sort();
    assert_eq!(on_disk, listed, "shaders/ and shaders::MODULES differ");
    for (name, _, _) in MODULES {
        assert!(
            PASSES.iter().any(|(entry, _)| files_of(entry).expect("known").contains(name)),
            "{name} is in no pass"
        );
    }
}

#[test]
fn no_shader_file_defines_a_shared_constant_or_its_include_order() {
    let generated = constants();
    for (name, text, _) in MODULES {
        for line in generated.lines().filter_map(|l| l.strip_prefix("const ")) {
            let decl = format!("const {}", line.split(':').next().unwrap_or_default());
            assert!(!text.contains(&decl), "{name} declares `{decl}`, which Rust generates");
        }
        assert!(!text.contains("Composed after"), "{name} writes its include order in its header");
    }
}
