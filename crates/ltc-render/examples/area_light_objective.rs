//! Which fit objective serves area lights better: the LTC tables of a folder (written by
//! `ltc-fit fit --out DIR`, e.g. with `--objective l3`) against the embedded ones (the point-light
//! L1 fit), over rectangles and disks, each against the exact BRDF integrated over the light
//! (`cpu::shade_quad_brdf`, `cpu::shade_disk_brdf` at 96 × 96 cells). CPU only, f64.
//!
//! `cargo run --release -p ltc-render --example area_light_objective -- DIR`

use anyhow::{Context, Result};
use glam::DVec3;
use ltc_fit::brdf::Material;
use ltc_fit::{embedded_table, Lobe, LtcTable};
use ltc_render::cpu::{
    shade_disk_brdf, shade_disk_ltc, shade_quad_brdf, shade_quad_ltc, DiskLight, QuadLight, SurfacePoint,
};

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

/// relL1 (total, specular, diffuse) summed over the configurations, per shape.
fn errors(spec: &LtcTable, diff: &LtcTable) -> [[f64; 3]; 2] {
    let face = |c: DVec3| c.normalize();
    let places = [
        (DVec3::new(0.0, 0.2, 1.5), DVec3::Z, 0.25),
        (DVec3::new(1.2, 0.4, 1.0), face(DVec3::new(1.2, 0.4, 1.0)), 0.2),
        (DVec3::new(-1.5, 0.0, 0.6), face(DVec3::new(-1.5, 0.0, 0.6)), 0.25),
        (DVec3::new(0.1, 0.0, 0.4), DVec3::Z, 0.5),
        (DVec3::new(0.8, 0.0, 0.1), DVec3::new(1.0, 0.0, 0.2).normalize(), 0.25),
    ];
    let mut sums = [[[0.0f64; 2]; 3]; 2];
    for (c, z, r) in places {
        let x = DVec3::Y.cross(z).normalize();
        let disk = DiskLight { centre: c, radius_x: x * r, radius_y: z.cross(x) * r, luminance: DVec3::ONE };
        let side = r * std::f64::consts::PI.sqrt();
        let quad = QuadLight::rectangle(c, x, z, side, side, DVec3::ONE);
        for roughness in [0.1, 0.25, 0.5, 0.75, 1.0] {
            for metallic in [0.0, 1.0] {
                for view in [0.0, 45.0, 75.0] {
                    let s = point(roughness, metallic, view);
                    let shapes = [
                        (shade_quad_ltc(&s, &quad, spec, diff), shade_quad_brdf(&s, &quad, 96)),
                        (shade_disk_ltc(&s, &disk, spec, diff), shade_disk_brdf(&s, &disk, 96)),
                    ];
                    for (k, ((ls, ld), (bs, bd))) in shapes.into_iter().enumerate() {
                        for (j, (a, b)) in [(ls + ld, bs + bd), (ls, bs), (ld, bd)].into_iter().enumerate() {
                            sums[k][j][0] += (a - b).abs().element_sum();
                            sums[k][j][1] += b.abs().element_sum();
                        }
                    }
                }
            }
        }
    }
    sums.map(|shape| shape.map(|[d, b]| d / b))
}

fn main() -> Result<()> {
    let dir = std::env::args()
        .nth(1)
        .context("usage: area_light_objective DIR (the tables of `ltc-fit fit --out DIR`)")?;
    let dir = std::path::Path::new(&dir);
    let other = (
        ltc_fit::io::read_table(&dir.join("ggx_specular.ltcb"), Lobe::Specular)
            .with_context(|| format!("cannot read {}", dir.join("ggx_specular.ltcb").display()))?,
        ltc_fit::io::read_table(&dir.join("burley_diffuse.ltcb"), Lobe::Diffuse)
            .with_context(|| format!("cannot read {}", dir.join("burley_diffuse.ltcb").display()))?,
    );
    let embedded = (embedded_table(Lobe::Specular), embedded_table(Lobe::Diffuse));
    println!("150 configurations per shape; relL1 total / specular / diffuse against the BRDF at 96² cells");
    for (name, (s, d)) in [("embedded (point-light L1)", &embedded), (dir.to_str().unwrap_or("DIR"), &other)]
    {
        let e = errors(s, d);
        println!(
            "{name}: rectangle {:.4} / {:.4} / {:.4}; disk {:.4} / {:.4} / {:.4}",
            e[0][0], e[0][1], e[0][2], e[1][0], e[1][1], e[1][2]
        );
    }
    Ok(())
}
