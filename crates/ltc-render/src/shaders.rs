//! The WGSL sources, embedded at build time, and how the passes compose them.
//!
//! WGSL has no `#include`: a pipeline's module is its files concatenated in a fixed order,
//! libraries first (see each `*_SOURCE_FILES`).

/// Every WGSL file of `shaders/`, by name.
pub const FILES: &[(&str, &str)] = &[
    ("brdf.wgsl", include_str!("../shaders/brdf.wgsl")),
    ("ltc.wgsl", include_str!("../shaders/ltc.wgsl")),
    ("frame.wgsl", include_str!("../shaders/frame.wgsl")),
    ("lights.wgsl", include_str!("../shaders/lights.wgsl")),
    ("shading.wgsl", include_str!("../shaders/shading.wgsl")),
    ("batch.wgsl", include_str!("../shaders/batch.wgsl")),
    ("clusters.wgsl", include_str!("../shaders/clusters.wgsl")),
    ("cluster_assign.wgsl", include_str!("../shaders/cluster_assign.wgsl")),
    ("clustered.wgsl", include_str!("../shaders/clustered.wgsl")),
    ("tonemap.wgsl", include_str!("../shaders/tonemap.wgsl")),
    ("accumulate.wgsl", include_str!("../shaders/accumulate.wgsl")),
    ("resolve.wgsl", include_str!("../shaders/resolve.wgsl")),
    ("gbuffer.wgsl", include_str!("../shaders/gbuffer.wgsl")),
];

/// Files of the accumulation pass, in order.
pub const ACCUMULATE_SOURCE_FILES: &[&str] =
    &["frame.wgsl", "brdf.wgsl", "ltc.wgsl", "lights.wgsl", "shading.wgsl", "batch.wgsl", "accumulate.wgsl"];
/// Files of the light-assignment pass of clustered culling, in order.
pub const CLUSTER_ASSIGN_SOURCE_FILES: &[&str] = &["lights.wgsl", "clusters.wgsl", "cluster_assign.wgsl"];
/// Files of the clustered accumulation pass, in order.
pub const CLUSTERED_SOURCE_FILES: &[&str] = &[
    "frame.wgsl",
    "brdf.wgsl",
    "ltc.wgsl",
    "lights.wgsl",
    "shading.wgsl",
    "clusters.wgsl",
    "clustered.wgsl",
];
/// Files of the resolve pass, in order.
pub const RESOLVE_SOURCE_FILES: &[&str] =
    &["frame.wgsl", "brdf.wgsl", "ltc.wgsl", "tonemap.wgsl", "resolve.wgsl"];
/// Files of the G-buffer pass.
pub const GBUFFER_SOURCE_FILES: &[&str] = &["gbuffer.wgsl"];

/// Concatenates files of [`FILES`] by name.
///
/// ```
/// let src = ltc_render::shaders::compose(ltc_render::shaders::GBUFFER_SOURCE_FILES);
/// assert!(src.contains("fn fs_gbuffer"));
/// ```
pub fn compose(names: &[&str]) -> String {
    let mut s = String::new();
    for n in names {
        let (_, text) = FILES.iter().find(|(f, _)| f == n).copied().unwrap_or((n, ""));
        s.push_str(&format!("// ---- {n} ----\n"));
        s.push_str(text);
        s.push('\n');
    }
    s
}

pub(crate) fn module(device: &wgpu::Device, label: &str, names: &[&str]) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(compose(names).into()),
    })
}
