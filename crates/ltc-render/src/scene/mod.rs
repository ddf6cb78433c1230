//! Meshes, instances with glTF metallic-roughness materials and their textures, a camera, and
//! the built-in procedural scene: a ground plane and a grid of spheres across roughness and
//! metallic.
//!
//! A [`Scene`] lives on the CPU; [`GpuScene`] is its upload (mesh data once, one instance buffer,
//! one bind group per material). glTF files become scenes through [`crate::gltf`].

mod bounds;
mod gpu;
mod random;
mod texture;

pub use bounds::Bounds;
pub use gpu::GpuScene;
#[cfg(test)]
pub(crate) use gpu::MaterialUniform;
pub(crate) use gpu::{material_layout, InstanceRaw, MaterialVariant};
pub use random::SplitMix64;
pub use texture::{ColorSpace, Filter, Sampler, Texture, Wrap};

use glam::{Mat4, Vec3, Vec4};

/// A mesh vertex (56 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// Object-space position.
    pub position: [f32; 3],
    /// Object-space normal.
    pub normal: [f32; 3],
    /// Texture coordinate (glTF TEXCOORD_0).
    pub uv: [f32; 2],
    /// Object-space tangent, w = ±1 the bitangent sign (glTF TANGENT); zero when the mesh has no
    /// normal map.
    pub tangent: [f32; 4],
    /// Second texture coordinate (glTF TEXCOORD_1), for textures that name it.
    pub uv1: [f32; 2],
}

impl Vertex {
    /// Makes a vertex with a position and a normal, no texture coordinate and no tangent.
    ///
    /// ```
    /// let v = ltc_render::Vertex::new([0.0; 3], [0.0, 1.0, 0.0]);
    /// assert_eq!(v.uv, [0.0; 2]);
    /// ```
    pub fn new(position: [f32; 3], normal: [f32; 3]) -> Self {
        Self { position, normal, uv: [0.0; 2], tangent: [0.0; 4], uv1: [0.0; 2] }
    }
}

/// An indexed triangle mesh with one material (a glTF primitive).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Triangle indices.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// Makes a UV sphere of radius 1.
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
                let uv = [s as f32 / segments as f32, r as f32 / rings as f32];
                let tangent = [-phi.sin(), 0.0, phi.cos(), 1.0];
                m.vertices.push(Vertex { position: n, normal: n, uv, tangent, uv1: uv });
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

    /// Makes a square in the xz-plane, from −1 to 1, facing +y.
    pub fn plane() -> Self {
        let n = [0.0, 1.0, 0.0];
        let v = |x: f32, z: f32| Vertex {
            position: [x, 0.0, z],
            normal: n,
            uv: [0.5 * (x + 1.0), 0.5 * (z + 1.0)],
            tangent: [1.0, 0.0, 0.0, 1.0],
            uv1: [0.5 * (x + 1.0), 0.5 * (z + 1.0)],
        };
        Mesh {
            vertices: vec![v(-1.0, -1.0), v(1.0, -1.0), v(1.0, 1.0), v(-1.0, 1.0)],
            indices: vec![0, 2, 1, 0, 3, 2],
        }
    }
}

/// How a material's alpha is used (glTF `alphaMode`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AlphaMode {
    /// Alpha is ignored.
    Opaque,
    /// Fragments with alpha below the cutoff are discarded.
    Mask {
        /// glTF `alphaCutoff` (0.5 by default).
        cutoff: f32,
    },
    /// Deferred shading keeps one surface per pixel, so blending is drawn as screen-door
    /// transparency: a fragment is kept where alpha exceeds a 4×4 ordered-dither threshold, which
    /// covers the same fraction of pixels as alpha would blend.
    Blend,
}

/// A glTF metallic-roughness material: factors, and textures by index into [`Scene::textures`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Linear base colour (glTF `baseColorFactor` rgb).
    pub base_color: Vec3,
    /// Alpha (glTF `baseColorFactor` a).
    pub alpha: f32,
    /// Metallic factor.
    pub metallic: f32,
    /// Perceptual roughness factor.
    pub roughness: f32,
    /// Emissive radiance (glTF `emissiveFactor` × `KHR_materials_emissive_strength`).
    pub emissive: Vec3,
    /// sRGB base colour and alpha texture, multiplied by the factors.
    pub base_color_texture: Option<usize>,
    /// Linear texture: G = roughness, B = metallic, multiplied by the factors.
    pub metallic_roughness_texture: Option<usize>,
    /// Tangent-space normal map.
    pub normal_texture: Option<usize>,
    /// Scale of the normal map's x and y.
    pub normal_scale: f32,
    /// Ambient-occlusion texture (R).
    pub occlusion_texture: Option<usize>,
    /// Strength of the occlusion texture.
    pub occlusion_strength: f32,
    /// sRGB emissive texture, multiplied by [`Material::emissive`].
    pub emissive_texture: Option<usize>,
    /// Alpha mode.
    pub alpha_mode: AlphaMode,
    /// Both faces are drawn (back faces with the normal flipped); otherwise back faces are
    /// culled.
    pub double_sided: bool,
    /// Which texture coordinates each texture reads, through which transform.
    pub uvs: TextureUvs,
}

/// Where a texture is sampled: a texture coordinate set (glTF `texCoord`, 0 or 1) through a
/// `KHR_texture_transform` (offset, rotation in radians, scale).
///
/// ```
/// use glam::Vec2;
/// let t = ltc_render::UvTransform { offset: Vec2::new(0.5, 0.0), scale: Vec2::splat(2.0), ..Default::default() };
/// assert_eq!(t.apply(Vec2::new(0.25, 0.25)), Vec2::new(1.0, 0.5));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    /// The texture coordinate set: 0 (TEXCOORD_0) or 1 (TEXCOORD_1).
    pub tex_coord: u32,
    /// Offset, applied last.
    pub offset: glam::Vec2,
    /// Rotation in radians (counter-clockwise in UV space), applied after the scale.
    pub rotation: f32,
    /// Scale, applied first.
    pub scale: glam::Vec2,
}

impl Default for UvTransform {
    fn default() -> Self {
        Self { tex_coord: 0, offset: glam::Vec2::ZERO, rotation: 0.0, scale: glam::Vec2::ONE }
    }
}

impl UvTransform {
    /// Returns the two rows of the 3×2 matrix T·R·S of the `KHR_texture_transform` specification:
    /// uv' = (row0 · (u, v, 1), row1 · (u, v, 1)).
    pub fn rows(&self) -> [[f32; 3]; 2] {
        let (sin, cos) = self.rotation.sin_cos();
        let (s, o) = (self.scale, self.offset);
        [[cos * s.x, sin * s.y, o.x], [-sin * s.x, cos * s.y, o.y]]
    }

    /// Returns the transformed coordinate.
    pub fn apply(&self, uv: glam::Vec2) -> glam::Vec2 {
        let [a, b] = self.rows();
        glam::Vec2::new(a[0] * uv.x + a[1] * uv.y + a[2], b[0] * uv.x + b[1] * uv.y + b[2])
    }
}

/// The [`UvTransform`] of each of a material's textures.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TextureUvs {
    /// Base colour texture.
    pub base_color: UvTransform,
    /// Metallic-roughness texture.
    pub metallic_roughness: UvTransform,
    /// Normal map.
    pub normal: UvTransform,
    /// Occlusion texture.
    pub occlusion: UvTransform,
    /// Emissive texture.
    pub emissive: UvTransform,
}

impl TextureUvs {
    /// Returns the transforms in the order of the textures' WGSL flags: base colour,
    /// metallic-roughness, normal, occlusion, emissive.
    pub fn all(&self) -> [UvTransform; 5] {
        [self.base_color, self.metallic_roughness, self.normal, self.occlusion, self.emissive]
    }
}

impl AlphaMode {
    /// Returns the code `gbuffer.wgsl` compares against: 0 opaque, `ALPHA_MASK`, `ALPHA_BLEND`.
    pub fn code(self) -> u32 {
        match self {
            AlphaMode::Opaque => 0,
            AlphaMode::Mask { .. } => 1,
            AlphaMode::Blend => 2,
        }
    }

    pub(crate) const WGSL_CONSTANTS: &'static [(&'static str, u32)] =
        &[("ALPHA_MASK", 1), ("ALPHA_BLEND", 2)];
}

/// The bits of a material's "textures present" flags, by WGSL constant, in the order base
/// colour, metallic-roughness, normal, occlusion, emissive.
pub(crate) const TEXTURE_FLAGS: &[(&str, u32)] = &[
    ("TEXTURE_BASE_COLOR", 1),
    ("TEXTURE_METALLIC_ROUGHNESS", 2),
    ("TEXTURE_NORMAL", 4),
    ("TEXTURE_OCCLUSION", 8),
    ("TEXTURE_EMISSIVE", 16),
];

impl Default for Material {
    /// glTF's defaults: white, metallic 1, roughness 1, no textures, opaque, single-sided.
    fn default() -> Self {
        Self {
            base_color: Vec3::ONE,
            alpha: 1.0,
            metallic: 1.0,
            roughness: 1.0,
            emissive: Vec3::ZERO,
            base_color_texture: None,
            metallic_roughness_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            occlusion_texture: None,
            occlusion_strength: 1.0,
            emissive_texture: None,
            alpha_mode: AlphaMode::Opaque,
            double_sided: false,
            uvs: TextureUvs::default(),
        }
    }
}

impl Material {
    /// Makes a double-sided, untextured material from its factors.
    ///
    /// ```
    /// let m = ltc_render::Material::from_factors(glam::Vec3::ONE, 0.0, 0.5);
    /// assert!(m.base_color_texture.is_none() && m.double_sided);
    /// ```
    pub fn from_factors(base_color: Vec3, metallic: f32, roughness: f32) -> Self {
        Self { base_color, metallic, roughness, double_sided: true, ..Default::default() }
    }

    /// Returns the base colour factor as glTF writes it (rgb, alpha).
    pub fn base_color_factor(&self) -> Vec4 {
        self.base_color.extend(self.alpha)
    }
}

/// One drawn copy of a mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instance {
    /// Index into [`Scene::meshes`].
    pub mesh: usize,
    /// Object-to-world transform.
    pub transform: Mat4,
    /// Index into [`Scene::materials`].
    pub material: usize,
}

/// The brightest emission a material is drawn with, in nits: the G-buffer keeps emission in
/// half floats, whose largest finite value this is (the G-buffer pass clamps to it).
pub const MAX_EMISSIVE: f32 = HALF_MAX;

pub(crate) use crate::domain::within;
pub use crate::domain::{HALF_MAX, MAX_COORDINATE};

/// How a [`Camera`] projects.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Projection {
    /// Perspective, with the camera's `fov_y`.
    #[default]
    Perspective,
    /// Orthographic (glTF `xmag`, `ymag`): the view is 2·ymag metres high and as wide as the
    /// frame's aspect ratio makes it (`xmag` is kept, as glTF's `aspectRatio` of a perspective
    /// camera is, for the record).
    Orthographic {
        /// Half the view's width in metres, as the file gives it.
        xmag: f32,
        /// Half the view's height in metres.
        ymag: f32,
    },
}

/// A camera: perspective or orthographic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub position: Vec3,
    /// Point looked at.
    pub target: Vec3,
    /// Vertical field of view in radians (perspective).
    pub fov_y: f32,
    /// Near plane distance.
    pub near: f32,
    /// Far plane distance.
    pub far: f32,
    /// Perspective or orthographic.
    pub projection: Projection,
}

impl Camera {
    /// Returns the view-projection for an aspect ratio (width / height), wgpu depth range [0, 1].
    ///
    /// ```
    /// let c = ltc_render::Scene::sphere_grid().camera;
    /// let vp = c.view_proj(1.0);
    /// let p = vp.project_point3(c.target);
    /// assert!(p.x.abs() < 1e-5 && p.y.abs() < 1e-5);
    /// ```
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let view = Mat4::look_at_rh(self.position, self.target, Vec3::Y);
        match self.projection {
            Projection::Perspective => Mat4::perspective_rh(self.fov_y, aspect, self.near, self.far) * view,
            Projection::Orthographic { ymag, .. } => {
                let (x, y) = (ymag * aspect, ymag);
                Mat4::orthographic_rh(-x, x, -y, y, self.near, self.far) * view
            }
        }
    }

    /// Checks that the camera can be drawn from: finite position and target apart, not looking
    /// straight up or down (its up is +y), a field of view in (0, π), 0 < near < far (near may
    /// be 0 for an orthographic camera), and a finite `ymag` > 0. [`crate::Renderer::render`]
    /// refuses a camera that fails it; the glTF loader corrects a file's camera with a warning.
    ///
    /// ```
    /// let mut c = ltc_render::Scene::sphere_grid().camera;
    /// assert!(c.validate().is_ok());
    /// c.far = c.near * 0.5;
    /// assert!(c.validate().unwrap_err().contains("near plane"));
    /// ```
    pub fn validate(&self) -> Result<(), String> {
        let v = |p: Vec3| format!("[{}, {}, {}]", p.x, p.y, p.z);
        if !(within(self.position, MAX_COORDINATE) && within(self.target, MAX_COORDINATE)) {
            return Err(format!(
                "position {} and target {} must be finite, within ±1e12 m",
                v(self.position),
                v(self.target)
            ));
        }
        let f = (self.target - self.position).normalize_or_zero();
        if f == Vec3::ZERO || f.y.abs() > 0.99999 {
            return Err(format!(
                "the view from {} to {} has no direction, or looks straight along the y axis (its up)",
                v(self.position),
                v(self.target)
            ));
        }
        let orthographic = self.is_orthographic();
        let near_ok = self.near > 0.0 || (orthographic && self.near == 0.0);
        if !(self.near.is_finite() && self.far.is_finite() && near_ok && self.far > self.near) {
            return Err(format!(
                "the near plane {} and far plane {} must be finite with 0 < near < far",
                self.near, self.far
            ));
        }
        match self.projection {
            Projection::Perspective if !(self.fov_y > 0.0 && self.fov_y < std::f32::consts::PI) => {
                Err(format!("the field of view {} rad must lie in (0, π)", self.fov_y))
            }
            Projection::Orthographic { ymag, .. } if !(ymag.is_finite() && ymag > 0.0) => {
                Err(format!("the orthographic ymag {ymag} must be finite and > 0"))
            }
            _ => Ok(()),
        }
    }

    /// Tells whether the camera is orthographic.
    pub fn is_orthographic(&self) -> bool {
        matches!(self.projection, Projection::Orthographic { .. })
    }

    /// Returns (forward, right, up) scaled so that NDC (x, y) maps to `forward + x·right + y·up`,
    /// the direction of the ray through it, for a perspective camera (right and up scaled by
    /// tan(fov/2), ×aspect for right), as `pixel_ray` in `frame.wgsl` builds it; for an
    /// orthographic camera every ray is `forward`, from `position + x·right + y·up` (right and up
    /// scaled to the view's half width and height).
    pub fn ray_basis(&self, aspect: f32) -> [Vec3; 3] {
        let f = (self.target - self.position).normalize();
        let r = f.cross(Vec3::Y).normalize();
        let u = r.cross(f);
        let t = match self.projection {
            Projection::Perspective => (0.5 * self.fov_y).tan(),
            Projection::Orthographic { ymag, .. } => ymag,
        };
        [f, r * (t * aspect), u * t]
    }

    /// Returns the ray through NDC (x, y): origin and unit direction, as `frame.wgsl` builds it.
    ///
    /// ```
    /// let c = ltc_render::Scene::sphere_grid().camera;
    /// let (o, d) = c.ndc_ray(0.0, 0.0, 1.5);
    /// assert_eq!(o, c.position);
    /// assert!((d - (c.target - c.position).normalize()).length() < 1e-6);
    /// ```
    pub fn ndc_ray(&self, x: f32, y: f32, aspect: f32) -> (Vec3, Vec3) {
        let [f, r, u] = self.ray_basis(aspect);
        if self.is_orthographic() {
            (self.position + x * r + y * u, f)
        } else {
            (self.position, (f + x * r + y * u).normalize())
        }
    }
}

/// Meshes, materials, textures, instances, a camera, the scene's own lights, and the box and
/// intensity that random lights are made with.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Meshes.
    pub meshes: Vec<Mesh>,
    /// Materials.
    pub materials: Vec<Material>,
    /// Textures, decoded, with their samplers.
    pub textures: Vec<Texture>,
    /// Drawn instances.
    pub instances: Vec<Instance>,
    /// The default camera.
    pub camera: Camera,
    /// Lights that come with the scene (glTF `KHR_lights_punctual`), in world space.
    pub lights: Vec<crate::Light>,
    /// Box (min, max) random lights are placed in.
    pub light_bounds: (Vec3, Vec3),
    /// Total intensity in candela shared by the point and spot lights of [`Scene::random_lights`], scaled with the scene so
    /// that a scene ten times larger gets a hundred times the intensity and looks alike.
    pub light_intensity: f32,
}

/// Roughness values of the sphere grid's columns.
pub const GRID_ROUGHNESS: [f32; 7] = [0.0, 1.0 / 6.0, 2.0 / 6.0, 0.5, 4.0 / 6.0, 5.0 / 6.0, 1.0];
/// Bounding radius of the sphere grid in metres (half its diagonal): the size that
/// [`SPHERE_GRID_LIGHT_INTENSITY`] and the benchmarks' light ranges were chosen for.
pub const SPHERE_GRID_RADIUS: f32 = 7.22;
/// The box (min, max) the sphere grid's random lights are placed in, metres.
pub const SPHERE_GRID_LIGHT_BOUNDS: (Vec3, Vec3) = (Vec3::new(-4.5, 0.1, -2.8), Vec3::new(4.5, 2.0, 2.8));
/// Total random-light intensity of the sphere grid, in candela.
pub const SPHERE_GRID_LIGHT_INTENSITY: f32 = 50.0;
/// Metallic values of the sphere grid's rows.
pub const GRID_METALLIC: [f32; 4] = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];

impl Scene {
    /// Makes the built-in scene: a 12 m × 8 m grey ground plane (double-sided) and 7 × 4 spheres
    /// of radius 0.4 m (single-sided: closed solids, whose back faces the G-buffer culls),
    /// roughness 0 → 1 along x and metallic 0 → 1 along z, framed by the default camera.
    pub fn sphere_grid() -> Self {
        let mut materials = vec![Material::from_factors(Vec3::splat(0.5), 0.0, 0.6)];
        let mut instances =
            vec![Instance { mesh: 0, transform: Mat4::from_scale(Vec3::new(6.0, 1.0, 4.0)), material: 0 }];
        for (j, &metallic) in GRID_METALLIC.iter().enumerate() {
            for (i, &roughness) in GRID_ROUGHNESS.iter().enumerate() {
                let pos = Vec3::new(i as f32 - 3.0, 0.4, j as f32 * 1.0 - 1.5);
                let base = if j % 2 == 0 { Vec3::new(0.95, 0.64, 0.54) } else { Vec3::new(0.91, 0.92, 0.92) };
                instances.push(Instance {
                    mesh: 1,
                    transform: Mat4::from_translation(pos) * Mat4::from_scale(Vec3::splat(0.4)),
                    material: materials.len(),
                });
                // A sphere is a closed solid seen from outside: single-sided, so that the G-buffer
                // culls its back faces (half its triangles) and draws the same pixels.
                materials.push(Material {
                    double_sided: false,
                    ..Material::from_factors(base, metallic, roughness)
                });
            }
        }
        Scene {
            meshes: vec![Mesh::plane(), Mesh::uv_sphere(48, 24)],
            materials,
            textures: vec![],
            instances,
            camera: Camera {
                position: Vec3::new(0.0, 5.2, 7.6),
                target: Vec3::new(0.0, 0.2, 0.0),
                fov_y: 45f32.to_radians(),
                // Tight planes around the scene: the clusters' depth slices span near to far.
                near: 0.5,
                far: 30.0,
                projection: Projection::Perspective,
            },
            lights: vec![],
            light_bounds: SPHERE_GRID_LIGHT_BOUNDS,
            light_intensity: SPHERE_GRID_LIGHT_INTENSITY,
        }
    }

    /// The bounds of each mesh in its own space (`None` for a mesh without vertices), by index.
    pub(crate) fn mesh_bounds(&self) -> Vec<Option<Bounds>> {
        self.meshes.iter().map(|m| Bounds::of_points(m.vertices.iter().map(|v| v.position.into()))).collect()
    }

    /// Returns the world-space bounds of every instance (transformed mesh bounds); `None` for an
    /// empty scene.
    ///
    /// ```
    /// let b = ltc_render::Scene::sphere_grid().bounds().unwrap();
    /// assert!((b.max.x - 6.0).abs() < 1e-5);
    /// ```
    pub fn bounds(&self) -> Option<Bounds> {
        let mesh_bounds = self.mesh_bounds();
        self.instances
            .iter()
            .filter_map(|i| mesh_bounds.get(i.mesh).copied().flatten().map(|b| b.transformed(i.transform)))
            .reduce(Bounds::union)
    }

    /// Places the camera, the random-light box and the random-light intensity from the scene's
    /// bounds: the camera looks at the centre from the front and above, far enough to see the
    /// bounding sphere; lights fill the box grown by 10 %, with an intensity that grows with the
    /// square of the size. Scenes from millimetres to hundreds of metres come out alike. Returns
    /// the bounds used (`None`, and nothing changed, for an empty scene).
    ///
    /// ```
    /// let mut s = ltc_render::Scene::sphere_grid();
    /// let b = s.frame_from_bounds().unwrap();
    /// assert!(s.camera.near < s.camera.far && (b.radius() - ltc_render::scene::SPHERE_GRID_RADIUS).abs() < 0.01);
    /// ```
    pub fn frame_from_bounds(&mut self) -> Option<Bounds> {
        let b = self.bounds()?;
        self.camera = b.framing_camera(45f32.to_radians());
        let grow = b.size() * 0.1 + Vec3::splat(b.radius() * 0.02);
        let max = Vec3::splat(MAX_COORDINATE);
        self.light_bounds = ((b.min - grow).max(-max), (b.max + grow).min(max));
        self.light_intensity = SPHERE_GRID_LIGHT_INTENSITY * (b.radius() / SPHERE_GRID_RADIUS).powi(2);
        Some(b)
    }
}
