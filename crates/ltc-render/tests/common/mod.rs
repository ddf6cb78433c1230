pub mod gltf_writer;
pub mod twin;

/// The largest relative difference between two radiance images over RGB, with its pixel; values
/// are compared against 1e-6 of the second image's maximum at least.
#[allow(dead_code)] // for the GPU and culling tests, not every test crate
pub fn max_rel_diff(a: &[[f32; 4]], b: &[[f32; 4]]) -> (f64, usize) {
    let max = b.iter().map(|p| p[0].max(p[1]).max(p[2])).fold(0.0f32, f32::max) as f64;
    let mut worst = (0.0, 0);
    for (i, (p, q)) in a.iter().zip(b).enumerate() {
        for k in 0..3 {
            let (x, y) = (f64::from(p[k]), f64::from(q[k]));
            let e = (x - y).abs() / y.abs().max(1e-6 * max);
            if e > worst.0 {
                worst = (e, i);
            }
        }
    }
    worst
}
