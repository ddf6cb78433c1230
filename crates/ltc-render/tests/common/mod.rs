pub mod gltf_writer;
pub mod twin;

/// The largest relative difference between two radiance images over RGB, with its pixel; values
/// are compared against 1e-6 of the second image's maximum at least.
#[allow(dead_code)] // for the GPU and culling tests, not every test crate
pub fn max_rel_diff(a: &[[f32; 4]], b: &[[f32; 4]]) -> (f64, usize) {
    let max = b.iter().map(|p| p[0].max(p[1]).max(p[2])).fold(0.0f32, f32::max) as f64;
    let mut worst = (0.0, 0);
    for (i, (p, q)) in a.iter().zip(b).enumerate() {
        for k in 0..3 {
            let (x, y) = (f64::from(p[k]), f64::from(q[k]));
            let e = (x - y).abs() / y.abs().max(1e-6 * max);
            if e > worst.0 {
                worst = (e, i);
            }
        }
    }
    worst
}

/// Renders `mode` with the brute-force and the clustered loop and asserts the two images are
/// equal within 1e-4 per pixel (relative; the clustered loop only skips lights that add nothing)
/// and the reference is not black. Returns the clustered frame's statistics.
#[allow(dead_code)] // for the culling, light-type and camera tests
pub fn assert_clustered_equals_brute_force(
    gpu: &ltc_render::GpuContext,
    r: &mut ltc_render::Renderer,
    gs: &ltc_render::GpuScene,
    camera: &ltc_render::Camera,
    mode: ltc_render::ShadingMode,
    name: &str,
) -> ltc_render::ClusterStats {
    use ltc_render::{FrameSettings, LightLoop};
    let mut image = |light_loop| {
        r.render(
            &gpu.device,
            &gpu.queue,
            gs,
            camera,
            &FrameSettings { mode, light_loop, ..Default::default() },
        )
        .expect("render");
        r.read(&gpu.device, &gpu.queue, ltc_render::frame::RadianceTarget).expect("radiance")
    };
    let brute = image(LightLoop::BruteForce);
    let culled = image(LightLoop::Clustered);
    let stats = r.cluster_stats().expect("stats");
    assert!(!stats.overflowed && stats.total + stats.wide_lights > 0, "{name} {mode:?}: {stats:?}");
    assert!(brute.iter().any(|p| p[0] > 0.0), "{name} {mode:?}: black reference");
    let (e, i) = max_rel_diff(&culled, &brute);
    assert!(e <= 1e-4, "{name} {mode:?}: clustered differs from brute force by {e} at pixel {i}");
    stats
}

/// A renderer of `size` on the test's device, drawing to an sRGB display target.
#[allow(dead_code)] // not every test crate makes its own
pub fn renderer(gpu: &ltc_render::GpuContext, size: (u32, u32)) -> ltc_render::Renderer {
    ltc_render::Renderer::new(&gpu.device, &gpu.queue, size, ltc_render::wgpu::TextureFormat::Rgba8UnormSrgb)
        .expect("renderer")
}
