//! Headless output: a tone-mapped PNG, and with the `output` feature a multi-layer EXR of
//! linear data and a JSON sidecar.

use crate::RenderError;

fn out_err(path: &std::path::Path, e: impl std::error::Error + Send + Sync + 'static) -> RenderError {
    RenderError::Output { path: path.display().to_string(), source: Box::new(e) }
}

/// Writes RGBA8 pixels (rows top to bottom) as a PNG.
pub fn write_png(path: &std::path::Path, width: u32, height: u32, rgba: &[u8]) -> Result<(), RenderError> {
    image::save_buffer(path, rgba, width, height, image::ColorType::Rgba8).map_err(|e| out_err(path, e))
}

/// One EXR layer: a name and 1–4 named float channels, `width × height` values each.
#[cfg(feature = "output")]
pub struct ExrLayer {
    /// Layer name, e.g. `radiance`.
    pub name: String,
    /// (channel name, values) pairs, e.g. ("R", …).
    pub channels: Vec<(String, Vec<f32>)>,
}

#[cfg(feature = "output")]
impl ExrLayer {
    /// Makes a layer from per-pixel vectors, with channel names such as `["R", "G", "B"]`.
    pub fn from_pixels<const N: usize>(
        name: &str,
        names: [&str; N],
        pixels: impl Iterator<Item = [f32; N]>,
    ) -> Self {
        let mut channels: Vec<(String, Vec<f32>)> = names.iter().map(|n| (n.to_string(), vec![])).collect();
        for p in pixels {
            for k in 0..N {
                channels[k].1.push(p[k]);
            }
        }
        Self { name: name.into(), channels }
    }
}

/// Writes float32 layers into one EXR file.
#[cfg(feature = "output")]
pub fn write_exr(
    path: &std::path::Path,
    width: u32,
    height: u32,
    layers: Vec<ExrLayer>,
) -> Result<(), RenderError> {
    use exr::prelude::*;
    let size = (width as usize, height as usize);
    let layers: Vec<Layer<AnyChannels<FlatSamples>>> = layers
        .into_iter()
        .map(|l| {
            let ch: SmallVec<[AnyChannel<FlatSamples>; 4]> = l
                .channels
                .into_iter()
                .map(|(n, v)| AnyChannel::new(n.as_str(), FlatSamples::F32(v)))
                .collect();
            Layer::new(
                size,
                LayerAttributes::named(l.name.as_str()),
                Encoding::SMALL_LOSSLESS,
                AnyChannels::sort(ch),
            )
        })
        .collect();
    Image::from_layers(ImageAttributes::new(IntegerBounds::from_dimensions(size)), layers)
        .write()
        // One thread, so the chunk order (and the file) is the same on every run.
        .non_parallel()
        .to_file(path)
        .map_err(|e| out_err(path, e))
}

/// The JSON sidecar of a frame: camera, lights and settings.
#[derive(serde::Serialize)]
#[cfg(feature = "output")]
pub struct FrameRecord<'a> {
    /// Adapter name.
    pub adapter: String,
    /// Shading mode.
    pub mode: crate::ShadingMode,
    /// Width, height.
    pub resolution: [u32; 2],
    /// Camera position.
    pub camera_position: [f32; 3],
    /// Camera target.
    pub camera_target: [f32; 3],
    /// Vertical field of view, degrees.
    pub fov_y_degrees: f32,
    /// Every light.
    pub lights: &'a [crate::Light],
    /// GPU seconds per pass, where timestamps are available.
    pub gpu_times: Option<crate::PassTimes>,
}

/// Writes a [`FrameRecord`] as pretty JSON.
#[cfg(feature = "output")]
pub fn write_json(path: &std::path::Path, record: &FrameRecord<'_>) -> Result<(), RenderError> {
    let s = serde_json::to_string_pretty(record).map_err(|e| out_err(path, e))?;
    std::fs::write(path, s).map_err(|e| out_err(path, e))
}
