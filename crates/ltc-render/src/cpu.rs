//! The CPU twin of the lighting passes: shades a read-back G-buffer with `ltc-fit`'s functions
//! and table lookup, in f64, so tests can compare it with the GPU pixel by pixel.
//!
//! It mirrors the shaders' conventions (pixel rays, n·v clamp, local frame) but evaluates the
//! LTC in its textbook form, E·D_o(ω) with D_o from [`ltc_fit::Ltc::eval`], rather than the
//! shaders' unnormalized-vector algebra, so the two check each other.

use crate::lights::area::Planar;
pub use crate::lights::area::{DiskLight, QuadLight};
use crate::lights::capsule::orthonormal;
pub use crate::lights::capsule::CapsuleLight;
use crate::lights::rect::DEFAULT_AREA_SAMPLES;
use crate::{Camera, Light, ShadingMode};
use glam::DVec3;
use ltc_fit::brdf::{
    alpha_from_roughness, d_ggx, diffuse_burley, fresnel_schlick, visibility_smith_ggx_correlated, Material,
};
use ltc_fit::form_factor::FormFactorTable;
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
    orthonormal(n)
}

/// Computes the specular and diffuse radiance of one surface point lit by `lights` (any type:
/// punctual lights through [`Light::incidence`], area lights through [`Light::quad`] and
/// [`Light::disk_light`]), in a
/// shading mode; BRDF mode samples an area light on [`DEFAULT_AREA_SAMPLES`]² cells
/// ([`shade_with_area_samples`] for another count).
pub fn shade(
    s: &SurfacePoint,
    lights: &[Light],
    mode: ShadingMode,
    specular: &LtcTable,
    diffuse: &LtcTable,
) -> (DVec3, DVec3) {
    shade_with_area_samples(s, lights, mode, specular, diffuse, DEFAULT_AREA_SAMPLES)
}

/// Computes what [`shade`] does, with BRDF mode's area lights sampled on `area_samples`² cells
/// (the renderer's [`crate::Renderer::set_area_light_samples`]).
pub fn shade_with_area_samples(
    s: &SurfacePoint,
    lights: &[Light],
    mode: ShadingMode,
    specular: &LtcTable,
    diffuse: &LtcTable,
    area_samples: u32,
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
                if !area_lights(l, s) {
                    continue;
                }
                if let Some(q) = l.quad() {
                    let local = q.corners.map(|p| {
                        let d = p - s.position;
                        DVec3::new(t1.dot(d), t2.dot(d), n.dot(d))
                    });
                    let lum = q.luminance * area_window(l, s.position);
                    let table = FormFactorTable::renderer();
                    spec += lum * ls.ltc.integrate_polygon_clipless(&local, table);
                    diff += lum * ld.ltc.integrate_polygon_clipless(&local, table);
                    continue;
                }
                if let Some(d) = l.disk_light() {
                    let (sp, di) = disk_ltc_sums(s, &d, specular, diffuse);
                    let window = area_window(l, s.position);
                    spec += sp * window;
                    diff += di * window;
                    continue;
                }
                if let Some(k) = l.capsule() {
                    let (sp, di) = capsule_ltc_sums(s, &k, specular, diffuse);
                    let window = area_window(l, s.position);
                    spec += sp * window;
                    diff += di * window;
                    continue;
                }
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
                if !area_lights(l, s) {
                    continue;
                }
                if let Some(mut q) = l.quad() {
                    q.luminance *= area_window(l, s.position);
                    let (sp, di) = quad_brdf_sums(s, &q, area_samples);
                    spec += sp;
                    diff += di;
                    continue;
                }
                if let Some(d) = l.disk_light() {
                    let lum = d.luminance * area_window(l, s.position);
                    let (sp, di) = area_brdf_sums(s, &d.planar(), lum, area_samples);
                    spec += sp;
                    diff += di;
                    continue;
                }
                if let Some(mut k) = l.capsule() {
                    k.luminance *= area_window(l, s.position);
                    let (sp, di) = capsule_brdf_sums(s, &k, area_samples);
                    spec += sp;
                    diff += di;
                    continue;
                }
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
            for l in lights.iter().filter(|l| area_lights(l, s)) {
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

/// Whether a light may light the surface point: every punctual light (their own terms test
/// the horizon), an area light where [`QuadLight::can_light`], [`DiskLight::can_light`] or
/// [`CapsuleLight::can_light`] says so (the shaders' test, in every mode).
fn area_lights(l: &Light, s: &SurfacePoint) -> bool {
    let rect = l.quad().is_none_or(|q| q.can_light(s.position, s.normal));
    rect && l.disk_light().is_none_or(|d| d.can_light(s.position, s.normal))
        && l.capsule().is_none_or(|k| k.can_light(s.position, s.normal))
}

/// The range window of an area light at `p`: of the distance to its centre, as the shaders'
/// (`area_light_window`).
fn area_window(l: &Light, p: DVec3) -> f64 {
    crate::lights::range_window((l.position.as_dvec3() - p).length_squared(), f64::from(l.range))
}

/// Computes the specular and diffuse radiance of a disk light at a surface point by LTC
/// (`docs/method.md` §9): each lobe's integral over the ellipse its M⁻¹ makes of the disk
/// ([`ltc_fit::Ltc::integrate_ellipse_clipless`]), with the magnitudes and Fresnel factors of the
/// point lights; nothing where the light cannot light the point ([`DiskLight::can_light`]).
pub fn shade_disk_ltc(
    s: &SurfacePoint,
    d: &DiskLight,
    specular: &LtcTable,
    diffuse: &LtcTable,
) -> (DVec3, DVec3) {
    resolve_sums(s, disk_ltc_sums(s, d, specular, diffuse), specular, diffuse)
}

/// Turns an area light's two LTC sums into specular and diffuse radiance at `s`: the magnitudes
/// and Fresnel factors of the point lights, the diffuse colour (the twin of `ltc_resolve`'s
/// factors without the |M⁻¹|/π that the area lights' weights undo).
fn resolve_sums(
    s: &SurfacePoint,
    (sums_spec, sums_diff): (DVec3, DVec3),
    specular: &LtcTable,
    diffuse: &LtcTable,
) -> (DVec3, DVec3) {
    let (nv, m) = (shading_n_dot_v(s), s.material);
    let (ls, ld) = (specular.lookup(m.roughness, nv), diffuse.lookup(m.roughness, nv));
    let f0 = m.f0();
    let scale = DVec3::new(ls.specular_scale(f0.x), ls.specular_scale(f0.y), ls.specular_scale(f0.z));
    (scale * sums_spec, m.diffuse_color() * ld.magnitude * sums_diff)
}

/// The two sums of a disk light by LTC (before the resolve's factors).
fn disk_ltc_sums(s: &SurfacePoint, d: &DiskLight, specular: &LtcTable, diffuse: &LtcTable) -> (DVec3, DVec3) {
    let (n, nv, m) = (s.normal, shading_n_dot_v(s), s.material);
    if !d.can_light(s.position, n) {
        return (DVec3::ZERO, DVec3::ZERO);
    }
    let t1 = tangent_t1(n, s.view);
    let t2 = n.cross(t1);
    let local = |v: DVec3| DVec3::new(t1.dot(v), t2.dot(v), n.dot(v));
    let (c, a, b) = (local(d.centre - s.position), local(d.radius_x), local(d.radius_y));
    let (ls, ld) = (specular.lookup(m.roughness, nv), diffuse.lookup(m.roughness, nv));
    let table = FormFactorTable::renderer();
    (
        d.luminance * ls.ltc.integrate_ellipse_clipless(c, a, b, table),
        d.luminance * ld.ltc.integrate_ellipse_clipless(c, a, b, table),
    )
}

/// Computes the specular and diffuse radiance of a disk light at a surface point by the exact
/// BRDF of Eq. 28 integrated over its solid angle, by the quadrature of [`shade_quad_brdf`] with
/// its area cells on the disk by the concentric map. The CPU twin of `brdf_area_light` for a disk.
pub fn shade_disk_brdf(s: &SurfacePoint, d: &DiskLight, n: u32) -> (DVec3, DVec3) {
    let (spec, diff) = area_brdf_sums(s, &d.planar(), d.luminance, n);
    (spec, s.material.diffuse_color() * diff)
}

/// Computes the specular and diffuse radiance of a quad light at a surface point by LTC
/// (`docs/method.md` §9): each lobe's integral over the quad as the shaders take it
/// ([`ltc_fit::Ltc::integrate_polygon_clipless`]), with the magnitudes and Fresnel factors of the
/// point lights; nothing where the light cannot light the point ([`QuadLight::can_light`]).
pub fn shade_quad_ltc(
    s: &SurfacePoint,
    q: &QuadLight,
    specular: &LtcTable,
    diffuse: &LtcTable,
) -> (DVec3, DVec3) {
    let (n, nv, m) = (s.normal, shading_n_dot_v(s), s.material);
    if !q.can_light(s.position, n) {
        return (DVec3::ZERO, DVec3::ZERO);
    }
    let t1 = tangent_t1(n, s.view);
    let t2 = n.cross(t1);
    let local = q.corners.map(|p| {
        let d = p - s.position;
        DVec3::new(t1.dot(d), t2.dot(d), n.dot(d))
    });
    let (ls, ld) = (specular.lookup(m.roughness, nv), diffuse.lookup(m.roughness, nv));
    let f0 = m.f0();
    let scale = DVec3::new(ls.specular_scale(f0.x), ls.specular_scale(f0.y), ls.specular_scale(f0.z));
    let table = FormFactorTable::renderer();
    let spec = q.luminance * scale * ls.ltc.integrate_polygon_clipless(&local, table);
    let diff =
        q.luminance * m.diffuse_color() * ld.magnitude * ld.ltc.integrate_polygon_clipless(&local, table);
    (spec, diff)
}

/// Computes the specular and diffuse radiance of a rectangle light at a surface point by the
/// exact BRDF of Eq. 28 integrated over its solid angle, the reference the LTC is measured
/// against: a deterministic quadrature of `n` × `n` cells twice over, the light's area at each
/// cell's midpoint and GGX's half vectors at each cell's midpoint (their reflected rays that hit
/// the light's emitting side), the specular combined by the balance heuristic so that a sharp
/// highlight converges as fast as a broad one, the diffuse from the area cells; above the
/// surface's horizon only, nothing from the light's back. The CPU twin of `brdf_rect_light`
/// (`shading.wgsl`).
pub fn shade_quad_brdf(s: &SurfacePoint, q: &QuadLight, n: u32) -> (DVec3, DVec3) {
    let (spec, diff) = quad_brdf_sums(s, q, n);
    (spec, s.material.diffuse_color() * diff)
}

/// The exact specular BRDF × n·l for the unit direction `l` and its half vector `h`, per
/// channel, and the density of GGX's half-vector sampling at `l`, D(h) n·h / (4 l·h).
fn specular_at(s: &SurfacePoint, alpha: f64, nv: f64, l: DVec3, h: DVec3, nl: f64) -> (DVec3, f64) {
    let m = s.material;
    let (nh, lh) = (s.normal.dot(h).clamp(0.0, 1.0), l.dot(h).clamp(0.0, 1.0));
    let d = d_ggx(nh, alpha);
    let f = fresnel_schlick(m.f0(), lh) * (d * visibility_smith_ggx_correlated(nv, nl, alpha) * nl);
    (f, d * nh / (4.0 * lh).max(1e-8))
}

/// The half vector of cell (u, w) of GGX's normal distribution sampled by inversion (Walter et al.
/// 2007, Eqs. 35–36), about `n`: the twin of `ggx_half_vector`.
fn ggx_half_vector(n: DVec3, alpha: f64, u: f64, w: f64) -> DVec3 {
    let cos2 = (1.0 - u) / (1.0 + (alpha * alpha - 1.0) * u);
    let sin_t = (1.0 - cos2).max(0.0).sqrt();
    let phi = 2.0 * std::f64::consts::PI * w;
    let t = orthonormal(n);
    t * (sin_t * phi.cos()) + n.cross(t) * (sin_t * phi.sin()) + n * cos2.sqrt()
}

/// A light cell of the area lights' quadratures, the direction `l` (unit, n·l = `nl` > 0) from the
/// light's own cells at solid-angle density `pdf_light`: its specular term by the balance
/// heuristic against GGX's half-vector density, and its diffuse term before the diffuse colour
/// (the twin of `brdf_light_cell`).
fn light_cell(s: &SurfacePoint, alpha: f64, nv: f64, l: DVec3, nl: f64, pdf_light: f64) -> (DVec3, f64) {
    let h = (s.view + l).normalize();
    let (f, pdf) = specular_at(s, alpha, nv, l, h, nl);
    let diff = diffuse_burley(nv, nl, l.dot(h).clamp(0.0, 1.0), s.material.roughness) * nl / pdf_light;
    (f / (pdf_light + pdf), diff)
}

/// [`shade_quad_brdf`]'s specular radiance and its diffuse sum before the diffuse colour (the
/// shaders' two sums).
fn quad_brdf_sums(s: &SurfacePoint, q: &QuadLight, n: u32) -> (DVec3, DVec3) {
    area_brdf_sums(s, &q.planar(), q.luminance, n)
}

/// The BRDF quadrature's two sums (the diffuse one before the diffuse colour) of a planar light
/// of luminance `luminance`: the twin of `brdf_area_light`.
fn area_brdf_sums(s: &SurfacePoint, light: &Planar, luminance: DVec3, n: u32) -> (DVec3, DVec3) {
    let (c, hx, hy) = (light.c, light.hx, light.hy);
    let normal = hx.cross(hy);
    let area = light.area();
    if area <= 0.0 {
        return (DVec3::ZERO, DVec3::ZERO);
    }
    let z = normal / normal.length();
    let to_centre = c - s.position;
    let (nrm, nv, m) = (s.normal, shading_n_dot_v(s), s.material);
    let alpha = alpha_from_roughness(m.roughness);
    let (mut spec, mut diff) = (DVec3::ZERO, 0.0);
    for i in 0..n {
        for j in 0..n {
            let (u, w) = ((f64::from(i) + 0.5) / f64::from(n), (f64::from(j) + 0.5) / f64::from(n));
            // The light's area at the cell.
            let to = to_centre + light.point(u, w);
            let d2 = to.length_squared();
            if d2 > 0.0 {
                let l = to / d2.sqrt();
                let (nl, facing) = (nrm.dot(l), l.dot(z));
                if nl > 0.0 && facing > 0.0 {
                    let (sp, di) = light_cell(s, alpha, nv, l, nl, d2 / (area * facing));
                    spec += sp;
                    diff += di;
                }
            }
            // GGX's half vector at the cell, and where its reflected ray meets the light.
            let h = ggx_half_vector(nrm, alpha, u, w);
            let vh = s.view.dot(h);
            let r = 2.0 * vh * h - s.view;
            let (nr, toward) = (nrm.dot(r), r.dot(z));
            if vh > 0.0 && nr > 0.0 && toward > 0.0 {
                let t = to_centre.dot(z) / toward;
                let p = r * t - to_centre;
                if t > 0.0 && light.contains(p) {
                    let pdf_area = t * t / (area * toward);
                    let (f, pdf) = specular_at(s, alpha, nv, r, h, nr);
                    spec += f / (pdf_area + pdf);
                }
            }
        }
    }
    let cells = f64::from(n * n);
    (luminance * spec / cells, luminance * diff / cells)
}

/// Computes the specular and diffuse radiance of a sphere or tube light at a surface point by LTC
/// (`docs/method.md` §10): each lobe's integral over its silhouette (a sphere's: the disk facing
/// the point that subtends its cone; a tube's: the rectangle its cylinder subtends and half of
/// each cap's sphere, or the near cap's whole sphere from within the cylinder's extension beyond
/// an end), with the magnitudes and Fresnel factors of the point lights; nothing where
/// the light cannot light the point ([`CapsuleLight::can_light`]).
///
/// ```
/// use glam::DVec3;
/// use ltc_fit::{brdf::Material, embedded_table, Lobe};
/// use ltc_render::cpu::{shade_capsule_brdf, shade_capsule_ltc, CapsuleLight, SurfacePoint};
/// let (spec, diff) = (embedded_table(Lobe::Specular), embedded_table(Lobe::Diffuse));
/// let s = SurfacePoint {
///     position: DVec3::ZERO,
///     normal: DVec3::Z,
///     view: DVec3::new(0.6, 0.0, 0.8),
///     material: Material { base_color: DVec3::splat(0.8), metallic: 0.0, roughness: 0.5 },
///     emissive: DVec3::ZERO,
/// };
/// let bulb = CapsuleLight { centre: DVec3::new(-0.5, 0.0, 1.0), half_axis: DVec3::ZERO, radius: 0.2, luminance: DVec3::ONE };
/// let total = |(a, b): (DVec3, DVec3)| (a + b).x;
/// let (ltc, exact) = (total(shade_capsule_ltc(&s, &bulb, &spec, &diff)), total(shade_capsule_brdf(&s, &bulb, 64)));
/// assert!((ltc - exact).abs() < 0.05 * exact, "{ltc} vs {exact}");
/// ```
pub fn shade_capsule_ltc(
    s: &SurfacePoint,
    k: &CapsuleLight,
    specular: &LtcTable,
    diffuse: &LtcTable,
) -> (DVec3, DVec3) {
    resolve_sums(s, capsule_ltc_sums(s, k, specular, diffuse), specular, diffuse)
}

/// Returns the vector form factors of the specular and the diffuse LTC lobe over the sphere of
/// centre `c` (relative to the point, in its local frame) and radius `r`, seen from outside it
/// (the twin of `ltc_sphere_form_factors`): the specular lobe's over its cone by
/// [`sphere_cone_form_factor`], the diffuse lobe's by [`cone_form_factor`].
fn sphere_form_factors(spec: &ltc_fit::Ltc, diff: &ltc_fit::Ltc, c: DVec3, r: f64) -> [DVec3; 2] {
    let d2 = c.length_squared().max(1e-300);
    let w = c / d2.sqrt();
    let x = (r * r / d2).min(1.0);
    let t2 = x / (1.0 - x).max(1e-30);
    let k = x / (1.0 + (1.0 - x).sqrt());
    [sphere_cone_form_factor(spec, w, t2), cone_form_factor(diff, w, k)]
}

/// Returns the vector form factor of an LTC lobe over the circular cone about the unit `w` with
/// tan²(half angle) = `t2`, from its dual conic transformed by M⁻¹, t2 M⁻¹M⁻ᵀ − (1 + t2)(M⁻¹w)(M⁻¹w)ᵀ,
/// and the determinant |M⁻¹| t2 (the twin of `ltc_sphere_axis`; the same as
/// [`ltc_fit::Ltc::ellipse_form_factor`] of the disk of radius tan(half angle) facing the point
/// at unit distance, tested).
fn sphere_cone_form_factor(ltc: &ltc_fit::Ltc, w: DVec3, t2: f64) -> DVec3 {
    let tc = ltc.transform_inverse(w);
    let (m00, m02, m20, m22) = (ltc.m00, ltc.m02, ltc.m20, ltc.m22);
    let k = 1.0 + t2;
    let d = DVec3::new(m00 * m00 + m02 * m02, 1.0, m20 * m20 + m22 * m22) * t2 - tc * tc * k;
    let o = DVec3::new(0.0, t2 * (m00 * m20 + m02 * m22), 0.0)
        - DVec3::new(tc.x * tc.y, tc.x * tc.z, tc.y * tc.z) * k;
    ltc_fit::form_factor::dual_conic_vector_form_factor(d, o, tc, (m00 * m22 - m02 * m20) * t2)
}

/// Returns the vector form factor of a broad LTC lobe over the circular cone about the unit `w`
/// with 1 − cos(half angle) = `k`, as the circular cone about M⁻¹w of the solid angle the map's
/// Jacobian at the axis, |M⁻¹| / |M⁻¹w|³, gives it (the twin of `ltc_cone_axis`;
/// `docs/method.md` §10).
fn cone_form_factor(ltc: &ltc_fit::Ltc, w: DVec3, k: f64) -> DVec3 {
    let u = ltc.transform_inverse(w);
    let len = u.length();
    let det = ltc.m00 * ltc.m22 - ltc.m02 * ltc.m20;
    let k2 = (k * det / (len * len * len)).min(1.0);
    u / len * (k2 * (2.0 - k2))
}

/// The two sums of a sphere or tube light by LTC, before the resolve's factors (the twin of
/// `ltc_sphere_weights` and `ltc_tube_weights`).
fn capsule_ltc_sums(
    s: &SurfacePoint,
    k: &CapsuleLight,
    specular: &LtcTable,
    diffuse: &LtcTable,
) -> (DVec3, DVec3) {
    let (n, nv, m) = (s.normal, shading_n_dot_v(s), s.material);
    if !k.can_light(s.position, n) {
        return (DVec3::ZERO, DVec3::ZERO);
    }
    let t1 = tangent_t1(n, s.view);
    let t2 = n.cross(t1);
    let local = |v: DVec3| DVec3::new(t1.dot(v), t2.dot(v), n.dot(v));
    let (c, h, r) = (local(k.centre - s.position), local(k.half_axis), k.radius);
    let (ls, ld) = (specular.lookup(m.roughness, nv), diffuse.lookup(m.roughness, nv));
    let sphere = |c: DVec3| sphere_form_factors(&ls.ltc, &ld.ltc, c, r);
    let [spec, diff] = if h == DVec3::ZERO {
        sphere(c)
    } else {
        // The cylinder's rectangle facing the point, its half width r d / sqrt(d² - r²) for the
        // point's distance d to the axis (at least r √2), and half of each cap's sphere: their
        // form factors added, clipped once. Within the cylinder's extension beyond an end
        // (d < r) the point sees the near cap whole and nothing else; around that region the one
        // turns into the other ([`tube_end_on`]).
        let across = c.cross(h);
        let q = across.length_squared();
        let hh = h.length_squared();
        let rr = r * r * hh;
        let (side, near) = tube_end_on(q, hh, rr, c.dot(h));
        let y = across * (side * r / (q - rr).max(0.5 * q).max(1e-300).sqrt());
        let quad = [c + h + y, c - h + y, c - h - y, c + h - y];
        let (ends, starts) = (sphere(c + h), sphere(c - h));
        let (end_share, start_share) = (0.5 + near, 0.5 - near);
        [
            ls.ltc.polygon_form_factor(&quad) + end_share * ends[0] + start_share * starts[0],
            ld.ltc.polygon_form_factor(&quad) + end_share * ends[1] + start_share * starts[1],
        ]
    };
    let table = FormFactorTable::renderer();
    (k.luminance * table.horizon_clipped(spec), k.luminance * table.horizon_clipped(diff))
}

/// Returns how a tube's point sees its ends, for a point at |c × h|² = `q` (`hh` = |h|², `rr` =
/// r² hh, `ch` = c·h): the factor on its rectangle's width, and what the near cap's share of its
/// sphere gains over ½ and the far one's loses (+ for the end at c + h, − for the start). Beyond
/// an end, within the cylinder's extension (the point's distance to the axis d ≤ r), the point
/// sees the near cap whole, the cylinder and the far cap behind it: (0, ½); where it sees the
/// cylinder's side, (1, 0). Between, the end-on part is the product of two ramps, one linear in d²
/// from d = r to r √3, one linear in the distance a beyond the end from 0 to r, so that nothing
/// jumps at the end's plane (the twin of `ltc_tube_end_on`).
fn tube_end_on(q: f64, hh: f64, rr: f64, ch: f64) -> (f64, f64) {
    let across = ((q - rr) / (2.0 * rr).max(1e-300)).clamp(0.0, 1.0);
    let beyond = ((ch.abs() - hh) / rr.max(1e-300).sqrt()).clamp(0.0, 1.0);
    let end_on = beyond * (1.0 - across);
    (1.0 - end_on, if ch < 0.0 { 0.5 } else { -0.5 } * end_on)
}

/// Computes the specular and diffuse radiance of a sphere or tube light at a surface point by the
/// exact BRDF of Eq. 28, the reference the LTC is measured against: for a sphere over the cone it
/// subtends (directions uniform in its solid angle), for a tube over its visible surface (its
/// equal-area cells facing the point), each with GGX's half vectors whose reflected rays meet
/// the light, on `n` × `n` cells combined by the balance heuristic as [`shade_quad_brdf`]. The
/// CPU twin of `brdf_sphere_light` and `brdf_tube_light` (`shading.wgsl`).
pub fn shade_capsule_brdf(s: &SurfacePoint, k: &CapsuleLight, n: u32) -> (DVec3, DVec3) {
    let (spec, diff) = capsule_brdf_sums(s, k, n);
    (spec, s.material.diffuse_color() * diff)
}

/// [`shade_capsule_brdf`]'s specular radiance and its diffuse sum before the diffuse colour.
fn capsule_brdf_sums(s: &SurfacePoint, k: &CapsuleLight, n: u32) -> (DVec3, DVec3) {
    if k.radius <= 0.0 {
        return (DVec3::ZERO, DVec3::ZERO);
    }
    let (nrm, nv, m) = (s.normal, shading_n_dot_v(s), s.material);
    let alpha = alpha_from_roughness(m.roughness);
    let sphere = k.half_axis == DVec3::ZERO;
    let to_centre = k.centre - s.position;
    let d2c = to_centre.length_squared();
    if sphere && d2c <= k.radius * k.radius {
        return (DVec3::ZERO, DVec3::ZERO);
    }
    // The sphere's cone: its axis, 1 - cos(s) without cancellation, and its density.
    let w = to_centre / d2c.sqrt();
    let x = k.radius * k.radius / d2c;
    let one_minus_cos = x / (1.0 + (1.0 - x).sqrt());
    let pdf_cone = 1.0 / (2.0 * std::f64::consts::PI * one_minus_cos);
    let t = orthonormal(w);
    let b = w.cross(t);
    let area = k.area();
    let (mut spec, mut diff) = (DVec3::ZERO, 0.0);
    for i in 0..n {
        for j in 0..n {
            let (u, v) = ((f64::from(i) + 0.5) / f64::from(n), (f64::from(j) + 0.5) / f64::from(n));
            // The light's direction at the cell, and its density in solid angle.
            let sample = if sphere {
                let cos_t = 1.0 - u * one_minus_cos;
                let sin_t = (u * one_minus_cos * (1.0 + cos_t)).max(0.0).sqrt();
                let phi = 2.0 * std::f64::consts::PI * v;
                Some((t * (sin_t * phi.cos()) + b * (sin_t * phi.sin()) + w * cos_t, pdf_cone))
            } else {
                let (q, normal) = k.point(u, v);
                let to = q - s.position;
                let d2 = to.length_squared().max(1e-12);
                let l = to / d2.sqrt();
                let facing = -l.dot(normal);
                (facing > 0.0).then(|| (l, d2 / (area * facing)))
            };
            if let Some((l, pdf_light)) = sample {
                let nl = nrm.dot(l);
                if nl > 0.0 {
                    let (sp, di) = light_cell(s, alpha, nv, l, nl, pdf_light);
                    spec += sp;
                    diff += di;
                }
            }
            // GGX's half vector at the cell, and where its reflected ray meets the light.
            let h = ggx_half_vector(nrm, alpha, u, v);
            let vh = s.view.dot(h);
            let r = 2.0 * vh * h - s.view;
            let nr = nrm.dot(r);
            if vh > 0.0 && nr > 0.0 {
                let pdf_light = if sphere {
                    (r.dot(w) >= 1.0 - one_minus_cos).then_some(pdf_cone)
                } else {
                    k.ray_enters(s.position, r)
                        .map(|(th, normal)| th * th / (area * (-r.dot(normal)).max(1e-6)))
                };
                if let Some(pdf_light) = pdf_light {
                    let (f, pdf) = specular_at(s, alpha, nv, r, h, nr);
                    spec += f / (pdf_light + pdf);
                }
            }
        }
    }
    let cells = f64::from(n * n);
    (k.luminance * spec / cells, k.luminance * diff / cells)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ltc_fit::{embedded_table, Lobe};

    /// The sphere's diffuse lobe by [`cone_form_factor`] against the disk integral it stands for, per
    /// roughness, over views and spheres of every size all over the hemisphere (docs/method.md
    /// §10): within relL1 0.01; and the same cone for the specular lobe would not be (more than
    /// 0.1 off below roughness 0.6; above it the lobe is broad enough for either).
    #[test]
    fn the_jacobian_cone_holds_the_diffuse_lobe_of_a_sphere() {
        let table = FormFactorTable::renderer();
        for lobe in [Lobe::Diffuse, Lobe::Specular] {
            let t = embedded_table(lobe);
            for roughness in [0.0, 0.05, 0.2, 0.5, 1.0] {
                let (mut num, mut den) = (0.0, 0.0);
                for nv in [0.95, 0.7, 0.4, 0.15] {
                    let ltc = t.lookup(roughness, nv).ltc;
                    for k in 0..600 {
                        let sin_s: f64 = [0.01, 0.05, 0.1, 0.2, 0.4, 0.7][k % 6];
                        let (u1, u2) = ((k as f64 * 0.618_034).fract(), (k as f64 * 0.754_877_7).fract());
                        let z = u1 * 1.1 - 0.1;
                        let r = (1.0 - z * z).max(0.0).sqrt();
                        let phi = std::f64::consts::TAU * u2;
                        let w = DVec3::new(r * phi.cos(), r * phi.sin(), z);
                        let a = orthonormal(w) * (sin_s / (1.0 - sin_s * sin_s).sqrt());
                        let exact = ltc.integrate_ellipse_clipless(w, a, w.cross(a), table);
                        let cone = table.horizon_clipped(cone_form_factor(
                            &ltc,
                            w,
                            1.0 - (1.0 - sin_s * sin_s).sqrt(),
                        ));
                        num += (cone - exact).abs();
                        den += exact.abs();
                    }
                }
                let e = num / den;
                println!("{lobe:?}, roughness {roughness}: relL1 {e:.4}");
                assert!(e.is_finite(), "{lobe:?}, roughness {roughness}: relL1 {e}");
                if lobe == Lobe::Diffuse {
                    assert!(e <= 0.01, "the diffuse lobe's cone is {e} off at roughness {roughness}");
                } else if roughness < 0.6 {
                    assert!(e > 0.1, "the specular lobe's cone is {e} off: it could replace the disk");
                }
            }
        }
    }

    /// The sphere's specular form factor from its dual conic written directly equals the one
    /// of the disk facing the point that it stands for, over lobes, directions and sizes.
    #[test]
    fn the_sphere_dual_conic_is_the_facing_disk() {
        let t = embedded_table(Lobe::Specular);
        let mut worst: f64 = 0.0;
        for roughness in [0.0, 0.1, 0.4, 1.0] {
            for nv in [0.99, 0.6, 0.1] {
                let ltc = t.lookup(roughness, nv).ltc;
                for k in 0..200 {
                    let sin_s: f64 = [0.001, 0.05, 0.3, 0.9][k % 4];
                    let (u1, u2) = ((k as f64 * 0.618_034).fract(), (k as f64 * 0.754_877_7).fract());
                    let z = u1 * 1.2 - 0.2;
                    let r = (1.0 - z * z).max(0.0).sqrt();
                    let phi = std::f64::consts::TAU * u2;
                    let w = DVec3::new(r * phi.cos(), r * phi.sin(), z);
                    let tan_s = sin_s / (1.0 - sin_s * sin_s).sqrt();
                    let a = orthonormal(w) * tan_s;
                    let disk = ltc.ellipse_form_factor(w, a, w.cross(a));
                    let conic = sphere_cone_form_factor(&ltc, w, tan_s * tan_s);
                    worst = worst.max((conic - disk).length() / disk.length().max(1e-300));
                }
            }
        }
        // Alike to f64's rounding where the eigenvalue is well conditioned; where a lobe of
        // roughness 0 lies inside a large cone (|F| near 1), the two ways of writing P round
        // apart by up to ~2.5e-5 of |F| (the eigenvalue solver's own conditioning there).
        assert!(worst < 1e-4, "relative difference {worst}");
    }

    /// Below a hanging tube, on its axis and around it out to 8 radii: LTC within 3 % of the exact
    /// BRDF, on a rough and on a glossy floor, for a short and a long tube; and within 4 % beside a
    /// tube lying just above the floor, where the point sees the cylinder's side. Within the
    /// cylinder's extension the point sees the near cap whole and the rest hidden behind it; with
    /// half of each cap, as from the side, it was 28 % dark 0.8 m below a tube of 0.4 m (45 %
    /// below one of 2 m).
    #[test]
    fn a_point_beyond_a_tube_end_sees_its_near_cap_whole() {
        let (spec, diff) = (embedded_table(Lobe::Specular), embedded_table(Lobe::Diffuse));
        // The red radiance by LTC and by the exact BRDF (96² cells) at a point of an upward-facing
        // floor of `roughness`, and their relative difference.
        let against_brdf = |tube: &CapsuleLight, position: DVec3, roughness: f64| {
            let s = SurfacePoint {
                position,
                normal: DVec3::Z,
                view: DVec3::new(0.6, 0.0, 0.8),
                material: Material { base_color: DVec3::splat(0.8), metallic: 0.0, roughness },
                emissive: DVec3::ZERO,
            };
            let total = |(a, b): (DVec3, DVec3)| (a + b).x;
            let ltc = total(shade_capsule_ltc(&s, tube, &spec, &diff));
            let exact = total(shade_capsule_brdf(&s, tube, 96));
            (ltc, exact, (ltc - exact).abs() / exact)
        };
        for (length, radius) in [(0.4, 0.05), (2.0, 0.05)] {
            let tube = CapsuleLight {
                centre: DVec3::new(0.0, 0.0, 0.8 + radius + 0.5 * length),
                half_axis: DVec3::new(0.0, 0.0, 0.5 * length),
                radius,
                luminance: DVec3::ONE,
            };
            for roughness in [0.8, 0.3] {
                for offset in [0.0, 0.02, 0.05, 0.07, 0.1, 0.2, 0.4] {
                    let (ltc, exact, e) = against_brdf(&tube, DVec3::new(offset, 0.0, 0.0), roughness);
                    println!("length {length}, roughness {roughness}, {offset} m off the axis: {ltc:.5} vs {exact:.5} ({e:.4})");
                    assert!(
                        e <= 0.03,
                        "length {length}, roughness {roughness}, {offset} m off: {ltc} vs {exact}"
                    );
                }
            }
        }
        // Beside a tube lying close above the floor (the axis 1.3 r above the point, where the
        // point sees the cylinder's side, not an end), along it and near an end.
        let tube = CapsuleLight {
            centre: DVec3::new(0.0, 0.0, 0.065),
            half_axis: DVec3::new(0.2, 0.0, 0.0),
            radius: 0.05,
            luminance: DVec3::ONE,
        };
        for x in [0.0, 0.15, 0.19] {
            let (ltc, exact, e) = against_brdf(&tube, DVec3::new(x, 0.0, 0.0), 0.8);
            println!("beside, x = {x}: {ltc:.5} vs {exact:.5} ({e:.4})");
            assert!(e <= 0.04, "beside the tube at x = {x}: {ltc} vs {exact}");
        }
    }
}
