// A capsule's geometry, the points within a radius r of the segment c +- h (a sphere's of length 0):
// where a ray enters it and its equal-area cells, for the sphere and tube lights' exact BRDF
// (shading.wgsl) and their drawn surfaces (gbuffer.wgsl). Pure functions; no bindings. CPU twin:
// ltc_render::cpu::CapsuleLight.
#define_import_path ltc_render::capsule

#import ltc_render::brdf::PI

// The distance along the unit ray o + t d to where it enters a ball (centre c, radius r), or -1.
fn ray_enters_ball(o: vec3<f32>, d: vec3<f32>, c: vec3<f32>, r: f32) -> f32 {
    let oc = o - c;
    let b = dot(d, oc);
    let disc = b * b - (dot(oc, oc) - r * r);
    if disc < 0.0 {
        return -1.0;
    }
    return -b - sqrt(disc);
}

// Where the unit ray o + t d first meets a capsule (centre c, half axis h, radius r) from outside:
// the nearest of where it enters the infinite cylinder (if there between the caps) and where it
// enters either end's ball (the flat ends of the cylinder lie inside the balls); t < 0 for a miss.
fn ray_enters_capsule(o: vec3<f32>, d: vec3<f32>, c: vec3<f32>, h: vec3<f32>, r: f32) -> f32 {
    var best = 1e30;
    let hh = dot(h, h);
    let oc = o - c;
    let dh = dot(d, h);
    let a = hh - dh * dh;
    if a > 1e-9 * hh {
        let bq = hh * dot(d, oc) - dot(oc, h) * dh;
        let cq = hh * (dot(oc, oc) - r * r) - dot(oc, h) * dot(oc, h);
        let disc = bq * bq - a * cq;
        if disc >= 0.0 {
            let t = (-bq - sqrt(disc)) / a;
            let y = dot(oc + d * t, h);
            if t > 0.0 && abs(y) <= hh {
                best = t;
            }
        }
    }
    // Both ends written out, not as a loop: every loop iteration counts against lavapipe's limit
    // per invocation (lighting.wgsl's Batch), and BRDF mode calls this once per cell of a tube.
    let t0 = ray_enters_ball(o, d, c - h, r);
    let t1 = ray_enters_ball(o, d, c + h, r);
    best = min(best, min(select(1e30, t0, t0 > 0.0), select(1e30, t1, t1 > 0.0)));
    return select(-1.0, best, best < 1e30);
}

// The point of a capsule's surface (centre c, half axis h of unit axis a and length hl, radius r,
// the unit vectors t, b across it) at cell (u, v), and its outward normal: by Archimedes' hat-box
// theorem the area of a cylinder of radius r and of its ball's zones alike is 2 pi r per unit of
// length along the axis, so the axial coordinate uniform over the capsule's whole length
// (2 hl + 2 r) and the angle uniform make equal-area cells of the cylinder and the caps at once.
struct CapsulePoint {
    p: vec3<f32>,
    normal: vec3<f32>,
}

fn capsule_point(c: vec3<f32>, a: vec3<f32>, hl: f32, r: f32, t: vec3<f32>, b: vec3<f32>, u: f32, v: f32) -> CapsulePoint {
    let z = (2.0 * u - 1.0) * (hl + r);
    let phi = 2.0 * PI * v;
    let around = t * cos(phi) + b * sin(phi);
    let end = clamp(z, -hl, hl);
    let zc = z - end;
    let normal = a * (zc / r) + around * (sqrt(max(r * r - zc * zc, 0.0)) / r);
    return CapsulePoint(c + a * end + normal * r, normal);
}

// The outward unit normal of a capsule (half axis h) at a point q of its surface, relative to
// its centre: away from the segment's nearest point.
fn capsule_normal(q: vec3<f32>, h: vec3<f32>) -> vec3<f32> {
    let along = clamp(dot(q, h) / max(dot(h, h), 1e-30), -1.0, 1.0);
    return normalize(q - h * along);
}
