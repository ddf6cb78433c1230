use super::{gbuffer::target, storage_entry, uniform_entry, FrameBindings, LightBuffer, ShadingMode};
use crate::LtcGpuTables;

/// Format of the HDR radiance target.
pub const RADIANCE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// Which part of the radiance the resolve writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum View {
    /// Specular + diffuse + emissive.
    Full,
    /// The specular lobe alone.
    Specular,
    /// The diffuse lobe alone.
    Diffuse,
    /// Lights in each pixel's cluster as a heat map (clustered culling only; black otherwise):
    /// black at 0, through red and yellow, to white at `ResolveSettings::heat_scale` lights.
    LightCount,
}

/// How the accumulation pass finds the lights of a pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Culling {
    /// Every light at every pixel (the chapter's loop).
    BruteForce,
    /// Only the lights of the pixel's view-space cluster (32 × 18 × 48 froxels).
    Clustered,
}

/// A named tone map for the display target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ToneMap {
    /// Clamp to [0, 1].
    Clamp,
    /// Reinhard, x / (1 + x).
    Reinhard,
    /// Narkowicz's ACES filmic fit.
    Aces,
}

/// Settings of the resolve pass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResolveSettings {
    /// How the sums were made.
    pub mode: ShadingMode,
    /// Which lobe to write.
    pub view: View,
    /// Tone map of the display target.
    pub tone_map: ToneMap,
    /// Linear exposure scale applied before the tone map.
    pub exposure: f32,
    /// Brute force or clustered light loop.
    pub culling: Culling,
    /// Light count shown as white by [`View::LightCount`].
    pub heat_scale: f32,
}

impl Default for ResolveSettings {
    fn default() -> Self {
        Self {
            mode: ShadingMode::Ltc,
            view: View::Full,
            tone_map: ToneMap::Aces,
            exposure: 1.0,
            culling: Culling::BruteForce,
            heat_scale: 64.0,
        }
    }
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ResolveUniform {
    flags: [u32; 4],
    params: [f32; 4],
}

/// The resolve pass: a full-screen triangle writing the radiance and display targets.
pub struct ResolvePass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    uniform: wgpu::Buffer,
    /// The display target's format.
    pub display_format: wgpu::TextureFormat,
}

impl ResolvePass {
    /// Builds the pipeline for a display format (e.g. `Rgba8UnormSrgb`, or a surface's format).
    pub fn new(
        device: &wgpu::Device,
        frame: &FrameBindings,
        tables: &LtcGpuTables,
        display_format: wgpu::TextureFormat,
    ) -> Self {
        let module = crate::shaders::module(device, "resolve.wgsl", crate::shaders::RESOLVE_SOURCE_FILES);
        let f = wgpu::ShaderStages::FRAGMENT;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("resolve"),
            entries: &[storage_entry(0, f, true), uniform_entry(1, f)],
        });
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("resolve"),
            bind_group_layouts: &[Some(&frame.layout), Some(&tables.layout), Some(&layout)],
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
                targets: &[target(RADIANCE_FORMAT), target(display_format)],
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
        Self { layout, pipeline, uniform, display_format }
    }

    /// The HDR radiance target for a size.
    pub fn create_radiance_target(
        &self,
        device: &wgpu::Device,
        size: (u32, u32),
    ) -> (wgpu::Texture, wgpu::TextureView) {
        target(device, "radiance", size, RADIANCE_FORMAT)
    }

    /// Group 2 for a light buffer's sums.
    pub fn bind_sums(&self, device: &wgpu::Device, lights: &LightBuffer) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("resolve"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: lights.sums.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: self.uniform.as_entire_binding() },
            ],
        })
    }

    /// Writes the settings for the next [`ResolvePass::encode`].
    pub fn set_settings(&self, queue: &wgpu::Queue, s: &ResolveSettings) {
        let view = match s.view {
            View::Full => 0,
            View::Specular => 1,
            View::Diffuse => 2,
            View::LightCount => 3,
        };
        let tone = match s.tone_map {
            ToneMap::Clamp => 0,
            ToneMap::Reinhard => 1,
            ToneMap::Aces => 2,
        };
        let u = ResolveUniform {
            flags: [s.mode.code(), view, tone, 0],
            params: [s.exposure, s.heat_scale.max(1e-6), 0.0, 0.0],
        };
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&u));
    }

    /// Draws the full-screen resolve into the radiance and display views.
    #[allow(clippy::too_many_arguments)]
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        frame: &FrameBindings,
        tables: &LtcGpuTables,
        sums: &wgpu::BindGroup,
        radiance: &wgpu::TextureView,
        display: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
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
            color_attachments: &[att(radiance), att(display)],
            depth_stencil_attachment: None,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, frame.bind_group(), &[]);
        pass.set_bind_group(1, &tables.bind_group, &[]);
        pass.set_bind_group(2, sums, &[]);
        pass.draw(0..3, 0..1);
    }
}
