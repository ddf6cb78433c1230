// The three shading modes: per-pixel set-up, the geometry of one light, and the term one light
// adds (docs/method.md, §4 and §5). The lighting loop (lighting.wgsl) calls `shading_point`
// once per pixel; a light type's module (lights/) calls `position_sample` or `direction_sample`
// once per light, and the loop `shade_light` for each light that reaches the point. The mode
// is the pipeline-overridable SHADING_MODE (@id(0): naga_oil renames an imported module's
// overrides, ids stay), so each pipeline compiles one mode's code only. No bindings of its own.
//
// LTC (Eq. 27): sums of E_i max(0, w.z)/(w.w)^2 for w = M^-1 R l_i, specular and diffuse.
// With L = p_light - p unnormalized and d = |L|, E_i = I/d^2 and w = M^-1 R L:
//   E_i max(0, w_u.z)/(w_u.w_u)^2 (w_u = w/d) = I d max(0, w.z)/(w.w)^2.
// R L is formed from the light's position directly: (t1.p_light - t1.p, t2.p_light - t2.p,
// n.p_light - n.p), and d^2 = |R L|^2 since R is orthonormal.
// The determinants, 1/pi, magnitudes and albedo are applied once per pixel by the resolve.
// BRDF (Eq. 28): sums of f_spec E_i (n.l_i) and (f_d / c) E_i (n.l_i).
// Floor: the sum of E_i max(n.l_i, 0) alone, the cheapest possible light loop.

#define_import_path ltc_render::shading

#import ltc_render::constants::{MODE_LTC, MODE_BRDF, MODE_FLOOR}
#import ltc_render::frame::{Surface, shading_n_dot_v}
#import ltc_render::brdf::{PI, alpha_from_roughness, d_ggx, v_smith_ggx_correlated, fresnel_schlick, diffuse_burley}
#import ltc_render::ltc::{LtcPixel, ltc_pixel, ltc_light_local, ltc_direction_local, ltc_light_weights, ltc_quad_weights, ltc_disk_weights, ltc_sphere_weights, ltc_tube_weights, ltc_orthonormal}
#import ltc_render::lights::{LightSample, Sums}
#import ltc_render::capsule::{capsule_point, capsule_normal, ray_enters_capsule}

@id(0) override SHADING_MODE: u32 = MODE_LTC;
// The cells per side of BRDF mode's midpoint rule over an area light (n x n directions per
// light; the renderer's setting, ltc_render::lights::rect::DEFAULT_AREA_SAMPLES unless set).
@id(1) override AREA_LIGHT_SAMPLES: u32 = 8u;

// The LTC set-up of a pixel (ltc.wgsl).
fn ltc_surface(s: Surface) -> LtcPixel {
    return ltc_pixel(s.position, s.normal, s.view, s.roughness);
}

// A light in the pixel's local frame.
fn ltc_light_sample(px: LtcPixel, light_position: vec3<f32>) -> LightSample {
    let l = ltc_light_local(px, light_position);
    // Written out so that l.y^2 is shared with ltc_light_weights'.
    let d2 = l.x * l.x + l.y * l.y + l.z * l.z;
    return LightSample(l, d2, l.z, 0.0, 0.0);
}

// A directional light in the pixel's local frame: `to_light` is the unit direction to it.
fn ltc_direction_sample(px: LtcPixel, to_light: vec3<f32>) -> LightSample {
    let l = ltc_direction_local(px, to_light);
    return LightSample(l, 1.0, l.z, 1.0, 1.0);
}

// One light's LTC terms (Eq. 27, ltc.wgsl), for its colour x intensity in candela.
fn ltc_light(px: LtcPixel, s: LightSample, intensity: vec3<f32>, acc: ptr<function, Sums>) {
    let w = ltc_light_weights(px, s.l, sqrt(s.dist_sq) * s.window);
    (*acc).spec += intensity * w.x;
    (*acc).diff += intensity * w.y;
}

// The BRDF set-up of a pixel.
struct BrdfPixel {
    position: vec3<f32>,
    n: vec3<f32>,
    v: vec3<f32>,
    nv: f32,
    roughness: f32,
    alpha: f32,
    f0_rgb: vec3<f32>,
}

fn brdf_pixel(s: Surface) -> BrdfPixel {
    return BrdfPixel(
        s.position, s.normal, s.view, shading_n_dot_v(s), s.roughness, alpha_from_roughness(s.roughness),
        mix(vec3<f32>(0.04), s.base_color, s.metallic),
    );
}

// The least squared distance (m^2) the exact BRDF shades a light at: 1/d^2 stays finite for
// a light at or next to the shading point (a point light of 1 um radius).
const BRDF_MIN_D2: f32 = 1e-12;

// A light as the exact BRDF sees it: the unit direction l and n.l.
fn brdf_light_sample(px: BrdfPixel, light_position: vec3<f32>) -> LightSample {
    let l_raw = light_position - px.position;
    let d2 = max(dot(l_raw, l_raw), BRDF_MIN_D2);
    let inv_d = inverseSqrt(d2);
    let l = l_raw * inv_d;
    return LightSample(l, d2, dot(px.n, l), inv_d, 0.0);
}

// One light's exact BRDF terms (Eq. 28), specular and diffuse / c.
fn brdf_light(px: BrdfPixel, s: LightSample, intensity: vec3<f32>, acc: ptr<function, Sums>) {
    let l = s.l;
    let nl = s.n_dot_l;
    let h = normalize(px.v + l);
    let nh = clamp(dot(px.n, h), 0.0, 1.0);
    let lh = clamp(dot(l, h), 0.0, 1.0);
    let irradiance = intensity * (s.inv_d * s.inv_d * nl * s.window);
    let dv = d_ggx(nh, cross(px.n, h), px.alpha) * v_smith_ggx_correlated(px.nv, nl, px.alpha);
    (*acc).spec += irradiance * dv * fresnel_schlick(px.f0_rgb, lh);
    (*acc).diff += irradiance * diffuse_burley(px.nv, nl, lh, px.roughness);
}

// The half vector of cell (u, w) of GGX's normal distribution sampled by inversion (Walter et al.
// 2007, Eqs. 35-36): cos^2(theta_h) = (1 - u) / (1 + (alpha^2 - 1) u), phi = 2 pi w, about n.
fn ggx_half_vector(n: vec3<f32>, alpha: f32, u: f32, w: f32) -> vec3<f32> {
    let cos2 = (1.0 - u) / (1.0 + (alpha * alpha - 1.0) * u);
    let sin_t = sqrt(max(1.0 - cos2, 0.0));
    let phi = 2.0 * PI * w;
    let t = ltc_orthonormal(n);
    return t * (sin_t * cos(phi)) + cross(n, t) * (sin_t * sin(phi)) + n * sqrt(cos2);
}

// The exact specular BRDF times n.l for the direction l (unit) and its half vector h, per
// channel, with the density of GGX's half-vector sampling at l: D(h) (n.h) / (4 l.h).
struct BrdfAt {
    f_cos: vec3<f32>,
    pdf: f32,
}

fn brdf_specular_at(px: BrdfPixel, l: vec3<f32>, h: vec3<f32>, nl: f32) -> BrdfAt {
    let nh = clamp(dot(px.n, h), 0.0, 1.0);
    let lh = clamp(dot(l, h), 0.0, 1.0);
    let d = d_ggx(nh, cross(px.n, h), px.alpha);
    let f = d * v_smith_ggx_correlated(px.nv, nl, px.alpha) * fresnel_schlick(px.f0_rgb, lh);
    return BrdfAt(f * nl, d * nh / max(4.0 * lh, 1e-8));
}

// A light cell of the area lights' quadratures: the direction l (unit, n.l = nl > 0) from the
// light's own cells, of solid-angle density pdf_light: its specular term weighted by the balance
// heuristic against GGX's half-vector density (Veach 1997), and its diffuse term / c.
struct CellTerms {
    spec: vec3<f32>,
    diff: f32,
}

fn brdf_light_cell(px: BrdfPixel, l: vec3<f32>, nl: f32, pdf_light: f32) -> CellTerms {
    let h = normalize(px.v + l);
    let b = brdf_specular_at(px, l, h, nl);
    let diff = diffuse_burley(px.nv, nl, clamp(dot(l, h), 0.0, 1.0), px.roughness) * nl / pdf_light;
    return CellTerms(b.f_cos / (pdf_light + b.pdf), diff);
}

// GGX's half vector h at cell (u, w) and its reflected ray r, with v.h and n.r: the ray counts
// where both are positive and it meets the light.
struct GgxRay {
    h: vec3<f32>,
    r: vec3<f32>,
    vh: f32,
    nr: f32,
}

fn ggx_ray(px: BrdfPixel, u: f32, w: f32) -> GgxRay {
    let h = ggx_half_vector(px.n, px.alpha, u, w);
    let vh = dot(px.v, h);
    let r = 2.0 * vh * h - px.v;
    return GgxRay(h, r, vh, dot(px.n, r));
}

// A GGX ray that meets the light, where the light's cells have the density pdf_light: its
// specular term by the balance heuristic.
fn brdf_ggx_cell(px: BrdfPixel, g: GgxRay, pdf_light: f32) -> vec3<f32> {
    let b = brdf_specular_at(px, g.r, g.h, g.nr);
    return b.f_cos / (pdf_light + b.pdf);
}

// Point (x, y) of the unit disk at cell (u, w) of the unit square, by Shirley and Chiu's
// concentric map (area-preserving, so each cell is an equal share of the disk).
fn concentric_disk(u: f32, w: f32) -> vec2<f32> {
    let a = 2.0 * u - 1.0;
    let b = 2.0 * w - 1.0;
    if a == 0.0 && b == 0.0 {
        return vec2<f32>(0.0);
    }
    if abs(a) > abs(b) {
        let phi = 0.25 * PI * (b / a);
        return a * vec2<f32>(cos(phi), sin(phi));
    }
    let phi = 0.5 * PI - 0.25 * PI * (a / b);
    return b * vec2<f32>(cos(phi), sin(phi));
}

// The light's point at cell (u, w), relative to its centre: a rectangle's (2u - 1, 2w - 1) or a
// disk's concentric point, along its half axes.
fn area_point(hx: vec3<f32>, hy: vec3<f32>, disk: bool, u: f32, w: f32) -> vec3<f32> {
    let st = select(vec2<f32>(2.0 * u - 1.0, 2.0 * w - 1.0), concentric_disk(u, w), disk);
    return hx * st.x + hy * st.y;
}

// A planar light (centre c, orthogonal half axes hx and hy: a rectangle's, or a disk's radii; it
// emits along -(hx x hy)) of luminance `luminance` (cd/m^2) by the exact BRDF (Eq. 28)
// integrated over its solid angle, the reference of the LTC's closed forms, by a deterministic
// quadrature of n x n cells twice over: the light's area at each cell's point (solid-angle
// density d^2 / (A cos(theta'))) and GGX's half vectors at each cell's midpoint, their reflected
// rays that hit the light's emitting side; specular combined by the balance heuristic (Veach
// 1997), so that a sharp highlight converges as fast as a broad one; diffuse from the area cells.
// Above the surface's horizon only. Adds the specular sum and the diffuse sum / c, as brdf_light
// does. CPU twins: ltc_render::cpu::{shade_quad_brdf, shade_disk_brdf}.
fn brdf_area_light(px: BrdfPixel, c: vec3<f32>, hx: vec3<f32>, hy: vec3<f32>, disk: bool, luminance: vec3<f32>, n: u32, acc: ptr<function, Sums>) {
    let normal = cross(hx, hy);
    let len = length(normal);
    let area = select(4.0, PI, disk) * len;
    if area <= 0.0 {
        return;
    }
    let z = normal / len;
    let to_centre = c - px.position;
    let cells = f32(n * n);
    var spec = vec3<f32>(0.0);
    var diff = 0.0;
    for (var i = 0u; i < n; i++) {
        for (var j = 0u; j < n; j++) {
            let u = (f32(i) + 0.5) / f32(n);
            let w = (f32(j) + 0.5) / f32(n);
            // The light's area at the cell.
            let to = to_centre + area_point(hx, hy, disk, u, w);
            let d2 = max(dot(to, to), BRDF_MIN_D2);
            let l = to * inverseSqrt(d2);
            let nl = dot(px.n, l);
            let facing = dot(l, z);
            if nl > 0.0 && facing > 0.0 {
                let cell = brdf_light_cell(px, l, nl, d2 / (area * facing));
                spec += cell.spec;
                diff += cell.diff;
            }
            // GGX's half vector at the cell, and where its reflected ray meets the light.
            let g = ggx_ray(px, u, w);
            let toward = dot(g.r, z);
            if g.vh > 0.0 && g.nr > 0.0 && toward > 0.0 {
                let t = dot(to_centre, z) / toward;
                let q = g.r * t - to_centre;
                let s = vec2<f32>(dot(q, hx) / dot(hx, hx), dot(q, hy) / dot(hy, hy));
                let inside = select(max(abs(s.x), abs(s.y)) <= 1.0, dot(s, s) <= 1.0, disk);
                if t > 0.0 && inside {
                    spec += brdf_ggx_cell(px, g, t * t / (area * toward));
                }
            }
        }
    }
    (*acc).spec += luminance * (spec / cells);
    (*acc).diff += luminance * (diff / cells);
}

// A rectangle light by brdf_area_light (the tests' entry of the GPU reference).
fn brdf_rect_light(px: BrdfPixel, c: vec3<f32>, hx: vec3<f32>, hy: vec3<f32>, luminance: vec3<f32>, n: u32, acc: ptr<function, Sums>) {
    brdf_area_light(px, c, hx, hy, false, luminance, n, acc);
}

// A sphere light (centre c, radius r) of luminance `luminance` (cd/m^2) by the exact BRDF (Eq. 28)
// integrated over the cone it subtends, for a point outside it (the caller's test), by n x n
// cells twice over as brdf_area_light: directions uniform in the cone's solid angle (cos(theta)
// uniform between cos(s) and 1, sin(s) = r / d), and GGX's half vectors whose reflected rays fall
// in the cone (a ray from the point meets the sphere exactly then), combined by the balance
// heuristic; diffuse from the cone's cells. Above the surface's horizon only. CPU twin:
// ltc_render::cpu::shade_capsule_brdf.
fn brdf_sphere_light(px: BrdfPixel, c: vec3<f32>, r: f32, luminance: vec3<f32>, n: u32, acc: ptr<function, Sums>) {
    let to_centre = c - px.position;
    let d2 = dot(to_centre, to_centre);
    if r <= 0.0 || d2 <= r * r {
        return;
    }
    let w = to_centre * inverseSqrt(d2);
    // 1 - cos(s), without cancellation for a small sphere.
    let x = r * r / d2;
    let one_minus_cos = x / (1.0 + sqrt(1.0 - x));
    let cos_s = 1.0 - one_minus_cos;
    let pdf_cone = 1.0 / (2.0 * PI * one_minus_cos);
    let t = ltc_orthonormal(w);
    let b = cross(w, t);
    let cells = f32(n * n);
    var spec = vec3<f32>(0.0);
    var diff = 0.0;
    for (var i = 0u; i < n; i++) {
        for (var j = 0u; j < n; j++) {
            let u = (f32(i) + 0.5) / f32(n);
            let v = (f32(j) + 0.5) / f32(n);
            // The cone's direction at the cell.
            let cos_t = 1.0 - u * one_minus_cos;
            let sin_t = sqrt(max(u * one_minus_cos * (1.0 + cos_t), 0.0));
            let phi = 2.0 * PI * v;
            let l = t * (sin_t * cos(phi)) + b * (sin_t * sin(phi)) + w * cos_t;
            let nl = dot(px.n, l);
            if nl > 0.0 {
                let cell = brdf_light_cell(px, l, nl, pdf_cone);
                spec += cell.spec;
                diff += cell.diff;
            }
            // GGX's half vector at the cell, and whether its reflected ray meets the sphere.
            let g = ggx_ray(px, u, v);
            if g.vh > 0.0 && g.nr > 0.0 && dot(g.r, w) >= cos_s {
                spec += brdf_ggx_cell(px, g, pdf_cone);
            }
        }
    }
    (*acc).spec += luminance * (spec / cells);
    (*acc).diff += luminance * (diff / cells);
}

// A tube light (a capsule: centre c, half axis h, radius r) of luminance `luminance` (cd/m^2) by
// the exact BRDF (Eq. 28) integrated over its visible surface, for a point outside it (the
// caller's test), by n x n cells twice over as brdf_area_light: the capsule's equal-area cells
// (capsule_point) whose outward normal faces the point (on a convex surface those are the
// visible ones; solid-angle density d^2 / (A cos(theta'))), and GGX's half vectors whose
// reflected rays meet the capsule (ray_enters_capsule), combined by the balance heuristic;
// diffuse from the surface cells. Above the surface's horizon only. CPU twin:
// ltc_render::cpu::shade_capsule_brdf.
fn brdf_tube_light(px: BrdfPixel, c: vec3<f32>, h: vec3<f32>, r: f32, luminance: vec3<f32>, n: u32, acc: ptr<function, Sums>) {
    if r <= 0.0 {
        return;
    }
    let hl = length(h);
    let a = select(vec3<f32>(0.0, 0.0, 1.0), h / hl, hl > 0.0);
    let t = ltc_orthonormal(a);
    let b = cross(a, t);
    let area = 4.0 * PI * r * (hl + r);
    let cells = f32(n * n);
    var spec = vec3<f32>(0.0);
    var diff = 0.0;
    for (var i = 0u; i < n; i++) {
        for (var j = 0u; j < n; j++) {
            let u = (f32(i) + 0.5) / f32(n);
            let v = (f32(j) + 0.5) / f32(n);
            // The capsule's surface at the cell, where it faces the point.
            let q = capsule_point(c, a, hl, r, t, b, u, v);
            let to = q.p - px.position;
            let d2 = max(dot(to, to), BRDF_MIN_D2);
            let l = to * inverseSqrt(d2);
            let nl = dot(px.n, l);
            let facing = -dot(l, q.normal);
            if nl > 0.0 && facing > 0.0 {
                let cell = brdf_light_cell(px, l, nl, d2 / (area * facing));
                spec += cell.spec;
                diff += cell.diff;
            }
            // GGX's half vector at the cell, and where its reflected ray meets the capsule.
            let g = ggx_ray(px, u, v);
            if g.vh > 0.0 && g.nr > 0.0 {
                let th = ray_enters_capsule(px.position, g.r, c, h, r);
                if th > 0.0 {
                    let normal = capsule_normal(px.position + g.r * th - c, h);
                    spec += brdf_ggx_cell(px, g, th * th / (area * max(-dot(g.r, normal), 1e-6)));
                }
            }
        }
    }
    (*acc).spec += luminance * (spec / cells);
    (*acc).diff += luminance * (diff / cells);
}

// A light as the floor sees it: L and n.L, unnormalized.
fn floor_light_sample(position: vec3<f32>, n: vec3<f32>, light_position: vec3<f32>) -> LightSample {
    let l = light_position - position;
    return LightSample(l, dot(l, l), dot(n, l), 0.0, 0.0);
}

// A directional light for the exact BRDF and the floor: the unit direction to it, d = 1.
fn world_direction_sample(n: vec3<f32>, to_light: vec3<f32>) -> LightSample {
    return LightSample(to_light, 1.0, dot(n, to_light), 1.0, 1.0);
}

// One light's floor term, E n.l, into the diffuse sum.
fn floor_light(s: LightSample, intensity: vec3<f32>, acc: ptr<function, Sums>) {
    let inv_d = inverseSqrt(s.dist_sq);
    (*acc).diff += intensity * (s.n_dot_l * inv_d * inv_d * inv_d * s.window);
}

// Whether the mode's term of an area light is a loop over its cells (BRDF mode's quadrature),
// whose iterations a CPU adapter counts against a limit per invocation (lighting.wgsl's
// Batch.area_window).
fn area_light_loops() -> bool {
    return SHADING_MODE == MODE_BRDF;
}

// A pixel as every mode shades it: the set-up of SHADING_MODE (the other modes' fields stay
// unused and are compiled out).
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
        px.ltc = ltc_surface(s);
    } else if SHADING_MODE == MODE_BRDF {
        px.brdf = brdf_pixel(s);
    }
    return px;
}

// The geometry of a light at `light_position` as the mode needs it (the window is set later).
fn position_sample(px: ShadingPoint, light_position: vec3<f32>) -> LightSample {
    switch SHADING_MODE {
        case MODE_LTC: { return ltc_light_sample(px.ltc, light_position); }
        case MODE_BRDF: { return brdf_light_sample(px.brdf, light_position); }
        case MODE_FLOOR, default: { return floor_light_sample(px.position, px.n, light_position); }
    }
}

// The height above the point's tangent plane of a light at `to_light` from it (n.L, unnormalised)
// whose sample is s: the LTC sample's local z, else computed.
fn sample_height(px: ShadingPoint, s: LightSample, to_light: vec3<f32>) -> f32 {
    if SHADING_MODE == MODE_LTC {
        return s.l.z;
    }
    return dot(px.n, to_light);
}

// The geometry of a directional light shining along `direction` (unit), with d = 1 so that the
// point-light terms give E = illuminance; its window is 1.
fn direction_sample(px: ShadingPoint, direction: vec3<f32>) -> LightSample {
    switch SHADING_MODE {
        case MODE_LTC: { return ltc_direction_sample(px.ltc, -direction); }
        case MODE_BRDF, MODE_FLOOR, default: { return world_direction_sample(px.n, -direction); }
    }
}

// The term of one light that reaches the point (n.L > 0, within its range), for its colour x
// intensity in candela.
fn shade_light(px: ShadingPoint, s: LightSample, intensity: vec3<f32>, acc: ptr<function, Sums>) {
    switch SHADING_MODE {
        case MODE_LTC: { ltc_light(px.ltc, s, intensity, acc); }
        case MODE_BRDF: { brdf_light(px.brdf, s, intensity, acc); }
        case MODE_FLOOR, default: { floor_light(s, intensity, acc); }
    }
}

// The term of a planar light (centre c, orthogonal half axes hx and hy: a rectangle's, or a
// disk's radii; it emits along -(hx x hy)) of luminance `luminance` (cd/m^2, with its window) in
// the mode: LTC, both lobes' closed-form integrals (ltc_quad_weights, ltc_disk_weights); BRDF,
// the exact BRDF by brdf_area_light's quadrature (AREA_LIGHT_SAMPLES per side); the floor, its
// point-light equivalent at its centre, L A cos(theta') E n.l. CPU twins:
// ltc_render::cpu::{shade_quad_ltc, shade_disk_ltc, shade_quad_brdf, shade_disk_brdf} and
// Light::incidence.
fn shade_area(px: ShadingPoint, c: vec3<f32>, hx: vec3<f32>, hy: vec3<f32>, disk: bool, luminance: vec3<f32>, acc: ptr<function, Sums>) {
    switch SHADING_MODE {
        case MODE_LTC: {
            var w: vec2<f32>;
            if disk {
                w = ltc_disk_weights(px.ltc, c, hx, hy);
            } else {
                w = ltc_quad_weights(px.ltc, c, hx, hy);
            }
            (*acc).spec += luminance * w.x;
            (*acc).diff += luminance * w.y;
        }
        case MODE_BRDF: { brdf_area_light(px.brdf, c, hx, hy, disk, luminance, AREA_LIGHT_SAMPLES, acc); }
        case MODE_FLOOR, default: {
            // A N = A (hx x hy) / |hx x hy|, L = c - p: L_v A cos(theta') n.l / d^2 = L_v (A N.L)(n.L) / d^4.
            let area_normal = select(4.0, PI, disk) * cross(hx, hy);
            let l = c - px.position;
            let d2 = max(dot(l, l), BRDF_MIN_D2);
            (*acc).diff += luminance * (max(dot(area_normal, l), 0.0) * max(dot(px.n, l), 0.0) / (d2 * d2));
        }
    }
}

// A rectangle light's term (shade_area).
fn shade_rect_area(px: ShadingPoint, c: vec3<f32>, hx: vec3<f32>, hy: vec3<f32>, luminance: vec3<f32>, acc: ptr<function, Sums>) {
    shade_area(px, c, hx, hy, false, luminance, acc);
}

// A disk light's term (shade_area), for two orthogonal radii.
fn shade_disk_area(px: ShadingPoint, c: vec3<f32>, a: vec3<f32>, b: vec3<f32>, luminance: vec3<f32>, acc: ptr<function, Sums>) {
    shade_area(px, c, a, b, true, luminance, acc);
}

// A sphere light's term (centre c, radius r; luminance with its window) in the mode: LTC, both
// lobes' integrals over its silhouette (ltc_sphere_weights); BRDF, the exact BRDF over its cone
// (brdf_sphere_light); the floor, its point-light equivalent at its centre, of L pi r^2 candela in
// every direction. CPU twins: ltc_render::cpu::{shade_capsule_ltc, shade_capsule_brdf} and
// Light::incidence.
fn shade_sphere_area(px: ShadingPoint, c: vec3<f32>, r: f32, luminance: vec3<f32>, acc: ptr<function, Sums>) {
    switch SHADING_MODE {
        case MODE_LTC: {
            let w = ltc_sphere_weights(px.ltc, c, r);
            (*acc).spec += luminance * w.x;
            (*acc).diff += luminance * w.y;
        }
        case MODE_BRDF: { brdf_sphere_light(px.brdf, c, r, luminance, AREA_LIGHT_SAMPLES, acc); }
        case MODE_FLOOR, default: {
            let l = c - px.position;
            let d2 = max(dot(l, l), BRDF_MIN_D2);
            (*acc).diff += luminance * (PI * r * r * max(dot(px.n, l), 0.0) * inverseSqrt(d2) / d2);
        }
    }
}

// A tube light's term (centre c, half axis h, radius r; luminance with its window) in the mode:
// LTC, both lobes' integrals over its silhouette (ltc_tube_weights); BRDF, the exact BRDF over
// its visible surface (brdf_tube_light); the floor, its point-light equivalent at its centre,
// of L times its area projected along L: 4 r |h| sin(theta) + pi r^2 candela, theta the angle
// between L and the axis. CPU twins: ltc_render::cpu::{shade_capsule_ltc, shade_capsule_brdf} and
// Light::incidence.
fn shade_tube_area(px: ShadingPoint, c: vec3<f32>, h: vec3<f32>, r: f32, luminance: vec3<f32>, acc: ptr<function, Sums>) {
    switch SHADING_MODE {
        case MODE_LTC: {
            let w = ltc_tube_weights(px.ltc, c, h, r);
            (*acc).spec += luminance * w.x;
            (*acc).diff += luminance * w.y;
        }
        case MODE_BRDF: { brdf_tube_light(px.brdf, c, h, r, luminance, AREA_LIGHT_SAMPLES, acc); }
        case MODE_FLOOR, default: {
            let l = c - px.position;
            let d2 = max(dot(l, l), BRDF_MIN_D2);
            let inv_d = inverseSqrt(d2);
            let projected = 4.0 * r * length(cross(l, h)) * inv_d + PI * r * r;
            (*acc).diff += luminance * (projected * max(dot(px.n, l), 0.0) * inv_d / d2);
        }
    }
}
