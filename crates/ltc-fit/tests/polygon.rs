//! The LTC's integral over a polygon (`Ltc::integrate_polygon`, the exact closed form) against a
//! numerical integration of the lobe over the polygon's solid angle, for fitted lobes across
//! roughness and view angle, rectangles above, across and below the horizon, and from behind;
//! and the shaders' form (`Ltc::integrate_polygon_clipless`, the horizon-clipped sphere) against
//! the exact one.

use glam::DVec3;
use ltc_fit::{embedded_table, Lobe, Ltc};

/// A rectangle's corners, counter-clockwise about its own +Z (it emits along −Z).
fn rect(centre: DVec3, x_axis: DVec3, y_axis: DVec3, half_w: f64, half_h: f64) -> [DVec3; 4] {
    let (x, y) = (x_axis * half_w, y_axis * half_h);
    [centre + x + y, centre - x + y, centre - x - y, centre + x - y]
}

/// Unit axes x, y of a rectangle whose +Z is `z` (x × y = z).
fn frame(z: DVec3) -> (DVec3, DVec3) {
    let z = z.normalize();
    let x = DVec3::Y.cross(z).normalize();
    (x, z.cross(x))
}

/// ∫ D(ω) dω over the rectangle's solid angle from the origin, where it faces the origin, by the
/// midpoint rule on an n × n grid over its area (dω = dA cos θ' / d²), above the surface only.
fn numeric(ltc: &Ltc, r: &[DVec3; 4], n: usize) -> f64 {
    let (o, ex, ey) = (r[2], r[3] - r[2], r[1] - r[2]);
    let normal = ex.cross(ey).normalize(); // +Z of the light
    let area = ex.cross(ey).length();
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let q = o + ex * ((i as f64 + 0.5) / n as f64) + ey * ((j as f64 + 0.5) / n as f64);
            let d2 = q.length_squared();
            let w = q / d2.sqrt();
            // The light emits along −Z: the origin must lie on that side.
            let facing = -normal.dot(-w);
            if facing <= 0.0 || w.z <= 0.0 {
                continue;
            }
            sum += ltc.eval(w) * facing / d2;
        }
    }
    sum * area / (n * n) as f64
}

#[test]
fn the_closed_form_equals_the_numerical_integral_of_fitted_lobes() {
    let spec = embedded_table(Lobe::Specular);
    let diff = embedded_table(Lobe::Diffuse);
    // Each rectangle's +Z points away from the point, tilted: it emits towards the point.
    let cases = [
        ("above", DVec3::new(0.3, -0.2, 1.5), DVec3::new(0.1, 0.0, 1.0), 0.5, 0.3),
        ("off to the side", DVec3::new(1.4, 0.5, 0.8), DVec3::new(1.0, 0.2, 0.3), 0.4, 0.4),
        ("across the horizon", DVec3::new(0.8, 0.1, 0.05), DVec3::new(1.0, 0.0, 0.4), 0.3, 0.5),
        ("large and near", DVec3::new(0.0, 0.0, 0.3), DVec3::Z, 1.0, 1.0),
        ("one corner below the horizon", DVec3::new(0.6, 0.2, 0.3), DVec3::new(1.0, 0.3, 0.5), 0.35, 0.35),
    ];
    let mut worst: f64 = 0.0;
    for (roughness, cos_theta) in [(0.3, 0.9), (0.5, 0.5), (0.8, 0.2), (1.0, 0.95)] {
        for (lobe, table) in [("specular", &spec), ("diffuse", &diff)] {
            let ltc = table.lookup(roughness, cos_theta).ltc;
            for (name, centre, z, hw, hh) in cases {
                let (x, y) = frame(z);
                let r = rect(centre, x, y, hw, hh);
                let closed = ltc.integrate_polygon(&r);
                let num = numeric(&ltc, &r, 600);
                let err = (closed - num).abs() / num.max(1e-3);
                worst = worst.max(err);
                assert!(
                    err < 1e-3,
                    "{lobe} r={roughness} cos={cos_theta} {name}: closed {closed}, numeric {num}"
                );
            }
        }
    }
    assert!(worst > 0.0, "the comparison compared nothing");
    if std::env::var_os("LTC_POLYGON_VERBOSE").is_some() {
        eprintln!("worst relative error {worst:.2e}");
    }
}

/// The clip of a quad with one corner below the plane leaves a pentagon.
#[test]
fn a_quad_with_one_corner_below_the_horizon_clips_to_a_pentagon() {
    let (x, y) = frame(DVec3::new(1.0, 0.3, 0.5));
    let r = rect(DVec3::new(0.6, 0.2, 0.3), x, y, 0.35, 0.35);
    assert_eq!(r.iter().filter(|v| v.z < 0.0).count(), 1, "{r:?}");
    assert_eq!(ltc_fit::ltc::clip_to_upper_half_space(r).len(), 5);
}

/// The shaders' form: exact but for the edge fit (2e-5) and the table's cells that straddle the
/// clipping boundary where the sphere of the same F is wholly above the horizon (measured 5e-4),
/// and within 5 % of |F| of the exact clip where it is not (measured 3.2 %).
#[test]
fn the_horizon_clipped_sphere_is_close_to_the_exact_clip() {
    let table = ltc_fit::form_factor::FormFactorTable::renderer();
    let spec = embedded_table(Lobe::Specular);
    let (mut above, mut clipped): (f64, f64) = (0.0, 0.0);
    for (roughness, cos_theta) in [(0.1, 0.9), (0.3, 0.9), (0.5, 0.5), (0.8, 0.2), (1.0, 0.95)] {
        let ltc = spec.lookup(roughness, cos_theta).ltc;
        for (centre, z, hw, hh) in [
            (DVec3::new(0.3, -0.2, 1.5), DVec3::new(0.1, 0.0, 1.0), 0.5, 0.3),
            (DVec3::new(1.4, 0.5, 0.8), DVec3::new(1.0, 0.2, 0.3), 0.4, 0.4),
            (DVec3::new(0.8, 0.1, 0.05), DVec3::new(1.0, 0.0, 0.4), 0.3, 0.5),
            (DVec3::new(0.6, 0.2, 0.3), DVec3::new(1.0, 0.3, 0.5), 0.35, 0.35),
        ] {
            let (x, y) = frame(z);
            let r = rect(centre, x, y, hw, hh);
            let exact = ltc.integrate_polygon(&r);
            let got = ltc.integrate_polygon_clipless(&r, table);
            let f = ltc_fit::form_factor::polygon_vector_form_factor(&r.map(|v| ltc.transform_inverse(v)));
            let sphere_above = f.z > 0.0 && f.z * f.z > f.length_squared() * f.length();
            let polygon_above = r.iter().all(|&v| ltc.transform_inverse(v).z >= 0.0);
            if sphere_above && polygon_above {
                above = above.max((got - exact).abs() / exact);
            } else {
                clipped = clipped.max((got - exact).abs() / f.length());
            }
        }
    }
    assert!(above > 0.0 && above < 1e-3, "above the horizon: worst relative error {above}");
    assert!(clipped > 0.0 && clipped < 0.05, "clipped: worst error {clipped} of |F|");
}

#[test]
fn a_rectangle_below_the_horizon_or_seen_from_behind_adds_nothing() {
    let ltc = embedded_table(Lobe::Specular).lookup(0.4, 0.6).ltc;
    let below = rect(DVec3::new(0.2, 0.1, -0.5), DVec3::X, DVec3::Y, 0.4, 0.4);
    assert_eq!(ltc.integrate_polygon(&below), 0.0);
    // Above the point but facing up (its +Z towards the point): the point is behind it.
    let flipped = rect(DVec3::new(0.0, 0.0, 1.0), DVec3::Y, DVec3::X, 0.5, 0.5);
    assert_eq!(ltc.integrate_polygon(&flipped), 0.0);
    // The same rectangle facing the point is seen.
    let facing = rect(DVec3::new(0.0, 0.0, 1.0), DVec3::X, DVec3::Y, 0.5, 0.5);
    assert!(ltc.integrate_polygon(&facing) > 0.01);
    // A rectangle of zero area, and one in the tangent plane: finite, 0.
    let flat = rect(DVec3::new(0.5, 0.0, 0.0), DVec3::X, DVec3::Y, 0.3, 0.3);
    let none = rect(DVec3::new(0.0, 0.0, 1.0), DVec3::X, DVec3::Y, 0.0, 0.0);
    for r in [flat, none] {
        let v = ltc.integrate_polygon(&r);
        assert!(v.is_finite() && v.abs() < 1e-12, "{v}");
    }
}

/// The clamped cosine over a small rectangle facing the point is its point-light limit:
/// E/L = A cos θ cos θ' / (π d²).
#[test]
fn a_small_rectangle_is_its_point_light_limit() {
    let centre = DVec3::new(0.6, -0.3, 1.2);
    let d = centre.length();
    let to = centre / d;
    // Facing the point: its +Z away from the point.
    let z = to;
    let x = z.cross(DVec3::Y).normalize();
    let y = z.cross(x);
    let r = rect(centre, x, y, 1e-3, 1e-3);
    let area = 4e-6;
    let expected = area * to.z * 1.0 / (std::f64::consts::PI * d * d);
    let got = Ltc::IDENTITY.integrate_polygon(&r);
    assert!((got - expected).abs() / expected < 1e-4, "{got} vs {expected}");
    let table = ltc_fit::form_factor::FormFactorTable::renderer();
    let clipless = Ltc::IDENTITY.integrate_polygon_clipless(&r, table);
    assert!((clipless - expected).abs() / expected < 1e-4, "{clipless} vs {expected}");
}
