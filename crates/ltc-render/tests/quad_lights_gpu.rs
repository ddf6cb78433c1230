//! The quad-light functions of the WGSL modules on the GPU, imported through naga_oil as any
//! renderer would, against their CPU twins: the LTC integral over a quad (`ltc_quad_integral`,
//! twin `ltc_fit::Ltc::integrate_polygon_clipless`) for fitted lobes across roughness and view
//! angle and quads above, across and below the horizon, seen from behind, tiny and large; and the
//! exact BRDF integrated over a rectangle (`brdf_rect_light`, twin
//! `ltc_render::cpu::shade_quad_brdf`).

use glam::DVec3;
use ltc_fit::brdf::Material;
use ltc_fit::{embedded_table, Lobe};
use ltc_render::composable::{
    self,
    naga_oil::compose::{Composer, NagaModuleDescriptor},
};
use ltc_render::cpu::{QuadLight, SurfacePoint};
use ltc_render::{GpuContext, TableSlot};

const SHADER: &str = "
#import ltc_render::ltc::ltc_quad_integral
struct Case { m: vec4<f32>, q0: vec4<f32>, q1: vec4<f32>, q2: vec4<f32>, q3: vec4<f32> }
@group(0) @binding(0) var<storage, read> cases: array<Case>;
@group(0) @binding(1) var<storage, read_write> results: array<f32>;
@compute @workgroup_size(1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let c = cases[id.x];
    // The rectangle's centre and half axes from its corners (counter-clockwise about its +Z).
    results[id.x] = ltc_quad_integral(c.m, 0.5 * (c.q0.xyz + c.q2.xyz), 0.5 * (c.q0.xyz - c.q1.xyz), 0.5 * (c.q1.xyz - c.q2.xyz));
}";

/// A quad's corners, counter-clockwise about its own +Z (`z`, which it does not emit towards).
fn quad(centre: DVec3, z: DVec3, half_w: f64, half_h: f64) -> [DVec3; 4] {
    let z = z.normalize();
    let x = DVec3::Y.cross(z).normalize_or(DVec3::X);
    let y = z.cross(x);
    let (x, y) = (x * half_w, y * half_h);
    [centre + x + y, centre - x + y, centre - x - y, centre + x - y]
}

/// Runs `main` of `source` (composed with every module of the crate, the LTC tables at group 1
/// binding 0 where it reads them) once per case: binding 0 the cases, binding 1 `per_case` f32
/// results each.
fn dispatch(gpu: &GpuContext, source: &str, cases: &[u8], count: usize, per_case: usize) -> Vec<f32> {
    let mut composer = Composer::default();
    composable::add_to(&mut composer, TableSlot { group: 1, binding: 0 }).expect("modules");
    let module = composer
        .make_naga_module(NagaModuleDescriptor { source, file_path: "test.wgsl", ..Default::default() })
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&composer)));
    let shader = gpu.device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("quad light test"),
        source: wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(module)),
    });
    let pipeline = gpu.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("quad light test"),
        layout: None,
        module: &shader,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    use wgpu::util::DeviceExt;
    let input = gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("cases"),
        contents: cases,
        usage: wgpu::BufferUsages::STORAGE,
    });
    let output = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("results"),
        size: (4 * per_case * count) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: input.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: output.as_entire_binding() },
        ],
    });
    let tables = (source.contains("ltc_pixel") || source.contains("ltc_quad_integral")).then(|| {
        let g = ltc_render::LtcGpuTables::embedded(&gpu.device, &gpu.queue);
        // The derived layout holds the header (binding 0) only where the shader looks the LTCs up;
        // the nodes and the horizon table (binding 1) in both.
        let mut entries = vec![wgpu::BindGroupEntry {
            binding: 1,
            resource: wgpu::BindingResource::TextureView(g.nodes()),
        }];
        if source.contains("ltc_pixel") {
            entries.push(wgpu::BindGroupEntry { binding: 0, resource: g.buffer().as_entire_binding() });
        }
        gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("tables"),
            layout: &pipeline.get_bind_group_layout(1),
            entries: &entries,
        })
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        if let Some(t) = &tables {
            pass.set_bind_group(1, t, &[]);
        }
        pass.dispatch_workgroups(count as u32, 1, 1);
    }
    gpu.queue.submit([encoder.finish()]);
    let bytes = ltc_render::readback::read_buffer(&gpu.device, &gpu.queue, &output).expect("read");
    ltc_render::readback::f32s(&bytes)
}

#[test]
fn the_gpu_quad_integral_equals_its_cpu_twin() {
    let gpu = GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let quads = [
        quad(DVec3::new(0.3, -0.2, 1.5), DVec3::new(0.1, 0.0, 1.0), 0.5, 0.3),
        quad(DVec3::new(1.4, 0.5, 0.8), DVec3::new(1.0, 0.2, 0.3), 0.4, 0.4),
        quad(DVec3::new(0.8, 0.1, 0.05), DVec3::new(1.0, 0.0, 0.4), 0.3, 0.5),
        quad(DVec3::new(0.0, 0.0, 0.3), DVec3::Z, 1.0, 1.0),
        quad(DVec3::new(0.2, 0.1, -0.5), DVec3::Z, 0.4, 0.4),
        quad(DVec3::new(0.0, 0.0, 1.0), DVec3::NEG_Z, 0.5, 0.5),
        quad(DVec3::new(2.0, -1.0, 3.0), DVec3::new(2.0, -1.0, 3.0), 0.01, 0.02),
        quad(DVec3::new(0.5, 0.0, 0.0), DVec3::Z, 0.3, 0.3),
        // One corner below the horizon: horizon-clipped as a sphere.
        quad(DVec3::new(0.6, 0.2, 0.3), DVec3::new(1.0, 0.3, 0.5), 0.35, 0.35),
    ];
    let (spec, diff) = (embedded_table(Lobe::Specular), embedded_table(Lobe::Diffuse));
    let mut cases: Vec<[f32; 20]> = vec![];
    let mut expected = vec![];
    for (roughness, cos_theta) in [(0.05, 0.9), (0.3, 0.9), (0.5, 0.5), (0.8, 0.2), (1.0, 0.95)] {
        for table in [&spec, &diff] {
            let ltc = table.lookup(roughness, cos_theta).ltc;
            for q in &quads {
                let mut c = [0.0f32; 20];
                c[..4].copy_from_slice(&[ltc.m00 as f32, ltc.m02 as f32, ltc.m20 as f32, ltc.m22 as f32]);
                for (k, v) in q.iter().enumerate() {
                    c[4 + 4 * k..7 + 4 * k].copy_from_slice(&v.as_vec3().to_array());
                }
                cases.push(c);
                // The twin from the same f32 inputs the GPU gets.
                let q32 = q.map(|v| v.as_vec3().as_dvec3());
                let ltc32 = ltc_fit::Ltc {
                    m00: f64::from(ltc.m00 as f32),
                    m02: f64::from(ltc.m02 as f32),
                    m20: f64::from(ltc.m20 as f32),
                    m22: f64::from(ltc.m22 as f32),
                };
                let table = ltc_fit::form_factor::FormFactorTable::renderer();
                expected.push(ltc32.integrate_polygon_clipless(&q32, table));
            }
        }
    }
    let got = dispatch(&gpu, SHADER, bytemuck::cast_slice(&cases), cases.len(), 1);
    let (mut nonzero, mut clipped_lit) = (0, 0);
    for (i, (g, e)) in got.iter().zip(&expected).enumerate() {
        let (g, e) = (f64::from(*g), *e);
        assert!(g.is_finite() && g >= 0.0, "case {i}: {g}");
        if i % quads.len() == quads.len() - 1 {
            clipped_lit += usize::from(e > 1e-3);
        }
        // An absolute floor far below the tiny quad's values (~1e-5), so that its short edges
        // count; f32's own error is ~3 % in the far tail of a roughness-0.05 lobe (~2e-5).
        let tolerance = 1e-6 + 2e-3 * e;
        assert!((g - e).abs() <= tolerance, "case {i}: GPU {g}, CPU {e}");
        nonzero += usize::from(e > 1e-3);
    }
    // The quad across the horizon is seen by most lobes (not by the sharpest).
    assert!(clipped_lit >= 5, "the clipped quad is lit in {clipped_lit} of 10 cases");
    // Three of the nine quads are below the horizon, behind the point or in its tangent plane.
    assert!(nonzero > cases.len() / 3, "{nonzero} of {} cases see the quad", cases.len());
    gpu.check().expect("no validation error");
}

/// The base colour of the material cases.
const BASE: DVec3 = DVec3::new(0.8, 0.6, 0.4);

/// One case of the material shaders below — normal +z and roughness, view and metallic, base
/// colour, the quad's corners, as the WGSL `Case` holds them — with the surface point and the
/// light of luminance 1 its CPU twin takes, from the same f32 values.
fn material_case(
    roughness: f64,
    metallic: f64,
    view_deg: f64,
    q: &[DVec3; 4],
) -> ([f32; 28], SurfacePoint, QuadLight) {
    let t = view_deg.to_radians();
    let v = DVec3::new(t.sin(), 0.0, t.cos()).as_vec3();
    let mut c = [0.0f32; 28];
    c[..4].copy_from_slice(&[0.0, 0.0, 1.0, roughness as f32]);
    c[4..8].copy_from_slice(&[v.x, v.y, v.z, metallic as f32]);
    c[8..11].copy_from_slice(&BASE.as_vec3().to_array());
    for (k, p) in q.iter().enumerate() {
        c[12 + 4 * k..15 + 4 * k].copy_from_slice(&p.as_vec3().to_array());
    }
    let s = SurfacePoint {
        position: DVec3::ZERO,
        normal: DVec3::Z,
        view: v.as_dvec3(),
        material: Material { base_color: BASE, metallic, roughness: f64::from(roughness as f32) },
        emissive: DVec3::ZERO,
    };
    (c, s, QuadLight { corners: q.map(|p| p.as_vec3().as_dvec3()), luminance: DVec3::ONE })
}

/// The diffuse sum before the diffuse colour (what the GPU's sums hold; the resolve applies the
/// colour), or NaN for a metal, which has none.
fn diffuse_over_colour(s: &SurfacePoint, diff: DVec3) -> f64 {
    let c = s.material.diffuse_color();
    if c.x > 0.0 {
        diff.x / c.x
    } else {
        f64::NAN
    }
}

/// A material shader: its imports, then the `Case` the cases hold (normal +z and roughness,
/// view and metallic, base colour, the quad's corners) and an entry point that reads the case's
/// `n` and `v` and runs `body`, which writes `results[id.x]`.
macro_rules! material_shader {
    ($imports:literal, $body:literal) => {
        concat!(
            $imports,
            "
struct Case { n_r: vec4<f32>, v_m: vec4<f32>, base: vec4<f32>, q0: vec4<f32>, q1: vec4<f32>, q2: vec4<f32>, q3: vec4<f32> }
@group(0) @binding(0) var<storage, read> cases: array<Case>;
@group(0) @binding(1) var<storage, read_write> results: array<vec4<f32>>;
@compute @workgroup_size(1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let c = cases[id.x];
    let n = c.n_r.xyz;
    let v = c.v_m.xyz;
    let quad = array<vec3<f32>, 4>(c.q0.xyz, c.q1.xyz, c.q2.xyz, c.q3.xyz);
",
            $body,
            "}\n"
        )
    };
}

const BRDF_SHADER: &str = material_shader!(
    "#import ltc_render::shading::{BrdfPixel, brdf_rect_light}
#import ltc_render::brdf::alpha_from_roughness
#import ltc_render::lights::Sums",
    "    let f0 = mix(vec3<f32>(0.04), c.base.xyz, c.v_m.w);
    let px = BrdfPixel(vec3<f32>(0.0), n, v, clamp(dot(n, v), 1e-4, 1.0), c.n_r.w, alpha_from_roughness(c.n_r.w), f0);
    var acc = Sums(vec3<f32>(0.0), vec3<f32>(0.0));
    // The rectangle's centre and half axes (corners counter-clockwise about its +Z).
    let centre = 0.5 * (quad[0] + quad[2]);
    brdf_rect_light(px, centre, 0.5 * (quad[0] - quad[1]), 0.5 * (quad[1] - quad[2]), vec3<f32>(1.0), 48u, &acc);
    results[id.x] = vec4<f32>(acc.spec, acc.diff.x);
"
);

#[test]
fn the_gpu_quad_brdf_equals_its_cpu_twin() {
    use ltc_render::cpu::shade_quad_brdf;
    let gpu = GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let quads = [
        quad(DVec3::new(0.3, -0.2, 1.5), DVec3::new(0.1, 0.0, 1.0), 0.5, 0.3),
        quad(DVec3::new(1.4, 0.5, 0.8), DVec3::new(1.0, 0.2, 0.3), 0.4, 0.4),
        quad(DVec3::new(0.8, 0.1, 0.05), DVec3::new(1.0, 0.0, 0.4), 0.3, 0.5),
        quad(DVec3::new(0.0, 0.0, 1.0), DVec3::NEG_Z, 0.5, 0.5),
    ];
    let mut cases: Vec<[f32; 28]> = vec![];
    let mut expected = vec![];
    for (roughness, metallic, view_deg) in
        [(0.25, 0.0, 0.0), (0.5, 1.0, 45.0), (1.0, 0.0, 75.0), (0.75, 1.0, 30.0)]
    {
        for q in &quads {
            let (c, s, light) = material_case(roughness, metallic, view_deg, q);
            cases.push(c);
            let (spec, diff) = shade_quad_brdf(&s, &light, 48);
            expected.push((spec, diffuse_over_colour(&s, diff)));
        }
    }
    let got = dispatch(&gpu, BRDF_SHADER, bytemuck::cast_slice(&cases), cases.len(), 4);
    let mut lit = 0;
    for (i, (g, (spec, diff))) in got.chunks_exact(4).zip(&expected).enumerate() {
        let gs = DVec3::new(f64::from(g[0]), f64::from(g[1]), f64::from(g[2]));
        assert!(gs.is_finite() && gs.min_element() >= 0.0 && g[3] >= 0.0, "case {i}: {g:?}");
        assert!(
            (gs - *spec).abs().max_element() <= 1e-6 + 1e-3 * spec.max_element(),
            "case {i}: GPU {gs:?}, CPU {spec:?}"
        );
        if diff.is_finite() {
            assert!(
                (f64::from(g[3]) - diff).abs() <= 1e-6 + 1e-3 * diff,
                "case {i}: GPU {}, CPU {diff}",
                g[3]
            );
        }
        lit += usize::from(spec.max_element() > 1e-4);
    }
    assert!(lit >= cases.len() / 2, "{lit} of {} cases lit", cases.len());
    gpu.check().expect("no validation error");
}

const WEIGHTS_SHADER: &str = material_shader!(
    "#import ltc_render::ltc::{ltc_pixel, ltc_quad_weights, ltc_resolve}",
    "    let px = ltc_pixel(vec3<f32>(0.0), n, v, c.n_r.w);
    let w = ltc_quad_weights(px, 0.5 * (quad[0] + quad[2]), 0.5 * (quad[0] - quad[1]), 0.5 * (quad[1] - quad[2]));
    let r = ltc_resolve(n, v, c.n_r.w, mix(vec3<f32>(0.04), c.base.xyz, c.v_m.w));
    // Radiance of a quad of luminance 1: specular, and diffuse before the diffuse colour.
    results[id.x] = vec4<f32>(r.specular * w.x, r.diffuse * w.y);
"
);

/// `ltc_quad_weights` adds into the point lights' sums: resolved by `ltc_resolve`, a quad of
/// luminance 1 gives the radiance of the CPU twin `cpu::shade_quad_ltc`.
#[test]
fn the_gpu_quad_weights_resolve_to_the_cpu_twin() {
    use ltc_render::cpu::shade_quad_ltc;
    let gpu = GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let (spec_t, diff_t) = (embedded_table(Lobe::Specular), embedded_table(Lobe::Diffuse));
    let quads = [
        quad(DVec3::new(0.3, -0.2, 1.5), DVec3::new(0.1, 0.0, 1.0), 0.5, 0.3),
        quad(DVec3::new(1.4, 0.5, 0.8), DVec3::new(1.0, 0.2, 0.3), 0.4, 0.4),
        quad(DVec3::new(0.6, 0.2, 0.3), DVec3::new(1.0, 0.3, 0.5), 0.35, 0.35),
    ];
    let mut cases: Vec<[f32; 28]> = vec![];
    let mut expected = vec![];
    for (roughness, metallic, view_deg) in [(0.2, 0.0, 10.0), (0.5, 1.0, 45.0), (0.9, 0.0, 70.0)] {
        for q in &quads {
            let (c, s, light) = material_case(roughness, metallic, view_deg, q);
            cases.push(c);
            let (spec, diff) = shade_quad_ltc(&s, &light, &spec_t, &diff_t);
            expected.push((spec, diffuse_over_colour(&s, diff)));
        }
    }
    let got = dispatch(&gpu, WEIGHTS_SHADER, bytemuck::cast_slice(&cases), cases.len(), 4);
    let mut lit = 0;
    for (i, (g, (spec, diff))) in got.chunks_exact(4).zip(&expected).enumerate() {
        let gs = DVec3::new(f64::from(g[0]), f64::from(g[1]), f64::from(g[2]));
        assert!(gs.is_finite() && gs.min_element() >= 0.0 && g[3] >= 0.0, "case {i}: {g:?}");
        lit += usize::from(spec.max_element() > 1e-3);
        assert!(
            (gs - *spec).abs().max_element() <= 1e-6 + 5e-3 * spec.max_element(),
            "case {i}: GPU {gs:?}, CPU {spec:?}"
        );
        if diff.is_finite() {
            assert!(
                (f64::from(g[3]) - diff).abs() <= 1e-6 + 5e-3 * diff,
                "case {i}: GPU {}, CPU {diff}",
                g[3]
            );
        }
    }
    assert!(lit >= cases.len() / 2, "{lit} of {} cases lit", cases.len());
    gpu.check().expect("no validation error");
}
