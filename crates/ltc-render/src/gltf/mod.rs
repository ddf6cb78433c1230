//! glTF 2.0 scenes (`.gltf` with external or embedded buffers and images, and `.glb`) as
//! [`Scene`]s: meshes, metallic-roughness materials with their textures (TEXCOORD_0 or
//! TEXCOORD_1, through `KHR_texture_transform`), every `KHR_lights_punctual` light (point, spot,
//! directional), the rectangle and disk lights of the draft `EXT_lights_area` and the first camera
//! (perspective or orthographic).
//!
//! A bad file gives one [`GltfError`] that names the file and the problem; what can still be
//! drawn loads with [`LoadedScene::warnings`], one sentence per thing not applied (points and
//! lines, skins and morph targets, every used extension the loader does not apply, an image that
//! does not decode). The loader reads only the CPU side, so it runs without a GPU (and
//! under a fuzzer); [`crate::GpuScene::new`] uploads the result.
//!
//! ```no_run
//! let loaded = ltc_render::gltf::load("MetalRoughSpheresNoTextures.glb")?;
//! for w in &loaded.warnings {
//!     eprintln!("warning: {w}");
//! }
//! let scene = loaded.scene; // camera framed from the bounds, lights scaled to them
//! # Ok::<(), ltc_render::gltf::GltfError>(())
//! ```

mod area_lights;
mod material;
mod mesh;

use crate::scene::{Camera, Instance, Material, Scene};
use crate::Light;
use glam::{Mat4, Vec3};
use std::collections::HashMap;
use std::path::Path;

/// A glTF file that could not be loaded: which file, and what is wrong with it.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{file}: {problem}")]
pub struct GltfError {
    /// The file (or the name given to [`load_slice`]).
    pub file: String,
    /// What is wrong, in one sentence.
    pub problem: String,
    /// The error underneath (reading the file, parsing its JSON or binary chunk), if any.
    #[source]
    pub source: Option<std::sync::Arc<dyn std::error::Error + Send + Sync>>,
}

impl PartialEq for GltfError {
    /// The same file and problem (the sources are not compared).
    fn eq(&self, other: &Self) -> bool {
        self.file == other.file && self.problem == other.problem
    }
}

impl GltfError {
    fn new(file: &str, problem: String) -> Self {
        Self { file: file.to_string(), problem, source: None }
    }

    fn caused_by(mut self, e: impl std::error::Error + Send + Sync + 'static) -> Self {
        self.source = Some(std::sync::Arc::new(e));
        self
    }
}

/// A loaded scene and what of the file it could not draw.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedScene {
    /// The scene, with its camera and random-light box placed from its bounds.
    pub scene: Scene,
    /// Things in the file that are not drawn, or drawn differently, one sentence each.
    pub warnings: Vec<String>,
}

/// Extensions that may be required: the loader implements them.
pub const SUPPORTED_REQUIRED_EXTENSIONS: [&str; 4] = [
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_texture_transform",
    area_lights::EXTENSION,
];

/// Extensions the loader applies; any other in `extensionsUsed` is named in a warning.
pub const APPLIED_EXTENSIONS: [&str; 4] = SUPPORTED_REQUIRED_EXTENSIONS;

/// What a used extension that is not applied changes, for its warning.
fn unapplied_effect(name: &str) -> &'static str {
    match name {
        "KHR_materials_pbrSpecularGlossiness" => {
            "specular-glossiness materials are drawn with their metallic-roughness factors (glTF's defaults where they have none)"
        }
        "KHR_materials_clearcoat" => "materials are drawn without their clearcoat layer",
        "KHR_materials_transmission" | "KHR_materials_volume" => "transmissive materials are drawn opaque",
        "KHR_materials_sheen" => "materials are drawn without sheen",
        "KHR_materials_specular" | "KHR_materials_ior" => "materials keep the default specular (F0 = 0.04)",
        "KHR_materials_unlit" => "unlit materials are lit",
        "KHR_texture_basisu" | "EXT_texture_webp" | "MSFT_texture_dds" => "textures in that format are not loaded",
        "KHR_materials_variants" => "the default variant is drawn",
        _ => "it is ignored",
    }
}

/// One warning per file for each feature the file uses and the loader does not apply:
/// skins and morph targets (drawn in their bind pose / base shape), and every used extension
/// outside [`APPLIED_EXTENSIONS`].
fn unapplied_features(doc: &gltf::Document, problems: &mut Problems) {
    let skins = doc.skins().count();
    if skins > 0 {
        problems.warn(format!("the file has {skins} skin(s); skinned meshes are drawn in their bind pose"));
    }
    let morphed = doc.meshes().filter(|m| m.primitives().any(|p| p.morph_targets().next().is_some())).count();
    if morphed > 0 {
        problems.warn(format!("{morphed} mesh(es) have morph targets; they are drawn in their base shape"));
    }
    for ext in doc.extensions_used().filter(|e| !APPLIED_EXTENSIONS.contains(e)) {
        problems.warn(format!(
            "the file uses {ext}, which this loader does not apply: {}",
            unapplied_effect(ext)
        ));
    }
}

/// The most instances a node hierarchy may expand to (a guard against hostile files).
const MAX_INSTANCES: usize = 1 << 20;

pub(crate) struct Problems {
    warnings: Vec<String>,
}

impl Problems {
    fn warn(&mut self, w: String) {
        if !self.warnings.contains(&w) {
            self.warnings.push(w);
        }
    }
}

/// Loads a `.gltf` or `.glb` file; external buffers and images are read beside it.
///
/// ```
/// let e = ltc_render::gltf::load("no/such/file.glb").unwrap_err();
/// assert!(e.to_string().starts_with("no/such/file.glb: cannot read the file"));
/// ```
pub fn load(path: impl AsRef<Path>) -> Result<LoadedScene, GltfError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let bytes = std::fs::read(path)
        .map_err(|e| GltfError::new(&file, format!("cannot read the file ({e})")).caused_by(e))?;
    let base = path.parent().map(|p| if p.as_os_str().is_empty() { Path::new(".") } else { p });
    load_bytes(&bytes, base, &file)
}

/// Loads a glTF from memory. `base` is the folder external files are read from; with `None`,
/// only embedded (GLB or `data:`) buffers and images load. `name` is used in messages.
///
/// ```
/// let e = ltc_render::gltf::load_slice(b"not a scene", None, "x.glb").unwrap_err();
/// assert!(e.to_string().starts_with("x.glb: not a glTF 2.0 file"));
/// ```
pub fn load_slice(bytes: &[u8], base: Option<&Path>, name: &str) -> Result<LoadedScene, GltfError> {
    load_bytes(bytes, base, name)
}

fn describe_extension(name: &str) -> &'static str {
    match name {
        "KHR_draco_mesh_compression" => " (Draco mesh compression)",
        "EXT_meshopt_compression" | "KHR_meshopt_compression" => " (meshoptimizer compression)",
        "KHR_texture_basisu" => " (KTX2/Basis Universal textures)",
        "EXT_texture_webp" => " (WebP textures)",
        _ => "",
    }
}

fn load_bytes(bytes: &[u8], base: Option<&Path>, file: &str) -> Result<LoadedScene, GltfError> {
    let err = |problem: String| GltfError::new(file, problem);
    let looks_binary = bytes.starts_with(b"glTF");
    let looks_json = bytes.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{');
    if !looks_binary && !looks_json {
        return Err(err("not a glTF 2.0 file: neither a .glb (magic 'glTF') nor .gltf JSON".into()));
    }
    let gltf::Gltf { document, blob } = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| {
        err(if looks_binary {
            format!("not a valid .glb (truncated or corrupt: {e})")
        } else {
            format!("not a glTF 2.0 file: the JSON does not parse ({e})")
        })
        .caused_by(e)
    })?;
    if let Some(ext) = document.extensions_required().find(|e| !SUPPORTED_REQUIRED_EXTENSIONS.contains(e)) {
        return Err(err(format!(
            "requires the extension {ext}{}, which this loader does not support",
            describe_extension(ext)
        )));
    }
    let json = document.into_json();
    precheck(&json).map_err(err)?;
    let document =
        gltf::Document::from_json(json).map_err(|e| err(format!("invalid glTF ({e})")).caused_by(e))?;
    let mut blob = blob;
    let mut buffers = vec![];
    for b in document.buffers() {
        let what = match b.source() {
            gltf::buffer::Source::Bin => format!("buffer {} (the GLB binary chunk)", b.index()),
            gltf::buffer::Source::Uri(u) if u.starts_with("data:") => {
                format!("buffer {} (data URI)", b.index())
            }
            gltf::buffer::Source::Uri(u) => format!("buffer {} ('{u}')", b.index()),
        };
        if let gltf::buffer::Source::Uri(u) = b.source() {
            check_external(base, u).map_err(|e| err(format!("buffer {}: {e}", b.index())))?;
        }
        let data = gltf::buffer::Data::from_source_and_blob(b.source(), base, &mut blob)
            .map_err(|e| err(format!("{what} cannot be loaded ({e})")).caused_by(e))?;
        if data.len() < b.length() {
            return Err(err(format!("{what} holds {} bytes; the file says {}", data.len(), b.length())));
        }
        buffers.push(data);
    }
    mesh::check_views(&document, &buffers).map_err(err)?;
    build_scene(&document, base, &buffers).map_err(err)
}

/// A glTF camera's projection: perspective (yfov) or orthographic (xmag, ymag).
struct Perspective {
    yfov: f32,
    znear: f32,
    zfar: Option<f32>,
    ortho: Option<(f32, f32)>,
}

/// What gltf 1.4.1 assumes rather than checks (it panics otherwise; the mutation test found
/// each): the POSITION accessor exists (the validator indexes it), and an image has a URI or a
/// buffer view with a MIME type (`Image::source` unwraps them), and a relative URI
/// percent-decodes to UTF-8 (the importer unwraps that).
fn precheck(json: &gltf::json::Root) -> Result<(), String> {
    let buffers = json.buffers.iter().enumerate().map(|(i, b)| ("buffer", i, &b.uri));
    let uris = buffers.chain(json.images.iter().enumerate().map(|(i, im)| ("image", i, &im.uri)));
    for (what, i, uri) in uris {
        if let Some(uri) = uri.as_deref().filter(|u| !u.contains(':')) {
            if percent_decode(uri).is_none() {
                return Err(format!("{what} {i}: the uri {uri:?} does not decode to UTF-8"));
            }
        }
    }
    for (mi, m) in json.meshes.iter().enumerate() {
        for (pi, prim) in m.primitives.iter().enumerate() {
            let position =
                prim.attributes.get(&gltf::json::validation::Checked::Valid(gltf::Semantic::Positions));
            if let Some(a) = position.filter(|a| a.value() >= json.accessors.len()) {
                return Err(format!(
                    "mesh {mi} primitive {pi}: POSITION refers to accessor {}, which does not exist",
                    a.value()
                ));
            }
        }
    }
    for (i, image) in json.images.iter().enumerate() {
        match (&image.uri, &image.buffer_view, &image.mime_type) {
            (_, Some(_), None) => return Err(format!("image {i} is in a buffer view but has no mimeType")),
            (None, None, _) => return Err(format!("image {i} has neither a uri nor a bufferView")),
            _ => {}
        }
    }
    Ok(())
}

/// A URI with its %XX escapes decoded; `None` if that is not valid UTF-8.
fn percent_decode(uri: &str) -> Option<String> {
    let b = uri.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = |c: u8| (c as char).to_digit(16);
        match (b[i], b.get(i + 1).copied().and_then(hex), b.get(i + 2).copied().and_then(hex)) {
            (b'%', Some(h), Some(l)) => {
                out.push((h * 16 + l) as u8);
                i += 3;
            }
            (c, _, _) => {
                out.push(c);
                i += 1;
            }
        }
    }
    String::from_utf8(out).ok()
}

/// The file an external URI names, as gltf's importer resolves it (relative to `base`, or a
/// `file:` URI); `None` for `data:` and other schemes.
fn external_path(base: Option<&Path>, uri: &str) -> Option<std::path::PathBuf> {
    if let Some(rest) = uri.strip_prefix("file://").or_else(|| uri.strip_prefix("file:")) {
        return Some(rest.into());
    }
    if uri.contains(':') {
        return None;
    }
    Some(base?.join(percent_decode(uri)?))
}

/// Refuses an external URI that names something other than a regular file (a folder, a device
/// such as `/dev/zero`, a FIFO), which would otherwise fail late or never finish reading.
pub(crate) fn check_external(base: Option<&Path>, uri: &str) -> Result<(), String> {
    match external_path(base, uri) {
        Some(p) if p.exists() && !p.is_file() => Err(format!("'{uri}' is not a regular file")),
        _ => Ok(()),
    }
}

struct Builder<'a> {
    buffers: &'a [gltf::buffer::Data],
    textures: material::TextureCache<'a>,
    problems: Problems,
    scene: Scene,
    materials: HashMap<Option<usize>, usize>,
    // (mesh, primitive) -> scene mesh index, None when not drawn
    meshes: HashMap<(usize, usize), Option<usize>>,
    camera: Option<(Mat4, Perspective)>,
    visits: usize,
    /// The root `EXT_lights_area` lights, which nodes place.
    area_lights: Vec<area_lights::AreaLightDef>,
}

fn build_scene(
    doc: &gltf::Document,
    base: Option<&Path>,
    buffers: &[gltf::buffer::Data],
) -> Result<LoadedScene, String> {
    let mut b = Builder {
        buffers,
        textures: material::TextureCache::new(base, buffers),
        problems: Problems { warnings: vec![] },
        scene: Scene {
            meshes: vec![],
            materials: vec![],
            textures: vec![],
            instances: vec![],
            camera: Scene::sphere_grid().camera,
            lights: vec![],
            light_bounds: (Vec3::ZERO, Vec3::ONE),
            light_intensity: crate::scene::SPHERE_GRID_LIGHT_INTENSITY,
        },
        materials: HashMap::new(),
        meshes: HashMap::new(),
        camera: None,
        visits: 0,
        area_lights: area_lights::definitions(doc),
    };
    unapplied_features(doc, &mut b.problems);
    let scene = doc.default_scene().or_else(|| doc.scenes().next()).ok_or("the file has no scene")?;
    b.walk(scene.nodes(), doc.nodes().len())?;
    let Builder { textures, mut problems, mut scene, camera, .. } = b;
    scene.textures = textures.textures;
    drop_far_instances(&mut scene, &mut problems);
    if scene.instances.is_empty() {
        problems.warn("the scene has no triangles to draw".into());
    }
    let bounds = scene.frame_from_bounds();
    if bounds.is_some_and(|b| 0.5 * b.size().length() < crate::scene::Bounds::MIN_RADIUS) {
        problems
            .warn("the scene is smaller than a micrometre; it is framed as a sphere of 1 µm radius".into());
    }
    if let Some((m, p)) = camera {
        let camera = gltf_camera(bounds, m, &p);
        match camera.validate() {
            Ok(()) => scene.camera = camera,
            Err(e) => problems
                .warn(format!("the file's camera is not used ({e}); the view is framed from the bounds")),
        }
    }
    Ok(LoadedScene { scene, warnings: problems.warnings })
}

/// How far from the origin a file's surfaces may reach, in metres: a hundredth of the
/// renderer's domain ([`crate::scene::MAX_COORDINATE`]), so that the camera framed from the
/// bounds and the random-light box around them stay inside it.
pub const MAX_SCENE_EXTENT: f32 = crate::scene::MAX_COORDINATE / 100.0;

/// Drops, with one warning, the mesh instances whose world bounds reach beyond
/// [`MAX_SCENE_EXTENT`]: the rest of the scene is framed and drawn without them.
fn drop_far_instances(scene: &mut Scene, problems: &mut Problems) {
    let max = MAX_SCENE_EXTENT;
    let mesh_bounds = scene.mesh_bounds();
    let before = scene.instances.len();
    scene.instances.retain(|i| {
        mesh_bounds.get(i.mesh).copied().flatten().is_none_or(|b| {
            let w = b.transformed(i.transform);
            crate::scene::within(w.min, max) && crate::scene::within(w.max, max)
        })
    });
    let dropped = before - scene.instances.len();
    if dropped > 0 {
        problems.warn(format!(
            "{dropped} mesh instance(s) reach beyond ±{max:e} m (what the renderer shades); they are not drawn"
        ));
    }
}

/// A glTF camera's projection, with every value the specification bounds checked: each one
/// outside its domain gets one warning that names the camera and the value, and this
/// correction (which is also what the framing does for a value that is absent):
/// - `yfov` ≤ 0, ≥ 3.1 or not finite: 45°;
/// - `znear` ≤ 0 (perspective), < 0 (orthographic) or not finite: 1 % of the scene's radius;
/// - `zfar` ≤ `znear` or not finite: both planes from the scene's bounds (a near plane beyond
///   the far one would otherwise clip every surface: a black frame);
/// - `aspectRatio` ≤ 0 or not finite: ignored (every camera takes the frame's aspect);
/// - `xmag` or `ymag` zero or not finite: the view is framed from the bounds instead.
fn camera_of(camera: &gltf::Camera<'_>, problems: &mut Problems) -> Option<Perspective> {
    let name = camera.name().map_or(format!("camera {}", camera.index()), |n| format!("camera '{n}'"));
    match camera.projection() {
        gltf::camera::Projection::Perspective(p) => {
            let mut yfov = p.yfov();
            if !(yfov.is_finite() && yfov > 0.0 && yfov < 3.1) {
                problems
                    .warn(format!("{name} has yfov {yfov} (0 < yfov < 3.1 rad expected); drawn with 45°"));
                yfov = 45f32.to_radians();
            }
            if let Some(aspect) = p.aspect_ratio().filter(|a| !(a.is_finite() && *a > 0.0)) {
                problems.warn(format!(
                    "{name} has aspectRatio {aspect} (> 0 expected); the frame's aspect is used"
                ));
            }
            let (znear, zfar) = checked_planes(&name, p.znear(), p.zfar(), false, problems);
            Some(Perspective { yfov, znear, zfar, ortho: None })
        }
        gltf::camera::Projection::Orthographic(o) => {
            let (x, y) = (o.xmag().abs(), o.ymag().abs());
            if !(x.is_finite() && y.is_finite() && x > 0.0 && y > 0.0) {
                problems.warn(format!(
                    "{name} is orthographic with xmag {} and ymag {}; the view is framed from the bounds",
                    o.xmag(),
                    o.ymag()
                ));
                return None;
            }
            let (znear, zfar) = checked_planes(&name, o.znear(), Some(o.zfar()), true, problems);
            Some(Perspective { yfov: 0.0, znear, zfar, ortho: Some((x, y)) })
        }
    }
}

/// A camera's clip planes with the specification's domain checked (see [`camera_of`]); a
/// plane replaced by the framing comes back as NaN (near) or `None` (far).
fn checked_planes(
    name: &str,
    znear: f32,
    zfar: Option<f32>,
    orthographic: bool,
    problems: &mut Problems,
) -> (f32, Option<f32>) {
    let near_ok = znear.is_finite() && (znear > 0.0 || (orthographic && znear == 0.0));
    let mut near = znear;
    if !near_ok {
        let bound = if orthographic { "≥ 0" } else { "> 0" };
        problems.warn(format!(
            "{name} has znear {znear} ({bound} expected); the near plane is placed from the scene's bounds"
        ));
        near = f32::NAN;
    }
    match zfar {
        Some(far) if !(far.is_finite() && (!near_ok || far > znear)) => {
            problems.warn(format!(
                "{name} has zfar {far} with znear {znear} (znear < zfar expected); both planes are placed \
                 from the scene's bounds"
            ));
            (f32::NAN, None)
        }
        _ => (near, zfar),
    }
}

/// A glTF camera (looking down its −z, +y up) as a [`Camera`], with its far plane (infinite in
/// the file when absent) from the scene's bounds.
fn gltf_camera(bounds: Option<crate::scene::Bounds>, m: Mat4, p: &Perspective) -> Camera {
    let position = m.transform_point3(Vec3::ZERO);
    let mut forward = m.transform_vector3(-Vec3::Z).normalize_or(-Vec3::Z);
    if forward.y.abs() > 0.9999 {
        forward = (forward + Vec3::new(0.0, 0.0, -1e-3)).normalize(); // our camera keeps +y up
    }
    let (center, radius) = bounds.map_or((Vec3::ZERO, 1.0), |b| (b.center(), b.radius()));
    let along = (center - position).dot(forward);
    // An orthographic camera may have its near plane at 0 (the clusters keep a small one).
    let near = match p.ortho {
        Some(_) if p.znear.is_finite() && p.znear >= 0.0 => p.znear,
        _ if p.znear.is_finite() && p.znear > 0.0 => p.znear,
        _ => radius * 0.01,
    };
    let far = p
        .zfar
        .filter(|f| f.is_finite() && *f > near)
        .unwrap_or_else(|| (center - position).length() + 2.0 * radius);
    Camera {
        position,
        target: position + forward * along.max(radius * 0.1),
        fov_y: if p.yfov.is_finite() && p.yfov > 0.0 && p.yfov < 3.1 { p.yfov } else { 45f32.to_radians() },
        near,
        far: far.max(near * 1.001).max(near + radius * 1e-3),
        projection: match p.ortho {
            Some((xmag, ymag)) => crate::scene::Projection::Orthographic { xmag, ymag },
            None => crate::scene::Projection::Perspective,
        },
    }
}

/// One node on the traversal's path from a scene root: its world transform and the children
/// still to visit. The path is a heap stack, so its depth is not the call stack's (glTF puts no
/// limit on depth); its memory grows with the depth, never with the width.
struct PathNode<'a> {
    index: usize,
    world: Mat4,
    children: gltf::scene::iter::Children<'a>,
}

impl<'a> Builder<'a> {
    /// Visits the scene's node hierarchy depth first, each node before its children and these
    /// in order, without recursion: a 100,000-deep chain needs no more call stack than one node.
    /// A cycle is an error; a node whose world transform is not finite is skipped with its
    /// subtree, with a warning.
    fn walk(&mut self, roots: gltf::scene::iter::Nodes<'a>, node_count: usize) -> Result<(), String> {
        let mut on_path = vec![false; node_count];
        for root in roots {
            let mut path: Vec<PathNode<'a>> = vec![];
            let mut next = Some((root, Mat4::IDENTITY));
            loop {
                if let Some((node, parent)) = next.take() {
                    if let Some(entered) = self.enter(&node, parent, &on_path)? {
                        on_path[entered.index] = true;
                        path.push(entered);
                    }
                }
                let Some(top) = path.last_mut() else { break };
                match top.children.next() {
                    Some(child) => next = Some((child, top.world)),
                    None => {
                        on_path[top.index] = false;
                        path.pop();
                    }
                }
            }
        }
        Ok(())
    }

    /// Draws what a node holds (mesh, camera, light) under its parent's transform; returns it
    /// as a path entry whose children are to be visited, or `None` where its subtree is skipped.
    fn enter(
        &mut self,
        node: &gltf::Node<'a>,
        parent: Mat4,
        on_path: &[bool],
    ) -> Result<Option<PathNode<'a>>, String> {
        let i = node.index();
        self.visits += 1;
        if self.visits > MAX_INSTANCES {
            return Err(format!("the node hierarchy expands to more than {MAX_INSTANCES} nodes"));
        }
        if on_path[i] {
            return Err(format!("node {i} is its own ancestor (the node hierarchy has a cycle)"));
        }
        let local = Mat4::from_cols_array_2d(&node.transform().matrix());
        let world = parent * local;
        if !world.is_finite() {
            self.problems.warn(format!(
                "node {i}{}: its world transform is not finite (a value overflows f32); the node and \
                 its descendants are not drawn",
                node.name().map_or(String::new(), |n| format!(" ('{n}')"))
            ));
            return Ok(None);
        }
        if let Some(mesh) = node.mesh() {
            self.mesh(&mesh, world)?;
        }
        if let Some(camera) = node.camera() {
            if self.camera.is_none() {
                self.camera = camera_of(&camera, &mut self.problems).map(|p| (world, p));
            }
        }
        if let Some(light) = node.light() {
            self.light(&light, world);
        }
        if let Some(index) = area_lights::node_light(node) {
            match area_lights::place(&self.area_lights, &index, world) {
                Ok(light) => self.scene.lights.push(light),
                Err(warning) => self.problems.warn(warning),
            }
        }
        Ok(Some(PathNode { index: i, world, children: node.children() }))
    }

    /// A KHR_lights_punctual light under its node's world transform. Values the specification
    /// bounds are corrected with one warning each: a range ≤ 0 is dropped (the light is
    /// unbounded, as without one); cone angles outside 0 ≤ inner ≤ outer ≤ π/2 are clamped into
    /// it (a non-finite outer angle becomes π/4, a non-finite inner 0). A light that would still
    /// not shade to finite values ([`Light::validate`]: a negative or non-finite intensity, a
    /// colour × intensity that overflows f32, a node with no direction for a spot or
    /// directional light) is not drawn, with a warning naming it and the value.
    fn light(&mut self, light: &gltf::khr_lights_punctual::Light<'_>, world: Mat4) {
        let name = light.name().map_or(format!("light {}", light.index()), |n| format!("light '{n}'"));
        let color = Vec3::from(light.color());
        let mut range = light.range().unwrap_or(0.0);
        if light.range().is_some() && !(range.is_finite() && range > 0.0) {
            self.problems.warn(format!("{name} has range {range} (> 0 expected); it is drawn unbounded"));
            range = 0.0;
        }
        // KHR_lights_punctual: a light sits at its node's origin and points along its -Z.
        let position = world.transform_point3(Vec3::ZERO);
        let direction = world.transform_vector3(Vec3::NEG_Z);
        let light = match light.kind() {
            gltf::khr_lights_punctual::Kind::Point => Light::point(position, color, light.intensity()),
            gltf::khr_lights_punctual::Kind::Spot { inner_cone_angle, outer_cone_angle } => {
                let (inner, outer) = (inner_cone_angle, outer_cone_angle);
                if !crate::lights::cone_in_domain(inner, outer) {
                    self.problems.warn(format!(
                        "{name} has cone angles inner {inner} and outer {outer} \
                         (0 <= inner <= outer <= π/2 expected); drawn with them clamped"
                    ));
                }
                let outer = if outer.is_finite() { outer } else { std::f32::consts::FRAC_PI_4 };
                let inner = if inner.is_finite() { inner } else { 0.0 };
                // Light::spot clamps the angles into 0 <= inner <= outer <= π/2.
                Light::spot(position, direction, color, light.intensity(), inner, outer)
            }
            gltf::khr_lights_punctual::Kind::Directional => {
                Light::directional(direction, color, light.intensity())
            }
        };
        // Light::spot and ::directional normalise a zero direction to a default; the node has none.
        let aimed = light.kind != crate::LightKind::Point;
        if aimed && !(direction.is_finite() && direction.length_squared() > 1e-20) {
            self.problems.warn(format!("{name}'s node transform has no direction; the light is not drawn"));
            return;
        }
        let light = light.with_range(range);
        match light.validate() {
            Ok(()) => self.scene.lights.push(light),
            Err(e) => self.problems.warn(format!("{name}: {e}; the light is not drawn")),
        }
    }

    fn material(&mut self, m: &gltf::Material<'_>) -> usize {
        if let Some(&i) = self.materials.get(&m.index()) {
            return i;
        }
        let material = material::material(m, &mut self.textures, &mut self.problems);
        self.scene.materials.push(material);
        let i = self.scene.materials.len() - 1;
        self.materials.insert(m.index(), i);
        i
    }

    fn mesh(&mut self, mesh: &gltf::Mesh<'_>, world: Mat4) -> Result<(), String> {
        let name = mesh.name().map_or(mesh.index().to_string(), |n| format!("{} ('{n}')", mesh.index()));
        for prim in mesh.primitives() {
            let material = self.material(&prim.material());
            let key = (mesh.index(), prim.index());
            let index = match self.meshes.get(&key) {
                Some(&done) => done,
                None => {
                    let m: Option<&Material> = self.scene.materials.get(material);
                    let needs = mesh::PrimitiveNeeds {
                        tangents: m.is_some_and(|m| m.normal_texture.is_some()),
                        uv1: m.is_some_and(|m| m.uvs.all().iter().any(|t| t.tex_coord == 1)),
                    };
                    let read = mesh::read_primitive(&prim, &name, self.buffers, needs, &mut self.problems)?;
                    let index = read.map(|m| {
                        self.scene.meshes.push(m);
                        self.scene.meshes.len() - 1
                    });
                    self.meshes.insert(key, index);
                    index
                }
            };
            if let Some(mesh) = index {
                if self.scene.instances.len() >= MAX_INSTANCES {
                    return Err(format!(
                        "the node hierarchy expands to more than {MAX_INSTANCES} mesh instances"
                    ));
                }
                self.scene.instances.push(Instance { mesh, transform: world, material });
            }
        }
        Ok(())
    }
}
