// The lighting pass: per pixel, the loop over the lights, written once. The pipeline-overridable
// LIGHT_LOOP picks where the lights come from (every light of a batch, or the pixel's cluster)
// and SHADING_MODE (shading.wgsl) what each light adds. The two per-pixel sums are added into
// the storage buffer that the resolve reads.

override LIGHT_LOOP: u32 = LOOP_BRUTE_FORCE;

// Group 2, the frame's sums, two vec4 per pixel:
// [specular sum (rgb, 0), diffuse sum (rgb, lights in the pixel's cluster, or 0)].
@group(2) @binding(0) var<storage, read_write> sums: array<vec4<f32>>;

// Group 3, the light list. The brute-force loop reads one batch per dispatch, bound as a
// uniform array (BATCH_SIZE lights at a dynamic offset into the light buffer): every invocation
// reads the same light, which uniform (constant-cache) loads broadcast. The clustered loop
// reads the cluster lists of light_assign.wgsl and the whole light buffer.
struct Batch {
    // Index of the batch's first light in the whole list (the binding starts there).
    first: u32,
    count: u32,
    _pad0: u32,
    _pad1: u32,
}

@group(3) @binding(0) var<uniform> batch_lights: array<Light, BATCH_SIZE>;
@group(3) @binding(1) var<uniform> batch: Batch;
@group(3) @binding(2) var<uniform> grid: ClusterGrid;
@group(3) @binding(3) var<storage, read> all_lights: array<Light>;
@group(3) @binding(4) var<storage, read> cluster_counts: array<u32>;
@group(3) @binding(5) var<storage, read> cluster_offsets: array<u32>;
@group(3) @binding(6) var<storage, read> cluster_indices: array<u32>;

fn pixel_index(p: vec2<u32>) -> u32 {
    return 2u * (p.x + p.y * frame.size.x);
}

// The pixel's lights: indices [first, end) of `light_at`.
struct LightRange {
    first: u32,
    end: u32,
}

fn pixel_lights(p: vec2<u32>, s: Surface) -> LightRange {
    if LIGHT_LOOP == LOOP_CLUSTERED {
        let depth = dot(s.position - frame.camera_pos.xyz, frame.forward.xyz);
        let c = pixel_cluster(grid, p, depth);
        let first = cluster_offsets[c];
        return LightRange(first, min(first + cluster_counts[c], grid.limits.x));
    }
    return LightRange(0u, min(batch.count, BATCH_SIZE));
}

fn light_at(i: u32) -> Light {
    if LIGHT_LOOP == LOOP_CLUSTERED {
        return all_lights[cluster_indices[i]];
    }
    return batch_lights[i];
}

// Whether a light reaches the point: in front of its horizon (the LTC lobe leaks below it) and
// within its range window.
fn reaches(s: LightSample, light: Light) -> bool {
    return s.n_dot_l > 0.0 && !out_of_range(s.d2, light.intensity.w);
}

// The term of a light that reaches the point, with its range window.
fn add_reached(px: ShadingPoint, s: LightSample, light: Light, acc: ptr<function, Sums>) {
    var w = s;
    w.window = range_window(s.d2, light.intensity.w);
    shade_light(px, w, light.intensity.xyz, acc);
}

// Lights fetched together: the group's loads issue at once, its lights' geometry and tests are
// computed before any branch, and the loop's own scalar work is shared by the group.
const LIGHT_GROUP: u32 = 4u;

@compute @workgroup_size(8, 8, 1)
fn lighting(@builtin(global_invocation_id) gid: vec3<u32>) {
    let p = gid.xy;
    let s = pixel_surface(p);
    if !s.covered {
        return;
    }
    let lights = pixel_lights(p, s);
    let px = shading_point(s);
    var acc = Sums(vec3<f32>(0.0), vec3<f32>(0.0));
    var i = lights.first;
    for (; i + LIGHT_GROUP <= lights.end; i += LIGHT_GROUP) {
        var group: array<Light, LIGHT_GROUP>;
        var samples: array<LightSample, LIGHT_GROUP>;
        var reached: array<bool, LIGHT_GROUP>;
        for (var k = 0u; k < LIGHT_GROUP; k++) {
            group[k] = light_at(i + k);
            samples[k] = light_sample(px, group[k].position_range.xyz);
            reached[k] = reaches(samples[k], group[k]);
        }
        for (var k = 0u; k < LIGHT_GROUP; k++) {
            if reached[k] {
                add_reached(px, samples[k], group[k], &acc);
            }
        }
    }
    for (; i < lights.end; i++) {
        let light = light_at(i);
        let sample = light_sample(px, light.position_range.xyz);
        if reaches(sample, light) {
            add_reached(px, sample, light, &acc);
        }
    }
    // Brute force adds one batch per dispatch; the clustered loop adds once into cleared sums.
    let o = pixel_index(p);
    let tested = select(0.0, f32(lights.end - lights.first), LIGHT_LOOP == LOOP_CLUSTERED);
    sums[o] += vec4<f32>(acc.spec, 0.0);
    sums[o + 1u] += vec4<f32>(acc.diff, tested);
}
