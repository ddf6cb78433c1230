//! Fuzz target for the glTF loader: any bytes give a scene or a `GltfError`, never a panic or a
//! hang. `cargo +nightly fuzz run gltf_load fuzz/corpus/gltf_load` (see the README).

#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    // Embedded data only (no base folder): external URIs are reported as errors.
    let _ = ltc_render::gltf::load_slice(data, None, "fuzz input");
});
