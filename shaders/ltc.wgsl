// LTC tables and their lookup; CPU twin: LtcTable::lookup in ltc-fit/src/table.rs.
// Each table is N_R x N_T nodes of two vec4 in interpolation form:
//   (m00, m02, m20', m22'), (magnitude, fresnel, 0, 0), flat index a + N_R * t,
// where row 2 of the specular M^-1 is divided by alpha at the node (alpha-factored form).

struct LtcTableInfo {
    // n_roughness, n_theta, specular_alpha_factored (1 or 0), diffuse offset in vec4s
    dims: vec4<u32>,
    // alpha_min of the specular table
    params: vec4<f32>,
}

@group(1) @binding(0) var<uniform> ltc_info: LtcTableInfo;
@group(1) @binding(1) var<storage, read> ltc_nodes: array<vec4<f32>>;

// An interpolated LTC: M^-1 rows [[m.x, 0, m.y], [0, 1, 0], [m.z, 0, m.w]].
struct LtcSample {
    m: vec4<f32>,
    magnitude: f32,
    fresnel: f32,
}

// Bilinear lookup of one table (base: its first vec4), at roughness r and view cosine c.
fn ltc_lookup(base: u32, roughness: f32, cos_theta: f32, alpha_factored: bool) -> LtcSample {
    let nr = ltc_info.dims.x;
    let nt = ltc_info.dims.y;
    let r = clamp(roughness, 0.0, 1.0);
    let c = clamp(cos_theta, 0.0, 1.0);
    let u = clamp(r * f32(nr - 1u), 0.0, f32(nr - 1u));
    let v = clamp(sqrt(1.0 - c) * f32(nt - 1u), 0.0, f32(nt - 1u));
    let a0 = min(u32(floor(u)), nr - 2u);
    let t0 = min(u32(floor(v)), nt - 2u);
    let fa = u - f32(a0);
    let ft = v - f32(t0);
    let i00 = base + 2u * (a0 + nr * t0);
    let i10 = i00 + 2u;
    let i01 = i00 + 2u * nr;
    let i11 = i01 + 2u;
    let m_lo = mix(ltc_nodes[i00], ltc_nodes[i10], fa);
    let m_hi = mix(ltc_nodes[i01], ltc_nodes[i11], fa);
    let k_lo = mix(ltc_nodes[i00 + 1u], ltc_nodes[i10 + 1u], fa);
    let k_hi = mix(ltc_nodes[i01 + 1u], ltc_nodes[i11 + 1u], fa);
    var m = mix(m_lo, m_hi, ft);
    let k = mix(k_lo, k_hi, ft);
    if alpha_factored {
        let a = max(r * r, ltc_info.params.x);
        m = vec4<f32>(m.x, m.y, m.z * a, m.w * a);
    }
    return LtcSample(m, k.x, k.y);
}

fn ltc_specular(roughness: f32, cos_theta: f32) -> LtcSample {
    return ltc_lookup(0u, roughness, cos_theta, ltc_info.dims.z == 1u);
}

fn ltc_diffuse(roughness: f32, cos_theta: f32) -> LtcSample {
    return ltc_lookup(ltc_info.dims.w, roughness, cos_theta, false);
}

// |M^-1| of an interpolated LTC.
fn ltc_det(s: LtcSample) -> f32 {
    return s.m.x * s.m.w - s.m.y * s.m.z;
}
