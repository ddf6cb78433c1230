//! The WGSL integral of an LTC lobe over a quad (`ltc_quad_integral` in `ltc.wgsl`, imported
//! through naga_oil as any renderer would) against its CPU twin `ltc_fit::Ltc::integrate_polygon`,
//! on the GPU: fitted lobes across roughness and view angle, quads above, across and below the
//! horizon, seen from behind, tiny and large.

use glam::DVec3;
use ltc_fit::{embedded_table, Lobe};
use ltc_render::composable::{
    self,
    naga_oil::compose::{Composer, NagaModuleDescriptor},
};
use ltc_render::{GpuContext, TableSlot};

const SHADER: &str = "
#import ltc_render::ltc::ltc_quad_integral
struct Case { m: vec4<f32>, q0: vec4<f32>, q1: vec4<f32>, q2: vec4<f32>, q3: vec4<f32> }
@group(0) @binding(0) var<storage, read> cases: array<Case>;
@group(0) @binding(1) var<storage, read_write> results: array<f32>;
@compute @workgroup_size(1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let c = cases[id.x];
    results[id.x] = ltc_quad_integral(c.m, array<vec3<f32>, 4>(c.q0.xyz, c.q1.xyz, c.q2.xyz, c.q3.xyz));
}";

/// A quad's corners, counter-clockwise about its own +Z (`z`, which it does not emit towards).
fn quad(centre: DVec3, z: DVec3, half_w: f64, half_h: f64) -> [DVec3; 4] {
    let z = z.normalize();
    let x = DVec3::Y.cross(z).normalize_or(DVec3::X);
    let y = z.cross(x);
    let (x, y) = (x * half_w, y * half_h);
    [centre + x + y, centre - x + y, centre - x - y, centre + x - y]
}

#[test]
fn the_gpu_quad_integral_equals_its_cpu_twin() {
    let gpu = GpuContext::new().unwrap_or_else(|e| panic!("{e}"));
    let mut composer = Composer::default();
    composable::add_to(&mut composer, TableSlot { group: 1, binding: 0 }).expect("modules");
    let module = composer
        .make_naga_module(NagaModuleDescriptor {
            source: SHADER,
            file_path: "test.wgsl",
            ..Default::default()
        })
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&composer)));
    let shader = gpu.device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("ltc quad integral"),
        source: wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(module)),
    });
    let pipeline = gpu.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("ltc quad integral"),
        layout: None,
        module: &shader,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });

    let quads = [
        quad(DVec3::new(0.3, -0.2, 1.5), DVec3::new(0.1, 0.0, 1.0), 0.5, 0.3),
        quad(DVec3::new(1.4, 0.5, 0.8), DVec3::new(1.0, 0.2, 0.3), 0.4, 0.4),
        quad(DVec3::new(0.8, 0.1, 0.05), DVec3::new(1.0, 0.0, 0.4), 0.3, 0.5),
        quad(DVec3::new(0.0, 0.0, 0.3), DVec3::Z, 1.0, 1.0),
        quad(DVec3::new(0.2, 0.1, -0.5), DVec3::Z, 0.4, 0.4),
        quad(DVec3::new(0.0, 0.0, 1.0), DVec3::NEG_Z, 0.5, 0.5),
        quad(DVec3::new(2.0, -1.0, 3.0), DVec3::new(2.0, -1.0, 3.0), 0.01, 0.02),
        quad(DVec3::new(0.5, 0.0, 0.0), DVec3::Z, 0.3, 0.3),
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
                expected.push(ltc32.integrate_polygon(&q32));
            }
        }
    }
    use wgpu::util::DeviceExt;
    let input = gpu.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("cases"),
        contents: bytemuck::cast_slice(&cases),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let output = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("results"),
        size: 4 * cases.len() as u64,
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
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.dispatch_workgroups(cases.len() as u32, 1, 1);
    }
    gpu.queue.submit([encoder.finish()]);
    let got = ltc_render::readback::f32s(
        &ltc_render::readback::read_buffer(&gpu.device, &gpu.queue, &output).expect("read"),
    );
    let mut nonzero = 0;
    for (i, (g, e)) in got.iter().zip(&expected).enumerate() {
        let (g, e) = (f64::from(*g), *e);
        assert!(g.is_finite() && g >= 0.0, "case {i}: {g}");
        assert!((g - e).abs() <= 1e-5 + 2e-3 * e, "case {i}: GPU {g}, CPU {e}");
        nonzero += usize::from(e > 1e-3);
    }
    // Three of the eight quads are below the horizon, behind the point or in its tangent plane.
    assert!(nonzero > cases.len() / 3, "{nonzero} of {} cases see the quad", cases.len());
    gpu.check().expect("no validation error");
}
