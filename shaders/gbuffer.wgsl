// The G-buffer pass: instanced meshes with glTF metallic-roughness materials write normal +
// roughness, base colour + metallic, emissive + occlusion and the distance along the camera ray.
// ALPHA_* and TEXTURE_* come from the generated constants (ltc_render::shaders::constants).

#import ltc_render::capsule::{capsule_normal, ray_enters_capsule}
#import ltc_render::ltc::ltc_orthonormal
#import ltc_render::constants::{ALPHA_MASK, ALPHA_BLEND, TEXTURE_BASE_COLOR, TEXTURE_METALLIC_ROUGHNESS, TEXTURE_NORMAL, TEXTURE_OCCLUSION, TEXTURE_EMISSIVE, HALF_MAX}

struct Camera {
    view_proj: mat4x4<f32>,
    position: vec4<f32>,
    // The view direction; w 1 for an orthographic camera, whose rays all run along it.
    forward: vec4<f32>,
}

@group(0) @binding(0) var<uniform> camera: Camera;

struct MaterialUniform {
    base_color: vec4<f32>,
    // rgb emissive (factor x strength), a roughness factor
    emissive_roughness: vec4<f32>,
    // metallic factor, normal scale, occlusion strength, alpha cutoff
    params: vec4<f32>,
    // alpha mode, has normal map, textures present (TEXTURE_* bits), 0
    flags: vec4<u32>,
    // Per texture (base colour, metallic-roughness, normal, occlusion, emissive) the two rows of
    // its KHR_texture_transform matrix; the first row's w is its texture coordinate set (0 or 1).
    uv: array<vec4<f32>, 10>,
}

// false for the pipeline of untextured, opaque materials: the texture reads and the discard are
// compiled out (a discard alone keeps a CPU rasterizer from testing depth early).
override MATERIAL_FULL: bool = true;

@group(1) @binding(0) var<uniform> material: MaterialUniform;
@group(1) @binding(1) var base_color_texture: texture_2d<f32>;
@group(1) @binding(2) var base_color_sampler: sampler;
@group(1) @binding(3) var metallic_roughness_texture: texture_2d<f32>;
@group(1) @binding(4) var metallic_roughness_sampler: sampler;
@group(1) @binding(5) var normal_texture: texture_2d<f32>;
@group(1) @binding(6) var normal_sampler: sampler;
@group(1) @binding(7) var occlusion_texture: texture_2d<f32>;
@group(1) @binding(8) var occlusion_sampler: sampler;
@group(1) @binding(9) var emissive_texture: texture_2d<f32>;
@group(1) @binding(10) var emissive_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) tangent: vec4<f32>,
    @location(11) uv1: vec2<f32>,
    // Instance: model matrix columns, then the normal matrix (inverse transpose) columns, whose
    // first w is the sign of the model's determinant.
    @location(4) model0: vec4<f32>,
    @location(5) model1: vec4<f32>,
    @location(6) model2: vec4<f32>,
    @location(7) model3: vec4<f32>,
    @location(8) normal0: vec4<f32>,
    @location(9) normal1: vec4<f32>,
    @location(10) normal2: vec4<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) tangent: vec4<f32>,
    @location(4) uv1: vec2<f32>,
}

@vertex
fn vs_gbuffer(in: VertexIn) -> VertexOut {
    let model = mat4x4<f32>(in.model0, in.model1, in.model2, in.model3);
    let world = model * vec4<f32>(in.position, 1.0);
    let normal_matrix = mat3x3<f32>(in.normal0.xyz, in.normal1.xyz, in.normal2.xyz);
    let m = mat3x3<f32>(in.model0.xyz, in.model1.xyz, in.model2.xyz);
    var out: VertexOut;
    out.clip = camera.view_proj * world;
    out.world = world.xyz;
    out.normal = normal_matrix * in.normal;
    out.uv = in.uv;
    out.uv1 = in.uv1;
    // A mirroring transform flips the bitangent (glTF: bitangent = cross(normal, tangent.xyz) * w).
    out.tangent = vec4<f32>(m * in.tangent.xyz, in.tangent.w * in.normal0.w);
    return out;
}

struct GBuffer {
    @location(0) normal_roughness: vec4<f32>,
    @location(1) base_metallic: vec4<f32>,
    @location(2) emissive_occlusion: vec4<f32>,
    // The f32 distance's bits: R32Uint is renderable on every backend, R32Float is not.
    @location(3) distance: u32,
}

// 4x4 ordered-dither threshold in (0, 1) of a pixel, for screen-door transparency (BLEND).
fn dither_threshold(p: vec2<f32>) -> f32 {
    let bayer = array<f32, 16>(0.0, 8.0, 2.0, 10.0, 12.0, 4.0, 14.0, 6.0, 3.0, 11.0, 1.0, 9.0, 15.0, 7.0, 13.0, 5.0);
    let i = vec2<u32>(p) % vec2<u32>(4u);
    return (bayer[i.y * 4u + i.x] + 0.5) / 16.0;
}

// glTF 2.0 §3.9.3: the tangent-space normal map, n = normalize(TBN ((2 t - 1) * (s, s, 1))).
fn perturbed_normal(n: vec3<f32>, tangent: vec4<f32>, texel: vec3<f32>, scale: f32) -> vec3<f32> {
    let t_len = length(tangent.xyz);
    if t_len < 1e-8 {
        return n;
    }
    let t = normalize(tangent.xyz - n * dot(n, tangent.xyz));
    let b = cross(n, t) * select(-1.0, 1.0, tangent.w >= 0.0);
    let m = (2.0 * texel - 1.0) * vec3<f32>(scale, scale, 1.0);
    let p = t * m.x + b * m.y + n * m.z;
    return select(n, normalize(p), dot(p, p) > 1e-12);
}

// The coordinate texture `slot` (0 base colour ... 4 emissive) is sampled at: its set, through
// its transform.
fn texture_uv(in: VertexOut, slot: u32) -> vec2<f32> {
    let r0 = material.uv[2u * slot];
    let r1 = material.uv[2u * slot + 1u];
    let uv = vec3<f32>(select(in.uv, in.uv1, r0.w > 0.5), 1.0);
    return vec2<f32>(dot(r0.xyz, uv), dot(r1.xyz, uv));
}

@fragment
fn fs_gbuffer(in: VertexOut, @builtin(front_facing) front: bool) -> GBuffer {
    // Only the textures a material has are sampled (the branches are on a uniform, so derivatives
    // stay defined); texture sampling dominates this pass on a CPU rasterizer.
    let has = select(0u, material.flags.z, MATERIAL_FULL);
    var base_texel = vec4<f32>(1.0);
    var mr_texel = vec4<f32>(1.0);
    var normal_texel = vec3<f32>(0.5, 0.5, 1.0);
    var occlusion_texel = 1.0;
    var emissive_texel = vec3<f32>(1.0);
    if (has & TEXTURE_BASE_COLOR) != 0u {
        base_texel = textureSample(base_color_texture, base_color_sampler, texture_uv(in, 0u));
    }
    if (has & TEXTURE_METALLIC_ROUGHNESS) != 0u {
        mr_texel = textureSample(metallic_roughness_texture, metallic_roughness_sampler, texture_uv(in, 1u));
    }
    if (has & TEXTURE_NORMAL) != 0u {
        normal_texel = textureSample(normal_texture, normal_sampler, texture_uv(in, 2u)).xyz;
    }
    if (has & TEXTURE_OCCLUSION) != 0u {
        occlusion_texel = textureSample(occlusion_texture, occlusion_sampler, texture_uv(in, 3u)).x;
    }
    if (has & TEXTURE_EMISSIVE) != 0u {
        emissive_texel = textureSample(emissive_texture, emissive_sampler, texture_uv(in, 4u)).xyz;
    }

    let base = material.base_color * base_texel;
    let mode = material.flags.x;
    if MATERIAL_FULL && ((mode == ALPHA_MASK && base.a < material.params.w)
        || (mode == ALPHA_BLEND && base.a < dither_threshold(in.clip.xy))) {
        discard;
    }
    // Back faces (drawn only for double-sided materials) take the flipped frame.
    let facing = select(-1.0, 1.0, front);
    var n = normalize(in.normal) * facing;
    if MATERIAL_FULL && material.flags.y != 0u {
        n = perturbed_normal(n, vec4<f32>(in.tangent.xyz * facing, in.tangent.w), normal_texel, material.params.y);
    }
    let roughness = clamp(material.emissive_roughness.w * mr_texel.y, 0.0, 1.0);
    let metallic = clamp(material.params.x * mr_texel.z, 0.0, 1.0);
    let occlusion = 1.0 + material.params.z * (occlusion_texel - 1.0);
    var out: GBuffer;
    out.normal_roughness = vec4<f32>(n, roughness);
    out.base_metallic = vec4<f32>(base.rgb, metallic);
    // Half floats hold at most HALF_MAX (scene::MAX_EMISSIVE); beyond it a texel would be inf.
    let emissive = min(material.emissive_roughness.xyz * emissive_texel, vec3<f32>(HALF_MAX));
    out.emissive_occlusion = vec4<f32>(emissive, occlusion);
    out.distance = ray_distance(in.world);
    return out;
}

// The distance target's value at a world position: its distance along the pixel's ray, from the
// eye, or for an orthographic camera from the view plane (the f32's bits).
fn ray_distance(world: vec3<f32>) -> u32 {
    let to_point = world - camera.position.xyz;
    let distance = select(length(to_point), dot(to_point, camera.forward.xyz), camera.forward.w > 0.5);
    return bitcast<u32>(max(distance, 1e-30));
}

// ---- The area lights' own surfaces (emitters) ----
//
// Each area light is drawn as its surface into the same G-buffer: its luminance as the emissive
// term (so the frame shows a panel where a panel lights it), black and rough, so that the other
// lights add almost nothing on it. One instance per light, six vertices: two triangles over its
// corners, wound so that its emitting side (-(half_x x half_y)) is the front face. Its back is
// drawn too, dark and not emitting.

struct EmitterIn {
    @location(12) centre: vec4<f32>,
    @location(13) half_x: vec4<f32>,
    @location(14) half_y: vec4<f32>,
    // rgb colour x luminance (cd/m^2), w the shape: 0 a rectangle, 1 a disk (its half axes its
    // radii: the quad around it, cut to the circle), 2 a capsule (a sphere or tube light: half_x
    // its half axis, half_x.w its radius; a quad facing the camera around it, cut to where the
    // pixel's ray meets it)
    @location(15) luminance: vec4<f32>,
}

struct EmitterOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) @interpolate(flat) normal: vec3<f32>,
    @location(2) @interpolate(flat) luminance: vec3<f32>,
    // The point's (s, t) on the light, and its shape's code.
    @location(3) st: vec2<f32>,
    @location(4) @interpolate(flat) shape: u32,
    // A capsule's centre, and its half axis and radius.
    @location(5) @interpolate(flat) centre: vec3<f32>,
    @location(6) @interpolate(flat) axis_radius: vec4<f32>,
}

// A drawn light's G-buffer texels and its depth (a capsule's, where the pixel's ray meets it).
struct EmitterTexels {
    @location(0) normal_roughness: vec4<f32>,
    @location(1) base_metallic: vec4<f32>,
    @location(2) emissive_occlusion: vec4<f32>,
    @location(3) distance: u32,
    @builtin(frag_depth) depth: f32,
}

// The half axes of the square facing the camera, through a capsule's centre, that covers its
// bounding sphere of radius `bound` as the camera sees it: the sphere's cone cut at the centre's
// distance d, bound d / sqrt(d^2 - bound^2) wide (bound for an orthographic camera); zero where
// the camera is inside that sphere (the light is not drawn).
fn capsule_billboard(centre: vec3<f32>, bound: f32) -> mat2x3<f32> {
    let ortho = camera.forward.w > 0.5;
    let to = centre - camera.position.xyz;
    let d2 = dot(to, to);
    let w = select(to * inverseSqrt(max(d2, 1e-30)), camera.forward.xyz, ortho);
    let inside = !ortho && d2 <= bound * bound * 1.0001;
    let size = select(select(bound * sqrt(d2 / max(d2 - bound * bound, 1e-30)), bound, ortho), 0.0, inside);
    let t = ltc_orthonormal(w);
    // t x (w x t) = w: the square's emitting side, -w as the panels' wind it, faces the camera.
    return mat2x3<f32>(t * size, cross(w, t) * size);
}

@vertex
fn vs_emitter(@builtin(vertex_index) vertex: u32, e: EmitterIn) -> EmitterOut {
    // Corners (s, t) of the two triangles, clockwise about +Z (half_x x half_y): counter-clockwise
    // seen from the emitting side.
    let corners = array<vec2<f32>, 6>(
        vec2<f32>(1.0, 1.0), vec2<f32>(1.0, -1.0), vec2<f32>(-1.0, -1.0),
        vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, -1.0), vec2<f32>(-1.0, 1.0),
    );
    let st = corners[vertex % 6u];
    var out: EmitterOut;
    out.shape = u32(e.luminance.w + 0.5);
    var hx = e.half_x.xyz;
    var hy = e.half_y.xyz;
    if out.shape == 2u {
        let square = capsule_billboard(e.centre.xyz, length(e.half_x.xyz) + e.half_x.w);
        hx = square[0];
        hy = square[1];
    }
    out.world = e.centre.xyz + hx * st.x + hy * st.y;
    out.clip = camera.view_proj * vec4<f32>(out.world, 1.0);
    let n = cross(hx, hy);
    out.normal = -n * inverseSqrt(max(dot(n, n), 1e-30));
    out.luminance = e.luminance.rgb;
    out.st = st;
    out.centre = e.centre.xyz;
    out.axis_radius = e.half_x;
    return out;
}

@fragment
fn fs_emitter(in: EmitterOut, @builtin(front_facing) front: bool) -> EmitterTexels {
    var out: EmitterTexels;
    out.depth = in.clip.z;
    var world = in.world;
    var normal = select(-in.normal, in.normal, front);
    var lit = front;
    if in.shape == 1u && dot(in.st, in.st) > 1.0 {
        discard;
    }
    if in.shape == 2u {
        // The pixel's ray (from the eye, or along the view for an orthographic camera) and where
        // it meets the capsule, whose whole surface emits.
        let ortho = camera.forward.w > 0.5;
        let eye = camera.position.xyz;
        let dir = select(normalize(in.world - eye), camera.forward.xyz, ortho);
        let origin = select(eye, in.world - dir * dot(in.world - eye, dir), ortho);
        let t = ray_enters_capsule(origin, dir, in.centre, in.axis_radius.xyz, in.axis_radius.w);
        if t <= 0.0 {
            discard;
        }
        world = origin + dir * t;
        normal = capsule_normal(world - in.centre, in.axis_radius.xyz);
        lit = true;
        let clip = camera.view_proj * vec4<f32>(world, 1.0);
        out.depth = clip.z / clip.w;
    }
    out.normal_roughness = vec4<f32>(normal, 1.0);
    out.base_metallic = vec4<f32>(0.0, 0.0, 0.0, 0.0);
    let emissive = select(vec3<f32>(0.0), min(in.luminance, vec3<f32>(HALF_MAX)), lit);
    out.emissive_occlusion = vec4<f32>(emissive, 1.0);
    out.distance = ray_distance(world);
    return out;
}
