//! The CPU twin of the lighting passes: shades a read-back G-buffer with `ltc-fit`'s functions
//! and table lookup, in f64, so tests can compare it with the GPU pixel by pixel.
//!
//! It mirrors the shaders' conventions (pixel rays, n·v clamp, local frame) but evaluates the
//! LTC in its textbook form, E·D_o(ω) with D_o from [`ltc_fit::Ltc::eval`], rather than the
//! shaders' unnormalized-vector algebra, so the two check each other.

use crate::{Camera, Light, ShadingMode};
use glam::DVec3;
use ltc_fit::brdf::{
    alpha_from_roughness, d_ggx, diffuse_burley, fresnel_schlick, visibility_smith_ggx_correlated, Material,
};
use ltc_fit::LtcTable;

/// A G-buffer read back from the GPU, decoded to f32.
#[derive(Clone, Debug, PartialEq)]
pub struct GBufferData {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Normal and roughness per pixel.
    pub normal_roughness: Vec<[f32; 4]>,
    /// Linear base colour and metallic per pixel.
    pub base_metallic: Vec<[f32; 4]>,
    /// Emissive per pixel.
    pub emissive: Vec<[f32; 4]>,
    /// Distance along the camera ray (0: background).
    pub distance: Vec<f32>,
}

/// A shaded surface point, as the shaders build it.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint {
    /// World position.
    pub position: DVec3,
    /// Unit normal.
    pub normal: DVec3,
    /// Unit direction to the eye.
    pub view: DVec3,
    /// Material.
    pub material: Material,
    /// Emissive radiance.
    pub emissive: DVec3,
}

impl GBufferData {
    /// Returns the surface at pixel (x, y), or `None` for background.
    pub fn surface(&self, x: u32, y: u32, cam: &Camera) -> Option<SurfacePoint> {
        let i = (x + y * self.width) as usize;
        if self.distance[i] <= 0.0 {
            return None;
        }
        // The ray and position exactly as `pixel_ray` / `load_surface` build them, in f32: a sharp
        // lobe turns a 1e-6 offset of the inputs into a 1e-3 change of radiance, so the twin
        // starts from the same inputs as the GPU.
        let ndc = (
            (x as f32 + 0.5) / self.width as f32 * 2.0 - 1.0,
            1.0 - (y as f32 + 0.5) / self.height as f32 * 2.0,
        );
        let (origin, ray32) = cam.ndc_ray(ndc.0, ndc.1, self.width as f32 / self.height as f32);
        let position = (origin + ray32 * self.distance[i]).as_dvec3();
        let ray = ray32.as_dvec3();
        let [nx, ny, nz, r] = self.normal_roughness[i].map(f64::from);
        let n = DVec3::new(nx, ny, nz);
        let normal = if n.length_squared() > 1e-12 { n.normalize() } else { -ray };
        let [br, bg, bb, m] = self.base_metallic[i].map(f64::from);
        let [er, eg, eb, _] = self.emissive[i].map(f64::from);
        Some(SurfacePoint {
            position,
            normal,
            view: -ray,
            material: Material {
                base_color: DVec3::new(br, bg, bb),
                metallic: m.clamp(0.0, 1.0),
                roughness: r.clamp(0.0, 1.0),
            },
            emissive: DVec3::new(er, eg, eb),
        })
    }
}

/// Returns n·v clamped to [1e-4, 1], as `ltc_n_dot_v` in `ltc.wgsl`.
pub fn shading_n_dot_v(s: &SurfacePoint) -> f64 {
    s.normal.dot(s.view).clamp(1e-4, 1.0)
}

/// Returns t1 of the local frame, as `ltc_tangent` in `ltc.wgsl`.
pub fn tangent_t1(n: DVec3, v: DVec3) -> DVec3 {
    let t = v - n * n.dot(v);
    if t.length_squared() > 1e-10 {
        return t.normalize();
    }
    let sign = if n.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x)
}

/// Computes the specular and diffuse radiance of one surface point lit by `lights` (any type,
/// through [`Light::incidence`]), in a shading mode.
pub fn shade(
    s: &SurfacePoint,
    lights: &[Light],
    mode: ShadingMode,
    specular: &LtcTable,
    diffuse: &LtcTable,
) -> (DVec3, DVec3) {
    let n = s.normal;
    let nv = shading_n_dot_v(s);
    let m = s.material;
    let c = m.diffuse_color();
    let (mut spec, mut diff) = (DVec3::ZERO, DVec3::ZERO);
    match mode {
        ShadingMode::Ltc => {
            let t1 = tangent_t1(n, s.view);
            let t2 = n.cross(t1);
            let (ls, ld) = (specular.lookup(m.roughness, nv), diffuse.lookup(m.roughness, nv));
            let f0 = m.f0();
            let scale = DVec3::new(ls.specular_scale(f0.x), ls.specular_scale(f0.y), ls.specular_scale(f0.z));
            for l in lights {
                let (w, irradiance) = l.incidence(s.position);
                if n.dot(w) <= 0.0 {
                    continue;
                }
                let e = l.color.as_dvec3() * irradiance;
                let local = DVec3::new(t1.dot(w), t2.dot(w), n.dot(w));
                spec += e * ls.ltc.eval(local);
                diff += e * ld.ltc.eval(local);
            }
            (scale * spec, c * ld.magnitude * diff)
        }
        ShadingMode::Brdf => {
            let alpha = alpha_from_roughness(m.roughness);
            for l in lights {
                let (w, irradiance) = l.incidence(s.position);
                let nl = n.dot(w);
                if nl <= 0.0 {
                    continue;
                }
                let h = (s.view + w).normalize();
                let (nh, lh) = (n.dot(h).clamp(0.0, 1.0), w.dot(h).clamp(0.0, 1.0));
                let e = l.color.as_dvec3() * irradiance * nl;
                let dv = d_ggx(nh, alpha) * visibility_smith_ggx_correlated(nv, nl, alpha);
                spec += e * dv * fresnel_schlick(m.f0(), lh);
                diff += e * diffuse_burley(nv, nl, lh, m.roughness);
            }
            (spec, c * diff)
        }
        ShadingMode::Floor => {
            for l in lights {
                let (w, irradiance) = l.incidence(s.position);
                diff += l.color.as_dvec3() * irradiance * n.dot(w).max(0.0);
            }
            (DVec3::ZERO, diff)
        }
    }
}

/// Computes the full radiance (specular + diffuse + emissive) of every pixel, RGB, rows top to
/// bottom; background pixels are 0.
pub fn shade_image(
    g: &GBufferData,
    camera: &Camera,
    lights: &[Light],
    mode: ShadingMode,
    specular: &LtcTable,
    diffuse: &LtcTable,
) -> Vec<[DVec3; 2]> {
    let mut out = Vec::with_capacity((g.width * g.height) as usize);
    for y in 0..g.height {
        for x in 0..g.width {
            out.push(match g.surface(x, y, camera) {
                Some(s) => {
                    let (sp, di) = shade(&s, lights, mode, specular, diffuse);
                    [sp, di + s.emissive]
                }
                None => [DVec3::ZERO, DVec3::ZERO],
            });
        }
    }
    out
}

/// A rectangle (or any parallelogram) light as the area-light functions take it: its corners in
/// world space, counter-clockwise about its own +Z (it emits along −Z, as `EXT_lights_area`
/// lights do), and its luminance in cd/m² (colour × intensity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadLight {
    /// The corners, counter-clockwise about the light's +Z.
    pub corners: [DVec3; 4],
    /// Luminance, cd/m², per channel.
    pub luminance: DVec3,
}

impl QuadLight {
    /// Makes a `width` × `height` rectangle at `centre` with its width along `x_axis` and its
    /// emitting side towards −`z_axis` (both unit, perpendicular).
    ///
    /// ```
    /// use glam::DVec3;
    /// let q = ltc_render::cpu::QuadLight::rectangle(DVec3::Y, DVec3::X, DVec3::Y, 2.0, 1.0, DVec3::ONE);
    /// assert_eq!(q.corners[0], DVec3::new(1.0, 1.0, -0.5));
    /// ```
    pub fn rectangle(
        centre: DVec3,
        x_axis: DVec3,
        z_axis: DVec3,
        width: f64,
        height: f64,
        luminance: DVec3,
    ) -> Self {
        let x = x_axis * (0.5 * width);
        let y = z_axis.cross(x_axis) * (0.5 * height);
        Self { corners: [centre + x + y, centre - x + y, centre - x - y, centre + x - y], luminance }
    }
}

/// Computes the specular and diffuse radiance of a quad light at a surface point by LTC
/// (`docs/method.md` §9): each lobe's integral over the quad ([`ltc_fit::Ltc::integrate_polygon`]),
/// with the magnitudes and Fresnel factors of the point lights.
pub fn shade_quad_ltc(
    s: &SurfacePoint,
    q: &QuadLight,
    specular: &LtcTable,
    diffuse: &LtcTable,
) -> (DVec3, DVec3) {
    let (n, nv, m) = (s.normal, shading_n_dot_v(s), s.material);
    let t1 = tangent_t1(n, s.view);
    let t2 = n.cross(t1);
    let local = q.corners.map(|p| {
        let d = p - s.position;
        DVec3::new(t1.dot(d), t2.dot(d), n.dot(d))
    });
    let (ls, ld) = (specular.lookup(m.roughness, nv), diffuse.lookup(m.roughness, nv));
    let f0 = m.f0();
    let scale = DVec3::new(ls.specular_scale(f0.x), ls.specular_scale(f0.y), ls.specular_scale(f0.z));
    let spec = q.luminance * scale * ls.ltc.integrate_polygon(&local);
    let diff = q.luminance * m.diffuse_color() * ld.magnitude * ld.ltc.integrate_polygon(&local);
    (spec, diff)
}

/// Computes the specular and diffuse radiance of a parallelogram light (corners 1, 2 and 3 span it)
/// at a surface point by the exact BRDF of Eq. 28 integrated over its area: the midpoint rule on
/// `n` × `n` cells, each a direction l with solid angle dA cos θ′ / d² (θ′ at the light's emitting
/// side; nothing from its back), above the surface's horizon only. The reference the LTC is
/// measured against.
pub fn shade_quad_brdf(s: &SurfacePoint, q: &QuadLight, n: u32) -> (DVec3, DVec3) {
    // Corner 2 is the origin of the grid; the edges from it.
    let [_, b, o, d] = q.corners;
    let (ex, ey) = (d - o, b - o);
    let emit = -ex.cross(ey).normalize_or_zero();
    let cell = ex.cross(ey).length() / f64::from(n * n);
    let (nrm, nv, m) = (s.normal, shading_n_dot_v(s), s.material);
    let alpha = alpha_from_roughness(m.roughness);
    let (mut spec, mut diff) = (DVec3::ZERO, DVec3::ZERO);
    for i in 0..n {
        for j in 0..n {
            let p =
                o + ex * ((f64::from(i) + 0.5) / f64::from(n)) + ey * ((f64::from(j) + 0.5) / f64::from(n));
            let to = p - s.position;
            let d2 = to.length_squared();
            if d2 <= 0.0 {
                continue;
            }
            let l = to / d2.sqrt();
            let (nl, facing) = (nrm.dot(l), emit.dot(-l));
            if nl <= 0.0 || facing <= 0.0 {
                continue;
            }
            let dw = cell * facing / d2;
            let h = (s.view + l).normalize();
            let (nh, lh) = (nrm.dot(h).clamp(0.0, 1.0), l.dot(h).clamp(0.0, 1.0));
            let dv = d_ggx(nh, alpha) * visibility_smith_ggx_correlated(nv, nl, alpha);
            spec += fresnel_schlick(m.f0(), lh) * (dv * nl * dw);
            diff += DVec3::splat(diffuse_burley(nv, nl, lh, m.roughness) * nl * dw);
        }
    }
    (q.luminance * spec, q.luminance * m.diffuse_color() * diff)
}
