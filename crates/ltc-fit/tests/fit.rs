//! The fitter reproduces the committed tables and does not depend on the thread count.

use ltc_fit::fit::{fit_rows, fit_table, FitConfig, Objective};
use ltc_fit::{embedded_table, io, Lobe};

#[test]
fn refitting_sample_rows_reproduces_the_committed_tables() {
    let config = FitConfig::default();
    for lobe in Lobe::ALL {
        let committed = embedded_table(lobe);
        let rows = [0, 9, 31];
        let fitted = fit_rows(lobe, &config, &rows, &|_| {});
        for (row, &t) in fitted.iter().zip(&rows) {
            for (a, node) in row.iter().enumerate() {
                let c = committed.node(a, t);
                let (x, y) = (node.ltc.inverse_rows(), c.ltc.inverse_rows());
                for k in 0..9 {
                    // f32 rounding of the committed file; the same build gives the same bits.
                    let tol = 2e-6 * y[k].abs().max(1e-3);
                    assert!(
                        (x[k] - y[k]).abs() <= tol,
                        "{lobe:?} node ({a},{t}) entry {k}: {} vs {}",
                        x[k],
                        y[k]
                    );
                }
                assert!((node.magnitude - c.magnitude).abs() <= 2e-6 * c.magnitude.max(1e-3));
                assert!((node.fresnel - c.fresnel).abs() <= 2e-6 * c.fresnel.max(1e-3));
            }
        }
    }
}

#[test]
fn output_is_byte_identical_for_any_thread_count() {
    let config = FitConfig {
        n_roughness: 8,
        n_theta: 8,
        samples: 256,
        magnitude_samples: 1024,
        ..FitConfig::default()
    };
    for objective in [Objective::PointL1, Objective::AreaL3] {
        let config = FitConfig { objective, ..config.clone() };
        let bytes = |threads| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
            io::to_bytes(&pool.install(|| fit_table(Lobe::Specular, &config, &|_| {})))
        };
        let one = bytes(1);
        assert_eq!(one, bytes(2));
        assert_eq!(one, bytes(3));
    }
}
