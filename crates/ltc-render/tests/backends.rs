//! Every wgpu backend renders or says in one sentence why it cannot. Here the downlevel one is
//! OpenGL ES through Mesa's llvmpipe (what wgpu falls back to without a Vulkan driver): the
//! renderer must either render the default scene as Vulkan does (mean FLIP ≤ 0.01) or refuse
//! with one line that names what is missing, and never panic or leave a validation error.

use ltc_render::{wgpu, FrameSettings, GpuContext, GpuScene, RenderError, Renderer, Scene};

fn display(gpu: &GpuContext, size: (u32, u32)) -> Result<Vec<u8>, RenderError> {
    let scene = Scene::sphere_grid();
    let gs = GpuScene::new(&gpu.device, &gpu.queue, &scene);
    let mut r = Renderer::new(&gpu.device, &gpu.queue, size, wgpu::TextureFormat::Rgba8UnormSrgb)?;
    r.set_lights(&gpu.device, &scene.random_lights(1, 100))?;
    r.render(&gpu.device, &gpu.queue, &gs, &scene.camera, &FrameSettings::default())?;
    r.read(&gpu.device, &gpu.queue, ltc_render::frame::DisplayTarget)
}

#[test]
fn the_gl_backend_renders_like_vulkan_or_refuses_in_one_sentence() {
    let desc = wgpu::InstanceDescriptor {
        backends: wgpu::Backends::GL,
        ..wgpu::InstanceDescriptor::new_without_display_handle_from_env()
    };
    let instance = wgpu::Instance::new(desc);
    let Some(adapter) =
        pollster::block_on(instance.enumerate_adapters(wgpu::Backends::GL)).into_iter().next()
    else {
        assert!(
            std::env::var_os("CI").is_none(),
            "no OpenGL adapter under CI (EGL and Mesa's llvmpipe expected)"
        );
        println!("no OpenGL adapter on this machine: nothing to check");
        return;
    };
    let gl = pollster::block_on(GpuContext::from_adapter(adapter)).expect("a GL device");
    let size = (96, 64);
    match display(&gl, size) {
        Err(e) => {
            let line = e.to_string();
            println!("{}: {line}", gl.adapter_name());
            assert!(matches!(e, RenderError::Unsupported { .. }), "{e:?}");
            assert_eq!(line.lines().count(), 1, "more than one line: {line}");
            assert!(line.contains("lavapipe"), "the sentence says how to get a capable driver: {line}");
            assert!(!GpuContext::can_run_renderer(&gl.adapter), "an adapter it refused was called capable");
        }
        Ok(image) => {
            let vulkan = GpuContext::new().expect("a Vulkan adapter");
            let reference = display(&vulkan, size).expect("Vulkan renders");
            let rgb = |v: &[u8]| v.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect::<Vec<u8>>();
            let flip = nv_flip::flip(
                nv_flip::FlipImageRgb8::with_data(size.0, size.1, &rgb(&reference)),
                nv_flip::FlipImageRgb8::with_data(size.0, size.1, &rgb(&image)),
                nv_flip::DEFAULT_PIXELS_PER_DEGREE,
            );
            let mean = nv_flip::FlipPool::from_image(&flip).mean();
            println!("{} renders; mean FLIP against {}: {mean:.5}", gl.adapter_name(), vulkan.adapter_name());
            assert!(mean <= 0.01, "GL differs from Vulkan by mean FLIP {mean}");
        }
    }
    assert!(gl.take_errors().is_empty(), "validation errors leaked: {:?}", gl.take_errors());
}

/// Without WGPU_BACKEND, the adapter chosen is one that can run the renderer.
#[test]
fn the_default_adapter_can_run_the_renderer() {
    if std::env::var_os("WGPU_BACKEND").is_some() || std::env::var_os("WGPU_ADAPTER_NAME").is_some() {
        return;
    }
    let gpu = GpuContext::new().expect("an adapter");
    assert!(GpuContext::can_run_renderer(&gpu.adapter), "{} was chosen", gpu.adapter_name());
}
