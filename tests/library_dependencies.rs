//! A renderer that depends on `ltc-render` (or on `ltc-fit` without its default features) does
//! not compile the command-line tools' crates: clap, anyhow, indicatif, or the EXR writer.
//! Asked of `cargo tree`, from the lock file, with no network.

const TOOL_CRATES: [&str; 4] = ["clap", "anyhow", "indicatif", "exr"];

/// The crates a package pulls in as normal dependencies, by name.
fn dependencies(args: &[&str]) -> Vec<String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let manifest = concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml");
    let out = std::process::Command::new(cargo)
        .args(["tree", "--offline", "--manifest-path", manifest, "-e", "normal", "--prefix", "none"])
        .args(args)
        .output()
        .expect("cargo runs");
    assert!(out.status.success(), "cargo tree failed: {}", String::from_utf8_lossy(&out.stderr));
    let mut names: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect();
    names.sort();
    names.dedup();
    names
}

#[test]
fn the_libraries_do_not_pull_in_the_tools_crates() {
    for package in ["ltc-render", "ltc-fit"] {
        let mut args = vec!["-p", package];
        if package == "ltc-fit" {
            args.push("--no-default-features");
        }
        let deps = dependencies(&args);
        assert!(deps.iter().any(|d| d == "glam"), "{package}: the tree was not read: {deps:?}");
        for tool in TOOL_CRATES {
            assert!(!deps.iter().any(|d| d == tool), "{package} pulls in `{tool}`");
        }
    }
}

/// The check can fail: the tools' features do bring those crates in.
#[test]
fn the_tools_features_do_pull_them_in() {
    let render_cli = dependencies(&["-p", "ltc-render", "--features", "cli"]);
    for tool in ["clap", "anyhow", "exr"] {
        assert!(render_cli.iter().any(|d| d == tool), "ltc-render's `cli` feature lacks `{tool}`");
    }
    let fit_cli = dependencies(&["-p", "ltc-fit"]);
    for tool in TOOL_CRATES {
        assert!(fit_cli.iter().any(|d| d == tool), "ltc-fit's default `cli` feature lacks `{tool}`");
    }
}
