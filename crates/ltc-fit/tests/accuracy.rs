//! The accuracy targets of the committed tables, measured pointwise against the exact lobes, on
//! the nodes and half-way between them (a deterministic subsample of the report's points; the
//! README's figures are the report on all of them).

use ltc_fit::lobe::Target;
use ltc_fit::report::{evaluate, evaluation_points, magnitudes_by_quadrature, summarize};
use ltc_fit::{embedded_table, reference, Lobe};

fn every<T: Copy>(v: &[T], k: usize) -> Vec<T> {
    v.iter().copied().step_by(k).collect()
}

#[test]
fn specular_table_beats_the_published_one_for_point_lights() {
    let ours = embedded_table(Lobe::Specular);
    let published = reference::load_ltc_code(&reference::ltc_code_csv_path()).expect("reference table");
    let pts = every(&evaluation_points(&ours, (0.1, 1.0), 80.0), 5);
    assert!(pts.iter().any(|p| p.2) && pts.iter().any(|p| !p.2), "nodes and in-between points");
    let rel = |t| summarize(&evaluate(t, &pts, 2048).iter().map(|e| e.rel_l1).collect::<Vec<_>>());
    let (a, b) = (rel(&ours), rel(&published));
    assert!(a.mean <= 0.06, "mean relL1 {} > 0.06", a.mean);
    assert!(a.p90 <= 0.16, "p90 relL1 {} > 0.16", a.p90);
    assert!(a.mean < b.mean && a.p90 < b.p90, "ours {a:?} vs published {b:?}");
}

#[test]
fn low_roughness_peak_is_within_three_percent_between_nodes() {
    let t = embedded_table(Lobe::Specular);
    let pts: Vec<_> = evaluation_points(&t, (0.02, 0.1), 80.0).into_iter().filter(|p| !p.2).collect();
    let pts = every(&pts, 3);
    for e in evaluate(&t, &pts, 256) {
        assert!(
            (e.peak_ratio - 1.0).abs() <= 0.03,
            "peak ratio {} at r = {}, cosθ = {}",
            e.peak_ratio,
            e.roughness,
            e.cos_theta
        );
    }
}

#[test]
fn diffuse_table_matches_burley() {
    let t = embedded_table(Lobe::Diffuse);
    let pts = every(&evaluation_points(&t, (0.0, 1.0), 88.0), 5);
    let s = summarize(&evaluate(&t, &pts, 2048).iter().map(|e| e.rel_l1).collect::<Vec<_>>());
    assert!(s.mean <= 0.02, "diffuse mean relL1 {}", s.mean);
    assert!(s.max <= 0.04, "diffuse max relL1 {}", s.max);
}

#[test]
fn magnitudes_match_an_independent_integral() {
    for lobe in Lobe::ALL {
        let t = embedded_table(lobe);
        // At nodes: within 0.5 %.
        let mut worst_node = 0.0f64;
        for ti in (0..64).step_by(7) {
            for ai in (0..64).step_by(9) {
                let (r, c) = (t.roughness_at(ai), t.cos_theta_at(ti));
                let (m, f) = magnitudes_by_quadrature(&Target::new(lobe, r, c, t.alpha_min()), 400);
                let node = t.node(ai, ti);
                worst_node = worst_node.max((node.magnitude / m - 1.0).abs());
                assert!(
                    (node.magnitude / m - 1.0).abs() <= 0.005,
                    "{lobe:?} n at ({ai},{ti}): {} vs {m}",
                    node.magnitude
                );
                if lobe == Lobe::Specular && f > 1e-3 {
                    assert!(
                        (node.fresnel / f - 1.0).abs() <= 0.01,
                        "f_D at ({ai},{ti}): {} vs {f}",
                        node.fresnel
                    );
                }
            }
        }
        // Between nodes: the interpolated magnitude within 1 % (95th percentile).
        let pts: Vec<_> = evaluation_points(&t, (0.0, 1.0), 88.0).into_iter().filter(|p| !p.2).collect();
        let errs: Vec<f64> = every(&pts, 23)
            .iter()
            .map(|&(r, c, _)| {
                let (m, _) = magnitudes_by_quadrature(&Target::new(lobe, r, c, t.alpha_min()), 300);
                (t.lookup(r, c).magnitude / m - 1.0).abs()
            })
            .collect();
        let p95 = {
            let mut e = errs.clone();
            e.sort_by(f64::total_cmp);
            e[(e.len() as f64 * 0.95) as usize]
        };
        println!("{lobe:?}: magnitude error at nodes max {worst_node:.5}, between nodes p95 {p95:.5}");
        assert!(p95 <= 0.01, "{lobe:?}: p95 of interpolated magnitude error {p95}");
    }
}
