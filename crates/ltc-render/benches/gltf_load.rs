//! Loading the 1M-triangle MetalRoughSpheresNoTextures scene (`tests/scenes/`): the glTF loader
//! alone (parse, checks, 1.04 M triangles into meshes), then load + upload to the GPU, then
//! load + upload + the first rendered frame (256×256, 100 lights, LTC), all in one run.
//!
//! The `hierarchy` group loads node hierarchies as hostile files build them: a chain of 100,000
//! nested nodes and a tree of 1,000,000 nodes (one root, the rest its children).
//!
//! `cargo bench -p ltc-render --bench gltf_load`. Under `cargo test` each case runs once.

use criterion::{criterion_group, criterion_main, Criterion};
use ltc_render::{gltf, wgpu, FrameSettings, GpuContext, GpuScene, Renderer};
use std::path::Path;
use std::time::Duration;

#[path = "../tests/common/hierarchy.rs"]
mod hierarchy;

fn spheres() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes/metal_rough_spheres_no_textures/MetalRoughSpheresNoTextures.glb")
}

fn bench(c: &mut Criterion) {
    let path = spheres();
    let gpu = GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let mut g = c.benchmark_group("gltf_load");
    g.sample_size(10).measurement_time(Duration::from_secs(20)).warm_up_time(Duration::from_secs(2));
    g.bench_function("load (CPU)", |b| b.iter(|| gltf::load(&path).unwrap_or_else(|e| panic!("{e}"))));
    g.bench_function("load + upload", |b| {
        b.iter(|| {
            let s = gltf::load(&path).unwrap_or_else(|e| panic!("{e}")).scene;
            let gs = GpuScene::new(&gpu.device, &gpu.queue, &s);
            gpu.queue.submit([]);
            let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
            gs
        })
    });
    let mut r = Renderer::new(&gpu.device, &gpu.queue, (256, 256), wgpu::TextureFormat::Rgba8UnormSrgb)
        .unwrap_or_else(|e| panic!("{e}"));
    g.bench_function("load + upload + first frame", |b| {
        b.iter(|| {
            let s = gltf::load(&path).unwrap_or_else(|e| panic!("{e}")).scene;
            let gs = GpuScene::new(&gpu.device, &gpu.queue, &s);
            r.set_lights(&gpu.device, &s.random_lights(1, 100)).unwrap_or_else(|e| panic!("{e}"));
            r.render(&gpu.device, &gpu.queue, &gs, &s.camera, &FrameSettings::default())
                .unwrap_or_else(|e| panic!("{e}"));
            r.read(&gpu.device, &gpu.queue, ltc_render::frame::DisplayTarget)
                .unwrap_or_else(|e| panic!("{e}"))
        })
    });
    g.finish();
    gpu.check().unwrap_or_else(|e| panic!("{e}"));
}

fn bench_hierarchy(c: &mut Criterion) {
    let mut g = c.benchmark_group("hierarchy");
    g.sample_size(10).measurement_time(Duration::from_secs(10)).warm_up_time(Duration::from_secs(1));
    for (name, json) in [
        ("chain of 100,000 nodes", hierarchy::chain(100_000)),
        ("tree of 1,000,000 nodes", hierarchy::wide(1_000_000)),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| gltf::load_slice(json.as_bytes(), None, name).unwrap_or_else(|e| panic!("{e}")))
        });
    }
    g.finish();
}

criterion_group!(benches, bench, bench_hierarchy);
criterion_main!(benches);
