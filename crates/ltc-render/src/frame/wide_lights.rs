//! Wide lights: the lights whose reach covers most of the view. The clustered loop keeps them
//! out of the cluster lists and shades them at every pixel, in brute-force batches of their own
//! after the clustered dispatch: a light in most clusters costs the light assignment a list
//! entry per cluster and the lighting pass an index load per pixel, and brute force shades it
//! for less (docs/measurements.md, 2026-12-22).
//!
//! The renderer picks them each frame on the CPU, from the box of clusters around each light's
//! bounding sphere (the CPU twin of `light_cluster_box` in `clusters.wgsl`), and writes one bit
//! per clustered light that the light assignment reads. The choice is only a matter of cost:
//! a light shaded at every pixel and a listed one add the same term, so a box a little larger
//! or smaller than the GPU's changes no pixel.

use super::{GridUniform, CLUSTERS_X, CLUSTERS_Y, CLUSTERS_Z};
use crate::lights::{Light, LightKind};
use glam::{Vec3, Vec4Swizzles};

/// The share of the cluster grid that the box of clusters around a light must cover for the
/// clustered loop to shade the light at every pixel instead of listing it in its clusters, by
/// family of light types, for a kind of device.
///
/// ```
/// use ltc_render::frame::wide_lights::WideLightShares;
/// use ltc_render::LightType;
/// let cpu = WideLightShares::for_device_type(ltc_render::wgpu::DeviceType::Cpu);
/// assert_eq!(cpu.of(LightType::Point), 0.04);
/// assert_eq!(cpu.of(LightType::Rect), 0.25);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WideLightShares {
    /// For the punctual types (point and spot lights; directional lights are never listed).
    pub punctual: f32,
    /// For the area types, whose term costs many times a point light's, so that what listing a
    /// light adds to it (the assignment's entries, the list reads) matters less.
    pub area: f32,
}

impl WideLightShares {
    /// On a CPU adapter (lavapipe), where the clustered loop pays several times what brute force
    /// pays per point light and pixel (each storage-buffer value is loaded lane by lane): the
    /// punctual share chosen among 1/32, 1/25, 1/16, 1/8 and 1/4 by the viewer at 5000 lights and
    /// the sweep at 2000 and 20,000, the area share by the sweep (docs/measurements.md,
    /// 2026-12-22).
    pub const CPU: Self = Self { punctual: 0.04, area: 0.25 };
    /// On a GPU the clustered loop's cost per point light is 1.03× brute force's (the ISA report's
    /// count on navi31), so listing a light is the cheaper way wherever it misses more than a few
    /// of the pixels: only lights that reach about the whole view are shaded at every pixel. Not
    /// timed on a GPU.
    pub const GPU: Self = Self { punctual: 0.875, area: 0.875 };

    /// Returns the shares for a kind of adapter.
    pub fn for_device_type(device_type: wgpu::DeviceType) -> Self {
        if device_type == wgpu::DeviceType::Cpu {
            Self::CPU
        } else {
            Self::GPU
        }
    }

    /// Returns the share for a light type.
    pub fn of(self, light_type: crate::LightType) -> f32 {
        if light_type.is_area() {
            self.area
        } else {
            self.punctual
        }
    }
}

const GRID_CLUSTERS: u32 = CLUSTERS_X * CLUSTERS_Y * CLUSTERS_Z;

/// Tells whether the clustered loop shades `light` at every pixel of a frame with this grid: its
/// box of clusters covers at least its type's share of the grid (every cluster for a light
/// without a range).
pub(crate) fn is_wide(grid: &GridUniform, light: &Light, shares: WideLightShares) -> bool {
    let (centre, r) = bounding_sphere(light);
    let share = shares.of(light.kind.light_type());
    cluster_box_len(grid, centre, r) as f32 >= share * GRID_CLUSTERS as f32
}

/// The world-space sphere around what a clustered light lights (radius 0: unbounded), as
/// `light_volume` in `lights/types.wgsl` bounds it: the range sphere, or around a spot light's
/// cone of that slant length.
fn bounding_sphere(light: &Light) -> (Vec3, f32) {
    let r = light.range.max(0.0);
    match light.kind {
        LightKind::Spot { outer_cone_angle, .. } if r > 0.0 => {
            let axis = light.direction.normalize_or_zero();
            let cos_outer = outer_cone_angle.cos().clamp(0.0, 1.0);
            let sin_outer = (1.0 - cos_outer * cos_outer).max(0.0).sqrt();
            if cos_outer >= std::f32::consts::FRAC_1_SQRT_2 {
                let radius = r / (2.0 * cos_outer);
                (light.position + axis * radius, radius)
            } else {
                (light.position + axis * (r * cos_outer), r * sin_outer)
            }
        }
        _ => (light.position, r),
    }
}

/// The depth slice of a view depth (`map_depth_slice` in `clusters.wgsl`).
fn depth_slice(grid: &GridUniform, depth: f32) -> u32 {
    let s = depth.max(1e-30).log2() * grid.slicing[2] - grid.slicing[3];
    (s.max(0.0) as u32).min(CLUSTERS_Z - 1)
}

/// Counts the clusters of the box around a sphere at world position `centre` with radius `r`
/// (r ≤ 0: unbounded, every cluster); 0 where the sphere misses the view volume. The CPU twin of
/// `light_cluster_box` in `clusters.wgsl`.
fn cluster_box_len(grid: &GridUniform, centre: Vec3, r: f32) -> u32 {
    if r <= 0.0 || !r.is_finite() {
        return GRID_CLUSTERS;
    }
    let view = glam::Mat4::from_cols_array_2d(&grid.view);
    let c = (view * centre.extend(1.0)).xyz();
    let [p00, p11, near, far] = grid.proj;
    let (dmin, dmax) = (-c.z - r, -c.z + r);
    if dmax < near || dmin > far {
        return 0;
    }
    let z0 = depth_slice(grid, dmin.max(near) * 0.9999);
    let z1 = depth_slice(grid, dmax.min(far) * 1.0001);
    let ortho = grid.limits[3] == 1;
    let (mut lo, mut hi) = (glam::Vec2::splat(-1.0), glam::Vec2::splat(1.0));
    if dmin > near || ortho {
        let k = if ortho { glam::Vec2::ONE } else { glam::Vec2::new(1.0 / dmin, 1.0 / dmax) };
        let xs = [(c.x - r) * k.x, (c.x - r) * k.y, (c.x + r) * k.x, (c.x + r) * k.y].map(|x| x * p00);
        let ys = [(c.y - r) * k.x, (c.y - r) * k.y, (c.y + r) * k.x, (c.y + r) * k.y].map(|y| y * p11);
        let min = |v: [f32; 4]| v.into_iter().fold(f32::INFINITY, f32::min);
        let max = |v: [f32; 4]| v.into_iter().fold(f32::NEG_INFINITY, f32::max);
        lo = glam::Vec2::new(min(xs), min(ys)) - 1e-4;
        hi = glam::Vec2::new(max(xs), max(ys)) + 1e-4;
        if lo.x > 1.0 || lo.y > 1.0 || hi.x < -1.0 || hi.y < -1.0 {
            return 0;
        }
    }
    let tile = |ndc: f32, n: u32| (ndc * 0.5 * n as f32).clamp(0.0, n as f32 - 1.0) as u32;
    let (tx0, tx1) = (tile(lo.x + 1.0, CLUSTERS_X), tile(hi.x + 1.0, CLUSTERS_X));
    let (ty0, ty1) = (tile(1.0 - hi.y, CLUSTERS_Y), tile(1.0 - lo.y, CLUSTERS_Y));
    (tx1 - tx0 + 1) * (ty1 - ty0 + 1) * (z1.saturating_sub(z0) + 1)
}

/// A frame's wide lights: one bit per clustered light of the set (in the light buffer's type
/// order) for the light assignment, and the wide lights themselves, in that order.
pub(crate) struct WidePick<'a> {
    pub(crate) mask: Vec<u32>,
    pub(crate) lights: Vec<&'a Light>,
}

/// Picks the wide lights among `clustered`, the set's clustered lights in the light buffer's
/// order, for a frame with this grid.
pub(crate) fn pick<'a>(grid: &GridUniform, clustered: &'a [Light], shares: WideLightShares) -> WidePick<'a> {
    let mut mask = vec![0u32; clustered.len().div_ceil(32).max(1)];
    let mut lights = Vec::new();
    for (i, light) in clustered.iter().enumerate() {
        if is_wide(grid, light, shares) {
            mask[i / 32] |= 1 << (i % 32);
            lights.push(light);
        }
    }
    WidePick { mask, lights }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grid of a perspective camera at the origin looking down −z, 60° vertical field of view,
    /// 16:9, near 0.1, far 100.
    fn grid() -> GridUniform {
        let camera = crate::Camera {
            position: Vec3::ZERO,
            target: Vec3::NEG_Z,
            fov_y: 60f32.to_radians(),
            near: 0.1,
            far: 100.0,
            projection: crate::Projection::Perspective,
        };
        GridUniform::new(&camera, (320, 180), 0, [0; 8], 1)
    }

    #[test]
    fn a_light_reaching_the_whole_view_is_wide_and_a_small_or_hidden_one_is_not() {
        let g = grid();
        let is_wide = |g: &GridUniform, l: &Light| is_wide(g, l, WideLightShares::GPU);
        let point = |p: Vec3, range: f32| Light::point(p, Vec3::ONE, 1.0).with_range(range);
        assert!(is_wide(&g, &point(Vec3::new(0.0, 0.0, -5.0), 0.0)), "unbounded");
        assert!(is_wide(&g, &point(Vec3::new(0.0, 0.0, -5.0), 200.0)), "around the whole frustum");
        assert!(!is_wide(&g, &point(Vec3::new(0.0, 0.0, -5.0), 0.35)), "small");
        assert!(!is_wide(&g, &point(Vec3::new(0.0, 0.0, 5.0), 3.0)), "behind the camera");
        assert_eq!(cluster_box_len(&g, Vec3::new(0.0, 0.0, 5.0), 3.0), 0);
        assert_eq!(cluster_box_len(&g, Vec3::ZERO, 0.0), GRID_CLUSTERS);
        // A small light fills a few tiles of a few slices.
        let n = cluster_box_len(&g, Vec3::new(0.0, 0.0, -5.0), 0.35);
        assert!((1..=64).contains(&n), "{n} clusters");
        // A spot light pointing away from the view, with a range that would reach it all as a
        // point light, is bounded by its cone.
        let spot = Light::spot(Vec3::new(0.0, 0.0, 1.0), Vec3::Z, Vec3::ONE, 1.0, 0.1, 0.3).with_range(50.0);
        assert!(!is_wide(&g, &spot));
        assert!(is_wide(&g, &point(Vec3::new(0.0, 0.0, 1.0), 50.0)));
        // A light that reaches a tenth of the grid is wide for the point lights on a CPU adapter
        // only, and for an area light on neither.
        let mid = point(Vec3::new(0.0, 0.0, -5.0), 2.5);
        let n = cluster_box_len(&g, mid.position, mid.range) as f32 / GRID_CLUSTERS as f32;
        assert!((0.04..0.25).contains(&n), "{n}");
        assert!(super::is_wide(&g, &mid, WideLightShares::CPU) && !is_wide(&g, &mid));
        let panel = Light::sphere(mid.position, 0.1, Vec3::ONE, 1.0).with_range(mid.range);
        assert!(!super::is_wide(&g, &panel, WideLightShares::CPU));
    }

    #[test]
    fn the_mask_has_a_bit_per_clustered_light_in_order() {
        let g = grid();
        let small = Light::point(Vec3::new(0.0, 0.0, -5.0), Vec3::ONE, 1.0).with_range(0.2);
        let big = small.with_range(0.0);
        let mut lights = vec![small; 40];
        lights[3] = big;
        lights[33] = big;
        let p = pick(&g, &lights, WideLightShares::GPU);
        assert_eq!(p.mask, vec![1 << 3, 1 << 1]);
        assert_eq!(p.lights.len(), 2);
        assert_eq!(pick(&g, &[], WideLightShares::CPU).mask, vec![0]);
    }
}
