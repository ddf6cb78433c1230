//! The disk integral as the shaders compute it (`ltc_disk_integral` in `shaders/ltc.wgsl`), written
//! out in f32 against the f64 form factor (`ellipse_vector_form_factor`): disks that fill a
//! cone about the mirror direction, seen through the specular lobe's M⁻¹ from roughness 0 to 0.5.
//! A sharp lobe inside a light makes the ellipse's negative eigenvalue 10⁻⁸ of the spread, which
//! f32 cannot hold from the cubic's root; the shader derives it from the other two roots.

use glam::{DVec3, Vec3, Vec4};
use ltc_fit::{embedded_table, Lobe};

/// M⁻¹ v, as `ltc_transform`.
fn tr(m: Vec4, v: Vec3) -> Vec3 {
    Vec3::new(m.x * v.x + m.y * v.z, v.y, m.z * v.x + m.w * v.z)
}
/// `ltc_cos_third_arccos`.
fn cos_third(x: f32) -> f32 {
    let s = (1.0 - x).clamp(0.0, 2.0).sqrt();
    -0.5 + s
        * (-0.408_240_6
            + s * (0.055_438_825
                + s * (-0.018_297_802 + s * (0.006_726_583 + s * (-0.001_932_781 + s * 0.000_280_376)))))
}
/// `ltc_disk_integral`'s vector form factor, before the horizon: f32 throughout.
fn gpu_disk(m: Vec4, c: Vec3, a: Vec3, b: Vec3) -> Vec3 {
    let (tc, ta, tb) = (tr(m, c), tr(m, a), tr(m, b));
    let d = ta * ta + tb * tb - tc * tc;
    let o = Vec3::new(ta.x * ta.y, ta.x * ta.z, ta.y * ta.z)
        + Vec3::new(tb.x * tb.y, tb.x * tb.z, tb.y * tb.z)
        - Vec3::new(tc.x * tc.y, tc.x * tc.z, tc.y * tc.z);
    let q = (d.x + d.y + d.z) / 3.0;
    let s = d - Vec3::splat(q);
    let p2 = ((s.dot(s) + 2.0 * o.dot(o)) / 6.0).max(1e-37);
    let inv_p = 1.0 / p2.sqrt();
    let bb = s * inv_p;
    let cc = o * inv_p;
    let det = bb.x * (bb.y * bb.z - cc.z * cc.z) - cc.x * (cc.x * bb.z - cc.z * cc.y)
        + cc.y * (cc.x * cc.z - bb.y * cc.y);
    let y = cos_third(0.5 * det);
    let mu = q + 2.0 * p2 * inv_p * y;
    let ed = bb - Vec3::splat(2.0 * y);
    let eo = cc;
    let a00 = ed.y * ed.z - eo.z * eo.z;
    let a11 = ed.x * ed.z - eo.y * eo.y;
    let a22 = ed.x * ed.y - eo.x * eo.x;
    let a01 = eo.y * eo.z - eo.x * ed.z;
    let a02 = eo.x * eo.z - eo.y * ed.y;
    let a12 = eo.x * eo.y - ed.x * eo.z;
    let t = tc;
    let v = Vec3::new(
        a00 * t.x + a01 * t.y + a02 * t.z,
        a01 * t.x + a11 * t.y + a12 * t.z,
        a02 * t.x + a12 * t.y + a22 * t.z,
    );
    // a'.(b' x c') as the shader forms it: |M^-1| a.(b x c) from the untransformed vectors.
    let det_m = (m.x * m.w - m.y * m.z) * a.dot(b.cross(c));
    let p = p2 * inv_p;
    let w = q - p * y;
    let pm_a = w * w - 3.0 * p * p * (1.0 - y * y);
    let det2 = det_m * det_m;
    let trust = mu.abs() >= 0.01 * p;
    let mu2 = if trust { mu } else { -det2 / pm_a.max(1e-37) };
    let pm = if trust { -det2 / mu.min(-1e-37) } else { pm_a };
    let sm = 2.0 * q - 2.0 * p * y;
    let den = (pm - mu2 * sm + mu2 * mu2).max(1e-37);
    let f2 = if mu2 < 0.0 { (pm / den).clamp(0.0, 1.0) } else { 0.0 };
    // F as ltc_axis_vector forms it from the LtcAxis (v, 1 / |v|, |F|).
    v * ((1.0 / v.dot(v).max(1e-37).sqrt()) * f2.sqrt())
}
/// `ltc_orthonormal`.
fn orth(w: DVec3) -> DVec3 {
    let sign = if w.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (sign + w.z);
    let b = w.x * w.y * a;
    DVec3::new(1.0 + sign * w.x * w.x * a, sign * b, -sign * w.x)
}
#[test]
fn the_f32_disk_integral_holds_a_sharp_lobe_inside_a_light() {
    let spec = embedded_table(Lobe::Specular);
    for rough in [0.0, 0.02, 0.05, 0.1, 0.2, 0.5] {
        for nv in [0.9, 0.5, 0.2] {
            let l = spec.lookup(rough, nv).ltc;
            let m = Vec4::new(l.m00 as f32, l.m02 as f32, l.m20 as f32, l.m22 as f32);
            let mut worst = (0.0f64, 0.0, 0.0);
            // mirror direction in local frame: view at angle acos(nv) in xz; mirror = (-sin, 0, cos)
            let st = (1.0 - nv * nv).sqrt();
            let mirror = DVec3::new(-st, 0.0, nv);
            for k in 0..400 {
                let sin_s = [0.02, 0.05, 0.1, 0.3, 0.7][k % 5];
                let t = sin_s / (1.0f64 - sin_s * sin_s).sqrt();
                let off = (k as f64 * 0.37).sin() * 2.0 * sin_s;
                let phi = k as f64 * 2.39996;
                let perp = orth(mirror);
                let perp2 = mirror.cross(perp);
                let w = (mirror + (perp * phi.cos() + perp2 * phi.sin()) * off).normalize();
                if w.z < 0.05 {
                    continue;
                }
                let a = orth(w) * t;
                let b = w.cross(a);
                let f64v = ltc_fit::form_factor::ellipse_vector_form_factor(
                    l.transform_inverse(w),
                    l.transform_inverse(a),
                    l.transform_inverse(b),
                );
                let f32v = gpu_disk(m, w.as_vec3(), a.as_vec3(), b.as_vec3()).as_dvec3();
                let e = (f32v - f64v).length() / f64v.length().max(1e-3);
                if e > worst.0 {
                    worst = (e, sin_s, f64v.length());
                }
            }
            println!(
                "roughness {rough}, n.v {nv}: largest relative error of F {:.2e} (sin s {}, |F| {:.4})",
                worst.0, worst.1, worst.2
            );
            // Measured: 2.3e-3 / 1.4e-3 / 5.5e-2 at roughness 0 (n.v 0.9 / 0.5 / 0.2), below 5e-3
            // from 0.05 on (before the fix: 100 % at roughness 0 and 0.02, 18 % at 0.05).
            let bound = match (rough < 0.05, nv < 0.3) {
                (true, true) => 0.06,
                (true, false) => 0.003,
                (false, true) => 0.005,
                (false, false) => 5e-4,
            };
            assert!(worst.0 <= bound, "roughness {rough}, n.v {nv}: {} > {bound}", worst.0);
        }
    }
}
