//! The real viewer in a window under Xvfb: it starts, renders, writes a screenshot and exits; the
//! screenshot is not blank. Needs `xvfb-run` (Debian: `apt-get install xvfb`), which .ci/run installs.

use std::process::{Command, Output};

/// Runs the viewer in an 800×500 window under Xvfb for five frames, writing `out` with
/// `screenshot_flag`; panics if it fails.
fn run_viewer(screenshot_flag: &str, out: &std::path::Path) -> Output {
    let run = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1024x768x24"])
        .arg(env!("CARGO_BIN_EXE_viewer"))
        .args(["--window", "800x500", "--frames", "5", "--no-animate", screenshot_flag])
        .arg(out)
        .output()
        .expect("run xvfb-run");
    assert!(run.status.success(), "viewer failed: {}", String::from_utf8_lossy(&run.stderr));
    run
}

#[test]
fn viewer_renders_a_non_blank_screenshot_under_xvfb() {
    let have_xvfb =
        Command::new("sh").args(["-c", "command -v xvfb-run"]).output().is_ok_and(|o| o.status.success());
    assert!(have_xvfb, "xvfb-run is missing: install xvfb (apt-get install xvfb) to run the window test");
    let out = std::env::temp_dir().join(format!("viewer-window-{}.png", std::process::id()));
    run_viewer("--screenshot", &out);
    let img = image_rgba(&out);
    let distinct: std::collections::HashSet<[u8; 3]> =
        img.chunks_exact(4).map(|p| [p[0], p[1], p[2]]).collect();
    let lit = img.chunks_exact(4).filter(|p| p[0] as u32 + p[1] as u32 + p[2] as u32 > 30).count();
    assert!(
        distinct.len() > 100 && lit > img.len() / 4 / 20,
        "the screenshot looks blank ({} colours)",
        distinct.len()
    );
}

/// `--window-screenshot` captures the whole window: its size, the side panel (one flat panel
/// colour with text on it) on the left, and the rendered frame on the right.
#[test]
fn the_window_screenshot_shows_the_side_panel_beside_the_frame() {
    let out = std::env::temp_dir().join(format!("viewer-whole-window-{}.png", std::process::id()));
    run_viewer("--window-screenshot", &out);
    let img = image::open(&out).expect("a PNG screenshot").to_rgb8();
    assert_eq!(img.dimensions(), (800, 500), "not the whole window");
    let region = |x0: u32, x1: u32| {
        let mut counts = std::collections::HashMap::<[u8; 3], usize>::new();
        for y in 0..img.height() {
            for x in x0..x1 {
                *counts.entry(img.get_pixel(x, y).0).or_default() += 1;
            }
        }
        let total = ((x1 - x0) * img.height()) as usize;
        let flat = counts.values().copied().max().unwrap_or(0) as f64 / total as f64;
        let bright = counts.iter().filter(|(c, _)| c.iter().all(|v| *v > 150)).map(|(_, n)| n).sum::<usize>();
        (flat, bright, counts.len())
    };
    // The panel: mostly one colour, with light text on it.
    let (flat, bright, _) = region(0, 200);
    assert!(flat > 0.4 && bright > 200, "no side panel on the left (flat {flat:.2}, {bright} text pixels)");
    // The frame: the scene's many colours.
    let (_, _, colours) = region(450, 800);
    assert!(colours > 500, "no rendered frame on the right ({colours} colours)");
}

fn image_rgba(path: &std::path::Path) -> Vec<u8> {
    image::open(path).expect("a PNG screenshot").to_rgba8().into_raw()
}

/// On OpenGL (WGPU_BACKEND=gl, Mesa's llvmpipe here) the viewer either renders, or a headless run
/// ends at once with one sentence saying why; it does not panic or wait forever.
#[test]
fn on_opengl_the_viewer_renders_or_says_why_in_one_sentence() {
    let out = std::env::temp_dir().join(format!("viewer-gl-{}.png", std::process::id()));
    let run = Command::new("timeout")
        .args(["120", "xvfb-run", "-a", "-s", "-screen 0 1024x768x24"])
        .arg(env!("CARGO_BIN_EXE_viewer"))
        .args(["--window", "400x300", "--frames", "3", "--screenshot"])
        .arg(&out)
        .env("WGPU_BACKEND", "gl")
        .env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE")
        .output()
        .expect("run xvfb-run");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_ne!(run.status.code(), Some(124), "the viewer hung on OpenGL");
    assert!(!stderr.contains("panicked"), "the viewer panicked on OpenGL: {stderr}");
    if !run.status.success() {
        let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("Error: ")).collect();
        assert_eq!(errors.len(), 1, "one error line expected: {stderr}");
        assert!(
            errors[0].contains("cannot run the renderer") || errors[0].contains("could not start"),
            "{stderr}"
        );
    }
}
