//! # ltc-render
//!
//! A wgpu renderer that shades many lights — point, spot and directional, every type of
//! KHR_lights_punctual, and the rectangle and disk area lights of `EXT_lights_area` ([`Light`]) — with Linearly Transformed Cosines (Heitz et al. 2016, as
//! the source chapter applies them to point lights, Eq. 27), and, in the same pipeline, with the
//! exact microfacet BRDF (Eq. 28), so both can be compared pixel for pixel and timed side by
//! side. Renderers with their own light loop import the LTC functions as WGSL ([`composable`]).
//!
//! A frame is four passes ([`passes`]), each a struct that owns its pipelines:
//! 1. [`GBufferPass`] (fragment): normal, roughness, base colour, metallic, emissive, distance.
//! 2. [`LightAssignPass`] (compute, clustered loop only): the per-cluster light lists.
//! 3. [`LightingPass`] (compute): the light loop, written once, specialised per
//!    [`ShadingMode`] and [`LightLoop`]; it adds the per-pixel sums into a storage buffer.
//! 4. [`ResolvePass`] (fragment, full screen): sums → radiance, emissive, exposure, tone map.
//!
//! What a frame does is one [`FrameSettings`] ([`settings`]); what it is made of is grouped by
//! lifetime in [`frame`]: [`FrameTargets`] (the frame size) and [`LightSet`] (the light list).
//! The method and its equations are written up in the repository's `docs/method.md`.
//!
//! Scenes are the built-in [`Scene::sphere_grid`] or glTF 2.0 files through [`gltf::load`]
//! (meshes, metallic-roughness materials and textures, lights, cameras), uploaded once by
//! [`GpuScene::new`].
//!
//! [`Renderer`] ties them together for one view; library users with their own device call
//! [`Renderer::new`] with it and record frames into their own encoder. [`cpu`] is the CPU twin
//! of the lighting, used by the tests.
//!
//! ```no_run
//! use ltc_render::{FrameSettings, GpuContext, GpuScene, Renderer, Scene};
//! let gpu = GpuContext::new()?; // follows WGPU_BACKEND / WGPU_ADAPTER_NAME
//! let scene = Scene::sphere_grid();
//! let mut renderer = Renderer::new(&gpu.device, &gpu.queue, (256, 256), wgpu::TextureFormat::Rgba8UnormSrgb)?;
//! renderer.set_lights(&gpu.device, &scene.random_lights(42, 1000))?;
//! let gpu_scene = GpuScene::new(&gpu.device, &gpu.queue, &scene);
//! renderer.render(&gpu.device, &gpu.queue, &gpu_scene, &scene.camera, &FrameSettings::default())?;
//! let pixels = renderer.read(&gpu.device, &gpu.queue, ltc_render::frame::DisplayTarget)?;
//! # Ok::<(), ltc_render::RenderError>(())
//! ```

#![warn(missing_docs)]

#[cfg(feature = "clap")]
pub mod cli;
pub mod compare;
pub mod composable;
pub mod cpu;
mod domain;
mod error;
pub mod frame;
pub mod gltf;
mod gpu;
pub mod heap;
pub mod lights;
pub mod output;
pub mod passes;
pub mod readback;
mod renderer;
pub mod scene;
pub mod settings;
pub mod shaders;
pub(crate) mod tables;
pub mod timing;

/// The wgpu this crate is built on, re-exported so that callers use the same version.
pub use wgpu;

pub use error::{ReadbackError, RenderError};
pub use frame::{ClusterStats, FrameTargets, LightSet, PixelSums};
pub use gpu::GpuContext;
pub use lights::{
    InvalidLight, Light, LightKind, LightMix, LightRange, LightType, PerType, DEFAULT_IRRADIANCE_CUTOFF,
};
#[doc(hidden)]
pub use passes::LightFetch;
pub use passes::{GBufferPass, KernelTypes, LightAssignPass, LightingPass, ResolvePass};
pub use renderer::Renderer;
pub use scene::{
    AlphaMode, Bounds, Camera, GpuScene, Instance, Material, Mesh, Projection, Scene, TextureUvs,
    UvTransform, Vertex,
};
pub use settings::{FrameSettings, LightLoop, Output, ShadingMode, ToneMap, View};
pub use tables::{LtcGpuTables, TableSizeMismatch, TableSlot};
pub use timing::PassTimes;
