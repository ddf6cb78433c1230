//! Every WGSL file parses and validates through naga, with no GPU: each library file on its
//! own, and each pass's composed module.

use ltc_render::shaders::{
    compose, ACCUMULATE_SOURCE_FILES, FILES, GBUFFER_SOURCE_FILES, RESOLVE_SOURCE_FILES,
};

fn validate(name: &str, src: &str) {
    let module =
        naga::front::wgsl::parse_str(src).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(src)));
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::default())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(src)));
}

#[test]
fn library_files_validate_alone() {
    for (name, src) in FILES {
        if ["brdf.wgsl", "tonemap.wgsl", "frame.wgsl", "ltc.wgsl", "lights.wgsl", "gbuffer.wgsl"]
            .contains(name)
        {
            validate(name, src);
        }
    }
}

#[test]
fn every_pass_module_validates() {
    for (name, files) in [
        ("accumulate", ACCUMULATE_SOURCE_FILES),
        ("resolve", RESOLVE_SOURCE_FILES),
        ("gbuffer", GBUFFER_SOURCE_FILES),
    ] {
        validate(name, &compose(files));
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
        let used = [ACCUMULATE_SOURCE_FILES, RESOLVE_SOURCE_FILES, GBUFFER_SOURCE_FILES]
            .iter()
            .any(|f| f.contains(name));
        assert!(used, "{name} is in no pass");
    }
}
