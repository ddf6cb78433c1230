//! UI tests with egui_kittest on a real wgpu device (lavapipe here): the controls drive the
//! renderer, and errors show in the UI.

use eframe::egui;
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use viewer::{DisplayMode, ViewSettings, ViewerApp};

fn harness(settings: ViewSettings) -> Harness<'static, ViewerApp> {
    Harness::builder()
        .with_size(egui::vec2(900.0, 600.0))
        .wgpu()
        .build_eframe(move |cc| ViewerApp::new(cc, settings, None))
}

fn still() -> ViewSettings {
    ViewSettings {
        animate: false,
        light_counts: ltc_render::LightMix::of(ltc_render::LightType::Point, 50),
        ..ViewSettings::default()
    }
}

fn frame_pixels(h: &Harness<'_, ViewerApp>) -> Vec<u8> {
    h.state().read_frame().expect("pixels")
}

#[test]
fn switching_the_mode_changes_what_the_renderer_draws() {
    let mut h = harness(still());
    h.run_steps(3);
    assert!(h.state().fatal.is_none(), "{:?}", h.state().fatal);
    let ltc = frame_pixels(&h);
    h.get_by_label("BRDF").click();
    h.run_steps(3);
    assert_eq!(h.state().core.as_ref().map(|c| c.settings.display), Some(DisplayMode::Brdf));
    let brdf = frame_pixels(&h);
    assert_eq!(ltc.len(), brdf.len());
    assert_ne!(ltc, brdf, "LTC and BRDF frames are identical");
    h.get_by_label("Difference").click();
    h.run_steps(3);
    let e = h.state().core.as_ref().and_then(|c| c.last_rel_l1).expect("relL1 in difference mode");
    assert!(e > 0.0 && e < 0.1, "relL1 {e}");
    assert!(h.query_by_label_contains("relL1 (LTC vs BRDF").is_some());
}

#[test]
fn the_panel_says_when_lights_reach_most_of_the_view() {
    // Without ranges the clustered loop derives them, and the built-in scene's reach most of it.
    let clustered = ViewSettings { light_loop: ltc_render::LightLoop::Clustered, ..still() };
    let mut h = harness(clustered.clone());
    h.run_steps(3);
    assert!(h.state().fatal.is_none(), "{:?}", h.state().fatal);
    let hint = "lights reach most of the view: every pixel shades them";
    assert!(h.query_by_label_contains(hint).is_some(), "no hint for derived ranges");
    let mut h = harness(ViewSettings { light_range: 0.35, ..clustered });
    h.run_steps(3);
    assert!(h.query_by_label_contains("light refs").is_some(), "no cluster statistics");
    assert!(h.query_by_label_contains(hint).is_none(), "a hint for lights of range 0.35 m");
    assert!(
        h.query_by_label_contains("culling saves little here").is_none(),
        "a hint for lights of range 0.35 m"
    );
}

#[test]
fn the_light_count_presets_change_the_light_buffer() {
    let mut h = harness(still());
    h.run_steps(2);
    assert_eq!(h.state().core.as_ref().map(|c| c.renderer.lights().len()), Some(50));
    h.get_by_label("5000").click();
    h.run_steps(2);
    let core = h.state().core.as_ref().expect("core");
    assert_eq!(core.renderer.lights().len(), 5000);
    assert_eq!(core.renderer.light_set().len(), 5000);
    assert_eq!(core.renderer.light_set().batch_count(), 5);
}

#[test]
fn a_bad_file_shows_an_error_in_the_ui() {
    let mut h = harness(still());
    h.run_steps(1);
    h.input_mut().dropped_files.push(std::sync::Arc::new(DroppedPath("/nonexistent/scene.glb".into())));
    h.run_steps(2);
    let label = h.query_by_label_contains("error: /nonexistent/scene.glb: cannot read the file");
    assert!(label.is_some(), "no error label after dropping a missing file");
    assert!(h.state().fatal.is_none());
    // A file that exists but is not a valid glb: the error names the problem, the scene stays.
    let bad = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("truncated.glb");
    let good = std::fs::read(scenes().join("box/Box.glb")).expect("Box.glb");
    std::fs::write(&bad, &good[..good.len() / 2]).expect("write");
    h.input_mut().dropped_files.push(std::sync::Arc::new(DroppedPath(bad)));
    h.run_steps(2);
    assert!(h.query_by_label_contains("truncated or corrupt").is_some(), "no error for a truncated glb");
    assert_eq!(h.state().core.as_ref().map(|c| c.scene_name.as_str()), Some(viewer::BUILT_IN_SCENE));
}

fn scenes() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../ltc-render/tests/scenes")
}

#[test]
fn a_dropped_gltf_is_shown_and_the_built_in_scene_comes_back() {
    let mut h = harness(still());
    h.run_steps(2);
    let grid = frame_pixels(&h);
    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(DroppedPath(scenes().join("box_textured/BoxTextured.gltf"))));
    h.run_steps(3);
    let core = h.state().core.as_ref().expect("core");
    assert_eq!(core.error, None);
    assert_eq!(core.scene_name, "BoxTextured.gltf");
    assert_eq!(core.scene.textures.len(), 1);
    assert!(h.query_by_label_contains("scene: BoxTextured.gltf").is_some());
    let boxed = frame_pixels(&h);
    assert_ne!(grid, boxed, "the frame did not change with the scene");
    h.get_by_label("built-in").click();
    h.run_steps(3);
    assert_eq!(h.state().core.as_ref().map(|c| c.scene_name.as_str()), Some(viewer::BUILT_IN_SCENE));
}

/// A dropped file, by path.
#[derive(Debug)]
struct DroppedPath(std::path::PathBuf);

impl egui::DroppedFile for DroppedPath {
    fn path(&self) -> &std::path::Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        Err("missing".into())
    }
}
