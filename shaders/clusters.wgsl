// The view-space cluster grid (froxels): nx x ny screen tiles times nz depth slices spaced
// exponentially between the near and far planes, and what the light assignment knows of a
// light's volume. Pure functions; no bindings.
#define_import_path ltc_render::clusters

#import ltc_render::constants::{CLUSTERS_X, CLUSTERS_Y, CLUSTERS_Z}

struct ClusterGrid {
    // nx, ny, nz, number of clustered lights (those of the clustered types, first in the list)
    dims: vec4<u32>,
    // world to view (right-handed, the camera looks down -z)
    view: mat4x4<f32>,
    // P00 = 1 / (tan(fov/2) aspect), P11 = 1 / tan(fov/2), near, far; for an orthographic
    // camera P00 = 1 / (ymag aspect), P11 = 1 / ymag: NDC x = P00 x / depth, or P00 x
    proj: vec4<f32>,
    // capacity of the index list, width, height, orthographic (1) or perspective (0)
    limits: vec4<u32>,
    // The pixel-to-cluster map as factors: tiles per pixel in x and y (nx / width, ny / height),
    // and the depth slice as log2(depth) z - w: z = nz / log2(far / near), w = z log2(near).
    slicing: vec4<f32>,
    // Where each light type's lights begin in the light list, by LIGHT_* code, and where the
    // last type's end: [point, spot, rect, disk, sphere, tube, directional, end]. dims.w lights, those of the clustered
    // types (which come first), are in the cluster lists.
    type_begin: array<vec4<u32>, 2>,
}

fn grid_cluster_count(g: ClusterGrid) -> u32 {
    return g.dims.x * g.dims.y * g.dims.z;
}

fn cluster_index(g: ClusterGrid, x: u32, y: u32, z: u32) -> u32 {
    return x + g.dims.x * (y + g.dims.y * z);
}

// Each cluster has one list slot per clustered light type (`slots` of them; one for a set of
// point lights only): the counts, offsets and cursors are indexed by
// cluster_slot(cluster, type code), so a cluster's list is its lights of each type in type order.
fn cluster_slot(cluster: u32, kind: u32, slots: u32) -> u32 {
    return slots * cluster + kind;
}

// Depth slice of a view depth (distance along the view axis), clamped to the grid: slices are
// spaced exponentially, slice s starting at near (far / near)^(s / nz); a depth below the near
// plane is in slice 0.
fn depth_slice(g: ClusterGrid, depth: f32) -> u32 {
    return map_depth_slice(g.slicing, depth);
}

// depth_slice for the pixel-to-cluster map `map` (ClusterGrid.slicing) of the grid of CLUSTERS_Z
// slices.
fn map_depth_slice(map: vec4<f32>, depth: f32) -> u32 {
    let s = log2(max(depth, 1e-30)) * map.z - map.w;
    return min(u32(max(s, 0.0)), CLUSTERS_Z - 1u);
}

// The cluster of pixel p at view depth `depth` in the grid of CLUSTERS_X x CLUSTERS_Y x
// CLUSTERS_Z clusters whose pixel-to-cluster map is `map` (ClusterGrid.slicing, which the frame
// uniform has too): the tile of the pixel's centre, as light_cluster_box maps NDC to tiles, and
// the slice of depth_slice. The lighting pass reads the map from its frame uniform rather than
// the grid's storage buffer: on a CPU adapter each of a storage buffer's values costs a load per
// lane (docs/measurements.md, 2026-12-22).
fn pixel_cluster(map: vec4<f32>, p: vec2<u32>, depth: f32) -> u32 {
    let tile = (vec2<f32>(p) + 0.5) * map.xy;
    let x = min(u32(tile.x), CLUSTERS_X - 1u);
    let y = min(u32(tile.y), CLUSTERS_Y - 1u);
    return x + CLUSTERS_X * (y + CLUSTERS_Y * map_depth_slice(map, depth));
}

// A conservative box of clusters around a light's sphere: min in xyz, max in the second vec;
// `valid` is false when the sphere misses the view volume.
struct ClusterBox {
    lo: vec3<u32>,
    hi: vec3<u32>,
    valid: bool,
}

// The box of a sphere at world position `centre` with radius r (r <= 0: unbounded).
fn light_cluster_box(g: ClusterGrid, centre: vec3<f32>, r: f32) -> ClusterBox {
    var b: ClusterBox;
    b.valid = false;
    let full_hi = vec3<u32>(g.dims.x - 1u, g.dims.y - 1u, g.dims.z - 1u);
    if r <= 0.0 {
        // Unbounded: every cluster.
        b.lo = vec3<u32>(0u);
        b.hi = full_hi;
        b.valid = true;
        return b;
    }
    let c = (g.view * vec4<f32>(centre, 1.0)).xyz;
    let near = g.proj.z;
    let far = g.proj.w;
    let dmin = -c.z - r;
    let dmax = -c.z + r;
    if dmax < near || dmin > far {
        return b;
    }
    // A small margin keeps the box conservative against rounding at slice and tile borders.
    let z0 = depth_slice(g, max(dmin, near) * 0.9999);
    let z1 = depth_slice(g, min(dmax, far) * 1.0001);
    var lo = vec2<f32>(-1.0);
    var hi = vec2<f32>(1.0);
    let ortho = g.limits.w == 1u;
    if dmin > near || ortho {
        // NDC bounds of the sphere's view-space box: extremes of x / depth over its corners
        // (orthographic: of x, at any depth).
        let k = select(vec2<f32>(1.0 / dmin, 1.0 / dmax), vec2<f32>(1.0), ortho);
        let xs = vec4<f32>((c.x - r) * k.x, (c.x - r) * k.y, (c.x + r) * k.x, (c.x + r) * k.y) * g.proj.x;
        let ys = vec4<f32>((c.y - r) * k.x, (c.y - r) * k.y, (c.y + r) * k.x, (c.y + r) * k.y) * g.proj.y;
        lo = vec2<f32>(min(min(xs.x, xs.y), min(xs.z, xs.w)), min(min(ys.x, ys.y), min(ys.z, ys.w))) - 1e-4;
        hi = vec2<f32>(max(max(xs.x, xs.y), max(xs.z, xs.w)), max(max(ys.x, ys.y), max(ys.z, ys.w))) + 1e-4;
        if lo.x > 1.0 || lo.y > 1.0 || hi.x < -1.0 || hi.y < -1.0 {
            return b;
        }
    }
    let n = vec2<f32>(f32(g.dims.x), f32(g.dims.y));
    // Tile x grows with NDC x; tile y grows downwards, with -NDC y.
    let tx0 = u32(clamp((lo.x + 1.0) * 0.5 * n.x, 0.0, n.x - 1.0));
    let tx1 = u32(clamp((hi.x + 1.0) * 0.5 * n.x, 0.0, n.x - 1.0));
    let ty0 = u32(clamp((1.0 - hi.y) * 0.5 * n.y, 0.0, n.y - 1.0));
    let ty1 = u32(clamp((1.0 - lo.y) * 0.5 * n.y, 0.0, n.y - 1.0));
    b.lo = vec3<u32>(tx0, ty0, z0);
    b.hi = vec3<u32>(tx1, ty1, z1);
    b.valid = true;
    return b;
}

// The view-space box around froxel (x, y, z), with depth positive (x, y, -z of view space):
// it holds every point whose pixel and depth fall in the froxel.
struct FroxelBox {
    lo: vec3<f32>,
    hi: vec3<f32>,
}

fn froxel_box(g: ClusterGrid, x: u32, y: u32, z: u32) -> FroxelBox {
    let near = g.proj.z;
    let far = g.proj.w;
    let k = log(far / near) / f32(g.dims.z);
    // Slice 0 reaches down to the eye and the last slice past the far plane, as depth_slice
    // clamps there.
    let d0 = select(near * exp(k * f32(z)), 0.0, z == 0u) * 0.9999;
    let d1 = select(near * exp(k * f32(z + 1u)), far * 2.0, z == g.dims.z - 1u) * 1.0001;
    let n = vec2<f32>(f32(g.dims.x), f32(g.dims.y));
    let ax = vec2<f32>(f32(x) / n.x * 2.0 - 1.0, f32(x + 1u) / n.x * 2.0 - 1.0) / g.proj.x;
    let ay = vec2<f32>(1.0 - f32(y + 1u) / n.y * 2.0, 1.0 - f32(y) / n.y * 2.0) / g.proj.y;
    if g.limits.w == 1u {
        // Orthographic: the tile's extent is the same at every depth.
        return FroxelBox(vec3<f32>(ax.x, ay.x, d0), vec3<f32>(ax.y, ay.y, d1));
    }
    let lo = vec3<f32>(min(ax.x * d0, ax.x * d1), min(ay.x * d0, ay.x * d1), d0);
    let hi = vec3<f32>(max(ax.y * d0, ax.y * d1), max(ay.y * d0, ay.y * d1), d1);
    return FroxelBox(lo, hi);
}

// Whether a sphere (view-space centre c, radius r) touches a froxel's box. The test only
// removes clusters the sphere cannot reach.
fn sphere_touches_froxel(f: FroxelBox, c: vec3<f32>, r: f32) -> bool {
    let p = vec3<f32>(c.x, c.y, -c.z);
    let q = clamp(p, f.lo, f.hi);
    let rr = r * 1.0001 + 1e-5;
    return dot(p - q, p - q) <= rr * rr;
}

// A clustered light's volume as the light assignment sees it: the world-space sphere around
// what it lights (centre xyz, radius w; radius 0: unbounded), and its type's own shape inside
// that sphere, in view space, which the type's module reads (a spot light's cone).
struct LightVolume {
    bound: vec4<f32>,
    shape: array<vec4<f32>, 2>,
}
