//! LTC against the exact BRDF on the same frame: relL1 over the linear radiance, per lobe, and a
//! difference heat map.

use crate::{FrameSettings, GpuContext, GpuScene, RenderError, Renderer, ShadingMode, View};

/// The two renderings of one frame and their difference.
pub struct Comparison {
    /// Σ|L_ltc − L_brdf| / Σ L_brdf over all pixels and channels (full radiance).
    pub rel_l1: f64,
    /// The same for the specular radiance alone.
    pub rel_l1_specular: f64,
    /// The same for the diffuse radiance alone.
    pub rel_l1_diffuse: f64,
    /// Per pixel |L_ltc − L_brdf| summed over channels, over Σ L_brdf of the pixel's channels
    /// averaged over the image (so 1 means "as large as an average pixel").
    pub difference: Vec<f32>,
    /// Linear radiance, LTC.
    pub ltc: Vec<[f32; 4]>,
    /// Linear radiance, BRDF.
    pub brdf: Vec<[f32; 4]>,
    /// Display bytes, LTC.
    pub ltc_display: Vec<u8>,
    /// Display bytes, BRDF.
    pub brdf_display: Vec<u8>,
}

/// Computes relL1 = Σ|a − b| / Σ b over RGB.
pub fn rel_l1(a: &[[f32; 4]], b: &[[f32; 4]]) -> f64 {
    let (mut num, mut den) = (0.0f64, 0.0f64);
    for (p, q) in a.iter().zip(b) {
        for k in 0..3 {
            num += f64::from((p[k] - q[k]).abs());
            den += f64::from(q[k].abs());
        }
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

/// Computes, per pixel, |a − b| summed over RGB, over the mean RGB sum of a pixel of `b` (so 1
/// means "as large as an average pixel of `b`").
pub fn relative_difference(a: &[[f32; 4]], b: &[[f32; 4]]) -> Vec<f32> {
    let mean = b.iter().map(|p| f64::from(p[0] + p[1] + p[2])).sum::<f64>() / b.len().max(1) as f64;
    a.iter()
        .zip(b)
        .map(|(p, q)| {
            (f64::from((p[0] - q[0]).abs() + (p[1] - q[1]).abs() + (p[2] - q[2]).abs()) / mean.max(1e-30))
                as f32
        })
        .collect()
}

/// Makes an RGBA8 heat map of values: black at 0, through red and yellow, to white at `scale`.
pub fn heat_rgba(values: &[f32], scale: f32) -> Vec<u8> {
    values
        .iter()
        .flat_map(|d| {
            let t = (d / scale).clamp(0.0, 1.0);
            let c = |x: f32| (255.0 * x.clamp(0.0, 1.0)) as u8;
            [c(3.0 * t), c(3.0 * t - 1.0), c(3.0 * t - 2.0), 255]
        })
        .collect()
}

impl Comparison {
    /// Returns the difference as an RGBA8 heat map (black → red → yellow → white at `scale`).
    pub fn difference_image(&self, scale: f32) -> Vec<u8> {
        heat_rgba(&self.difference, scale)
    }
}

/// Renders the frame in LTC and BRDF mode (full, specular and diffuse views) and compares.
pub fn compare_modes(
    gpu: &GpuContext,
    renderer: &mut Renderer,
    scene: &GpuScene,
    camera: &crate::Camera,
    settings: &FrameSettings,
) -> Result<Comparison, RenderError> {
    let (d, q) = (&gpu.device, &gpu.queue);
    let mut out = vec![];
    for mode in [ShadingMode::Ltc, ShadingMode::Brdf] {
        let mut s = FrameSettings { mode, ..*settings };
        s.output.view = View::Full;
        renderer.render(d, q, scene, camera, &s)?;
        let full = renderer.read(d, q, crate::frame::RadianceTarget)?;
        let display = renderer.read(d, q, crate::frame::DisplayTarget)?;
        s.output.view = View::Specular;
        renderer.resolve_again(d, q, &s);
        let spec = renderer.read(d, q, crate::frame::RadianceTarget)?;
        s.output.view = View::Diffuse;
        renderer.resolve_again(d, q, &s);
        let diff = renderer.read(d, q, crate::frame::RadianceTarget)?;
        out.push((full, display, spec, diff));
    }
    let (b, a) = (out.pop().unwrap_or_default(), out.pop().unwrap_or_default());
    let difference = relative_difference(&a.0, &b.0);
    Ok(Comparison {
        rel_l1: rel_l1(&a.0, &b.0),
        rel_l1_specular: rel_l1(&a.2, &b.2),
        rel_l1_diffuse: rel_l1(&a.3, &b.3),
        difference,
        ltc: a.0,
        brdf: b.0,
        ltc_display: a.1,
        brdf_display: b.1,
    })
}
