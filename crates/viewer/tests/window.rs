//! The real viewer in a window under Xvfb: it starts, renders, writes a screenshot and exits; the
//! screenshot is not blank. Needs `xvfb-run` (Debian: `apt-get install xvfb`), which .ci/run installs.

use std::process::Command;

#[test]
fn viewer_renders_a_non_blank_screenshot_under_xvfb() {
    let have_xvfb =
        Command::new("sh").args(["-c", "command -v xvfb-run"]).output().is_ok_and(|o| o.status.success());
    assert!(have_xvfb, "xvfb-run is missing: install xvfb (apt-get install xvfb) to run the window test");
    let out = std::env::temp_dir().join(format!("viewer-window-{}.png", std::process::id()));
    let status = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1024x768x24"])
        .arg(env!("CARGO_BIN_EXE_viewer"))
        .args(["--window", "800x500", "--frames", "5", "--no-animate", "--screenshot"])
        .arg(&out)
        .output()
        .expect("run xvfb-run");
    assert!(status.status.success(), "viewer failed: {}", String::from_utf8_lossy(&status.stderr));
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

fn image_rgba(path: &std::path::Path) -> Vec<u8> {
    image::open(path).expect("a PNG screenshot").to_rgba8().into_raw()
}
