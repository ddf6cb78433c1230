//! Wall time of the full default fit (specular + diffuse, 64 × 64, point-light L1), the figure
//! the README reports. `cargo bench -p ltc-fit --bench full_fit`; `LTC_FIT_THREADS` sets the
//! worker count (default: all cores). Under `cargo test` a 6 × 6 fit runs once as a smoke test.

use ltc_fit::fit::{fit_table, FitConfig};
use ltc_fit::Lobe;
use std::time::Instant;

fn main() {
    let bench = std::env::args().any(|a| a == "--bench");
    let config = if bench {
        FitConfig::default()
    } else {
        FitConfig {
            n_roughness: 6,
            n_theta: 6,
            samples: 256,
            magnitude_samples: 1024,
            ..FitConfig::default()
        }
    };
    let threads = std::env::var("LTC_FIT_THREADS").ok().and_then(|v| v.parse().ok()).unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
    let t0 = Instant::now();
    let mut per = vec![];
    for lobe in Lobe::ALL {
        let t = Instant::now();
        let table = pool.install(|| fit_table(lobe, &config, &|_| {}));
        assert!(table.nodes().iter().all(|n| n.ltc.is_valid()));
        per.push((lobe.name(), t.elapsed().as_secs_f64()));
    }
    let total = t0.elapsed().as_secs_f64();
    println!(
        "full_fit {}x{} on {} threads: specular {:.1} s, diffuse {:.1} s, total {:.1} s",
        config.n_roughness,
        config.n_theta,
        pool.current_num_threads(),
        per[0].1,
        per[1].1,
        total
    );
}
