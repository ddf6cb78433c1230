// The view-space cluster grid (froxels): nx x ny screen tiles times nz depth slices spaced
// exponentially between the near and far planes. Pure functions; no bindings.

struct ClusterGrid {
    // nx, ny, nz, number of lights
    dims: vec4<u32>,
    // world to view (right-handed, the camera looks down -z)
    view: mat4x4<f32>,
    // P00 = 1 / (tan(fov/2) aspect), P11 = 1 / tan(fov/2), near, far
    proj: vec4<f32>,
    // capacity of the index list, width, height, 0
    limits: vec4<u32>,
}

fn grid_cluster_count(g: ClusterGrid) -> u32 {
    return g.dims.x * g.dims.y * g.dims.z;
}

fn cluster_index(g: ClusterGrid, x: u32, y: u32, z: u32) -> u32 {
    return x + g.dims.x * (y + g.dims.y * z);
}

// Depth slice of a view depth (distance along the view axis), clamped to the grid.
fn depth_slice(g: ClusterGrid, depth: f32) -> u32 {
    let near = g.proj.z;
    let far = g.proj.w;
    let s = log(max(depth, near) / near) / log(far / near) * f32(g.dims.z);
    return min(u32(max(s, 0.0)), g.dims.z - 1u);
}

// The cluster of pixel p at view depth `depth`.
fn pixel_cluster(g: ClusterGrid, p: vec2<u32>, depth: f32) -> u32 {
    let x = min(p.x * g.dims.x / g.limits.y, g.dims.x - 1u);
    let y = min(p.y * g.dims.y / g.limits.z, g.dims.y - 1u);
    return cluster_index(g, x, y, depth_slice(g, depth));
}

// A conservative box of clusters around a light's sphere: min in xyz, max in the second vec;
// `valid` is false when the sphere misses the view volume.
struct ClusterBox {
    lo: vec3<u32>,
    hi: vec3<u32>,
    valid: bool,
}

fn light_cluster_box(g: ClusterGrid, light: Light) -> ClusterBox {
    var b: ClusterBox;
    b.valid = false;
    let r = light.position_range.w;
    let full_hi = vec3<u32>(g.dims.x - 1u, g.dims.y - 1u, g.dims.z - 1u);
    if r <= 0.0 {
        // Unbounded: every cluster.
        b.lo = vec3<u32>(0u);
        b.hi = full_hi;
        b.valid = true;
        return b;
    }
    let c = (g.view * vec4<f32>(light.position_range.xyz, 1.0)).xyz;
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
    if dmin > near {
        // NDC bounds of the sphere's view-space box: extremes of x / depth over its corners.
        let xs = vec4<f32>((c.x - r) / dmin, (c.x - r) / dmax, (c.x + r) / dmin, (c.x + r) / dmax) * g.proj.x;
        let ys = vec4<f32>((c.y - r) / dmin, (c.y - r) / dmax, (c.y + r) / dmin, (c.y + r) / dmax) * g.proj.y;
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

// Whether a light's sphere (view-space centre c, radius r) touches the view-space box around
// froxel (x, y, z). The box holds every point whose pixel and depth fall in the froxel, so the
// test only removes clusters the light cannot reach.
fn sphere_touches_froxel(g: ClusterGrid, c: vec3<f32>, r: f32, x: u32, y: u32, z: u32) -> bool {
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
    let lo = vec3<f32>(min(ax.x * d0, ax.x * d1), min(ay.x * d0, ay.x * d1), d0);
    let hi = vec3<f32>(max(ax.y * d0, ax.y * d1), max(ay.y * d0, ay.y * d1), d1);
    let p = vec3<f32>(c.x, c.y, -c.z);
    let q = clamp(p, lo, hi);
    let rr = r * 1.0001 + 1e-5;
    return dot(p - q, p - q) <= rr * rr;
}

// The light's view-space centre (for sphere_touches_froxel).
fn light_view_centre(g: ClusterGrid, light: Light) -> vec3<f32> {
    return (g.view * vec4<f32>(light.position_range.xyz, 1.0)).xyz;
}
