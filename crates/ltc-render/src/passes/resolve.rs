use super::{storage_entry, uniform_entry};
use crate::frame::{Frame, FrameInputs, Uploads};
use crate::settings::{Output, ShadingMode};
use crate::{LtcGpuTables, RenderError};

/// Format of the HDR radiance target.
pub const RADIANCE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// The radiance target's format on devices that cannot render to [`RADIANCE_FORMAT`] (OpenGL ES).
pub const RADIANCE_FORMAT_FALLBACK: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// [`RADIANCE_FORMAT`] where the device can render to it, else [`RADIANCE_FORMAT_FALLBACK`]:
/// a device (unlike an adapter) does not say which formats it renders to, so a one-texel target
/// is tried inside an error scope.
pub(crate) fn radiance_format(device: &wgpu::Device) -> wgpu::TextureFormat {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    drop(super::target(device, "radiance format probe", (1, 1), RADIANCE_FORMAT));
    match pollster::block_on(scope.pop()) {
        None => RADIANCE_FORMAT,
        Some(_) => RADIANCE_FORMAT_FALLBACK,
    }
}

/// The resolve's settings (`Resolve` in `resolve.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct ResolveUniform {
    /// Shading mode, view, tone map, 0.
    pub(crate) flags: [u32; 4],
    /// Exposure, heat scale, the largest radiance the target holds, 0.
    pub(crate) params: [f32; 4],
}

/// The resolve pass: a full-screen triangle writing the radiance and display targets.
pub struct ResolvePass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    uniform: wgpu::Buffer,
    display_format: wgpu::TextureFormat,
    radiance_format: wgpu::TextureFormat,
}

impl ResolvePass {
    /// Builds the pipeline for a display format (e.g. `Rgba8UnormSrgb`, or a surface's format);
    /// the radiance target is [`RADIANCE_FORMAT`], or [`RADIANCE_FORMAT_FALLBACK`] where the
    /// device cannot render to it.
    pub fn new(
        device: &wgpu::Device,
        inputs: &FrameInputs,
        tables: &LtcGpuTables,
        display_format: wgpu::TextureFormat,
    ) -> Result<Self, RenderError> {
        let radiance_format = radiance_format(device);
        let module = crate::shaders::module(device, crate::shaders::RESOLVE)?;
        let f = wgpu::ShaderStages::FRAGMENT;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("resolve"),
            entries: &[uniform_entry(0, f), storage_entry(1, f, true)],
        });
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("resolve"),
            bind_group_layouts: &[Some(&inputs.layout), Some(&tables.layout), Some(&layout)],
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
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("resolve settings"),
            size: std::mem::size_of::<ResolveUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Ok(Self { layout, pipeline, uniform, display_format, radiance_format })
    }

    /// The display target's format.
    pub fn display_format(&self) -> wgpu::TextureFormat {
        self.display_format
    }

    /// The largest radiance the radiance target holds: the resolve saturates there, so no
    /// pixel is inf (f32::MAX, or 65504 for the half-float fallback).
    pub fn max_radiance(&self) -> f32 {
        if self.radiance_format == RADIANCE_FORMAT {
            f32::MAX
        } else {
            crate::scene::HALF_MAX
        }
    }

    /// The radiance target's format on this device.
    pub fn radiance_format(&self) -> wgpu::TextureFormat {
        self.radiance_format
    }

    /// Group 2 over a frame's sums.
    pub(crate) fn bind_sums(&self, device: &wgpu::Device, sums: &wgpu::Buffer) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("resolve"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.uniform.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: sums.as_entire_binding() },
            ],
        })
    }

    /// Queues this frame's settings: how the sums were made and what to write.
    pub(crate) fn upload<'a>(&'a self, uploads: &mut Uploads<'a>, mode: ShadingMode, output: &Output) {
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
        uploads.write(&self.uniform, bytemuck::bytes_of(&u));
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
