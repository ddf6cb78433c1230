//! [`GpuScene`]: a scene's meshes, instances, materials and textures on the GPU.

use super::{AlphaMode, ColorSpace, Material, Scene, Texture};
use glam::Mat3;
use std::collections::{BTreeMap, HashMap};
use std::ops::Range;
use wgpu::util::DeviceExt;

/// Instance data as the G-buffer vertex shader reads it: the model matrix and the normal matrix
/// (inverse transpose), whose first column's w is the sign of the determinant.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct InstanceRaw {
    model: [[f32; 4]; 4],
    normal: [[f32; 4]; 3],
}

/// A material as `gbuffer.wgsl` reads it (`MaterialUniform`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct MaterialUniform {
    pub(crate) base_color: [f32; 4],
    pub(crate) emissive_roughness: [f32; 4],
    // metallic, normal scale, occlusion strength, alpha cutoff
    pub(crate) params: [f32; 4],
    // alpha mode (`AlphaMode::code`), has normal map, textures present (`TEXTURE_FLAGS` bits), 0
    pub(crate) flags: [u32; 4],
    // per texture (in `TEXTURE_FLAGS` order) the two rows of its UV transform, the first with
    // its texture coordinate set in w
    pub(crate) uv: [[f32; 4]; 10],
}

impl MaterialUniform {
    fn texture_bits(m: &Material) -> u32 {
        let present = [
            m.base_color_texture,
            m.metallic_roughness_texture,
            m.normal_texture,
            m.occlusion_texture,
            m.emissive_texture,
        ];
        present.iter().zip(super::TEXTURE_FLAGS).filter(|(t, _)| t.is_some()).map(|(_, &(_, bit))| bit).sum()
    }

    fn new(m: &Material) -> Self {
        let cutoff = match m.alpha_mode {
            AlphaMode::Mask { cutoff } => cutoff,
            AlphaMode::Opaque | AlphaMode::Blend => 0.0,
        };
        let mode = m.alpha_mode.code();
        let e = m.emissive;
        Self {
            base_color: m.base_color_factor().to_array(),
            emissive_roughness: [e.x, e.y, e.z, m.roughness],
            params: [m.metallic, m.normal_scale, m.occlusion_strength, cutoff],
            flags: [mode, u32::from(m.normal_texture.is_some()), Self::texture_bits(m), 0],
            uv: Self::uv_rows(m),
        }
    }

    fn uv_rows(m: &Material) -> [[f32; 4]; 10] {
        let mut rows = [[0.0; 4]; 10];
        for (k, t) in m.uvs.all().iter().enumerate() {
            let [a, b] = t.rows();
            rows[2 * k] = [a[0], a[1], a[2], t.tex_coord as f32];
            rows[2 * k + 1] = [b[0], b[1], b[2], 0.0];
        }
        rows
    }
}

/// Uniform offsets are aligned to this many bytes (the WebGPU minimum guarantee).
const MATERIAL_STRIDE: u64 = 256;

/// Which G-buffer pipeline draws a material: back faces culled or not, the front-face winding
/// (a mirroring transform, negative determinant, flips it), and whether the material needs the
/// full shader (textures, alpha test) or the factors-only one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct MaterialVariant {
    pub double_sided: bool,
    pub mirrored: bool,
    pub full: bool,
}

impl MaterialVariant {
    /// Number of variants.
    pub const COUNT: usize = 8;

    /// Returns the variant of an index (the inverse of [`MaterialVariant::index`]).
    pub fn from_index(i: usize) -> Self {
        Self { mirrored: i & 1 != 0, double_sided: i & 2 != 0, full: i & 4 != 0 }
    }

    pub fn index(self) -> usize {
        usize::from(self.full) * 4 + usize::from(self.double_sided) * 2 + usize::from(self.mirrored)
    }

    /// Returns the variant that draws a material under a transform.
    pub fn of(m: &Material, mirrored: bool) -> Self {
        let full = MaterialUniform::texture_bits(m) != 0 || m.alpha_mode != AlphaMode::Opaque;
        Self { double_sided: m.double_sided, mirrored, full }
    }
}

fn texture_entry(binding: u32) -> [wgpu::BindGroupLayoutEntry; 2] {
    [
        wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        },
        wgpu::BindGroupLayoutEntry {
            binding: binding + 1,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            count: None,
        },
    ]
}

/// The material bind group layout (group 1 of the G-buffer pass): the uniform, then five
/// texture + sampler pairs (base colour, metallic-roughness, normal, occlusion, emissive).
pub(crate) fn material_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let mut entries = vec![wgpu::BindGroupLayoutEntry {
        binding: 0,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<MaterialUniform>() as u64),
        },
        count: None,
    }];
    for slot in 0..5 {
        entries.extend(texture_entry(1 + 2 * slot));
    }
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("material"),
        entries: &entries,
    })
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

struct Draw {
    variant: usize,
    material: usize,
    mesh: usize,
    instances: Range<u32>,
}

/// A scene on the GPU: mesh data uploaded once, one instance buffer, one bind group per material,
/// and the draws grouped by pipeline, material and mesh.
pub struct GpuScene {
    meshes: Vec<GpuMesh>,
    instances: wgpu::Buffer,
    materials: wgpu::Buffer,
    material_groups: Vec<wgpu::BindGroup>,
    draws: Vec<Draw>,
}

impl GpuScene {
    /// Uploads a scene: meshes, instances, material uniforms, and textures with their mip chains.
    /// An instance whose mesh or material index is out of range is not drawn; a texture index out
    /// of range, or a texture whose data does not match its size, samples as white (a flat normal
    /// for normal maps).
    ///
    /// ```no_run
    /// let gpu = ltc_render::GpuContext::new()?;
    /// let scene = ltc_render::Scene::sphere_grid();
    /// let on_gpu = ltc_render::GpuScene::new(&gpu.device, &gpu.queue, &scene);
    /// # Ok::<(), ltc_render::RenderError>(())
    /// ```
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) -> Self {
        let init = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let meshes = scene
            .meshes
            .iter()
            .map(|mesh| GpuMesh {
                vertices: init(
                    "mesh vertices",
                    bytemuck::cast_slice(&mesh.vertices),
                    wgpu::BufferUsages::VERTEX,
                ),
                indices: init("mesh indices", bytemuck::cast_slice(&mesh.indices), wgpu::BufferUsages::INDEX),
                index_count: mesh.indices.len() as u32,
            })
            .collect();

        // Group instances by (pipeline variant, material, mesh), in that order, so that each group
        // is one draw and pipeline and material changes are fewest.
        let mut groups: BTreeMap<(usize, usize, usize), Vec<InstanceRaw>> = BTreeMap::new();
        for inst in &scene.instances {
            let (Some(mesh), Some(material)) =
                (scene.meshes.get(inst.mesh), scene.materials.get(inst.material))
            else {
                continue;
            };
            if mesh.indices.is_empty() {
                continue;
            }
            let m3 = Mat3::from_mat4(inst.transform);
            let det = m3.determinant();
            if det == 0.0 || !det.is_finite() {
                continue; // a degenerate transform draws nothing
            }
            let n = m3.inverse().transpose();
            let sign = det.signum();
            let variant = MaterialVariant::of(material, det < 0.0);
            groups.entry((variant.index(), inst.material, inst.mesh)).or_default().push(InstanceRaw {
                model: inst.transform.to_cols_array_2d(),
                normal: [
                    n.x_axis.extend(sign).into(),
                    n.y_axis.extend(0.0).into(),
                    n.z_axis.extend(0.0).into(),
                ],
            });
        }
        let mut raw = vec![];
        let mut draws = vec![];
        for (key, instances) in groups {
            let start = raw.len() as u32;
            raw.extend(instances);
            draws.push(Draw {
                variant: key.0,
                material: key.1,
                mesh: key.2,
                instances: start..raw.len() as u32,
            });
        }
        if raw.is_empty() {
            raw.push(bytemuck::Zeroable::zeroed());
        }
        let instances = init("instances", bytemuck::cast_slice(&raw), wgpu::BufferUsages::VERTEX);

        let materials = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("materials"),
            size: MATERIAL_STRIDE * scene.materials.len().max(1) as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let material_groups = Self::material_bind_groups(device, queue, scene, &materials);
        let gpu = Self { meshes, instances, materials, material_groups, draws };
        gpu.write_materials(queue, &scene.materials);
        gpu
    }

    fn material_bind_groups(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        buffer: &wgpu::Buffer,
    ) -> Vec<wgpu::BindGroup> {
        let layout = material_layout(device);
        let white = Texture::solid([255; 4], ColorSpace::Linear);
        let flat_normal = Texture::solid([128, 128, 255, 255], ColorSpace::Linear);
        let defaults = [white, flat_normal].map(|t| t.upload(device, queue).expect("a 1×1 texture is valid"));
        let default_sampler = device.create_sampler(&super::Sampler::default().descriptor());
        let views: Vec<Option<wgpu::TextureView>> =
            scene.textures.iter().map(|t| t.upload(device, queue)).collect();
        let mut samplers = HashMap::new();
        for t in &scene.textures {
            samplers.entry(t.sampler).or_insert_with(|| device.create_sampler(&t.sampler.descriptor()));
        }
        scene
            .materials
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let slots = [
                    (m.base_color_texture, 0),
                    (m.metallic_roughness_texture, 0),
                    (m.normal_texture, 1),
                    (m.occlusion_texture, 0),
                    (m.emissive_texture, 0),
                ];
                let mut entries = vec![wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer,
                        offset: i as u64 * MATERIAL_STRIDE,
                        size: wgpu::BufferSize::new(std::mem::size_of::<MaterialUniform>() as u64),
                    }),
                }];
                for (slot, (texture, default)) in slots.into_iter().enumerate() {
                    let uploaded =
                        texture.and_then(|t| Some((views.get(t)?.as_ref()?, &scene.textures[t].sampler)));
                    let (view, sampler) = match uploaded {
                        Some((view, sampler)) => (view, &samplers[sampler]),
                        None => (&defaults[default], &default_sampler),
                    };
                    let binding = 1 + 2 * slot as u32;
                    entries.push(wgpu::BindGroupEntry {
                        binding,
                        resource: wgpu::BindingResource::TextureView(view),
                    });
                    entries.push(wgpu::BindGroupEntry {
                        binding: binding + 1,
                        resource: wgpu::BindingResource::Sampler(sampler),
                    });
                }
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("material"),
                    layout: &layout,
                    entries: &entries,
                })
            })
            .collect()
    }

    /// Rewrites the material factors (colour, metallic, roughness, emissive, alpha cutoff) of the
    /// materials uploaded by [`GpuScene::new`], in the same order; textures and sidedness stay.
    /// Meshes are not uploaded again, so this is cheap enough for a slider.
    pub fn write_materials(&self, queue: &wgpu::Queue, materials: &[Material]) {
        let mut bytes = vec![0u8; MATERIAL_STRIDE as usize * materials.len().min(self.material_groups.len())];
        for (chunk, m) in bytes.chunks_exact_mut(MATERIAL_STRIDE as usize).zip(materials) {
            let u = MaterialUniform::new(m);
            chunk[..std::mem::size_of::<MaterialUniform>()].copy_from_slice(bytemuck::bytes_of(&u));
        }
        if !bytes.is_empty() {
            queue.write_buffer(&self.materials, 0, &bytes);
        }
    }

    /// Returns the number of draw calls per frame.
    pub fn draw_count(&self) -> usize {
        self.draws.len()
    }

    /// Records the draws; `pipelines` are indexed by [`MaterialVariant::index`].
    pub(crate) fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        pipelines: &[wgpu::RenderPipeline; MaterialVariant::COUNT],
    ) {
        pass.set_vertex_buffer(1, self.instances.slice(..));
        let (mut variant, mut material, mut mesh) = (usize::MAX, usize::MAX, usize::MAX);
        for d in &self.draws {
            if d.variant != variant {
                pass.set_pipeline(&pipelines[d.variant]);
                variant = d.variant;
            }
            if d.material != material {
                pass.set_bind_group(1, &self.material_groups[d.material], &[]);
                material = d.material;
            }
            let m = &self.meshes[d.mesh];
            if d.mesh != mesh {
                pass.set_vertex_buffer(0, m.vertices.slice(..));
                pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
                mesh = d.mesh;
            }
            pass.draw_indexed(0..m.index_count, 0, d.instances.clone());
        }
    }
}
