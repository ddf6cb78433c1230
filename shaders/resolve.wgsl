// The resolve pass (full-screen): turns the per-pixel sums into radiance.
//
// LTC mode (Eq. 27): L = (F0 n_D + (1 - F0) f_D) |M_s^-1|/pi S_spec + c n_d |M_d^-1|/pi S_diff.
// BRDF mode (Eq. 28): L = S_spec + c S_diff.  Floor: L = S_diff.
// Emissive is added, then exposure and the tone map for the display target.

#import ltc_render::constants::{MODE_BRDF, MODE_FLOOR, VIEW_LIGHT_COUNT, VIEW_SPECULAR, VIEW_DIFFUSE, VIEW_FULL, HALF_MAX}
#import ltc_render::frame::{frame, Surface, load_surface}
#import ltc_render::ltc::ltc_resolve
#import ltc_render::tonemap::tonemap

struct Resolve {
    // mode, view, tone map, 0
    flags: vec4<u32>,
    // exposure (a linear scale), light count shown white by the light-count view, the largest
    // radiance the radiance target holds (saturated there: an f32's or a half float's), 0
    params: vec4<f32>,
}

@group(2) @binding(0) var<uniform> resolve: Resolve;
@group(2) @binding(1) var<storage, read> sums: array<vec4<f32>>;

struct VertexOut {
    @builtin(position) position: vec4<f32>,
}

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> VertexOut {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return VertexOut(vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0));
}

struct Targets {
    @location(0) radiance: vec4<f32>,
    @location(1) display: vec4<f32>,
}

// A sum as a finite number: +inf becomes the largest finite f32.
fn saturated(sum: vec3<f32>) -> vec3<f32> {
    return min(sum, vec3<f32>(3.4028235e38));
}

// Specular and diffuse radiance of a pixel from its sums.
fn resolve_lobes(s: Surface, spec_sum: vec3<f32>, diff_sum: vec3<f32>, mode: u32) -> array<vec3<f32>, 2> {
    let c = s.base_color * (1.0 - s.metallic);
    if mode == MODE_BRDF {
        return array<vec3<f32>, 2>(spec_sum, c * diff_sum);
    }
    if mode == MODE_FLOOR {
        return array<vec3<f32>, 2>(vec3<f32>(0.0), diff_sum);
    }
    let f0 = mix(vec3<f32>(0.04), s.base_color, s.metallic);
    let r = ltc_resolve(s.normal, s.view, s.roughness, f0);
    let spec = r.specular * spec_sum;
    let diff = c * r.diffuse * diff_sum;
    return array<vec3<f32>, 2>(spec, diff);
}

@fragment
fn fs_resolve(in: VertexOut) -> Targets {
    let p = vec2<u32>(in.position.xy);
    let s = load_surface(p);
    var radiance = vec3<f32>(0.0);
    let o = 2u * (p.x + p.y * frame.size.x);
    if resolve.flags.y == VIEW_LIGHT_COUNT {
        let t = clamp(sums[o + 1u].w / resolve.params.y, 0.0, 1.0);
        let heat = clamp(vec3<f32>(3.0 * t, 3.0 * t - 1.0, 3.0 * t - 2.0), vec3<f32>(0.0), vec3<f32>(1.0));
        return Targets(vec4<f32>(heat, 1.0), vec4<f32>(heat, 1.0));
    }
    if s.covered {
        // The sums are >= 0 and never NaN, but may be inf (lights beyond what f32 holds): they
        // saturate before a factor that may be 0 (inf x 0 is NaN), and so does the radiance.
        let lobes = resolve_lobes(s, saturated(sums[o].xyz), saturated(sums[o + 1u].xyz), resolve.flags.x);
        switch resolve.flags.y {
            case VIEW_SPECULAR: { radiance = lobes[0]; }
            case VIEW_DIFFUSE: { radiance = lobes[1]; }
            case VIEW_FULL, default: { radiance = lobes[0] + lobes[1] + s.emissive; }
        }
        radiance = min(radiance, vec3<f32>(resolve.params.z));
    }
    // Every tone map maps HALF_MAX (65504) to its white (and x^2 there is finite).
    let display = tonemap(min(radiance * resolve.params.x, vec3<f32>(HALF_MAX)), resolve.flags.z);
    return Targets(vec4<f32>(radiance, 1.0), vec4<f32>(display, 1.0));
}
