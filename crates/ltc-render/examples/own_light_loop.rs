//! Your own renderer, your own light loop, the crate's LTC math: a small forward renderer with
//! its own vertex and fragment shader, its own light buffer and its own loop over it, which
//! imports the WGSL module `ltc_render::ltc` through naga_oil and shades the sphere grid.
//!
//! The tables sit where this renderer wants them (group 2, bindings 5 and 6: its groups 0 and 1 are
//! its own camera, lights and per-draw data).
//!
//! Run with `cargo run --release -p ltc-render --example own_light_loop [-- out.png]`.

use ltc_render::composable::naga_oil::compose::{Composer, NagaModuleDescriptor};
use ltc_render::{composable, wgpu, Camera, Light, LtcGpuTables, Scene, TableSlot, Vertex};
use wgpu::util::DeviceExt;

/// Where this renderer's fragment shader finds the LTC tables.
pub const TABLES: TableSlot = TableSlot { group: 2, binding: 5 };

/// The renderer's own shader: a forward pass whose fragment stage loops over its lights.
pub const SHADER: &str = r#"
#import ltc_render::ltc as ltc

struct Camera { view_proj: mat4x4<f32>, position: vec4<f32> }
// This renderer's own light record: position, colour x intensity in candela.
struct MyLight { position: vec4<f32>, color: vec4<f32> }
struct Draw { model: mat4x4<f32>, normal: mat4x4<f32>, base_color: vec4<f32>, metallic_roughness: vec4<f32> }

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<storage, read> lights: array<MyLight>;
@group(1) @binding(0) var<uniform> draw: Draw;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> VsOut {
    let world = draw.model * vec4<f32>(position, 1.0);
    return VsOut(camera.view_proj * world, world.xyz, (draw.normal * vec4<f32>(normal, 0.0)).xyz);
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let v = normalize(camera.position.xyz - in.world);
    let base = draw.base_color.rgb;
    let metallic = draw.metallic_roughness.x;
    let roughness = draw.metallic_roughness.y;
    let px = ltc::ltc_pixel(in.world, n, v, roughness);
    var spec = vec3<f32>(0.0);
    var diff = vec3<f32>(0.0);
    for (var i = 0u; i < arrayLength(&lights); i++) {
        let w = ltc::ltc_point_light(px, lights[i].position.xyz);
        spec += lights[i].color.rgb * w.x;
        diff += lights[i].color.rgb * w.y;
    }
    let r = ltc::ltc_resolve(n, v, roughness, mix(vec3<f32>(0.04), base, metallic));
    return vec4<f32>(r.specular * spec + base * (1.0 - metallic) * r.diffuse * diff, 1.0);
}
"#;

/// The format the renderer writes: linear radiance.
pub const RADIANCE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// Per-draw data, one 256-byte slot per instance (a dynamic uniform offset).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Draw {
    model: [[f32; 4]; 4],
    normal: [[f32; 4]; 4],
    base_color: [f32; 4],
    metallic_roughness: [f32; 4],
    _pad: [f32; 24],
}

/// The forward renderer: a pipeline and its layouts, created once.
pub struct ForwardLtc {
    pipeline: wgpu::RenderPipeline,
    frame_layout: wgpu::BindGroupLayout,
    draw_layout: wgpu::BindGroupLayout,
    tables: LtcGpuTables,
}

impl ForwardLtc {
    /// Composes the shader with the LTC module and builds the pipeline on `device`.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> anyhow::Result<Self> {
        // 1. The LTC module and this renderer's shader, composed by naga_oil.
        let mut composer = Composer::default();
        composable::add_to(&mut composer, TABLES)
            .map_err(|e| anyhow::anyhow!(e.emit_to_string(&composer)))?;
        let module = composer
            .make_naga_module(NagaModuleDescriptor {
                source: SHADER,
                file_path: "own_light_loop.wgsl",
                ..Default::default()
            })
            .map_err(|e| anyhow::anyhow!(e.emit_to_string(&composer)))?;
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("own light loop"),
            source: wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(module)),
        });
        // 2. The tables, uploaded at the slot's bindings; their layout goes at the slot's group.
        let spec = ltc_fit::embedded_table(ltc_fit::Lobe::Specular);
        let diff = ltc_fit::embedded_table(ltc_fit::Lobe::Diffuse);
        let tables = LtcGpuTables::with_binding(
            device,
            queue,
            &spec,
            &diff,
            TABLES.binding,
            wgpu::ShaderStages::FRAGMENT,
        )?;

        let buffer = |binding, visibility, ty, has_dynamic_offset| wgpu::BindGroupLayoutEntry {
            binding,
            visibility,
            ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset, min_binding_size: None },
            count: None,
        };
        let vf = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("camera + lights"),
            entries: &[
                buffer(0, vf, wgpu::BufferBindingType::Uniform, false),
                buffer(
                    1,
                    wgpu::ShaderStages::FRAGMENT,
                    wgpu::BufferBindingType::Storage { read_only: true },
                    false,
                ),
            ],
        });
        let draw_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("draw"),
            entries: &[buffer(0, vf, wgpu::BufferBindingType::Uniform, true)],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("own light loop"),
            bind_group_layouts: &[Some(&frame_layout), Some(&draw_layout), Some(&tables.layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("own light loop"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
                })],
            },
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(RADIANCE_FORMAT.into())],
            }),
            primitive: wgpu::PrimitiveState { cull_mode: Some(wgpu::Face::Back), ..Default::default() },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: wgpu::TextureFormat::Depth32Float,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        });
        Ok(Self { pipeline, frame_layout, draw_layout, tables })
    }

    /// Renders `scene`'s instances (their factor materials) lit by `lights` (unbounded point
    /// lights) from `camera`, and reads back the radiance, row by row (alpha 1 where covered).
    pub fn render(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        camera: &Camera,
        lights: &[Light],
        size: (u32, u32),
    ) -> anyhow::Result<Vec<[f32; 4]>> {
        let init = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let view_proj = camera.view_proj(size.0 as f32 / size.1 as f32);
        let camera_data: Vec<f32> =
            view_proj.to_cols_array().into_iter().chain(camera.position.extend(1.0).to_array()).collect();
        let camera_buf = init("camera", bytemuck::cast_slice(&camera_data), wgpu::BufferUsages::UNIFORM);
        let light_data: Vec<[f32; 4]> = lights
            .iter()
            .flat_map(|l| [l.position.extend(1.0).to_array(), (l.color * l.intensity).extend(0.0).to_array()])
            .collect();
        anyhow::ensure!(!light_data.is_empty(), "the light loop needs at least one light");
        let light_buf = init("lights", bytemuck::cast_slice(&light_data), wgpu::BufferUsages::STORAGE);
        let draws: Vec<Draw> = scene
            .instances
            .iter()
            .map(|i| {
                let m = &scene.materials[i.material];
                Draw {
                    model: i.transform.to_cols_array_2d(),
                    normal: i.transform.inverse().transpose().to_cols_array_2d(),
                    base_color: m.base_color_factor().to_array(),
                    metallic_roughness: [m.metallic, m.roughness, 0.0, 0.0],
                    _pad: [0.0; 24],
                }
            })
            .collect();
        let draw_buf = init("draws", bytemuck::cast_slice(&draws), wgpu::BufferUsages::UNIFORM);
        let frame_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("camera + lights"),
            layout: &self.frame_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: camera_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: light_buf.as_entire_binding() },
            ],
        });
        let draw_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("draw"),
            layout: &self.draw_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &draw_buf,
                    offset: 0,
                    size: wgpu::BufferSize::new(std::mem::size_of::<Draw>() as u64),
                }),
            }],
        });
        let meshes: Vec<(wgpu::Buffer, wgpu::Buffer, u32)> = scene
            .meshes
            .iter()
            .map(|m| {
                (
                    init("vertices", bytemuck::cast_slice(&m.vertices), wgpu::BufferUsages::VERTEX),
                    init("indices", bytemuck::cast_slice(&m.indices), wgpu::BufferUsages::INDEX),
                    m.indices.len() as u32,
                )
            })
            .collect();
        let target = |label, format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let color = target("radiance", RADIANCE_FORMAT, attachment | wgpu::TextureUsages::COPY_SRC);
        let depth = target("depth", wgpu::TextureFormat::Depth32Float, attachment);
        let (color_view, depth_view) =
            (color.create_view(&Default::default()), depth.create_view(&Default::default()));

        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("own light loop"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &color_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &frame_group, &[]);
            pass.set_bind_group(TABLES.group, &self.tables.bind_group, &[]);
            for (k, instance) in scene.instances.iter().enumerate() {
                let (vertices, indices, count) = &meshes[instance.mesh];
                let offset = (k * std::mem::size_of::<Draw>()) as u32;
                pass.set_bind_group(1, &draw_group, &[offset]);
                pass.set_vertex_buffer(0, vertices.slice(..));
                pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..*count, 0, 0..1);
            }
        }
        queue.submit([encoder.finish()]);
        let bytes = ltc_render::readback::read_texture(device, queue, &color, 16)?;
        Ok(bytemuck::cast_slice::<u8, [f32; 4]>(&bytes).to_vec())
    }
}

#[allow(dead_code)]
fn main() -> anyhow::Result<()> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "own_light_loop.png".into());
    let gpu = ltc_render::GpuContext::new()?;
    let scene = Scene::sphere_grid();
    let lights = scene.random_lights(7, 200);
    let size = (320, 240);
    let renderer = ForwardLtc::new(&gpu.device, &gpu.queue)?;
    let radiance = renderer.render(&gpu.device, &gpu.queue, &scene, &scene.camera, &lights, size)?;
    gpu.check()?;
    // A plain exposure and sRGB encoding, enough to look at.
    let srgb =
        |x: f32| (if x <= 0.0031308 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 }).clamp(0.0, 1.0);
    let pixels: Vec<u8> = radiance
        .iter()
        .flat_map(|p| [srgb(p[0]), srgb(p[1]), srgb(p[2]), 1.0])
        .map(|c| (c * 255.0).round() as u8)
        .collect();
    image::save_buffer(&out, &pixels, size.0, size.1, image::ExtendedColorType::Rgba8)?;
    println!(
        "{}: {} lights through the module `{}`, wrote {out}",
        gpu.adapter_name(),
        lights.len(),
        composable::MODULE_NAME
    );
    Ok(())
}
