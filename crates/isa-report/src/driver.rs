//! Mesa's RADV Vulkan driver and its no-op amdgpu DRM shim, from the backports suite of the
//! machine's own Debian package source, unpacked (not installed) under `target/isa/driver/`.
//! With the shim preloaded, RADV believes an AMD GPU is present, so wgpu builds every pipeline
//! for it and ACO prints the real ISA; submissions do nothing.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The packages and versions the budget was measured with: a report from another compiler
/// version would not be comparable, so they are pinned.
pub const PACKAGES: [(&str, &str); 4] = [
    ("mesa-vulkan-drivers", "25.0.7-2~bpo12+1"),
    ("mesa-drm-shim", "25.0.7-2~bpo12+1"),
    ("libdrm2", "2.4.123-1~bpo12+1"),
    ("libdrm-amdgpu1", "2.4.123-1~bpo12+1"),
];

const LIB_DIR: &str = "usr/lib/x86_64-linux-gnu";

/// An unpacked RADV with its shim.
pub struct Driver {
    root: PathBuf,
}

fn run(cmd: &mut Command) -> Result<(), String> {
    let out = cmd.output().map_err(|e| format!("cannot run {:?}: {e}", cmd.get_program()))?;
    if out.status.success() {
        return Ok(());
    }
    Err(format!(
        "{:?} failed: {}",
        cmd.get_program(),
        String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or_default()
    ))
}

/// Reads the URI and codename of the machine's main Debian suite, from its apt sources (deb822
/// `.sources` files or the one-line `sources.list`).
fn debian_source() -> Result<(String, String), String> {
    let os = std::fs::read_to_string("/etc/os-release").unwrap_or_default();
    let codename = os
        .lines()
        .find_map(|l| l.strip_prefix("VERSION_CODENAME="))
        .map(|c| c.trim_matches('"').to_string())
        .ok_or("this is not a Debian system (/etc/os-release has no VERSION_CODENAME)")?;
    let mut texts = vec![std::fs::read_to_string("/etc/apt/sources.list").unwrap_or_default()];
    if let Ok(dir) = std::fs::read_dir("/etc/apt/sources.list.d") {
        for e in dir.flatten().filter(|e| e.path().extension().is_some_and(|x| x == "sources" || x == "list"))
        {
            texts.push(std::fs::read_to_string(e.path()).unwrap_or_default());
        }
    }
    for text in &texts {
        // One-line form: `deb URI SUITE COMPONENTS`.
        for l in text.lines().map(str::trim).filter(|l| l.starts_with("deb ")) {
            let f: Vec<&str> = l.split_whitespace().filter(|w| !w.starts_with('[')).collect();
            if f.len() >= 3 && f[2] == codename && f[1].contains("debian") && !f[1].contains("security") {
                return Ok((f[1].to_string(), codename));
            }
        }
        // deb822 form: stanzas with `URIs:` and `Suites:`.
        for stanza in text.split("\n\n") {
            let field = |name: &str| {
                stanza
                    .lines()
                    .find_map(|l| l.strip_prefix(name))
                    .map(|v| v.trim().to_string())
                    .unwrap_or_default()
            };
            let (uris, suites) = (field("URIs:"), field("Suites:"));
            if suites.split_whitespace().any(|s| s == codename) && !uris.contains("security") {
                if let Some(uri) = uris.split_whitespace().next() {
                    return Ok((uri.to_string(), codename));
                }
            }
        }
    }
    Err(format!("no apt source for Debian `{codename}` in /etc/apt"))
}

impl Driver {
    /// Returns the driver under `dir`, downloading and unpacking it first if it is not there.
    pub fn ensure(dir: &Path) -> Result<Self, String> {
        let d = Driver { root: dir.to_path_buf() };
        if d.lib("libvulkan_radeon.so").exists()
            && d.lib("libamdgpu_noop_drm_shim.so").exists()
            && d.icd().exists()
        {
            return Ok(d);
        }
        let (uri, codename) = debian_source()?;
        for sub in ["lists/partial", "cache/archives/partial", "debs", "root"] {
            std::fs::create_dir_all(dir.join(sub)).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        let sources = dir.join("sources.list");
        std::fs::write(&sources, format!("deb {uri} {codename}-backports main\n"))
            .map_err(|e| format!("{}: {e}", sources.display()))?;
        // A private package list: the system's apt state and Mesa stay as they are.
        let apt_options = [
            format!("-oDir::Etc::sourcelist={}", sources.display()),
            "-oDir::Etc::sourceparts=-".to_string(),
            format!("-oDir::State::Lists={}", dir.join("lists").display()),
            format!("-oDir::Cache={}", dir.join("cache").display()),
            "-oAPT::Sandbox::User=root".to_string(),
        ];
        run(Command::new("apt-get").args(&apt_options).args(["-qq", "update"]))?;
        let wanted: Vec<String> = PACKAGES.iter().map(|(p, v)| format!("{p}={v}")).collect();
        run(Command::new("apt-get")
            .current_dir(dir.join("debs"))
            .args(&apt_options)
            .arg("download")
            .args(&wanted))
        .map_err(|e| format!("{e} (the pinned versions {wanted:?} must be in {codename}-backports)"))?;
        for entry in std::fs::read_dir(dir.join("debs")).map_err(|e| e.to_string())?.flatten() {
            run(Command::new("dpkg").arg("-x").arg(entry.path()).arg(dir.join("root")))?;
        }
        let icd = format!(
            "{{\"ICD\": {{\"api_version\": \"1.4.305\", \"library_path\": \"{}\"}}, \"file_format_version\": \"1.0.0\"}}\n",
            d.lib("libvulkan_radeon.so").display()
        );
        std::fs::write(d.icd(), icd).map_err(|e| e.to_string())?;
        if !d.lib("libvulkan_radeon.so").exists() || !d.lib("libamdgpu_noop_drm_shim.so").exists() {
            return Err(format!("the unpacked packages lack RADV or the shim under {}", d.root.display()));
        }
        Ok(d)
    }

    fn lib(&self, name: &str) -> PathBuf {
        self.root.join("root").join(LIB_DIR).join(name)
    }

    fn icd(&self) -> PathBuf {
        self.root.join("radv_icd.json")
    }

    /// Returns the environment of a process that compiles for `gpu` (an `AMDGPU_GPU_ID` such as
    /// `navi31`) and prints every shader's ISA and statistics on stderr.
    pub fn env(&self, gpu: &str) -> Vec<(String, String)> {
        let lib_dir = self.root.join("root").join(LIB_DIR);
        [
            ("LD_LIBRARY_PATH", lib_dir.display().to_string()),
            ("LD_PRELOAD", self.lib("libamdgpu_noop_drm_shim.so").display().to_string()),
            ("AMDGPU_GPU_ID", gpu.to_string()),
            ("VK_ICD_FILENAMES", self.icd().display().to_string()),
            ("RADV_DEBUG", "shaders,shaderstats".to_string()),
            ("MESA_SHADER_CACHE_DISABLE", "true".to_string()),
            ("WGPU_BACKEND", "vulkan".to_string()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect()
    }
}
