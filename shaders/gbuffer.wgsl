// The G-buffer pass: instanced meshes write normal + roughness, base colour + metallic,
// emissive and the distance along the camera ray.

struct Camera {
    view_proj: mat4x4<f32>,
    position: vec4<f32>,
}

@group(0) @binding(0) var<uniform> camera: Camera;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // Instance: model matrix columns, material.
    @location(2) model0: vec4<f32>,
    @location(3) model1: vec4<f32>,
    @location(4) model2: vec4<f32>,
    @location(5) model3: vec4<f32>,
    // rgb base colour, a metallic
    @location(6) base_metallic: vec4<f32>,
    // rgb emissive, a roughness
    @location(7) emissive_roughness: vec4<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) base_metallic: vec4<f32>,
    @location(3) emissive_roughness: vec4<f32>,
}

@vertex
fn vs_gbuffer(in: VertexIn) -> VertexOut {
    let model = mat4x4<f32>(in.model0, in.model1, in.model2, in.model3);
    let world = model * vec4<f32>(in.position, 1.0);
    // Normal matrix: inverse transpose of the upper 3x3 (cofactor form, no division).
    let m = mat3x3<f32>(in.model0.xyz, in.model1.xyz, in.model2.xyz);
    let cof = mat3x3<f32>(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
    var out: VertexOut;
    out.clip = camera.view_proj * world;
    out.world = world.xyz;
    out.normal = cof * in.normal;
    out.base_metallic = in.base_metallic;
    out.emissive_roughness = in.emissive_roughness;
    return out;
}

struct GBuffer {
    @location(0) normal_roughness: vec4<f32>,
    @location(1) base_metallic: vec4<f32>,
    @location(2) emissive: vec4<f32>,
    @location(3) distance: f32,
}

@fragment
fn fs_gbuffer(in: VertexOut, @builtin(front_facing) front: bool) -> GBuffer {
    var n = normalize(in.normal);
    if !front {
        n = -n;
    }
    var out: GBuffer;
    out.normal_roughness = vec4<f32>(n, in.emissive_roughness.w);
    out.base_metallic = in.base_metallic;
    out.emissive = vec4<f32>(in.emissive_roughness.xyz, 1.0);
    out.distance = length(in.world - camera.position.xyz);
    return out;
}
