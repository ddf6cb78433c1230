//! The `ltc-fit` command line.

use std::io::Write;
use std::process::{Command, Stdio};

fn ltc_fit(args: &[&str], stdin: &str) -> (bool, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ltc-fit"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run ltc-fit");
    child.stdin.take().expect("stdin").write_all(stdin.as_bytes()).expect("write stdin");
    let out = child.wait_with_output().expect("wait");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn lookup_prints_eleven_numbers_per_line_like_the_library() {
    let (ok, out, err) = ltc_fit(&["lookup", "--lobe", "specular"], "0.5 0.7\n0.03 0.2\n");
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 2);
    let v: Vec<f64> = lines[0].split(' ').map(|x| x.parse().expect("number")).collect();
    assert_eq!(v.len(), 11);
    let s = ltc_fit::embedded_table(ltc_fit::Lobe::Specular).lookup(0.5, 0.7);
    assert!((v[0] - s.ltc.m00).abs() < 1e-6 * s.ltc.m00.abs() && (v[9] - s.magnitude).abs() < 1e-7);
    assert_eq!((v[1], v[4]), (0.0, 1.0));
}

#[test]
fn bad_input_fails_with_a_message_not_a_panic() {
    for (args, input, want) in [
        (vec!["lookup", "--lobe", "diffuse"], "0.5\n", "line 1"),
        (vec!["lookup", "--lobe", "diffuse"], "0.5 1.5\n", "must be in [0, 1]"),
        (vec!["lookup", "--lobe", "diffuse"], "nan 0.5\n", "not a finite number"),
        (vec!["lookup", "--lobe", "diffuse", "--table", "/nonexistent.ltcb"], "", "/nonexistent.ltcb"),
        (vec!["fit", "--out", "/tmp/x", "--roughness-nodes", "1"], "", "between 2 and 4096"),
        (vec!["fit", "--out", "/tmp/x", "--threads", "0"], "", "--threads"),
    ] {
        let (ok, _, err) = ltc_fit(&args, input);
        assert!(!ok, "{args:?} should fail");
        assert!(err.contains(want) && !err.contains("panicked"), "{args:?}: `{err}`");
    }
    let truncated = std::env::temp_dir().join(format!("ltc-trunc-{}.ltcb", std::process::id()));
    std::fs::write(&truncated, &ltc_fit::SPECULAR_TABLE_BYTES[..1000]).expect("write");
    let (ok, _, err) =
        ltc_fit(&["export-csv", "--lobe", "specular", "--table", truncated.to_str().expect("utf8")], "");
    assert!(!ok && err.contains("truncated"), "{err}");
}

#[test]
fn fit_writes_tables_that_lookup_and_export_read() {
    let dir = std::env::temp_dir().join(format!("ltc-cli-fit-{}", std::process::id()));
    let d = dir.to_str().expect("utf8");
    let (ok, _, err) = ltc_fit(
        &[
            "fit",
            "--out",
            d,
            "--roughness-nodes",
            "6",
            "--theta-nodes",
            "5",
            "--samples",
            "256",
            "--objective",
            "l3",
        ],
        "",
    );
    assert!(ok, "{err}");
    for f in ["ggx_specular.ltcb", "burley_diffuse.ltcb", "ltc.exr"] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    let exr = dir.join("ltc.exr");
    let (ok, out, err) =
        ltc_fit(&["export-csv", "--lobe", "diffuse", "--table", exr.to_str().expect("utf8")], "");
    assert!(ok, "{err}");
    assert_eq!(out.lines().count(), 1 + 6 * 5);
    let (ok, out, _) =
        ltc_fit(&["lookup", "--lobe", "specular", "--table", exr.to_str().expect("utf8")], "1 1\n");
    assert!(ok && out.split(' ').count() == 11);
}

/// Every file `fit` writes (the binary tables and the EXR) is byte-identical for any thread
/// count and between runs: 48 view-angle rows make the EXR several compressed chunks, whose
/// order a parallel writer would leave to thread timing.
#[test]
fn fit_output_files_are_byte_identical_for_any_thread_count() {
    let files = ["ggx_specular.ltcb", "burley_diffuse.ltcb", "ltc.exr"];
    let run = |threads: &str, k: usize| {
        let dir = std::env::temp_dir().join(format!("ltc-cli-threads-{}-{threads}-{k}", std::process::id()));
        let d = dir.to_str().expect("utf8");
        let args = [
            "fit",
            "--out",
            d,
            "--roughness-nodes",
            "8",
            "--theta-nodes",
            "48",
            "--samples",
            "128",
            "--threads",
            threads,
        ];
        let (ok, _, err) = ltc_fit(&args, "");
        assert!(ok, "{err}");
        let bytes: Vec<Vec<u8>> =
            files.iter().map(|f| std::fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"))).collect();
        let _ = std::fs::remove_dir_all(&dir);
        bytes
    };
    let one = run("1", 0);
    for (threads, k) in [("2", 0), ("2", 1), ("3", 0)] {
        for (f, (a, b)) in files.iter().zip(one.iter().zip(run(threads, k))) {
            assert!(*a == b, "{f} differs between 1 and {threads} threads (run {k})");
        }
    }
}
