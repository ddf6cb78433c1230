// The accumulation pass: per pixel, add one batch of lights into the two per-pixel sums.
// Composed after frame.wgsl, brdf.wgsl, ltc.wgsl and lights.wgsl.
//
// LTC mode (Eq. 27): sums of E_i max(0, w.z)/(w.w)^2 for w = M^-1 R l_i, specular and diffuse.
// With L = p_light - p unnormalized and d = |L|, E_i = I/d^2 and w = M^-1 R L:
//   E_i max(0, w_u.z)/(w_u.w_u)^2 (w_u = w/d) = I d max(0, w.z)/(w.w)^2.
// The determinants, 1/pi, magnitudes and albedo are applied once per pixel in the resolve pass.
// BRDF mode (Eq. 28): sums of f_spec E_i (n.l_i) and (f_d / c) E_i (n.l_i).
// Floor: the sum of E_i max(n.l_i, 0) alone, the cheapest possible light loop.

fn pixel_index(p: vec2<u32>) -> u32 {
    return 2u * (p.x + p.y * frame.size.x);
}

@compute @workgroup_size(8, 8, 1)
fn accumulate_ltc(@builtin(global_invocation_id) gid: vec3<u32>) {
    let p = gid.xy;
    if p.x >= frame.size.x || p.y >= frame.size.y {
        return;
    }
    let s = load_surface(p);
    if !s.covered {
        return;
    }
    let n = s.normal;
    let nv = shading_n_dot_v(s);
    let t1 = tangent_t1(n, s.view);
    let t2 = cross(n, t1);
    let ls = ltc_specular(s.roughness, nv);
    let ld = ltc_diffuse(s.roughness, nv);
    // Rows 0 and 2 of M^-1 R, as world-space vectors; row 1 is t2 for both lobes.
    let s0 = ls.m.x * t1 + ls.m.y * n;
    let s2 = ls.m.z * t1 + ls.m.w * n;
    let d0 = ld.m.x * t1 + ld.m.y * n;
    let d2 = ld.m.z * t1 + ld.m.w * n;
    var spec = vec3<f32>(0.0);
    var diff = vec3<f32>(0.0);
    for (var i = 0u; i < batch.count; i++) {
        let light = lights[i];
        let l = light.position_range.xyz - s.position;
        if dot(n, l) <= 0.0 {
            continue;
        }
        let y = dot(t2, l);
        let y2 = y * y;
        let k = light.intensity.xyz * length(l);
        let sx = dot(s0, l);
        let sz = max(dot(s2, l), 0.0);
        let ws = sx * sx + y2 + sz * sz;
        spec += k * (sz / (ws * ws));
        let dx = dot(d0, l);
        let dz = max(dot(d2, l), 0.0);
        let wd = dx * dx + y2 + dz * dz;
        diff += k * (dz / (wd * wd));
    }
    let o = pixel_index(p);
    sums[o] += vec4<f32>(spec, 0.0);
    sums[o + 1u] += vec4<f32>(diff, 0.0);
}

@compute @workgroup_size(8, 8, 1)
fn accumulate_brdf(@builtin(global_invocation_id) gid: vec3<u32>) {
    let p = gid.xy;
    if p.x >= frame.size.x || p.y >= frame.size.y {
        return;
    }
    let s = load_surface(p);
    if !s.covered {
        return;
    }
    let n = s.normal;
    let v = s.view;
    let nv = shading_n_dot_v(s);
    let alpha = alpha_from_roughness(s.roughness);
    let f0 = mix(vec3<f32>(0.04), s.base_color, s.metallic);
    var spec = vec3<f32>(0.0);
    var diff = vec3<f32>(0.0);
    for (var i = 0u; i < batch.count; i++) {
        let light = lights[i];
        let l_raw = light.position_range.xyz - s.position;
        let inv_d = inverseSqrt(dot(l_raw, l_raw));
        let l = l_raw * inv_d;
        let nl = dot(n, l);
        if nl <= 0.0 {
            continue;
        }
        let h = normalize(v + l);
        let nh = clamp(dot(n, h), 0.0, 1.0);
        let lh = clamp(dot(l, h), 0.0, 1.0);
        let e = light.intensity.xyz * (inv_d * inv_d * nl);
        let dv = d_ggx(nh, cross(n, h), alpha) * v_smith_ggx_correlated(nv, nl, alpha);
        spec += e * dv * fresnel_schlick(f0, lh);
        diff += e * diffuse_burley(nv, nl, lh, s.roughness);
    }
    let o = pixel_index(p);
    sums[o] += vec4<f32>(spec, 0.0);
    sums[o + 1u] += vec4<f32>(diff, 0.0);
}

@compute @workgroup_size(8, 8, 1)
fn accumulate_floor(@builtin(global_invocation_id) gid: vec3<u32>) {
    let p = gid.xy;
    if p.x >= frame.size.x || p.y >= frame.size.y {
        return;
    }
    let s = load_surface(p);
    if !s.covered {
        return;
    }
    let n = s.normal;
    var diff = vec3<f32>(0.0);
    for (var i = 0u; i < batch.count; i++) {
        let light = lights[i];
        let l = light.position_range.xyz - s.position;
        let inv_d = inverseSqrt(dot(l, l));
        diff += light.intensity.xyz * (max(dot(n, l), 0.0) * inv_d * inv_d * inv_d);
    }
    sums[pixel_index(p) + 1u] += vec4<f32>(diff, 0.0);
}
