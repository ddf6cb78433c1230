use crate::frame::{
    FrameTargets, Uploads, BASE_METALLIC_FORMAT, DEPTH_FORMAT, DISTANCE_FORMAT, EMISSIVE_FORMAT,
    NORMAL_ROUGHNESS_FORMAT,
};
use crate::scene::{material_layout, GpuScene, InstanceRaw, MaterialVariant, Vertex};
use crate::{Camera, RenderError};

/// The G-buffer's camera (`Camera` in `gbuffer.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct CameraUniform {
    pub(crate) view_proj: [[f32; 4]; 4],
    pub(crate) position: [f32; 4],
    pub(crate) forward: [f32; 4],
}

/// The G-buffer pass: eight render pipelines (back faces culled or not × front-face winding, for
/// mirroring transforms × textured/alpha-tested or factors-only), shared by every instanced
/// mesh; materials are bind group 1.
pub struct GBufferPass {
    pipelines: [wgpu::RenderPipeline; MaterialVariant::COUNT],
    /// The area lights' surfaces (`vs_emitter`, `fs_emitter`).
    emitter_pipeline: wgpu::RenderPipeline,
    camera: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl GBufferPass {
    /// Builds the pipeline.
    pub fn new(device: &wgpu::Device) -> Result<Self, RenderError> {
        let module = crate::shaders::module(device, crate::shaders::Entry::GBuffer, &[]);
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("gbuffer camera"),
            entries: &[crate::frame::uniform_entry(
                0,
                wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
            )],
        });
        let camera = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("gbuffer camera"),
            size: std::mem::size_of::<CameraUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("gbuffer camera"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: camera.as_entire_binding() }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("gbuffer"),
            bind_group_layouts: &[Some(&layout), Some(&material_layout(device))],
            immediate_size: 0,
        });
        let vertex_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Float32x4, 11 => Float32x2];
        let instance_attrs = wgpu::vertex_attr_array![
            4 => Float32x4, 5 => Float32x4, 6 => Float32x4, 7 => Float32x4, 8 => Float32x4, 9 => Float32x4,
            10 => Float32x4
        ];
        let target =
            |format| Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL });
        // The G-buffer's four targets and depth test, shared by the scene's pipelines and the
        // emitters'.
        let targets = [
            target(NORMAL_ROUGHNESS_FORMAT),
            target(BASE_METALLIC_FORMAT),
            target(EMISSIVE_FORMAT),
            target(DISTANCE_FORMAT),
        ];
        let depth = wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        };
        let pipeline = |v: MaterialVariant| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("gbuffer"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_gbuffer"),
                    compilation_options: Default::default(),
                    buffers: &[
                        Some(wgpu::VertexBufferLayout {
                            array_stride: std::mem::size_of::<Vertex>() as u64,
                            step_mode: wgpu::VertexStepMode::Vertex,
                            attributes: &vertex_attrs,
                        }),
                        Some(wgpu::VertexBufferLayout {
                            array_stride: std::mem::size_of::<InstanceRaw>() as u64,
                            step_mode: wgpu::VertexStepMode::Instance,
                            attributes: &instance_attrs,
                        }),
                    ],
                },
                primitive: wgpu::PrimitiveState {
                    front_face: if v.mirrored { wgpu::FrontFace::Cw } else { wgpu::FrontFace::Ccw },
                    cull_mode: if v.double_sided { None } else { Some(wgpu::Face::Back) },
                    ..Default::default()
                },
                depth_stencil: Some(depth.clone()),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_gbuffer"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &[("MATERIAL_FULL", f64::from(u8::from(v.full)))],
                        ..Default::default()
                    },
                    targets: &targets,
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let pipelines = std::array::from_fn(|i| pipeline(MaterialVariant::from_index(i)));
        let emitter_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("emitters"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let emitter_attrs =
            wgpu::vertex_attr_array![12 => Float32x4, 13 => Float32x4, 14 => Float32x4, 15 => Float32x4];
        let emitter_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("emitters"),
            layout: Some(&emitter_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_emitter"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: 64,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: &emitter_attrs,
                })],
            },
            primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
            depth_stencil: Some(depth.clone()),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_emitter"),
                compilation_options: Default::default(),
                targets: &targets,
            }),
            multiview_mask: None,
            cache: None,
        });
        Ok(Self { pipelines, emitter_pipeline, camera, bind_group })
    }

    /// Queues this frame's camera for a frame size.
    pub(crate) fn upload<'a>(&'a self, uploads: &mut Uploads<'a>, camera: &Camera, size: (u32, u32)) {
        let p = camera.position;
        let f = (camera.target - camera.position).normalize_or_zero();
        let u = CameraUniform {
            view_proj: camera.view_proj(size.0 as f32 / size.1 as f32).to_cols_array_2d(),
            position: [p.x, p.y, p.z, 1.0],
            forward: [f.x, f.y, f.z, if camera.is_orthographic() { 1.0 } else { 0.0 }],
        };
        uploads.write(&self.camera, bytemuck::bytes_of(&u));
    }

    /// Clears the G-buffer and draws the scene into it, and where `emitters` is given, the
    /// surfaces of its area lights ([`crate::LightSet`]), their luminance as emissive.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &FrameTargets,
        scene: &GpuScene,
        emitters: Option<&crate::LightSet>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let g = &targets.gbuffer;
        let clear = |view| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("gbuffer"),
            color_attachments: &[
                clear(&g.normal_roughness.1),
                clear(&g.base_metallic.1),
                clear(&g.emissive.1),
                clear(&g.distance.1),
            ],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &g.depth.1,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipelines[0]);
        pass.set_bind_group(0, &self.bind_group, &[]);
        scene.draw(&mut pass, &self.pipelines);
        if let Some((buffer, count)) = emitters.map(|l| l.emitters()).filter(|&(_, n)| n > 0) {
            pass.set_pipeline(&self.emitter_pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..6, 0..count);
        }
    }
}
