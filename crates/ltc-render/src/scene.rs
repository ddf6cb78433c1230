//! Meshes, instances with glTF metallic-roughness materials, a camera, and the built-in
//! procedural scene: a ground plane and a grid of spheres across roughness and metallic.

use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

/// A mesh vertex.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// Object-space position.
    pub position: [f32; 3],
    /// Object-space normal.
    pub normal: [f32; 3],
}

/// An indexed triangle mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Triangle indices.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// A UV sphere of radius 1.
    ///
    /// ```
    /// let m = ltc_render::Mesh::uv_sphere(16, 8);
    /// assert_eq!(m.indices.len(), 16 * 8 * 6);
    /// ```
    pub fn uv_sphere(segments: u32, rings: u32) -> Self {
        let mut m = Mesh::default();
        for r in 0..=rings {
            let theta = std::f32::consts::PI * r as f32 / rings as f32;
            for s in 0..=segments {
                let phi = 2.0 * std::f32::consts::PI * s as f32 / segments as f32;
                let n = [theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin()];
                m.vertices.push(Vertex { position: n, normal: n });
            }
        }
        let w = segments + 1;
        for r in 0..rings {
            for s in 0..segments {
                let (a, b) = (r * w + s, (r + 1) * w + s);
                m.indices.extend_from_slice(&[a, a + 1, b, a + 1, b + 1, b]);
            }
        }
        m
    }

    /// A square in the xz-plane, from −1 to 1, facing +y.
    pub fn plane() -> Self {
        let n = [0.0, 1.0, 0.0];
        let v = |x: f32, z: f32| Vertex { position: [x, 0.0, z], normal: n };
        Mesh {
            vertices: vec![v(-1.0, -1.0), v(1.0, -1.0), v(1.0, 1.0), v(-1.0, 1.0)],
            indices: vec![0, 2, 1, 0, 3, 2],
        }
    }
}

/// A glTF metallic-roughness material (factors only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Linear base colour.
    pub base_color: Vec3,
    /// Metallic factor.
    pub metallic: f32,
    /// Perceptual roughness.
    pub roughness: f32,
    /// Emissive radiance.
    pub emissive: Vec3,
}

/// One drawn copy of a mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instance {
    /// Index into [`Scene::meshes`].
    pub mesh: usize,
    /// Object-to-world transform.
    pub transform: Mat4,
    /// Material.
    pub material: Material,
}

/// A perspective camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub position: Vec3,
    /// Point looked at.
    pub target: Vec3,
    /// Vertical field of view in radians.
    pub fov_y: f32,
    /// Near plane distance.
    pub near: f32,
    /// Far plane distance.
    pub far: f32,
}

impl Camera {
    /// View-projection for an aspect ratio (width / height), wgpu depth range [0, 1].
    ///
    /// ```
    /// let c = ltc_render::Scene::sphere_grid().camera;
    /// let vp = c.view_proj(1.0);
    /// let p = vp.project_point3(c.target);
    /// assert!(p.x.abs() < 1e-5 && p.y.abs() < 1e-5);
    /// ```
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh(self.fov_y, aspect, self.near, self.far)
            * Mat4::look_at_rh(self.position, self.target, Vec3::Y)
    }
}

impl Camera {
    /// (forward, right·tan(fov/2)·aspect, up·tan(fov/2)): the ray through NDC (x, y) is
    /// `forward + x·right + y·up`, as `pixel_ray` in `frame.wgsl` builds it.
    pub fn ray_basis(&self, aspect: f32) -> [Vec3; 3] {
        let f = (self.target - self.position).normalize();
        let r = f.cross(Vec3::Y).normalize();
        let u = r.cross(f);
        let t = (0.5 * self.fov_y).tan();
        [f, r * (t * aspect), u * t]
    }
}

/// Meshes, instances, a camera and the box lights are placed in.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Meshes.
    pub meshes: Vec<Mesh>,
    /// Drawn instances.
    pub instances: Vec<Instance>,
    /// The default camera.
    pub camera: Camera,
    /// Box (min, max) random lights are placed in.
    pub light_bounds: (Vec3, Vec3),
}

/// Roughness values of the sphere grid's columns.
pub const GRID_ROUGHNESS: [f32; 7] = [0.0, 1.0 / 6.0, 2.0 / 6.0, 0.5, 4.0 / 6.0, 5.0 / 6.0, 1.0];
/// Metallic values of the sphere grid's rows.
pub const GRID_METALLIC: [f32; 4] = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];

impl Scene {
    /// The built-in scene: a 12 m × 8 m grey ground plane and 7 × 4 spheres of radius 0.4 m,
    /// roughness 0 → 1 along x and metallic 0 → 1 along z, framed by the default camera.
    pub fn sphere_grid() -> Self {
        let mut instances = vec![Instance {
            mesh: 0,
            transform: Mat4::from_scale(Vec3::new(6.0, 1.0, 4.0)),
            material: Material {
                base_color: Vec3::splat(0.5),
                metallic: 0.0,
                roughness: 0.6,
                emissive: Vec3::ZERO,
            },
        }];
        for (j, &metallic) in GRID_METALLIC.iter().enumerate() {
            for (i, &roughness) in GRID_ROUGHNESS.iter().enumerate() {
                let pos = Vec3::new(i as f32 - 3.0, 0.4, j as f32 * 1.0 - 1.5);
                let base = if j % 2 == 0 { Vec3::new(0.95, 0.64, 0.54) } else { Vec3::new(0.91, 0.92, 0.92) };
                instances.push(Instance {
                    mesh: 1,
                    transform: Mat4::from_translation(pos) * Mat4::from_scale(Vec3::splat(0.4)),
                    material: Material { base_color: base, metallic, roughness, emissive: Vec3::ZERO },
                });
            }
        }
        Scene {
            meshes: vec![Mesh::plane(), Mesh::uv_sphere(48, 24)],
            instances,
            camera: Camera {
                position: Vec3::new(0.0, 5.2, 7.6),
                target: Vec3::new(0.0, 0.2, 0.0),
                fov_y: 45f32.to_radians(),
                // Tight planes around the scene: the clusters' depth slices span near to far.
                near: 0.5,
                far: 30.0,
            },
            light_bounds: (Vec3::new(-4.5, 0.1, -2.8), Vec3::new(4.5, 2.0, 2.8)),
        }
    }

    /// `count` seeded random lights in [`Scene::light_bounds`], each of `intensity` candela with
    /// a range of `range` metres (KHR_lights_punctual window): with a small range each light
    /// reaches a small part of the view (the clustered-culling benchmark scene).
    ///
    /// ```
    /// let s = ltc_render::Scene::sphere_grid();
    /// assert!(s.random_local_lights(1, 10, 0.35, 0.2).iter().all(|l| l.range == 0.35));
    /// ```
    pub fn random_local_lights(
        &self,
        seed: u64,
        count: usize,
        range: f32,
        intensity: f32,
    ) -> Vec<crate::PointLight> {
        crate::random_lights(seed, count, self.light_bounds.0, self.light_bounds.1, intensity)
            .into_iter()
            .map(|l| crate::PointLight { range, ..l })
            .collect()
    }

    /// `count` seeded random lights in [`Scene::light_bounds`], with a total intensity of
    /// 50 cd shared among them (so images stay exposed alike at every count).
    ///
    /// ```
    /// let s = ltc_render::Scene::sphere_grid();
    /// assert_eq!(s.random_lights(1, 500).len(), 500);
    /// ```
    pub fn random_lights(&self, seed: u64, count: usize) -> Vec<crate::PointLight> {
        let per = if count == 0 { 0.0 } else { 50.0 / count as f32 };
        crate::random_lights(seed, count, self.light_bounds.0, self.light_bounds.1, per)
    }
}

/// Instance data as the G-buffer vertex shader reads it.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct InstanceRaw {
    model: [[f32; 4]; 4],
    base_metallic: [f32; 4],
    emissive_roughness: [f32; 4],
}

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    instances: std::ops::Range<u32>,
}

/// A scene on the GPU: mesh data uploaded once, one instance buffer, one draw per mesh.
pub struct GpuScene {
    meshes: Vec<GpuMesh>,
    instances: wgpu::Buffer,
}

impl GpuScene {
    /// Uploads a scene.
    pub fn new(device: &wgpu::Device, scene: &Scene) -> Self {
        let mut raw = vec![];
        let mut meshes = vec![];
        for (mi, mesh) in scene.meshes.iter().enumerate() {
            let start = raw.len() as u32;
            for inst in scene.instances.iter().filter(|i| i.mesh == mi) {
                let m = inst.material;
                raw.push(InstanceRaw {
                    model: inst.transform.to_cols_array_2d(),
                    base_metallic: [m.base_color.x, m.base_color.y, m.base_color.z, m.metallic],
                    emissive_roughness: [m.emissive.x, m.emissive.y, m.emissive.z, m.roughness],
                });
            }
            let init = |label, contents: &[u8], usage| {
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents,
                    usage,
                })
            };
            meshes.push(GpuMesh {
                vertices: init(
                    "mesh vertices",
                    bytemuck::cast_slice(&mesh.vertices),
                    wgpu::BufferUsages::VERTEX,
                ),
                indices: init("mesh indices", bytemuck::cast_slice(&mesh.indices), wgpu::BufferUsages::INDEX),
                index_count: mesh.indices.len() as u32,
                instances: start..raw.len() as u32,
            });
        }
        if raw.is_empty() {
            raw.push(bytemuck::Zeroable::zeroed());
        }
        let instances = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("instances"),
            contents: bytemuck::cast_slice(&raw),
            usage: wgpu::BufferUsages::VERTEX,
        });
        Self { meshes, instances }
    }

    pub(crate) fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_vertex_buffer(1, self.instances.slice(..));
        for m in &self.meshes {
            if m.instances.is_empty() || m.index_count == 0 {
                continue;
            }
            pass.set_vertex_buffer(0, m.vertices.slice(..));
            pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..m.index_count, 0, m.instances.clone());
        }
    }
}
