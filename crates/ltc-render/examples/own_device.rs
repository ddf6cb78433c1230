//! Using ltc-render inside your own wgpu renderer: your instance, adapter, device and queue,
//! your command encoder, and (last) the lighting alone over a G-buffer your own pass fills.
//!
//! Run with `cargo run --release -p ltc-render --example own_device`.

use ltc_render::{wgpu, FrameSettings, GpuScene, LightLoop, Renderer, Scene, ShadingMode};

fn main() -> anyhow::Result<()> {
    // 1. Your own device (any wgpu device with default limits works).
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = pollster::block_on(wgpu::util::initialize_adapter_from_env_or_default(&instance, None))
        .map_err(|e| anyhow::anyhow!("no adapter ({e}); install mesa-vulkan-drivers for lavapipe"))?;
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor::default()))?;
    println!("adapter: {}", adapter.get_info().name);

    let scene = Scene::sphere_grid();
    let gpu_scene = GpuScene::new(&device, &queue, &scene);
    let lights = scene.random_lights(7, 500);

    // 2. The whole frame recorded into *your* encoder, between your own commands.
    let size = (160, 120);
    let mut renderer = Renderer::new(&device, &queue, size, wgpu::TextureFormat::Rgba8UnormSrgb)?;
    renderer.set_lights(&device, &lights)?;
    let mut encoder =
        device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("my frame") });
    // ... your passes before ...
    renderer.encode_frame(
        &device,
        &mut encoder,
        &gpu_scene,
        &scene.camera,
        &FrameSettings { mode: ShadingMode::Ltc, ..Default::default() },
    );
    // ... your passes after (post-processing of renderer.radiance_texture(), UI, ...) ...
    queue.submit([encoder.finish()]);
    let radiance = renderer.read(&device, &queue, ltc_render::frame::RadianceTarget)?;
    let centre = radiance[(size.1 / 2 * size.0 + size.0 / 2) as usize];
    println!("LTC radiance at the centre: {:?}", &centre[..3]);

    // 3. Lighting only, over a G-buffer your own pass filled: write `renderer.gbuffer()`'s
    //    textures (their formats are in `ltc_render::frame`) in your render pass, then record
    //    the lighting. Here the G-buffer still holds the frame above; it is lit again with the
    //    exact BRDF and the clustered light loop, over lights of range 0.6 m. A clustered frame
    //    you submit yourself may overflow the cluster lists: read the stats, grow, record again
    //    (`Renderer::render` does this for you).
    renderer.set_lights(
        &device,
        &scene
            .random_lights(7, 500)
            .into_iter()
            .map(|l| l.with_intensity(0.3).with_range(0.6))
            .collect::<Vec<_>>(),
    )?;
    let settings =
        FrameSettings { mode: ShadingMode::Brdf, light_loop: LightLoop::Clustered, ..Default::default() };
    let stats = loop {
        let mut encoder = device.create_command_encoder(&Default::default());
        renderer.encode_lighting(&device, &mut encoder, &scene.camera, &settings);
        queue.submit([encoder.finish()]);
        let stats = renderer.read_cluster_stats(&device)?;
        if !stats.overflowed {
            break stats;
        }
        renderer.set_cluster_capacity(&device, stats.total)?;
    };
    println!(
        "lit the G-buffer again: {} lights, {} light references in the clusters, at most {} in one",
        renderer.light_set().len(),
        stats.total,
        stats.max_per_cluster
    );
    Ok(())
}
