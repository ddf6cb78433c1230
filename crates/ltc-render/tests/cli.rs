//! The `ltc-render` binary as a user runs it on hostile arguments and files: it creates a
//! missing output folder, refuses one it cannot create before any work, refuses non-finite
//! numbers, loads a 20,000-deep node chain without overflowing its stack, and writes sphere and
//! tube lights into its JSON sidecar.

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
fn sphere_and_tube_lights_are_written_to_the_sidecar() {
    let prefix = tmp("volume-lights").join("frame");
    let out = ltc_render()
        .args(SMALL)
        .args(["--sphere-lights", "2", "--tube-lights", "3", "--out"])
        .arg(&prefix)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(prefix.with_extension("json")).expect("json")).expect("parses");
    let lights = json["lights"].as_array().expect("a light list");
    let of = |t: &str| lights.iter().filter(|l| l["type"] == t).collect::<Vec<_>>();
    let (spheres, tubes) = (of("sphere"), of("tube"));
    assert_eq!((spheres.len(), tubes.len()), (2, 3), "{lights:?}");
    assert!(spheres.iter().all(|l| l["radius"].as_f64().is_some_and(|r| (0.05..=0.25).contains(&r))));
    for t in tubes {
        let length = t["length"].as_f64().expect("a length");
        let axis: Vec<f64> =
            t["axis"].as_array().expect("an axis").iter().filter_map(|v| v.as_f64()).collect();
        let norm = axis.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((0.1..=0.5).contains(&length) && (norm - 1.0).abs() < 1e-5, "{t}");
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
