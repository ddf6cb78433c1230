//! Every WGSL file parses and validates through naga, with no GPU: each library file on its
//! own, and each pass's composed module.

use ltc_render::shaders::{
    compose, ACCUMULATE_SOURCE_FILES, CLUSTERED_SOURCE_FILES, CLUSTER_ASSIGN_SOURCE_FILES, FILES,
    GBUFFER_SOURCE_FILES, RESOLVE_SOURCE_FILES,
};

/// Each pass, its files and the entry points its pipelines use.
const PASSES: [(&str, &[&str], &[&str]); 5] = [
    ("accumulate", ACCUMULATE_SOURCE_FILES, &["accumulate_ltc", "accumulate_brdf", "accumulate_floor"]),
    ("clustered", CLUSTERED_SOURCE_FILES, &["clustered_ltc", "clustered_brdf", "clustered_floor"]),
    ("cluster_assign", CLUSTER_ASSIGN_SOURCE_FILES, &["cluster_count", "cluster_scan", "cluster_fill"]),
    ("resolve", RESOLVE_SOURCE_FILES, &["vs_fullscreen", "fs_resolve"]),
    ("gbuffer", GBUFFER_SOURCE_FILES, &["vs_gbuffer", "fs_gbuffer"]),
];

/// Files that stand alone (no functions or types from another file).
const LIBRARIES: [&str; 6] =
    ["brdf.wgsl", "tonemap.wgsl", "frame.wgsl", "ltc.wgsl", "lights.wgsl", "gbuffer.wgsl"];

fn validate(name: &str, src: &str) -> naga::Module {
    let module =
        naga::front::wgsl::parse_str(src).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(src)));
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::default())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(src)));
    module
}

#[test]
fn library_files_validate_alone() {
    for (name, src) in FILES.iter().filter(|(n, _)| LIBRARIES.contains(n)) {
        validate(name, src);
    }
}

#[test]
fn every_pass_module_validates() {
    for (name, files, entries) in PASSES {
        let module = validate(name, &compose(files));
        for e in entries {
            assert!(module.entry_points.iter().any(|p| p.name == *e), "{name}: no entry point `{e}`");
        }
    }
}

#[test]
fn every_shader_file_is_used_by_a_pass() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
        .expect("shaders folder")
        .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
        .filter(|n| n.ends_with(".wgsl"))
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = FILES.iter().map(|(n, _)| n.to_string()).collect();
    listed.sort();
    assert_eq!(on_disk, listed, "shaders/ and shaders::FILES differ");
    for (name, _) in FILES {
        assert!(PASSES.iter().any(|(_, f, _)| f.contains(name)), "{name} is in no pass");
    }
}
