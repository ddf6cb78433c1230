//! glTF primitives to [`Mesh`]es: accessor checks, triangle lists, generated normals and
//! MikkTSpace tangents.

use super::Problems;
use crate::scene::{Mesh, Vertex};
use glam::Vec3;
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Mode;

/// Checks every buffer view against its buffer, so that no later read can go out of bounds.
pub(super) fn check_views(doc: &gltf::Document, buffers: &[gltf::buffer::Data]) -> Result<(), String> {
    for v in doc.views() {
        let len = buffers.get(v.buffer().index()).map_or(0, |b| b.len());
        let end = v.offset().checked_add(v.length());
        if end.is_none_or(|end| end > len) {
            return Err(format!(
                "buffer view {} (bytes {}..{}) lies beyond buffer {} ({len} bytes)",
                v.index(),
                v.offset(),
                v.offset().saturating_add(v.length()),
                v.buffer().index()
            ));
        }
        if let Some(stride) = v.stride() {
            if !(4..=252).contains(&stride) || stride % 4 != 0 {
                return Err(format!("buffer view {} has an invalid byteStride {stride}", v.index()));
            }
        }
    }
    Ok(())
}

/// Checks that an accessor has the expected types and lies inside its buffer view.
fn check_accessor(
    a: &gltf::Accessor<'_>,
    what: &str,
    types: &[DataType],
    dims: Dimensions,
) -> Result<(), String> {
    let name = format!("accessor {} ({what})", a.index());
    if a.sparse().is_some() {
        return Err(format!("{name} is sparse, which this loader does not support yet"));
    }
    if !types.contains(&a.data_type()) || a.dimensions() != dims {
        return Err(format!(
            "{name} is {:?} {:?}; expected {dims:?} of {types:?}",
            a.dimensions(),
            a.data_type()
        ));
    }
    if a.count() == 0 {
        return Err(format!("{name} has no elements"));
    }
    let Some(view) = a.view() else {
        return Err(format!("{name} has no buffer view"));
    };
    let size = a.size();
    let stride = view.stride().unwrap_or(size);
    if stride < size {
        return Err(format!("{name}: byteStride {stride} is smaller than an element ({size} bytes)"));
    }
    let end = (a.count() - 1)
        .checked_mul(stride)
        .and_then(|x| x.checked_add(size))
        .and_then(|x| x.checked_add(a.offset()));
    if end.is_none_or(|end| end > view.length()) {
        return Err(format!(
            "{name} is out of range: {} elements from byte {} need more than buffer view {}'s {} bytes",
            a.count(),
            a.offset(),
            view.index(),
            view.length()
        ));
    }
    Ok(())
}

/// What a primitive needs beyond its data: whether its material has a normal map (tangents).
pub(super) struct PrimitiveNeeds {
    pub tangents: bool,
    /// A texture of the material reads TEXCOORD_1.
    pub uv1: bool,
}

/// Reads one triangle primitive; `Ok(None)` (with a warning) for points and lines.
pub(super) fn read_primitive(
    prim: &gltf::Primitive<'_>,
    mesh_name: &str,
    buffers: &[gltf::buffer::Data],
    needs: PrimitiveNeeds,
    problems: &mut Problems,
) -> Result<Option<Mesh>, String> {
    let label = format!("mesh {mesh_name} primitive {}", prim.index());
    if matches!(prim.mode(), Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip) {
        problems.warn(format!("{label}: {:?} primitives are not drawn (only triangles are)", prim.mode()));
        return Ok(None);
    }
    let float = [DataType::F32];
    let positions = prim.get(&gltf::Semantic::Positions).ok_or(format!("{label} has no POSITION"))?;
    check_accessor(&positions, "POSITION", &float, Dimensions::Vec3)?;
    let normals = prim.get(&gltf::Semantic::Normals);
    if let Some(a) = &normals {
        check_accessor(a, "NORMAL", &float, Dimensions::Vec3)?;
    }
    let tangents = prim.get(&gltf::Semantic::Tangents);
    if let Some(a) = &tangents {
        check_accessor(a, "TANGENT", &float, Dimensions::Vec4)?;
    }
    let uvs = prim.get(&gltf::Semantic::TexCoords(0));
    if let Some(a) = &uvs {
        check_accessor(a, "TEXCOORD_0", &[DataType::F32, DataType::U8, DataType::U16], Dimensions::Vec2)?;
    }
    let uvs1 = prim.get(&gltf::Semantic::TexCoords(1));
    if let Some(a) = &uvs1 {
        check_accessor(a, "TEXCOORD_1", &[DataType::F32, DataType::U8, DataType::U16], Dimensions::Vec2)?;
    }
    let indices = prim.indices();
    if let Some(a) = &indices {
        check_accessor(a, "indices", &[DataType::U8, DataType::U16, DataType::U32], Dimensions::Scalar)?;
    }
    let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
    let unreadable = |what: &str| format!("{label}: {what} could not be read");
    let pos: Vec<[f32; 3]> = reader.read_positions().ok_or_else(|| unreadable("POSITION"))?.collect();
    if pos.iter().flatten().any(|x| !x.is_finite()) {
        return Err(format!("{label}: POSITION holds a value that is not finite"));
    }
    let n = pos.len();
    let mut vertices: Vec<Vertex> = pos.iter().map(|&p| Vertex::new(p, [0.0; 3])).collect();
    let has_normals = normals.is_some();
    if has_normals {
        for (v, x) in vertices.iter_mut().zip(reader.read_normals().ok_or_else(|| unreadable("NORMAL"))?) {
            v.normal = if x.iter().all(|c| c.is_finite()) { x } else { [0.0; 3] };
        }
    }
    if uvs.is_some() {
        let read = reader.read_tex_coords(0).ok_or_else(|| unreadable("TEXCOORD_0"))?;
        for (v, x) in vertices.iter_mut().zip(read.into_f32()) {
            v.uv = if x.iter().all(|c| c.is_finite()) { x } else { [0.0; 2] };
        }
    }
    if uvs1.is_some() {
        let read = reader.read_tex_coords(1).ok_or_else(|| unreadable("TEXCOORD_1"))?;
        for (v, x) in vertices.iter_mut().zip(read.into_f32()) {
            v.uv1 = if x.iter().all(|c| c.is_finite()) { x } else { [0.0; 2] };
        }
    } else if needs.uv1 {
        problems
            .warn(format!("{label}: a texture reads TEXCOORD_1, which it does not have; it reads (0, 0)"));
    }
    let has_tangents = tangents.is_some();
    if has_tangents {
        for (v, x) in vertices.iter_mut().zip(reader.read_tangents().ok_or_else(|| unreadable("TANGENT"))?) {
            v.tangent = if x.iter().all(|c| c.is_finite()) { x } else { [0.0; 4] };
        }
    }
    let list: Vec<u32> = match reader.read_indices() {
        Some(i) => i.into_u32().collect(),
        None if indices.is_some() => return Err(unreadable("indices")),
        None => (0..n as u32).collect(),
    };
    if let Some(&bad) = list.iter().find(|&&i| i as usize >= n) {
        return Err(format!("{label}: index {bad} is beyond the vertex count {n}"));
    }
    let triangles = triangle_list(prim.mode(), &list);
    let mut mesh = Mesh { vertices, indices: triangles };
    if !has_normals {
        mesh = flat_normals(&mesh);
    }
    if needs.tangents && !has_tangents {
        if uvs.is_none() {
            problems.warn(format!("{label}: has a normal map but no TEXCOORD_0; the map is not applied"));
        } else {
            mesh = mikktspace_tangents(&mesh);
        }
    }
    Ok(Some(mesh))
}

/// Triangle lists from glTF's triangle modes (strips and fans unrolled, winding kept).
fn triangle_list(mode: Mode, idx: &[u32]) -> Vec<u32> {
    match mode {
        Mode::TriangleStrip => (0..idx.len().saturating_sub(2))
            .flat_map(|i| {
                let (a, b, c) = (idx[i], idx[i + 1], idx[i + 2]);
                if i % 2 == 0 {
                    [a, b, c]
                } else {
                    [b, a, c]
                }
            })
            .collect(),
        Mode::TriangleFan => {
            (1..idx.len().saturating_sub(1)).flat_map(|i| [idx[0], idx[i], idx[i + 1]]).collect()
        }
        _ => idx[..idx.len() / 3 * 3].to_vec(),
    }
}

/// One vertex per triangle corner (shared vertices split).
fn unindexed(mesh: &Mesh) -> Mesh {
    let vertices: Vec<Vertex> = mesh.indices.iter().map(|&i| mesh.vertices[i as usize]).collect();
    Mesh { indices: (0..vertices.len() as u32).collect(), vertices }
}

/// glTF 2.0 §3.7.2.1: "When normals are not specified, client implementations MUST calculate
/// flat normals."
fn flat_normals(mesh: &Mesh) -> Mesh {
    let mut m = unindexed(mesh);
    for tri in m.vertices.chunks_exact_mut(3) {
        let p = |i: usize| Vec3::from(tri[i].position);
        let n = (p(1) - p(0)).cross(p(2) - p(0)).normalize_or_zero();
        for v in tri {
            v.normal = n.into();
        }
    }
    m
}

struct MikkGeometry<'a>(&'a mut Mesh);

impl mikktspace::Geometry for MikkGeometry<'_> {
    fn num_faces(&self) -> usize {
        self.0.vertices.len() / 3
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.0.vertices[face * 3 + vert].position
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.0.vertices[face * 3 + vert].normal
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.0.vertices[face * 3 + vert].uv
    }
    fn set_tangent_encoded(&mut self, tangent: [f32; 4], face: usize, vert: usize) {
        self.0.vertices[face * 3 + vert].tangent = tangent;
    }
}

/// Tangents by MikkTSpace (the glTF-specified method when TANGENT is missing), per triangle
/// corner, for the triangles of non-zero area (the degenerate ones draw nothing and are left
/// out). Where positions or texture coordinates exceed 1e12, whose products overflow f32 inside
/// MikkTSpace, or no triangle is left, the tangents are zero and the shader keeps the vertex
/// normal: mikktspace 0.3.0 indexes out of bounds on both inputs (found by the structural
/// fuzzer).
fn mikktspace_tangents(mesh: &Mesh) -> Mesh {
    let mut m = unindexed(mesh);
    let tame = |x: &[f32]| x.iter().all(|c| c.abs() <= 1e12);
    let computable = m.vertices.iter().all(|v| tame(&v.position) && tame(&v.uv));
    m.vertices = m
        .vertices
        .chunks_exact(3)
        .filter(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|v| glam::Vec3::from(v.position));
            (b - a).cross(c - a).length_squared() > 0.0
        })
        .flatten()
        .copied()
        .collect();
    m.indices = (0..m.vertices.len() as u32).collect();
    if !computable || m.vertices.is_empty() || !mikktspace::generate_tangents(&mut MikkGeometry(&mut m)) {
        for v in &mut m.vertices {
            v.tangent = [0.0; 4]; // the shader then keeps the vertex normal
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_and_fans_unroll_with_their_winding() {
        assert_eq!(triangle_list(Mode::TriangleStrip, &[0, 1, 2, 3]), [0, 1, 2, 2, 1, 3]);
        assert_eq!(triangle_list(Mode::TriangleFan, &[0, 1, 2, 3]), [0, 1, 2, 0, 2, 3]);
        assert_eq!(triangle_list(Mode::Triangles, &[0, 1, 2, 3]), [0, 1, 2]);
    }

    #[test]
    fn flat_normals_face_by_the_winding() {
        let m = Mesh {
            vertices: [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
                .map(|p| Vertex::new(p, [0.0; 3]))
                .to_vec(),
            indices: vec![0, 1, 2],
        };
        assert!(flat_normals(&m).vertices.iter().all(|v| v.normal == [0.0, 0.0, 1.0]));
    }

    #[test]
    fn mikktspace_tangents_follow_u() {
        let v = |p: [f32; 3], uv: [f32; 2]| Vertex { uv, ..Vertex::new(p, [0.0, 0.0, 1.0]) };
        let m = Mesh {
            vertices: vec![
                v([0.0, 0.0, 0.0], [0.0, 0.0]),
                v([1.0, 0.0, 0.0], [1.0, 0.0]),
                v([0.0, 1.0, 0.0], [0.0, 1.0]),
            ],
            indices: vec![0, 1, 2],
        };
        for v in mikktspace_tangents(&m).vertices {
            let t = Vec3::from_slice(&v.tangent[..3]);
            assert!((t - Vec3::X).length() < 1e-5 && v.tangent[3].abs() == 1.0, "{:?}", v.tangent);
        }
    }
}
