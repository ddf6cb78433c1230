//! Rectangle lights on the CPU: the LTC's closed form (`cpu::shade_quad_ltc`, method §9)
//! against the exact BRDF integrated over the rectangle (`cpu::shade_quad_brdf`), across
//! roughness, metallic, view angle and placement, with the quadrature's own convergence.

use glam::DVec3;
use ltc_fit::brdf::Material;
use ltc_fit::{embedded_table, Lobe};
use ltc_render::cpu::{shade_quad_brdf, shade_quad_ltc, QuadLight, SurfacePoint};

fn point(roughness: f64, metallic: f64, view_deg: f64) -> SurfacePoint {
    let t = view_deg.to_radians();
    SurfacePoint {
        position: DVec3::ZERO,
        normal: DVec3::Z,
        view: DVec3::new(t.sin(), 0.0, t.cos()),
        material: Material { base_color: DVec3::new(0.8, 0.6, 0.4), metallic, roughness },
        emissive: DVec3::ZERO,
    }
}

/// Rectangles facing the point (each emits along −z_axis, towards the point): above it, off to
/// the side and tilted, in the mirror direction of a grazing view, near and large, and one that
/// reaches below the horizon.
fn lights() -> Vec<(&'static str, QuadLight)> {
    let face = |centre: DVec3| centre.normalize();
    let rect = |centre: DVec3, z: DVec3, w: f64, h: f64| {
        let z = z.normalize();
        let x = DVec3::Y.cross(z).normalize();
        QuadLight::rectangle(centre, x, z, w, h, DVec3::ONE)
    };
    vec![
        ("above", rect(DVec3::new(0.0, 0.2, 1.5), DVec3::Z, 0.5, 0.3)),
        ("to the side", rect(DVec3::new(1.2, 0.4, 1.0), face(DVec3::new(1.2, 0.4, 1.0)), 0.4, 0.4)),
        (
            "in the mirror direction",
            rect(DVec3::new(-1.5, 0.0, 0.6), face(DVec3::new(-1.5, 0.0, 0.6)), 0.3, 0.5),
        ),
        ("near and large", rect(DVec3::new(0.1, 0.0, 0.4), DVec3::Z, 1.0, 1.0)),
        ("across the horizon", rect(DVec3::new(0.8, 0.0, 0.1), DVec3::new(1.0, 0.0, 0.2), 0.5, 0.5)),
    ]
}

fn rel(a: DVec3, b: DVec3) -> f64 {
    (a - b).abs().element_sum() / b.abs().element_sum().max(1e-12)
}

#[test]
fn the_quadrature_converges() {
    for (name, q) in lights() {
        for r in [0.1, 0.5, 1.0] {
            let s = point(r, 0.0, 45.0);
            let (s1, d1) = shade_quad_brdf(&s, &q, 128);
            let (s2, d2) = shade_quad_brdf(&s, &q, 256);
            assert!(rel(s1 + d1, s2 + d2) < 2e-3, "{name} r={r}: {:?} vs {:?}", s1 + d1, s2 + d2);
        }
    }
}

/// The error of the LTC against the exact BRDF over a rectangle, per configuration: the
/// figures `docs/measurements.md` gives (2026-12-17).
#[test]
fn the_ltc_of_a_rectangle_is_close_to_the_exact_brdf() {
    let (spec_t, diff_t) = (embedded_table(Lobe::Specular), embedded_table(Lobe::Diffuse));
    // Summed over the configurations, as an image's relL1 sums over its pixels: |LTC − BRDF|
    // and |BRDF|, total, specular, diffuse.
    let mut sums = [[0.0f64; 2]; 3];
    let (mut total, mut spec, mut diff) = (vec![], vec![], vec![]);
    for (name, q) in lights() {
        for roughness in [0.25, 0.5, 0.75, 1.0] {
            for metallic in [0.0, 1.0] {
                for view in [0.0, 45.0, 75.0] {
                    let s = point(roughness, metallic, view);
                    let (ls, ld) = shade_quad_ltc(&s, &q, &spec_t, &diff_t);
                    let (bs, bd) = shade_quad_brdf(&s, &q, 256);
                    assert!(
                        ls.is_finite()
                            && ld.is_finite()
                            && ls.min_element() >= 0.0
                            && ld.min_element() >= 0.0
                    );
                    let e = rel(ls + ld, bs + bd);
                    if std::env::var_os("LTC_QUAD_VERBOSE").is_some() {
                        eprintln!("{name:>24} r={roughness:.2} m={metallic} view={view:>2}: rel {e:.4} (BRDF {:.5})", (bs + bd).element_sum());
                    }
                    for (k, (a, b)) in [(ls + ld, bs + bd), (ls, bs), (ld, bd)].into_iter().enumerate() {
                        sums[k][0] += (a - b).abs().element_sum();
                        sums[k][1] += b.abs().element_sum();
                    }
                    total.push(e);
                    spec.push(rel(ls, bs));
                    if metallic == 0.0 {
                        diff.push(rel(ld, bd));
                    }
                }
            }
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let rel_l1 = sums.map(|[d, b]| d / b);
    if std::env::var_os("LTC_QUAD_VERBOSE").is_some() {
        eprintln!(
            "{} configurations: relL1 total {:.4}, specular {:.4}, diffuse {:.4}; per configuration, median total {:.4}, specular {:.4}, diffuse {:.4}",
            total.len(), rel_l1[0], rel_l1[1], rel_l1[2], median(&mut total), median(&mut spec), median(&mut diff)
        );
    }
    assert!(
        rel_l1[0] < 0.03 && rel_l1[1] < 0.06 && rel_l1[2] < 0.015,
        "relL1 total / specular / diffuse {rel_l1:?}"
    );
}
