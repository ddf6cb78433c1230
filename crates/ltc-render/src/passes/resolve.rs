use crate::frame::{Frame, FrameInputs, ResolveUniform, Uploads, RADIANCE_FORMAT};
use crate::settings::{Output, ShadingMode};
use crate::{LtcGpuTables, RenderError};

/// The resolve pass: a full-screen triangle writing the radiance and display targets.
pub struct ResolvePass {
    pipeline: wgpu::RenderPipeline,
    display_format: wgpu::TextureFormat,
    radiance_format: wgpu::TextureFormat,
}

impl ResolvePass {
    /// Builds the pipeline for a display format (e.g. `Rgba8UnormSrgb`, or a surface's format)
    /// and the radiance format of `inputs` ([`FrameInputs::radiance_format`]).
    pub fn new(
        device: &wgpu::Device,
        inputs: &FrameInputs,
        tables: &LtcGpuTables,
        display_format: wgpu::TextureFormat,
    ) -> Result<Self, RenderError> {
        let radiance_format = inputs.radiance_format();
        let module = crate::shaders::module(device, crate::shaders::Entry::Resolve, &[]);
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("resolve"),
            bind_group_layouts: &[Some(&inputs.layout), Some(&tables.layout), Some(&inputs.resolve_layout)],
            immediate_size: 0,
        });
        let target =
            |format| Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("resolve"),
            layout: Some(&pl),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_fullscreen"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_resolve"),
                compilation_options: Default::default(),
                targets: &[target(radiance_format), target(display_format)],
            }),
            multiview_mask: None,
            cache: None,
        });
        Ok(Self { pipeline, display_format, radiance_format })
    }

    /// Returns the display target's format.
    pub fn display_format(&self) -> wgpu::TextureFormat {
        self.display_format
    }

    /// Returns the largest radiance the radiance target holds: the resolve saturates there, so no
    /// pixel is inf (f32::MAX, or 65504 for the half-float fallback).
    pub fn max_radiance(&self) -> f32 {
        if self.radiance_format == RADIANCE_FORMAT {
            f32::MAX
        } else {
            crate::scene::HALF_MAX
        }
    }

    /// Returns the radiance target's format on this device.
    pub fn radiance_format(&self) -> wgpu::TextureFormat {
        self.radiance_format
    }

    /// Queues this frame's settings: how the sums were made and what to write.
    pub(crate) fn upload<'a>(
        &self,
        uploads: &mut Uploads<'a>,
        inputs: &'a FrameInputs,
        mode: ShadingMode,
        output: &Output,
    ) {
        let u = ResolveUniform {
            flags: [mode.code(), output.view.code(), output.tone_map.code(), 0],
            params: [
                // Renderer::render refuses these (Output::validate); a caller that records
                // frames itself gets exposure 0 and the default scale instead of a NaN frame.
                if output.exposure.is_finite() { output.exposure.max(0.0) } else { 0.0 },
                if output.heat_scale.is_finite() {
                    output.heat_scale.max(1e-6)
                } else {
                    Output::default().heat_scale
                },
                self.max_radiance(),
                0.0,
            ],
        };
        uploads.write(&inputs.resolve_uniform, bytemuck::bytes_of(&u));
    }

    /// Draws the full-screen resolve into the frame's radiance and display targets.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        frame: &Frame<'_>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let targets = frame.targets;
        let att = |view| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("resolve"),
            color_attachments: &[att(&targets.radiance.1), att(&targets.display.1)],
            depth_stencil_attachment: None,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &targets.frame_group, &[]);
        pass.set_bind_group(crate::TableSlot::RENDERER.group, &frame.tables.bind_group, &[]);
        pass.set_bind_group(2, &targets.resolve_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
