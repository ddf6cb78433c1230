//! The `ltc-render` binary as a user runs it on hostile arguments and files: it creates a
//! missing output folder, refuses one it cannot create before any work, refuses non-finite
//! numbers, and loads a 20,000-deep node chain without overflowing its stack.

use std::path::{Path, PathBuf};
use std::process::Command;

fn ltc_render() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ltc-render"))
}

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli-tests").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("test dir");
    d
}

const SMALL: [&str; 6] = ["--width", "16", "--height", "16", "--lights", "2"];

#[test]
fn a_missing_output_folder_is_created() {
    let prefix = tmp("missing-folder").join("missing/dir/frame");
    let out = ltc_render().args(SMALL).arg("--out").arg(&prefix).output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for ext in ["png", "exr", "json"] {
        assert!(prefix.with_extension(ext).is_file(), "no {ext}");
    }
}

#[test]
fn an_output_folder_that_cannot_be_made_is_refused_before_rendering() {
    let dir = tmp("blocked-folder");
    std::fs::write(dir.join("file"), b"not a folder").expect("write");
    let out = ltc_render()
        .args(SMALL)
        .arg("--compare")
        .arg("--out")
        .arg(dir.join("file/sub/frame"))
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.starts_with("error: cannot create the output folder"), "{stderr}");
    assert!(out.stdout.is_empty(), "nothing was rendered: {}", String::from_utf8_lossy(&out.stdout));
}

#[test]
fn non_finite_numbers_are_refused_with_one_sentence() {
    for (flag, value, says) in [
        ("--exposure", "NaN", "--exposure must be a finite number"),
        ("--exposure", "inf", "--exposure must be a finite number"),
        ("--light-range", "-1", "--light-range must be a finite number"),
    ] {
        let out = ltc_render().args(SMALL).arg(format!("{flag}={value}")).output().expect("runs");
        assert_eq!(out.status.code(), Some(1), "{flag} {value}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(says) && stderr.lines().count() == 1, "{flag} {value}: {stderr}");
    }
}

#[test]
fn a_20000_deep_node_chain_renders() {
    let dir = tmp("deep-chain");
    let depth = 20_000;
    let mut nodes: Vec<String> = (1..depth).map(|i| format!(r#"{{"children":[{i}]}}"#)).collect();
    nodes.push(r#"{"extensions":{"KHR_lights_punctual":{"light":0}}}"#.into());
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"extensionsUsed":["KHR_lights_punctual"],
"extensions":{{"KHR_lights_punctual":{{"lights":[{{"type":"point","intensity":1}}]}}}},"nodes":[{}]}}"#,
        nodes.join(",")
    );
    let path = dir.join("chain.gltf");
    std::fs::write(&path, json).expect("write");
    let out = ltc_render()
        .args(SMALL)
        .arg("--scene")
        .arg(&path)
        .arg("--out")
        .arg(dir.join("frame"))
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("the scene has no triangles to draw"), "{stderr}");
}
