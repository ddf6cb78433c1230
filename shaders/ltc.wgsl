// The LTC shading functions: table lookup, the per-light term of Eq. 27 and the per-pixel
// resolve factor (docs/method.md, §3–§5). One copy of this math serves the crate's own passes
// (shaders::compose substitutes the two slot numbers) and any renderer that imports it through
// naga_oil as `ltc_render::ltc` (ltc_render::composable). CPU twins: LtcTable::lookup in
// ltc-fit/src/table.rs and ltc_render::cpu.
//
// The tables: a storage buffer, their header; and a texture array of both tables' N_R x N_T nodes
// in interpolation form, the node of roughness a and angle t at texel (a, t), four layers: the
// specular (m00, m02, m20', m22'), its (magnitude, fresnel, 0, 0), the diffuse table's two (from
// LTC_DIFFUSE_LAYER); row 2 of the specular M^-1 is divided by alpha at the node (alpha-factored
// form); then the horizon-clipped sphere of area lights, one texel per cell (LTC_HORIZON_LAYER,
// ltc_horizon_table). The array is at least the horizon table's cells wide and high, so the
// nodes' counts are the header's, not the texture's size. f32 texels, loaded without a sampler
// (a texel load is what a CPU adapter vectorizes, where it loads a storage buffer's value lane by
// lane: lavapipe's LTC pass at one light and over area lights takes about half the time;
// docs/measurements.md). Their group and bindings are the caller's: the shader defs
// LTC_TABLES_GROUP, LTC_TABLES_BINDING and LTC_NODES_BINDING (ltc_render::TableSlot: the binding
// after the tables').
#define_import_path ltc_render::ltc

struct LtcTables {
    // n_roughness, n_theta, specular_alpha_factored (1 or 0), the diffuse table's first layer
    dims: vec4<u32>,
    // alpha_min of the specular table, 0, 0, 0
    params: vec4<f32>,
    // the horizon-clipped sphere's table (area lights, ltc_horizon_table): its layer of ltc_nodes,
    // its nodes per axis (for other readers: the shader takes LTC_HORIZON_LAYER and
    // LTC_HORIZON_NODES), 0, 0
    form_factor: vec4<u32>,
}

@group(#{LTC_TABLES_GROUP}) @binding(#{LTC_TABLES_BINDING}) var<storage, read> ltc_tables: LtcTables;
@group(#{LTC_TABLES_GROUP}) @binding(#{LTC_NODES_BINDING}) var ltc_nodes: texture_2d_array<f32>;

const LTC_PI: f32 = 3.14159265358979;

// The first layer of the diffuse table's nodes in ltc_nodes (the header's dims.w; tested in
// ltc_render::tables).
const LTC_DIFFUSE_LAYER: u32 = 2u;

// The horizon-clipped sphere's nodes per axis (ltc_fit::form_factor::FORM_FACTOR_TABLE_SIZE, the
// table the renderer uploads) and its layer in ltc_nodes (the header's form_factor.x; both tested
// in ltc_render::tables).
const LTC_HORIZON_NODES: u32 = 32u;
const LTC_HORIZON_LAYER: u32 = 4u;

// The least height above the tangent plane at which a light is shaded: n.L in metres for a
// light at a position, the cosine for a direction. A light nearer the plane adds nothing
// measurable, and the bound keeps |L| >= 1e-6 m, so that (w.w)^2 in ltc_light_weights stays a
// normal f32 (>= ~1e-30) and no weight is inf or NaN, however near the light is.
const LTC_HORIZON_MIN: f32 = 1e-6;

// An interpolated LTC: M^-1 rows [[m.x, 0, m.y], [0, 1, 0], [m.z, 0, m.w]].
struct LtcSample {
    m: vec4<f32>,
    magnitude: f32,
    fresnel: f32,
}

// Bilinear lookup of one table (layer: the layer of its M^-1 nodes, its magnitudes and Fresnel
// terms the next), at roughness r and view cosine c. Its size is the header's.
fn ltc_lookup(layer: u32, roughness: f32, cos_theta: f32, alpha_factored: bool) -> LtcSample {
    let nr = ltc_tables.dims.x;
    let nt = ltc_tables.dims.y;
    let r = clamp(roughness, 0.0, 1.0);
    let c = clamp(cos_theta, 0.0, 1.0);
    let u = clamp(r * f32(nr - 1u), 0.0, f32(nr - 1u));
    let v = clamp(sqrt(1.0 - c) * f32(nt - 1u), 0.0, f32(nt - 1u));
    let a0 = min(u32(floor(u)), nr - 2u);
    let t0 = min(u32(floor(v)), nt - 2u);
    let fa = u - f32(a0);
    let ft = v - f32(t0);
    let p00 = vec2<u32>(a0, t0);
    let p10 = vec2<u32>(a0 + 1u, t0);
    let p01 = vec2<u32>(a0, t0 + 1u);
    let p11 = vec2<u32>(a0 + 1u, t0 + 1u);
    let m_lo = mix(textureLoad(ltc_nodes, p00, layer, 0), textureLoad(ltc_nodes, p10, layer, 0), fa);
    let m_hi = mix(textureLoad(ltc_nodes, p01, layer, 0), textureLoad(ltc_nodes, p11, layer, 0), fa);
    let k_lo = mix(textureLoad(ltc_nodes, p00, layer + 1u, 0), textureLoad(ltc_nodes, p10, layer + 1u, 0), fa);
    let k_hi = mix(textureLoad(ltc_nodes, p01, layer + 1u, 0), textureLoad(ltc_nodes, p11, layer + 1u, 0), fa);
    var m = mix(m_lo, m_hi, ft);
    let k = mix(k_lo, k_hi, ft);
    if alpha_factored {
        let a = max(r * r, ltc_tables.params.x);
        m = vec4<f32>(m.x, m.y, m.z * a, m.w * a);
    }
    return LtcSample(m, k.x, k.y);
}

// The specular (GGX, height-correlated Smith) LTC at perceptual roughness r (alpha = r^2).
fn ltc_specular(roughness: f32, cos_theta: f32) -> LtcSample {
    return ltc_lookup(0u, roughness, cos_theta, ltc_tables.dims.z == 1u);
}

// The diffuse (Burley) LTC at perceptual roughness r.
fn ltc_diffuse(roughness: f32, cos_theta: f32) -> LtcSample {
    return ltc_lookup(LTC_DIFFUSE_LAYER, roughness, cos_theta, false);
}

// |M^-1| of an interpolated LTC.
fn ltc_det(s: LtcSample) -> f32 {
    return ltc_matrix_det(s.m);
}

// |M^-1| for M^-1 rows [[m.x, 0, m.y], [0, 1, 0], [m.z, 0, m.w]] (as LtcSample and LtcPixel hold it).
fn ltc_matrix_det(m: vec4<f32>) -> f32 {
    return m.x * m.w - m.y * m.z;
}

// n.v as every shading path uses it: clamped away from 0, so grazing views and normals facing
// away from the viewer stay finite.
fn ltc_n_dot_v(n: vec3<f32>, v: vec3<f32>) -> f32 {
    return clamp(dot(n, v), 1e-4, 1.0);
}

// The local frame (docs/method.md, §3): t1 = normalize(v - n (n.v)), t2 = n x t1. Where v is along n,
// any unit t1 orthogonal to n (Duff et al. 2017).
fn ltc_tangent(n: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    let t = v - n * dot(n, v);
    let len2 = dot(t, t);
    if len2 > 1e-10 {
        return t * inverseSqrt(len2);
    }
    return ltc_orthonormal(n);
}

// The LTC set-up of a shading point, once per pixel: the local frame, the position's
// coordinates in it, and the free entries of both M^-1: rows [[m.x, 0, m.y], [0, 1, 0],
// [m.z, 0, m.w]].
struct LtcPixel {
    tangent: vec3<f32>,
    bitangent: vec3<f32>,
    n: vec3<f32>,
    // (t1.p, t2.p, n.p)
    p_local: vec3<f32>,
    spec: vec4<f32>,
    diff: vec4<f32>,
    // pi / |M^-1| of each lobe (specular, diffuse), for area lights (ltc_quad_weights); the
    // point lights' loops do not read it, and it is compiled out of their kernels.
    area_scale: vec2<f32>,
}

// The set-up at world position p with unit normal n, unit direction to the viewer v, and
// perceptual roughness r.
fn ltc_pixel(p: vec3<f32>, n: vec3<f32>, v: vec3<f32>, roughness: f32) -> LtcPixel {
    let nv = ltc_n_dot_v(n, v);
    let t1 = ltc_tangent(n, v);
    let t2 = cross(n, t1);
    let ls = ltc_specular(roughness, nv);
    let ld = ltc_diffuse(roughness, nv);
    let dets = vec2<f32>(ltc_det(ls), ltc_det(ld));
    return LtcPixel(t1, t2, n, vec3<f32>(dot(t1, p), dot(t2, p), dot(n, p)), ls.m, ld.m, LTC_PI / dets);
}

// R (p_light - p): the vector to a light at p_light in the pixel's local frame, unnormalized;
// its z is n.L, its length the distance. R p_light - R p, each row a chain of three fused
// multiply-adds from -(R p), so the subtraction costs nothing.
fn ltc_light_local(px: LtcPixel, light_position: vec3<f32>) -> vec3<f32> {
    let q = light_position;
    let column_x = vec3<f32>(px.tangent.x, px.bitangent.x, px.n.x);
    let column_y = vec3<f32>(px.tangent.y, px.bitangent.y, px.n.y);
    let column_z = vec3<f32>(px.tangent.z, px.bitangent.z, px.n.z);
    return fma(column_x, vec3<f32>(q.x), fma(column_y, vec3<f32>(q.y), fma(column_z, vec3<f32>(q.z), -px.p_local)));
}

// A world-space vector in the pixel's local frame, rotated only: a direction (unit, from the point
// towards a directional light) or an area light's axis.
fn ltc_direction_local(px: LtcPixel, direction: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(dot(px.tangent, direction), dot(px.bitangent, direction), dot(px.n, direction));
}

// Eq. 27 for one light, as the weights (specular, diffuse) of its colour x intensity: with
// w = M^-1 l, k max(0, w.z) / (w.w)^2 per lobe. For a point light l is ltc_light_local's
// vector and k = |l| x attenuation (E = I/d^2 folded in: I d max(0, w.z)/(w.w)^2 equals
// (I/d^2) max(0, w_u.z)/(w_u.w_u)^2 for w_u = w/d); for a directional light l is
// ltc_direction_local's vector and k = 1 (colour x illuminance in lux as its intensity). The caller tests the horizon (l.z > LTC_HORIZON_MIN) first:
// the lobes leak below it. The determinants, 1/pi and magnitudes are applied by ltc_resolve.
fn ltc_light_weights(px: LtcPixel, l: vec3<f32>, k: f32) -> vec2<f32> {
    // w.w is |M^-1 l|^2 whatever the sign of w.z (never 0 for l != 0: M^-1 is invertible);
    // only the cosine max(0, w.z) is clamped.
    let y2 = l.y * l.y;
    let sx = px.spec.x * l.x + px.spec.y * l.z;
    let szw = px.spec.z * l.x + px.spec.w * l.z;
    let ws = sx * sx + y2 + szw * szw;
    let sz = max(szw, 0.0);
    let dx = px.diff.x * l.x + px.diff.y * l.z;
    let dzw = px.diff.z * l.x + px.diff.w * l.z;
    let wd = dx * dx + y2 + dzw * dzw;
    let dz = max(dzw, 0.0);
    // One reciprocal for both lobes: 1 / (ws wd) times wd is 1 / ws, times ws is 1 / wd.
    let r = 1.0 / (ws * wd);
    let inv_ws = r * wd;
    let inv_wd = r * ws;
    return vec2<f32>(k * sz * inv_ws * inv_ws, k * dz * inv_wd * inv_wd);
}

// A directional light shining along `direction` (unit): its weights (specular, diffuse) for
// its colour x illuminance in lux, zero below the horizon.
fn ltc_directional_light(px: LtcPixel, direction: vec3<f32>) -> vec2<f32> {
    let l = ltc_direction_local(px, -direction);
    if l.z <= LTC_HORIZON_MIN {
        return vec2<f32>(0.0);
    }
    return ltc_light_weights(px, l, 1.0);
}

// An unbounded point light at light_position: its weights (specular, diffuse) for its colour x
// intensity in candela, zero below the horizon. Sum them over the lights, then resolve.
fn ltc_point_light(px: LtcPixel, light_position: vec3<f32>) -> vec2<f32> {
    let l = ltc_light_local(px, light_position);
    if l.z <= LTC_HORIZON_MIN {
        return vec2<f32>(0.0);
    }
    return ltc_light_weights(px, l, length(l));
}

// ---- Area lights: Heitz et al. 2016's integral over a polygon, horizon-clipped as a sphere ----
//
// A light's vector form factor F (Lambert's edge sum as a vector) gives the clamped cosine's
// integral F.z where the light lies above the horizon; where it crosses it, the integral over
// its part above is that of the sphere with the same F, from a table (Hill and Heitz 2016): no
// polygon clipping, no clipped polygon in memory (which a GPU keeps in scratch memory and a
// CPU's SIMD gathers lane by lane), the same few instructions whether or not the light
// crosses the horizon, and one function for every shape whose F is known. The surface's own
// horizon is not clipped: a light wholly below it is not shaded (the light type's test), and
// clipping one that crosses it changes the error against the exact BRDF by less than 1e-4
// (docs/method.md, §9). Nor is a light seen from behind zero here (its F is reversed): the light
// type tests that too. CPU twins: ltc_fit::form_factor, ltc_fit::Ltc::integrate_polygon_clipless.

// The clamped cosine's integral over the part above z = 0 of a shape of vector form factor f:
// ltc_horizon_clipped_polar at |f| and f.z / |f|; 0 for f = 0.
fn ltc_horizon_clipped(f: vec3<f32>) -> f32 {
    let len2 = dot(f, f);
    let inv_len = inverseSqrt(max(len2, 1e-30));
    return ltc_horizon_clipped_polar(len2 * inv_len, f.z * inv_len);
}

// The same for a vector form factor of length `len` at cos(theta) = `cos_theta` from the normal
// (+z): len times the table of the horizon-clipped sphere over its form factor, at cos(theta)
// and 1 - sqrt(1 - len), bilinear (ltc_fit::form_factor::FormFactorTable::lookup). The integrals
// that find F as a length along an axis (LtcAxis) pass them as they are.
fn ltc_horizon_clipped_polar(length: f32, cos_theta: f32) -> f32 {
    let len = min(length, 1.0);
    return ltc_horizon_table(len, 1.0 - sqrt(1.0 - len), cos_theta);
}

// ltc_horizon_clipped_polar for |F| = len <= 1 and its table coordinate depth = 1 - sqrt(1 - len)
// (1 - cos(s) for the sphere of half angle s whose |F| is sin(s)^2): a cone (ltc_cone_axis) has it
// without a square root.
fn ltc_horizon_table(len: f32, depth: f32, cos_theta: f32) -> f32 {
    let n = LTC_HORIZON_NODES;
    let u = saturate(cos_theta * 0.5 + 0.5) * ltc_last_cell_end(n);
    let v = saturate(depth) * ltc_last_cell_end(n);
    // The cell's texel from the floors.
    let iu = floor(u);
    let iv = floor(v);
    let c = textureLoad(ltc_nodes, vec2<u32>(u32(iu), u32(iv)), LTC_HORIZON_LAYER, 0);
    let fu = u - iu;
    return len * mix(mix(c.x, c.y, fu), mix(c.z, c.w, fu), v - iv);
}

// A vector form factor F as an integral finds it: along the direction of v, F = v scale len,
// scale = 1 / |v| and len = |F|, so that the horizon (ltc_axis_clipped) takes len and v.z scale
// as they are and a sum of form factors (ltc_axis_vector) multiplies out only once.
struct LtcAxis {
    v: vec3<f32>,
    scale: f32,
    len: f32,
    // 1 - sqrt(1 - len), the horizon table's coordinate of len (ltc_horizon_table).
    depth: f32,
}

// F of an LtcAxis.
fn ltc_axis_vector(f: LtcAxis) -> vec3<f32> {
    return f.v * (f.scale * f.len);
}

// The horizon-clipped integral of an LtcAxis (ltc_horizon_table).
fn ltc_axis_clipped(f: LtcAxis) -> f32 {
    return ltc_horizon_table(f.len, f.depth, f.v.z * f.scale);
}

// Where a table of n nodes per axis ends in node units: just short of node n - 1 (by 2^-20 of
// the table, below f32's rounding of what is interpolated), so that a coordinate clamped to it
// lies in a cell, the last one at most, and the cell and its fraction are floor(u) and
// u - floor(u), without a clamp.
fn ltc_last_cell_end(n: u32) -> f32 {
    return f32(n - 1u) * 0.99999905;
}

// v transformed by M^-1 (rows [[m.x, 0, m.y], [0, 1, 0], [m.z, 0, m.w]]).
fn ltc_transform(m: vec4<f32>, v: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(m.x * v.x + m.y * v.z, v.y, m.z * v.x + m.w * v.z);
}

// a.b for two vectors transformed by M^-1, its y term first and on its own: M^-1 keeps y, so where
// both lobes transform the same vectors that product is the same in both, and computed once.
fn ltc_transformed_dot(a: vec3<f32>, b: vec3<f32>) -> f32 {
    return fma(a.z, b.z, fma(a.x, b.x, a.y * b.y));
}

// theta / (2 pi sin theta) of an edge whose ends make the angle theta, from x = cos(theta), by
// the half angle phi = theta / 2: theta / sin(theta) = (phi / sin(phi)) / cos(phi), and
// phi / sin(phi) is smooth in t = cos(phi) = sqrt((1 + x) / 2) on [0, 1], a polynomial of degree 5
// (relative error < 2e-5; ltc_fit::form_factor::theta_over_two_pi_sin): no branch between the
// edges narrower and wider than a right angle, one reciprocal square root for both t and 1 / t.
fn ltc_theta_over_two_pi_sin(x: f32) -> f32 {
    let u = max(saturate(0.5 * x + 0.5), 2.5e-8);
    let inv_t = inverseSqrt(u);
    let t = u * inv_t;
    let v = 0.249995466 + t * (-0.158819105 + t * (0.120801617 + t * (-0.085673100 + t * (0.043194518 - 0.010344451 * t))));
    return v * inv_t;
}

// The weight of an edge between corners of squared lengths aa, bb and dot product ab in a
// polygon's vector form factor, theta / (2 pi sin theta) / (|a| |b|): the edge adds (a x b) times
// it. Each length on its own: aa bb overflows f32 for a light 1e10 m away.
fn ltc_edge_weight(aa: f32, bb: f32, ab: f32) -> f32 {
    let r = inverseSqrt(max(aa, 1e-30)) * inverseSqrt(max(bb, 1e-30));
    return ltc_theta_over_two_pi_sin(ab * r) * r;
}

// The vector form factor of a rectangle (or any parallelogram) transformed by one LTC lobe's
// M^-1 (as LtcPixel holds it, row 2 multiplied back by alpha: rows [[m.x, 0, m.y], [0, 1, 0],
// [m.z, 0, m.w]]), seen from the shading point: its centre c relative to the point and its half
// axes hx, hy, in the pixel's local frame (corners c + hx + hy, c - hx + hy, c - hx - hy,
// c + hx - hy, counter-clockwise about the light's own +Z, hx x hy; it emits along -Z), for a
// point in front of it (the caller's test: from behind, F is reversed, not 0). CPU twin:
// ltc_fit::Ltc::polygon_form_factor.
//
// Lambert's edge sum, written for a parallelogram: M^-1 is linear, so the transformed corners
// are c' +- x' +- y'; their squared lengths and the neighbours' dot products are sums of the six
// dot products of c', x', y', and the four edges' cross products are sums of c' x x', c' x y' and
// x' x y' (the edge (c + x + y) -> (c - x + y) has (c + x + y) x (-2 x) = 2 (x x y - c x x)), so
// F = 2 [(w2 - w0) c' x x' + (w3 - w1) c' x y' + (w0 + w1 + w2 + w3) x' x y'] for the edge
// weights w. No corner is formed and no cross product of two nearly parallel corners, so the
// term of a small or distant light keeps f32's relative precision. The cross products of the
// transformed vectors are those of c, hx, hy mapped by M^-1's cofactor matrix (ltc_cofactor), so
// the three cross products are of the untransformed vectors, the same for both lobes.
fn ltc_quad_form_factor(m: vec4<f32>, c: vec3<f32>, hx: vec3<f32>, hy: vec3<f32>) -> vec3<f32> {
    let tc = ltc_transform(m, c);
    let x = ltc_transform(m, hx);
    let y = ltc_transform(m, hy);
    let cc = ltc_transformed_dot(tc, tc);
    let xx = ltc_transformed_dot(x, x);
    let yy = ltc_transformed_dot(y, y);
    let cx = ltc_transformed_dot(tc, x);
    let cy = ltc_transformed_dot(tc, y);
    let xy = ltc_transformed_dot(x, y);
    // The corners' squared lengths, |c' + x' + y'|^2, |c' - x' + y'|^2, |c' - x' - y'|^2,
    // |c' + x' - y'|^2, and their neighbours' dot products (corner 0 with 1, 1 with 2, ...).
    let s = cc + xx + yy;
    let a = cx + xy;
    let b = cx - xy;
    let n0 = s + 2.0 * (a + cy);
    let n1 = s + 2.0 * (cy - a);
    let n2 = s - 2.0 * (b + cy);
    let n3 = s + 2.0 * (b - cy);
    let p = cc + yy - xx;
    let q = cc + xx - yy;
    let w0 = ltc_edge_weight(n0, n1, p + 2.0 * cy);
    let w1 = ltc_edge_weight(n1, n2, q - 2.0 * cx);
    let w2 = ltc_edge_weight(n2, n3, p - 2.0 * cy);
    let w3 = ltc_edge_weight(n3, n0, q + 2.0 * cx);
    let g = cross(c, hx) * (w2 - w0) + cross(c, hy) * (w3 - w1) + cross(hx, hy) * (w0 + w1 + w2 + w3);
    return 2.0 * ltc_cofactor(m, g);
}

// The cofactor matrix of M^-1 (rows [[m.x, 0, m.y], [0, 1, 0], [m.z, 0, m.w]]), |M^-1| M^-T, times g:
// (M^-1 a) x (M^-1 b) = cof(M^-1) (a x b).
fn ltc_cofactor(m: vec4<f32>, g: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(m.w * g.x - m.z * g.z, ltc_matrix_det(m) * g.y, m.x * g.z - m.y * g.x);
}

// The integral of one LTC lobe over a rectangle (ltc_quad_form_factor's arguments): its vector
// form factor horizon-clipped (ltc_horizon_clipped).
fn ltc_quad_integral(m: vec4<f32>, c: vec3<f32>, hx: vec3<f32>, hy: vec3<f32>) -> f32 {
    return ltc_horizon_clipped(ltc_quad_form_factor(m, c, hx, hy));
}

// A rectangle light's (specular, diffuse) weights at the pixel, for its centre and half axes in
// world space (hx x hy its +Z; it emits along -Z) and a pixel in front of the light (the
// caller's test), in the units of the point lights' (ltc_light_weights): times the light's
// luminance (cd/m^2) they add into the same two sums, which ltc_resolve turns into radiance.
// Each lobe's integral I over the rectangle is already over the lobe itself, so the weight is
// I pi / |M^-1|, undoing the resolve's |M^-1| / pi (docs/method.md, §9).
fn ltc_quad_weights(px: LtcPixel, centre: vec3<f32>, hx: vec3<f32>, hy: vec3<f32>) -> vec2<f32> {
    let c = ltc_light_local(px, centre);
    let x = ltc_direction_local(px, hx);
    let y = ltc_direction_local(px, hy);
    let integrals = vec2<f32>(ltc_quad_integral(px.spec, c, x, y), ltc_quad_integral(px.diff, c, x, y));
    return integrals * px.area_scale;
}

// The smallest eigenvalue mu of a symmetric matrix A, the mean q and the spread p of its
// eigenvalues (p^2 half their variance), the smallest root y of the normalised cubic (mu = q + 2 p y),
// and A - mu I divided by p, diagonal and off-diagonal (xy, xz, yz) as A's: the matrix whose null
// vector is mu's eigenvector, with entries of order 1.
struct LtcEigen {
    mu: f32,
    mean: f32,
    spread: f32,
    root: f32,
    d: vec3<f32>,
    o: vec3<f32>,
}

// The smallest eigenvalue of the symmetric matrix of diagonal d and off-diagonal o = (xy, xz,
// yz), by the trigonometric solution of its characteristic cubic (Smith 1961): for
// B = (A - q I) / p, q the mean eigenvalue, mu = q + 2 p y for the smallest root y of
// 4 y^3 - 3 y = det(B) / 2, its argument clamped into [-1, 1], so that rounding never makes it NaN
// (the negative discriminant of a general cubic solver); and (A - mu I) / p = B - 2 y I. CPU twin:
// ltc_fit::form_factor (smallest_symmetric_eigenvalue).
fn ltc_smallest_eigen(d: vec3<f32>, o: vec3<f32>) -> LtcEigen {
    let q = (d.x + d.y + d.z) / 3.0;
    let s = d - vec3<f32>(q);
    let p2 = max((dot(s, s) + 2.0 * dot(o, o)) / 6.0, 1e-37);
    let inv_p = inverseSqrt(p2);
    let b = s * inv_p;
    let c = o * inv_p;
    let det = b.x * (b.y * b.z - c.z * c.z) - c.x * (c.x * b.z - c.z * c.y) + c.y * (c.x * c.z - b.y * c.y);
    let y = ltc_cos_third_arccos(0.5 * det);
    let p = p2 * inv_p;
    return LtcEigen(q + 2.0 * p * y, q, p, y, b - vec3<f32>(2.0 * y), c);
}

// cos(arccos(x) / 3 + 2 pi / 3), the smallest root of 4 y^3 - 3 y = x, for x in [-1, 1] (clamped):
// a polynomial of degree 6 in sqrt(1 - x) (the root's branch point is x = 1), exact at x = 1,
// within 1.6e-7 (ltc_fit::form_factor::cos_third_arccos): no arccosine, no cosine.
fn ltc_cos_third_arccos(x: f32) -> f32 {
    let s = sqrt(clamp(1.0 - x, 0.0, 2.0));
    return -0.5 + s * (-0.408240583 + s * (0.055438825 + s * (-0.018297802 + s * (0.006726583 + s * (-0.001932781 + s * 0.000280376)))));
}

// adj(A) t for the symmetric matrix A of diagonal d and off-diagonal o. Where A is singular, of
// rank 2 with positive nonzero eigenvalues, adj(A) is (their product) v v^T for its unit null
// vector v: adj(A) t points along v on the side of t (one product of a matrix and a vector; no
// choice among cross products). Of order |t| for the entries of (P - mu I) / p (LtcEigen): no
// overflow, no underflow.
fn ltc_adjugate(d: vec3<f32>, o: vec3<f32>, t: vec3<f32>) -> vec3<f32> {
    let a00 = d.y * d.z - o.z * o.z;
    let a11 = d.x * d.z - o.y * o.y;
    let a22 = d.x * d.y - o.x * o.x;
    let a01 = o.y * o.z - o.x * d.z;
    let a02 = o.x * o.z - o.y * d.y;
    let a12 = o.x * o.y - d.x * o.z;
    return vec3<f32>(
        a00 * t.x + a01 * t.y + a02 * t.z,
        a01 * t.x + a11 * t.y + a12 * t.z,
        a02 * t.x + a12 * t.y + a22 * t.z,
    );
}

// The vector form factor of an ellipse transformed by one LTC lobe's M^-1 (as LtcPixel holds
// it), seen from the shading point: its centre c relative to the point and two conjugate half
// axes a, b (a disk's orthogonal radii), in the pixel's local frame, for a point in front of it
// (the caller's test), scaled so that |c| is about 1 (ltc_disk_weights does: P's entries are
// fourth powers of lengths).
// M^-1 maps the ellipse to another; the cone from the origin over it is elliptical, and its
// vector form factor lies along the cone's axis with length L1 L2 / sqrt((1 + L1^2)(1 + L2^2)),
// L1, L2 the tangents of its half angles (Heitz and Hill 2017), both from the eigen-decomposition
// of the cone's dual conic P = a a^T + b b^T - c c^T: its negative eigenvalue mu and that one's
// eigenvector, |F|^2 = mu1 mu2 / ((mu1 - mu)(mu2 - mu)) = P / (P - mu S + mu^2) for the product P and
// the sum S of the positive eigenvalues. mu mu1 mu2 = det(P) = -(a.(b x c))^2 gives whichever of mu
// and P f32 holds badly from the other: q + 2 p y holds mu to p's absolute precision, so a small
// ellipse (|mu| of order p) takes mu from it and P = -det / mu; where |mu| << p, a lobe far
// narrower than the ellipse (a sharp highlight inside a light: mu is then 1e-8 of p at roughness
// 0, and its own rounding would be all of it), P is the product of the other two roots, from y, and
// mu = -det / P. CPU twin: ltc_fit::form_factor::ellipse_vector_form_factor,
// ltc_fit::Ltc::ellipse_form_factor.
fn ltc_disk_form_factor(m: vec4<f32>, c: vec3<f32>, a: vec3<f32>, b: vec3<f32>) -> vec3<f32> {
    return ltc_axis_vector(ltc_disk_axis(m, c, a, b));
}

// ltc_disk_form_factor as an LtcAxis.
fn ltc_disk_axis(m: vec4<f32>, c: vec3<f32>, a: vec3<f32>, b: vec3<f32>) -> LtcAxis {
    let tc = ltc_transform(m, c);
    let ta = ltc_transform(m, a);
    let tb = ltc_transform(m, b);
    let d = ta * ta + tb * tb - tc * tc;
    let o = vec3<f32>(ta.x * ta.y, ta.x * ta.z, ta.y * ta.z) + vec3<f32>(tb.x * tb.y, tb.x * tb.z, tb.y * tb.z)
        - vec3<f32>(tc.x * tc.y, tc.x * tc.z, tc.y * tc.z);
    // a'.(b' x c') = |M^-1| a.(b x c): the triple product of the untransformed vectors is the
    // same for both lobes (computed once where both are inlined).
    return ltc_conic_axis(d, o, tc, ltc_matrix_det(m) * dot(a, cross(b, c)));
}

// The integral of one LTC lobe over an ellipse (ltc_disk_form_factor's arguments): its vector
// form factor horizon-clipped (ltc_horizon_clipped_polar).
fn ltc_disk_integral(m: vec4<f32>, c: vec3<f32>, a: vec3<f32>, b: vec3<f32>) -> f32 {
    return ltc_axis_clipped(ltc_disk_axis(m, c, a, b));
}

// The vector form factor of the elliptical cone of dual conic P (diagonal d, off-diagonal
// o = (xy, xz, yz)) about the transformed centre tc, of det_m = a'.(b' x c') for its transformed
// centre and half axes (ltc_disk_axis; ltc_sphere_axis writes P directly), as an LtcAxis.
fn ltc_conic_axis(d: vec3<f32>, o: vec3<f32>, tc: vec3<f32>, det_m: f32) -> LtcAxis {
    let eigen = ltc_smallest_eigen(d, o);
    let det2 = det_m * det_m;
    // The axis v (unnormalised): the eigenvector's precision does not depend on mu's.
    let v = ltc_adjugate(eigen.d, eigen.o, tc);
    // The other two roots are q + 2 p z for z^2 + y z + y^2 - 3/4 = 0 (the cubic's roots sum to 0,
    // their pairwise products to -3/4): q - p y -+ p sqrt(3 (1 - y^2)), so their sum S is
    // 2 (q - p y) and their product P (q - p y)^2 - 3 p^2 (1 - y^2), no square root.
    let p = eigen.spread;
    let y = eigen.root;
    let w = eigen.mean - p * y;
    let product = w * w - 3.0 * p * p * (1.0 - y * y);
    let sum = 2.0 * w;
    // One quotient: -det / mu where mu holds, else -det / P.
    let small = abs(eigen.mu) >= 0.01 * p;
    let other = -det2 / select(max(product, 1e-37), min(eigen.mu, -1e-37), small);
    let mu = select(other, eigen.mu, small);
    let pm = select(product, other, small);
    // |F|^2, at most 1 (0 for an ellipse seen edge-on, det_m = 0), and F's direction v / |v|.
    let f2 = select(0.0, saturate(pm / max(pm - mu * sum + mu * mu, 1e-37)), mu < 0.0);
    let len = sqrt(f2);
    return LtcAxis(v, inverseSqrt(max(dot(v, v), 1e-37)), len, 1.0 - sqrt(1.0 - len));
}

// A disk light's (specular, diffuse) weights at the pixel, for its centre and two orthogonal
// radii in world space (a x b its +Z; it emits along -Z) and a pixel in front of it (the
// caller's test), in the units of ltc_quad_weights.
fn ltc_disk_weights(px: LtcPixel, centre: vec3<f32>, a: vec3<f32>, b: vec3<f32>) -> vec2<f32> {
    // F does not change when the disk is scaled about the point: scaled to a unit distance,
    // ltc_disk_integral's products stay far from f32's range however far the light is.
    let local = ltc_light_local(px, centre);
    let k = inverseSqrt(max(dot(local, local), 1e-30));
    let c = local * k;
    let x = ltc_direction_local(px, a) * k;
    let y = ltc_direction_local(px, b) * k;
    let integrals = vec2<f32>(ltc_disk_integral(px.spec, c, x, y), ltc_disk_integral(px.diff, c, x, y));
    return integrals * px.area_scale;
}

// What turns the two sums of weights x intensity into radiance: radiance =
// specular x S_spec + diffuse_color x diffuse x S_diff, with diffuse_color the base colour x
// (1 - metallic). specular = (F0 n_D + (1 - F0) f_D) |M_s^-1| / pi, diffuse = n_d |M_d^-1| / pi.
struct LtcResolve {
    specular: vec3<f32>,
    diffuse: f32,
}

// The resolve factors at normal n, view v, perceptual roughness r and specular colour f0
// (mix(vec3(0.04), base_color, metallic) for glTF's metallic-roughness materials).
fn ltc_resolve(n: vec3<f32>, v: vec3<f32>, roughness: f32, f0: vec3<f32>) -> LtcResolve {
    let nv = ltc_n_dot_v(n, v);
    let ls = ltc_specular(roughness, nv);
    let ld = ltc_diffuse(roughness, nv);
    let scale = f0 * ls.magnitude + (vec3<f32>(1.0) - f0) * ls.fresnel;
    return LtcResolve(scale * (ltc_det(ls) / LTC_PI), ld.magnitude * ltc_det(ld) / LTC_PI);
}

// ---- Sphere and tube lights: the silhouette seen from the shading point ----

// A unit vector orthogonal to the unit w, with (t, w x t) a right-handed basis about it (Duff et
// al. 2017): ltc_tangent's fallback, and every basis the crate's shaders build about a direction
// (the BRDF's sampled half vectors, the cells of spheres and tubes, the emitters' billboards).
fn ltc_orthonormal(w: vec3<f32>) -> vec3<f32> {
    let sign = select(-1.0, 1.0, w.z >= 0.0);
    let a = -1.0 / (sign + w.z);
    let b = w.x * w.y * a;
    return vec3<f32>(1.0 + sign * w.x * w.x * a, sign * b, -sign * w.x);
}

// A sphere's vector form factors, one per lobe, before the horizon: what ltc_sphere_weights
// clips, and ltc_tube_weights adds to its cylinder's.
struct LtcFormFactors {
    spec: LtcAxis,
    diff: LtcAxis,
}

// The vector form factor of a broad lobe (M^-1 as LtcPixel holds it, of determinant det) over
// the circular cone about the unit direction w with 1 - cos(half angle) = k, taken as the circular
// cone about M^-1 w of the solid angle the cone's is mapped to at its axis: the map's Jacobian
// there is det / |M^-1 w|^3, and a cone of solid angle 2 pi k' has |F| = sin^2 = k' (2 - k'). Exact
// for a small cone; for the diffuse lobe, which M^-1 distorts little, within 1 % (relL1 over
// roughness, view and placement; docs/method.md, §10), at a small part of ltc_sphere_axis's
// cost; as an LtcAxis. CPU twin: ltc_render::cpu::cone_form_factor.
fn ltc_cone_axis(m: vec4<f32>, w: vec3<f32>, k: f32) -> LtcAxis {
    let u = ltc_transform(m, w);
    let inv_len = inverseSqrt(dot(u, u));
    let det = ltc_matrix_det(m);
    let k2 = min(k * det * inv_len * inv_len * inv_len, 1.0);
    return LtcAxis(u, inv_len, k2 * (2.0 - k2), k2);
}

// The vector form factor of one lobe (M^-1 as LtcPixel holds it) over a sphere's cone, about the
// unit direction w to its centre, of half angle s with tan(s)^2 = t2: the cone over the disk
// facing the point at unit distance, of radius tan(s) (the silhouette disk, moved along the cone:
// the same directions, so the same integral), whose dual conic a a^T + b b^T - w w^T is
// t2 I - (1 + t2) w w^T for any orthogonal radii a, b (a a^T + b b^T = t2 (I - w w^T)). Transformed,
// P = t2 M M^T - (1 + t2) (M w)(M w)^T, M M^T of diagonal (m.x^2 + m.y^2, 1, m.z^2 + m.w^2) and
// off-diagonal xz m.x m.z + m.y m.w, and a'.(b' x w') = |M| t2: ltc_disk_form_factor's result
// for that disk, no basis built; as an LtcAxis. CPU twin: ltc_render::cpu::sphere_cone_form_factor.
fn ltc_sphere_axis(m: vec4<f32>, w: vec3<f32>, t2: f32) -> LtcAxis {
    let tc = ltc_transform(m, w);
    let k = 1.0 + t2;
    let d = t2 * vec3<f32>(m.x * m.x + m.y * m.y, 1.0, m.z * m.z + m.w * m.w) - k * (tc * tc);
    let o = vec3<f32>(0.0, t2 * (m.x * m.z + m.y * m.w), 0.0) - k * vec3<f32>(tc.x * tc.y, tc.x * tc.z, tc.y * tc.z);
    return ltc_conic_axis(d, o, tc, ltc_matrix_det(m) * t2);
}

// A sphere light's vector form factors for its centre `local` in the pixel's local frame and its
// radius r, for a point outside it (the caller's test): the sphere covers the cone of half angle s,
// sin(s)^2 = r^2 / d^2 = x; the specular lobe's over it is ltc_sphere_axis's (tan(s)^2 =
// x / (1 - x)), the diffuse lobe's ltc_cone_axis's (1 - cos(s) = x / (1 + sqrt(1 - x)),
// without cancellation for a small sphere). CPU twin: ltc_render::cpu::sphere_form_factors.
fn ltc_sphere_form_factors(px: LtcPixel, local: vec3<f32>, r: f32) -> LtcFormFactors {
    // d^2 written out as the light sample writes it (shading.wgsl's ltc_light_sample), so that a
    // sphere's is the sample's.
    let inv_d = inverseSqrt(max(local.x * local.x + local.y * local.y + local.z * local.z, 1e-30));
    let w = local * inv_d;
    let x = min(r * r * (inv_d * inv_d), 1.0);
    let y = max(1.0 - x, 1e-30);
    // x / y and x / (1 + sqrt(y)) from one reciprocal.
    let e = 1.0 + sqrt(y);
    let q = x / (y * e);
    let t2 = q * e;
    let k = q * y;
    return LtcFormFactors(ltc_sphere_axis(px.spec, w, t2), ltc_cone_axis(px.diff, w, k));
}

// A sphere light's (specular, diffuse) weights at the pixel, for its centre in world space and
// its radius, in the units of ltc_quad_weights (times its luminance, cd/m^2).
fn ltc_sphere_weights(px: LtcPixel, centre: vec3<f32>, radius: f32) -> vec2<f32> {
    let f = ltc_sphere_form_factors(px, ltc_light_local(px, centre), radius);
    return vec2<f32>(ltc_axis_clipped(f.spec), ltc_axis_clipped(f.diff)) * px.area_scale;
}

// A tube light's (specular, diffuse) weights at the pixel: the capsule of centre `centre`, half
// axis h (the cylinder's half length along its axis) and radius r, in the units of
// ltc_quad_weights, for a point outside it (the caller's test). What the point sees is the
// cylinder's silhouette and the two caps' outer halves. The silhouette is the cone over the
// rectangle in the plane of the axis facing the point, of half axes h and r d / sqrt(d^2 - r^2)
// across it (d the point's distance to the axis: the planes tangent to the cylinder through the
// point cut that plane at that distance from the axis), exact between the caps; each cap is half
// of its sphere's cone (the plane through the point and the rectangle's end cuts the cone along
// its axis), taken as half of the sphere's vector form factor. Form factors add: each lobe's is
// the rectangle's plus half of each sphere's, horizon-clipped once, as one shape. Within the
// cylinder's extension beyond an end (d < r) the point sees the near cap's sphere whole, the
// cylinder and the far cap behind it: there the rectangle has no width and the near sphere counts
// whole, and around that region the weights go over to those of the side view
// (ltc_tube_end_on). A tube of length 0 is its sphere; a thin one tends to a line light of width
// 2r facing the point (Heitz and Hill 2017). Where the point is near the axis' line beyond an end,
// d is taken as at least r sqrt(2) in the rectangle's width, so that it stays no wider than its
// sphere's silhouette. CPU twin: ltc_render::cpu::capsule_ltc_sums.
fn ltc_tube_weights(px: LtcPixel, centre: vec3<f32>, half_axis: vec3<f32>, radius: f32) -> vec2<f32> {
    let c = ltc_light_local(px, centre);
    let h = ltc_direction_local(px, half_axis);
    // c x h is |h| d long, across the axis in the plane facing the point.
    let across = cross(c, h);
    let q = dot(across, across);
    let hh = dot(h, h);
    let rr = radius * radius * hh;
    let w = ltc_tube_end_on(q, hh, rr, dot(c, h));
    let y = across * (w.x * radius * inverseSqrt(max(q - rr, max(0.5 * q, 1e-30))));
    // The rectangle's form factors before the caps': in the other order the compiler keeps more
    // of the caps' work live, and the kernel with every area type needs more registers (navi31
    // clustered 84 -> 96 VGPRs, vega10 84 -> 128; docs/measurements.md, 2026-12-22).
    let body_spec = ltc_quad_form_factor(px.spec, c, h, y);
    let body_diff = ltc_quad_form_factor(px.diff, c, h, y);
    let ends = ltc_sphere_form_factors(px, c + h, radius);
    let starts = ltc_sphere_form_factors(px, c - h, radius);
    let end_share = 0.5 + w.y;
    let start_share = 0.5 - w.y;
    let spec = ltc_horizon_clipped(body_spec + end_share * ltc_axis_vector(ends.spec) + start_share * ltc_axis_vector(starts.spec));
    let diff = ltc_horizon_clipped(body_diff + end_share * ltc_axis_vector(ends.diff) + start_share * ltc_axis_vector(starts.diff));
    return vec2<f32>(spec, diff) * px.area_scale;
}

// How a tube's point sees its ends, for a point at |c x h|^2 = q (hh = |h|^2, rr = r^2 hh,
// ch = c.h): the factor on its rectangle's width, and what the near cap's share of its sphere
// gains over 1/2 and the far one's loses (+ for the end at c + h, - for the start at c - h).
// Beyond an end, within the cylinder's extension (the point's distance to the axis d <= r), the
// point sees the near cap whole, the cylinder and the far cap behind it: (0, 1/2); where it sees
// the cylinder's side, (1, 0). Between, the end-on part is the product of two ramps, one linear
// in d^2 from d = r to r sqrt(3), one linear in the distance a beyond the end from 0 to r, so that
// nothing jumps at the end's plane, where the cylinder's side comes into view. (1, 0) for a tube of length 0. CPU twin:
// ltc_render::cpu::tube_end_on.
fn ltc_tube_end_on(q: f32, hh: f32, rr: f32, ch: f32) -> vec2<f32> {
    // 1 / (r |h|) once: (d^2 - r^2) / (2 r^2) = (q - rr) / (2 rr), a / r = (|c.h| - hh) / (r |h|).
    let k = inverseSqrt(max(rr, 1e-30));
    let across = saturate((q - rr) * (0.5 * k * k));
    let beyond = saturate((abs(ch) - hh) * k);
    let end_on = beyond * (1.0 - across);
    return vec2<f32>(1.0 - end_on, select(-0.5, 0.5, ch < 0.0) * end_on);
}
