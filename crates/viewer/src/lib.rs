//! # viewer
//!
//! The interactive egui viewer of `ltc-render`: many lights of every KHR_lights_punctual type
//! (point, spot, directional) and rectangle, disk, sphere and tube area lights, LTC against the
//! exact BRDF, their difference and what each costs, live. `cargo run --release -p viewer`.
//!
//! - [`ViewCore`]: the render core (settings, scene, lights, renderer), usable without a window.
//! - [`ViewerApp`]: the eframe application around it.
//! - [`OrbitCamera`]: orbit, pan and zoom.

#![warn(missing_docs)]

mod app;
mod camera;
mod view;

pub use app::{ScreenshotRequest, ViewerApp, SHORTCUTS};
pub use camera::OrbitCamera;
pub use view::{
    max_lights, DisplayMode, ViewCore, ViewSettings, BUILT_IN_SCENE, MAX_DIRECTIONAL_LIGHTS, MAX_LIGHTS,
};
