//! Using ltc-render inside your own wgpu renderer: your instance, adapter, device and queue,
//! your command encoder, and (second half) your own G-buffer textures with the passes used one
//! by one.
//!
//! Run with `cargo run --release -p ltc-render --example own_device`.

use ltc_render::passes::{FrameBindings, FrameUniform, GBuffer, GBufferPass};
use ltc_render::{
    wgpu, AccumulatePass, GpuScene, LtcGpuTables, Renderer, ResolvePass, ResolveSettings, Scene, ShadingMode,
};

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
        &queue,
        &mut encoder,
        &gpu_scene,
        &scene.camera,
        &ResolveSettings { mode: ShadingMode::Ltc, ..Default::default() },
    );
    // ... your passes after (post-processing of renderer.radiance_texture(), UI, ...) ...
    queue.submit([encoder.finish()]);
    let radiance = renderer.read_radiance(&device, &queue)?;
    let centre = radiance[(size.1 / 2 * size.0 + size.0 / 2) as usize];
    println!("LTC radiance at the centre: {:?}", &centre[..3]);

    // 3. Your own G-buffer: allocate (or wrap) textures in the documented formats, fill them
    //    (here with our G-buffer pass; yours would be your own render pass), then light them.
    let tables = LtcGpuTables::embedded(&device);
    let mut frame = FrameBindings::new(&device);
    let my_gbuffer = GBuffer::new(&device, size);
    frame.bind(&device, &my_gbuffer);
    let fill = GBufferPass::new(&device);
    let accumulate = AccumulatePass::new(&device, &frame, &tables);
    let resolve = ResolvePass::new(&device, &frame, &tables, wgpu::TextureFormat::Rgba8UnormSrgb);
    let light_buffer = accumulate.create_lights(&device, &lights, u64::from(size.0 * size.1))?;
    let sums = resolve.bind_sums(&device, &light_buffer);
    let (_hdr_tex, hdr) = resolve.create_radiance_target(&device, size);
    let (_ldr_tex, ldr) =
        ltc_render::passes::gbuffer_target(&device, "my display", size, wgpu::TextureFormat::Rgba8UnormSrgb);
    let vp = scene.camera.view_proj(size.0 as f32 / size.1 as f32);
    fill.set_camera(&queue, vp, scene.camera.position);
    queue.write_buffer(
        &frame.uniform,
        0,
        bytemuck::bytes_of(&FrameUniform::new(&scene.camera, size.0, size.1)),
    );
    let settings = ResolveSettings { mode: ShadingMode::Brdf, ..Default::default() };
    resolve.set_settings(&queue, &settings);
    let mut encoder = device.create_command_encoder(&Default::default());
    fill.encode(&mut encoder, &my_gbuffer, &gpu_scene, None);
    accumulate.encode(&mut encoder, settings.mode, &frame, &tables, &light_buffer, size, None);
    resolve.encode(&mut encoder, &frame, &tables, &sums, &hdr, &ldr, None);
    queue.submit([encoder.finish()]);
    device.poll(wgpu::PollType::wait_indefinitely())?;
    println!(
        "lit a caller-owned G-buffer with {} lights in {} batches",
        light_buffer.len(),
        light_buffer.batch_count()
    );
    Ok(())
}
