// Per-frame data and the G-buffer as the lighting and resolve passes read it (group 0), and the
// surface of a pixel.
#define_import_path ltc_render::frame

#import ltc_render::ltc::ltc_n_dot_v

struct Frame {
    camera_pos: vec4<f32>,
    // Camera basis: the ray through NDC (x, y) is forward + x * right + y * up (perspective), or
    // forward from camera_pos + x * right + y * up (orthographic).
    forward: vec4<f32>,
    right: vec4<f32>,
    up: vec4<f32>,
    // width, height, orthographic (1) or perspective (0), 0
    size: vec4<u32>,
    // The cluster grid's pixel-to-cluster map (ClusterGrid.slicing in clusters.wgsl), for the
    // clustered loop's pixel_cluster.
    cluster_map: vec4<f32>,
}

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var gbuf_normal_roughness: texture_2d<f32>;
@group(0) @binding(2) var gbuf_base_metallic: texture_2d<f32>;
@group(0) @binding(3) var gbuf_emissive: texture_2d<f32>;
// The distance along the camera ray, stored as the bits of an f32.
@group(0) @binding(4) var gbuf_distance: texture_2d<u32>;

struct Surface {
    covered: bool,
    position: vec3<f32>,
    normal: vec3<f32>,
    view: vec3<f32>,
    roughness: f32,
    base_color: vec3<f32>,
    metallic: f32,
    emissive: vec3<f32>,
}

fn pixel_ndc(p: vec2<u32>) -> vec2<f32> {
    let size = vec2<f32>(frame.size.xy);
    return vec2<f32>((f32(p.x) + 0.5) / size.x * 2.0 - 1.0, 1.0 - (f32(p.y) + 0.5) / size.y * 2.0);
}

// World-space direction of the camera ray through the centre of pixel p. (Branch-free: the
// projection is data, not control flow.)
fn pixel_ray(p: vec2<u32>) -> vec3<f32> {
    let ndc = pixel_ndc(p);
    let perspective = normalize(frame.forward.xyz + ndc.x * frame.right.xyz + ndc.y * frame.up.xyz);
    return select(perspective, frame.forward.xyz, frame.size.z == 1u);
}

// Where that ray starts: the eye, or for an orthographic camera its point on the view plane.
fn pixel_origin(p: vec2<u32>) -> vec3<f32> {
    let ndc = pixel_ndc(p);
    let k = select(0.0, 1.0, frame.size.z == 1u);
    return frame.camera_pos.xyz + k * (ndc.x * frame.right.xyz + ndc.y * frame.up.xyz);
}

// The surface of a compute invocation's pixel; not covered outside the frame.
fn pixel_surface(p: vec2<u32>) -> Surface {
    if p.x >= frame.size.x || p.y >= frame.size.y {
        var none: Surface;
        none.covered = false;
        return none;
    }
    return load_surface(p);
}

fn load_surface(p: vec2<u32>) -> Surface {
    var s: Surface;
    let t = bitcast<f32>(textureLoad(gbuf_distance, p, 0).x);
    s.covered = t > 0.0;
    let ray = pixel_ray(p);
    s.position = pixel_origin(p) + ray * t;
    s.view = -ray;
    let nr = textureLoad(gbuf_normal_roughness, p, 0);
    let n_len2 = dot(nr.xyz, nr.xyz);
    s.normal = select(s.view, nr.xyz * inverseSqrt(n_len2), n_len2 > 1e-12);
    s.roughness = clamp(nr.w, 0.0, 1.0);
    let bm = textureLoad(gbuf_base_metallic, p, 0);
    s.base_color = bm.xyz;
    s.metallic = clamp(bm.w, 0.0, 1.0);
    s.emissive = textureLoad(gbuf_emissive, p, 0).xyz;
    return s;
}

// n.v as every shading path uses it (ltc.wgsl).
fn shading_n_dot_v(s: Surface) -> f32 {
    return ltc_n_dot_v(s.normal, s.view);
}
