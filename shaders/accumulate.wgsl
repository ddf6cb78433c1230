// The brute-force accumulation pass: per pixel, add one batch of lights into the two per-pixel
// sums (the chapter's loop over every light). Composed after frame.wgsl, brdf.wgsl, ltc.wgsl,
// lights.wgsl, shading.wgsl and batch.wgsl.

fn store_sums(p: vec2<u32>, acc: Sums) {
    let o = pixel_index(p);
    sums[o] += vec4<f32>(acc.spec, 0.0);
    sums[o + 1u] += vec4<f32>(acc.diff, 0.0);
}

@compute @workgroup_size(8, 8, 1)
fn accumulate_ltc(@builtin(global_invocation_id) gid: vec3<u32>) {
    let p = gid.xy;
    let s = pixel_surface(p);
    if !s.covered {
        return;
    }
    let px = ltc_pixel(s);
    var acc = Sums(vec3<f32>(0.0), vec3<f32>(0.0));
    for (var i = 0u; i < batch.count; i++) {
        ltc_add_light(px, lights[i], &acc);
    }
    store_sums(p, acc);
}

@compute @workgroup_size(8, 8, 1)
fn accumulate_brdf(@builtin(global_invocation_id) gid: vec3<u32>) {
    let p = gid.xy;
    let s = pixel_surface(p);
    if !s.covered {
        return;
    }
    let px = brdf_pixel(s);
    var acc = Sums(vec3<f32>(0.0), vec3<f32>(0.0));
    for (var i = 0u; i < batch.count; i++) {
        brdf_add_light(px, lights[i], &acc);
    }
    store_sums(p, acc);
}

@compute @workgroup_size(8, 8, 1)
fn accumulate_floor(@builtin(global_invocation_id) gid: vec3<u32>) {
    let p = gid.xy;
    let s = pixel_surface(p);
    if !s.covered {
        return;
    }
    var acc = Sums(vec3<f32>(0.0), vec3<f32>(0.0));
    for (var i = 0u; i < batch.count; i++) {
        floor_add_light(s.position, s.normal, lights[i], &acc);
    }
    store_sums(p, acc);
}
