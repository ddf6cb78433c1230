// Per-pixel set-up and per-light terms of the three shading modes, shared by the brute-force
// (accumulate.wgsl) and the clustered (clustered.wgsl) light loops. Needs frame.wgsl,
// brdf.wgsl, ltc.wgsl and lights.wgsl before it; declares no bindings.
//
// LTC mode (Eq. 27): sums of E_i max(0, w.z)/(w.w)^2 for w = M^-1 R l_i, specular and diffuse.
// With L = p_light - p unnormalized and d = |L|, E_i = I/d^2 and w = M^-1 R L:
//   E_i max(0, w_u.z)/(w_u.w_u)^2 (w_u = w/d) = I d max(0, w.z)/(w.w)^2.
// The determinants, 1/pi, magnitudes and albedo are applied once per pixel in the resolve pass.
// BRDF mode (Eq. 28): sums of f_spec E_i (n.l_i) and (f_d / c) E_i (n.l_i).
// Floor: the sum of E_i max(n.l_i, 0) alone, the cheapest possible light loop.
// Every E_i carries the range window of KHR_lights_punctual where the light has a range.

fn pixel_index(p: vec2<u32>) -> u32 {
    return 2u * (p.x + p.y * frame.size.x);
}

// The LTC set-up of a pixel: rows 0 and 2 of M^-1 R as world-space vectors, for both lobes;
// row 1 is t2 for both.
struct LtcPixel {
    position: vec3<f32>,
    n: vec3<f32>,
    t2: vec3<f32>,
    s0: vec3<f32>,
    s2: vec3<f32>,
    d0: vec3<f32>,
    d2: vec3<f32>,
}

fn ltc_pixel(s: Surface) -> LtcPixel {
    let n = s.normal;
    let nv = shading_n_dot_v(s);
    let t1 = tangent_t1(n, s.view);
    let ls = ltc_specular(s.roughness, nv);
    let ld = ltc_diffuse(s.roughness, nv);
    return LtcPixel(
        s.position, n, cross(n, t1),
        ls.m.x * t1 + ls.m.y * n, ls.m.z * t1 + ls.m.w * n,
        ld.m.x * t1 + ld.m.y * n, ld.m.z * t1 + ld.m.w * n,
    );
}

fn ltc_add_light(px: LtcPixel, light: Light, acc: ptr<function, Sums>) {
    let l = light.position_range.xyz - px.position;
    let d2 = dot(l, l);
    if dot(px.n, l) <= 0.0 || out_of_range(d2, light.position_range.w) {
        return;
    }
    let y = dot(px.t2, l);
    let y2 = y * y;
    let k = light.intensity.xyz * (sqrt(d2) * range_window(d2, light.position_range.w));
    let sx = dot(px.s0, l);
    let sz = max(dot(px.s2, l), 0.0);
    let ws = sx * sx + y2 + sz * sz;
    (*acc).spec += k * (sz / (ws * ws));
    let dx = dot(px.d0, l);
    let dz = max(dot(px.d2, l), 0.0);
    let wd = dx * dx + y2 + dz * dz;
    (*acc).diff += k * (dz / (wd * wd));
}

// The BRDF set-up of a pixel.
struct BrdfPixel {
    position: vec3<f32>,
    n: vec3<f32>,
    v: vec3<f32>,
    nv: f32,
    roughness: f32,
    alpha: f32,
    f0: vec3<f32>,
}

fn brdf_pixel(s: Surface) -> BrdfPixel {
    return BrdfPixel(
        s.position, s.normal, s.view, shading_n_dot_v(s), s.roughness,
        alpha_from_roughness(s.roughness), mix(vec3<f32>(0.04), s.base_color, s.metallic),
    );
}

fn brdf_add_light(px: BrdfPixel, light: Light, acc: ptr<function, Sums>) {
    let l_raw = light.position_range.xyz - px.position;
    let d2 = dot(l_raw, l_raw);
    if out_of_range(d2, light.position_range.w) {
        return;
    }
    let inv_d = inverseSqrt(d2);
    let l = l_raw * inv_d;
    let nl = dot(px.n, l);
    if nl <= 0.0 {
        return;
    }
    let h = normalize(px.v + l);
    let nh = clamp(dot(px.n, h), 0.0, 1.0);
    let lh = clamp(dot(l, h), 0.0, 1.0);
    let e = light.intensity.xyz * (inv_d * inv_d * nl * range_window(d2, light.position_range.w));
    let dv = d_ggx(nh, cross(px.n, h), px.alpha) * v_smith_ggx_correlated(px.nv, nl, px.alpha);
    (*acc).spec += e * dv * fresnel_schlick(px.f0, lh);
    (*acc).diff += e * diffuse_burley(px.nv, nl, lh, px.roughness);
}

fn floor_add_light(position: vec3<f32>, n: vec3<f32>, light: Light, acc: ptr<function, Sums>) {
    let l = light.position_range.xyz - position;
    let d2 = dot(l, l);
    if out_of_range(d2, light.position_range.w) {
        return;
    }
    let inv_d = inverseSqrt(d2);
    (*acc).diff += light.intensity.xyz
        * (max(dot(n, l), 0.0) * inv_d * inv_d * inv_d * range_window(d2, light.position_range.w));
}
