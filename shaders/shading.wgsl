// The three shading modes: per-pixel set-up and the term one light adds (docs/method.md, §4
// and §5). The lighting loop (lighting.wgsl) calls `shading_point` once per pixel and
// `shade_light` once per light that reaches the point; the mode is the pipeline-overridable
// SHADING_MODE, so each pipeline compiles one mode's code only. No bindings of its own.
//
// LTC (Eq. 27): sums of E_i max(0, w.z)/(w.w)^2 for w = M^-1 R l_i, specular and diffuse.
// With L = p_light - p unnormalized and d = |L|, E_i = I/d^2 and w = M^-1 R L:
//   E_i max(0, w_u.z)/(w_u.w_u)^2 (w_u = w/d) = I d max(0, w.z)/(w.w)^2.
// The determinants, 1/pi, magnitudes and albedo are applied once per pixel by the resolve.
// BRDF (Eq. 28): sums of f_spec E_i (n.l_i) and (f_d / c) E_i (n.l_i).
// Floor: the sum of E_i max(n.l_i, 0) alone, the cheapest possible light loop.

override SHADING_MODE: u32 = MODE_LTC;

// The LTC set-up of a pixel: rows 0 and 2 of M^-1 R as world-space vectors, for both lobes;
// row 1 is t2 for both.
struct LtcPixel {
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
        cross(n, t1),
        ls.m.x * t1 + ls.m.y * n, ls.m.z * t1 + ls.m.w * n,
        ld.m.x * t1 + ld.m.y * n, ld.m.z * t1 + ld.m.w * n,
    );
}

// One light's LTC terms (Eq. 27), for its colour x intensity in candela.
fn ltc_light(px: LtcPixel, s: LightSample, intensity: vec3<f32>, acc: ptr<function, Sums>) {
    let l = s.l;
    let y = dot(px.t2, l);
    let y2 = y * y;
    let k = intensity * (sqrt(s.d2) * s.window);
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
    v: vec3<f32>,
    nv: f32,
    roughness: f32,
    alpha: f32,
    f0: vec3<f32>,
}

fn brdf_pixel(s: Surface) -> BrdfPixel {
    return BrdfPixel(
        s.view, shading_n_dot_v(s), s.roughness, alpha_from_roughness(s.roughness),
        mix(vec3<f32>(0.04), s.base_color, s.metallic),
    );
}

// One light's exact BRDF terms (Eq. 28), specular and diffuse / c.
fn brdf_light(px: BrdfPixel, n: vec3<f32>, s: LightSample, intensity: vec3<f32>, acc: ptr<function, Sums>) {
    let inv_d = inverseSqrt(s.d2);
    let l = s.l * inv_d;
    let nl = s.n_dot_l * inv_d;
    let h = normalize(px.v + l);
    let nh = clamp(dot(n, h), 0.0, 1.0);
    let lh = clamp(dot(l, h), 0.0, 1.0);
    let irradiance = intensity * (inv_d * inv_d * nl * s.window);
    let dv = d_ggx(nh, cross(n, h), px.alpha) * v_smith_ggx_correlated(px.nv, nl, px.alpha);
    (*acc).spec += irradiance * dv * fresnel_schlick(px.f0, lh);
    (*acc).diff += irradiance * diffuse_burley(px.nv, nl, lh, px.roughness);
}

// One light's floor term, E n.l, into the diffuse sum.
fn floor_light(s: LightSample, intensity: vec3<f32>, acc: ptr<function, Sums>) {
    let inv_d = inverseSqrt(s.d2);
    (*acc).diff += intensity * (s.n_dot_l * inv_d * inv_d * inv_d * s.window);
}

// A pixel as every mode shades it: the position and normal the loop needs, and the set-up of
// SHADING_MODE (the other mode's fields stay unused and are compiled out).
struct ShadingPoint {
    position: vec3<f32>,
    n: vec3<f32>,
    ltc: LtcPixel,
    brdf: BrdfPixel,
}

fn shading_point(s: Surface) -> ShadingPoint {
    var px: ShadingPoint;
    px.position = s.position;
    px.n = s.normal;
    if SHADING_MODE == MODE_LTC {
        px.ltc = ltc_pixel(s);
    } else if SHADING_MODE == MODE_BRDF {
        px.brdf = brdf_pixel(s);
    }
    return px;
}

// The term of one light that reaches the point (n.L > 0, within its range), for its colour x
// intensity in candela.
fn shade_light(px: ShadingPoint, s: LightSample, intensity: vec3<f32>, acc: ptr<function, Sums>) {
    switch SHADING_MODE {
        case MODE_LTC: { ltc_light(px.ltc, s, intensity, acc); }
        case MODE_BRDF: { brdf_light(px.brdf, px.n, s, intensity, acc); }
        case MODE_FLOOR, default: { floor_light(s, intensity, acc); }
    }
}
