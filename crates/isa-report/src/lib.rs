//! The per-light ISA report of the lighting kernels for AMD GPUs, measured without a GPU:
//! Mesa's RADV compiles the renderer's pipelines under its no-op DRM shim ([`driver`]), and the
//! AMD disassembly it prints is counted ([`aco`]). A static count from the driver's own
//! compiler, not a timing.
//!
//! Used by the `isa-report` binary (`cargo run --release -p isa-report`, the report) and by
//! `tests/isa_budget.rs` (`cargo test --release -p isa-report`, the CI gate). Both re-run their
//! own executable as the compiling child under the shim: their `main` starts with
//! [`run_child_if_asked`].

#![warn(missing_docs)]

pub mod aco;
pub mod driver;

use ltc_render::{LightLoop, LightType, ShadingMode};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The GPUs of the report: RDNA3, RDNA2 and GCN 5, by the shim's `AMDGPU_GPU_ID` names.
pub const GPUS: [(&str, &str); 3] = [("navi31", "RDNA3"), ("navi21", "RDNA2"), ("vega10", "GCN 5")];

/// The GPU the budget gate compiles for.
pub const GATE_GPU: &str = "navi31";

/// The gate's tolerance: a kernel's per-light VALU-cycle estimate may exceed its budget by this.
const TOLERANCE: f64 = 0.02;

const BEGIN: &str = "=== ltc-render lighting kernels: begin ===";
const END: &str = "=== ltc-render lighting kernels: end ===";

/// The argument that makes a report or gate binary the compiling child.
const CHILD_ARG: &str = "--isa-child";

/// Returns the path of the gate's committed budget, `crates/isa-report/budget_navi31.csv`.
pub fn budget_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("budget_navi31.csv")
}

/// Returns where the report and the driver go: the workspace's `target/isa/` (or
/// `$CARGO_TARGET_DIR/isa/`).
pub fn out_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| {
        let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        workspace.canonicalize().unwrap_or(workspace).join("target")
    });
    target.join("isa")
}

/// In the child process (RADV under the shim): builds the lighting pass, whose twelve kernels
/// the driver prints between two markers, in [`ltc_render::LightingPass::KERNELS`] order (point
/// lights only, then every type).
fn child_main() -> Result<(), String> {
    let gpu = ltc_render::GpuContext::new().map_err(|e| format!("{e}"))?;
    let name = gpu.adapter_name();
    if !name.contains("RADV") {
        return Err(format!("the child got the adapter `{name}`, not RADV"));
    }
    let inputs = ltc_render::frame::FrameInputs::new(&gpu.device);
    let tables = ltc_render::LtcGpuTables::embedded(&gpu.device, &gpu.queue);
    eprintln!("{BEGIN}");
    let pass = ltc_render::LightingPass::new(&gpu.device, &inputs, &tables).map_err(|e| e.to_string())?;
    pass.prepare_all();
    eprintln!("{END}");
    gpu.check().map_err(|e| e.to_string())?;
    drop(pass);
    Ok(())
}

/// Runs `exe --isa-child` under the driver for one GPU and returns the dump of the lighting
/// kernels. `exe` must be a binary whose `main` starts with [`run_child_if_asked`] (the report's
/// or the gate's own executable).
pub fn compile(driver: &driver::Driver, gpu: &str, exe: &Path) -> Result<String, String> {
    let out = std::process::Command::new(exe)
        .arg(CHILD_ARG)
        .envs(driver.env(gpu))
        .env_remove("WGPU_ADAPTER_NAME")
        .output()
        .map_err(|e| format!("cannot run {}: {e}", exe.display()))?;
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    let (Some(b), Some(e)) = (err.find(BEGIN), err.find(END)) else {
        let last: Vec<&str> = err.lines().rev().take(5).collect();
        return Err(format!("the {gpu} compile printed no kernels ({:?}): {last:?}", out.status));
    };
    Ok(err[b + BEGIN.len()..e].to_string())
}

/// One lighting kernel's figures on one GPU.
#[derive(Clone, Debug)]
pub struct KernelRow {
    /// GPU name.
    pub gpu: String,
    /// Shading mode.
    pub mode: ShadingMode,
    /// Light loop.
    pub light_loop: LightLoop,
    /// The light type of the row's loop: `point`, `spot` or `directional`.
    pub light: &'static str,
    /// The counts.
    pub cost: aco::KernelCost,
    /// Per light of the loop of the lights that do not fill a group (one per iteration); an area
    /// type's loop is that loop.
    pub first_light: aco::Counts,
}

/// The figures of a [`KernelRow`], as [`KernelRow::values`] lists them.
pub const COLUMNS: [&str; 13] = [
    "lights_per_iteration",
    "valu",
    "transcendental",
    "valu_cycles",
    "salu",
    "smem",
    "vmem",
    "waits",
    "smem_waits",
    "vgprs",
    "waves_per_simd",
    "first_light_valu_cycles",
    "setup_valu_cycles",
];

impl KernelRow {
    /// Returns the kernel's name: `ltc/brute-force` (point lights), `ltc/brute-force/spot`, …
    pub fn kernel(&self) -> String {
        match self.light {
            "point" => format!("{}/{}", self.mode.name(), self.light_loop.name()),
            light => format!("{}/{}/{light}", self.mode.name(), self.light_loop.name()),
        }
    }

    /// Returns the figures, in [`COLUMNS`] order (per light of the grouped loop, then the
    /// registers, the occupancy, per light of the first lights' loop, and per pixel).
    pub fn values(&self) -> [f64; 13] {
        let (c, k) = (&self.cost.per_light, &self.cost);
        [
            f64::from(k.lights_per_iteration),
            c.valu,
            c.transcendental,
            c.valu_cycles(),
            c.salu,
            c.smem,
            c.vmem,
            c.waits,
            c.smem_waits,
            k.vgprs as f64,
            k.waves_per_simd as f64,
            self.first_light.valu_cycles(),
            k.setup.valu_cycles(),
        ]
    }
}

/// Compiles the lighting pass and returns the exit code when this process was started as the
/// compiling child (with `--isa-child`, by [`compile`]); otherwise returns `None`. A report or
/// gate binary calls it first thing in `main`.
pub fn run_child_if_asked() -> Option<std::process::ExitCode> {
    if !std::env::args().any(|a| a == CHILD_ARG) {
        return None;
    }
    Some(match child_main() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    })
}

/// Reads the eighteen kernels of a dump, matched with [`ltc_render::LightingPass::KERNELS`] for
/// each [`ltc_render::KernelTypes`] in turn (point lights only, the punctual types, every type):
/// one row per light type, from the smallest kernel that holds its loop — the point lights' from
/// the point-only kernel, spot and directional lights' from the punctual one, the area lights'
/// from the kernel with every type.
pub fn kernels(gpu: &str, dump: &str) -> Result<Vec<KernelRow>, String> {
    let shaders: Vec<aco::Shader> =
        aco::parse_dump(dump).into_iter().filter(|s| s.stage.contains("(CS)")).collect();
    let kernels = ltc_render::LightingPass::KERNELS;
    let variants = ltc_render::KernelTypes::ALL;
    if shaders.len() != variants.len() * kernels.len() {
        return Err(format!(
            "{gpu}: {} compute shaders, expected {}",
            shaders.len(),
            variants.len() * kernels.len()
        ));
    }
    let mut rows = vec![];
    for (k, (mode, light_loop)) in kernels.into_iter().enumerate() {
        // Each kernel's loops, those of each type it holds, in type order.
        let mut loops = vec![];
        for (v, types) in variants.into_iter().enumerate() {
            let held: Vec<LightType> = LightType::ALL.into_iter().filter(|&t| types.holds(t)).collect();
            let expected: usize = held.iter().map(|&t| loops_of(t)).sum();
            let costs = aco::typed_kernel_costs(&shaders[k + v * kernels.len()])
                .filter(|c| c.len() == expected)
                .ok_or_else(|| {
                    format!("{gpu}: {mode}/{light_loop} ({types:?}) has not the loops of its light types")
                })?;
            loops.push((types, held, costs));
        }
        for t in LightType::ALL {
            let (_, held, costs) = loops
                .iter()
                .find(|(types, _, _)| types.holds(t))
                .ok_or_else(|| format!("{gpu}: no kernel holds {} lights", t.name()))?;
            let start: usize = held.iter().take_while(|&&h| h != t).map(|&h| loops_of(h)).sum();
            let (first, cost) = (costs[start], costs[start + loops_of(t) - 1]);
            // An area light's loop takes its lights one at a time (lighting.wgsl), and so does
            // the loop of a punctual type's first lights.
            let first = first.with_lights_per_iteration(1);
            let cost = if t.is_area() { cost.with_lights_per_iteration(1) } else { cost };
            rows.push(KernelRow {
                gpu: gpu.to_string(),
                mode,
                light_loop,
                light: t.name(),
                cost,
                first_light: first.per_light,
            });
        }
    }
    Ok(rows)
}

/// The loops a light type's lights take in a kernel (lighting.wgsl): a punctual type's up to
/// three lights that do not fill a group, one per iteration, then its groups of four; an area
/// type's lights, one per iteration.
fn loops_of(t: LightType) -> usize {
    if t.is_area() {
        1
    } else {
        2
    }
}

fn find<'a>(
    rows: &'a [KernelRow],
    gpu: &str,
    mode: ShadingMode,
    light_loop: LightLoop,
) -> Option<&'a KernelRow> {
    rows.iter().find(|r| {
        r.gpu == gpu && r.mode == mode && r.light_loop == light_loop && r.light == LightType::ALL[0].name()
    })
}

/// Formats the report as Markdown; `mesa` is the driver's version.
pub fn markdown(rows: &[KernelRow], mesa: &str) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Lighting kernels on AMD GPUs: per-light ISA\n\n\
         A static count of the instructions Mesa's RADV ({mesa}, ACO) generates for the lighting \
         pass, compiled under the no-op amdgpu DRM shim: not a timing. Per light: the loop body \
         of a light that reaches the shading point, divided by the lights one iteration fetches. \
         VALU-cycles: one per full-rate VALU instruction, four per transcendental (rcp, rsq, \
         sqrt, exp, log, sin, cos: quarter rate), per wave; dual issue, transcendental co-issue and \
         memory latency are not modelled. Set-up: the per-pixel code outside the loops. First \
         lights: per light of the loop that shades, one per iteration, the up to three lights of a \
         punctual type that do not fill a group of four, before its grouped loop (an area light's \
         loop takes one light per iteration: both columns are that loop). \
         The kernels are those a GPU runs (the wave-uniform light fetch). Waves / \
         SIMD: the driver's occupancy figure for the kernel's registers. Each light type has its \
         own loop: a kernel's plain row is the point lights' loop of its pipeline for point lights \
         only, the `/spot` and `/directional` rows the loops of its pipeline for the punctual \
         types (used for sets without area lights), the `/rect`, `/disk`, `/sphere` and `/tube` rows those of its \
         pipeline for every type (used for sets with area lights); each of these also loops over \
         the types before it. A \
         light with a range takes the same path as one without (the range window has no branch), \
         so it has no row of its own.\n\n\
         What it predicts: where the lighting pass is bound by its arithmetic (many lights, so that \
         the per-light work outweighs the set-up), its time ratio BRDF / LTC tends to the \
         VALU-cycle ratio below; memory latency, occupancy and the G-buffer and resolve passes, \
         which both modes share, pull a frame's ratio towards 1.\n"
    );
    for (gpu, family) in GPUS {
        let g: Vec<&KernelRow> = rows.iter().filter(|r| r.gpu == gpu).collect();
        if g.is_empty() {
            continue;
        }
        let _ = writeln!(md, "## {gpu} ({family})\n");
        md.push_str(
            "| kernel | lights / iteration | VALU | transcendental | VALU-cycles | SALU | SMEM | VMEM | waits | scalar-memory waits | VGPRs | waves / SIMD | first lights' VALU-cycles | set-up VALU-cycles |\n\
             |---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for r in &g {
            let cells: Vec<String> = r
                .values()
                .iter()
                .zip(COLUMNS)
                .map(|(v, name)| match name {
                    "valu_cycles" => format!("**{v:.1}**"),
                    "lights_per_iteration" | "vgprs" | "waves_per_simd" => format!("{v}"),
                    "setup_valu_cycles" | "first_light_valu_cycles" => format!("{v:.0}"),
                    _ => format!("{v:.2}"),
                })
                .collect();
            let _ = writeln!(md, "| {} | {} |", r.kernel(), cells.join(" | "));
        }
        md.push('\n');
        md.push_str(&setup_parts(rows, gpu));
        for light_loop in LightLoop::ALL {
            let cyc = |m| find(rows, gpu, m, *light_loop).map(|r| r.cost.per_light.valu_cycles());
            if let (Some(b), Some(l), Some(f)) =
                (cyc(ShadingMode::Brdf), cyc(ShadingMode::Ltc), cyc(ShadingMode::Floor))
            {
                let _ = writeln!(
                    md,
                    "- {light_loop}: BRDF / LTC **{:.2}×**, LTC / floor {:.2}×, LTC / BRDF {:.3} (VALU-cycles per point light)",
                    b / l,
                    l / f,
                    l / b
                );
            }
        }
        md.push('\n');
    }
    md
}

/// Formats the split of the point lights' kernels' set-up by part, from the differences between
/// kernels: the floor's brute-force set-up is the G-buffer, the pixel and the final store; a mode's
/// over the floor's, that mode's own per-pixel set-up; the clustered loop's over brute force's, the
/// cluster index and the list ranges. The first lights are shaded in a loop (their column).
fn setup_parts(rows: &[KernelRow], gpu: &str) -> String {
    let setup = |mode, light_loop| find(rows, gpu, mode, light_loop).map(|r| r.cost.setup.valu_cycles());
    let (b, c) = (LightLoop::BruteForce, LightLoop::Clustered);
    let (Some(floor_b), Some(floor_c)) = (setup(ShadingMode::Floor, b), setup(ShadingMode::Floor, c)) else {
        return String::new();
    };
    let mut md = String::from(
        "Set-up of the point lights' kernels by part (VALU-cycles per pixel, from the differences \
         between kernels):\n\n\
         | part | LTC brute force | LTC clustered | BRDF brute force | BRDF clustered |\n\
         |---|---|---|---|---|\n",
    );
    let mut cells = |name: &str, f: &dyn Fn(ShadingMode, LightLoop) -> Option<f64>| {
        let v: Vec<String> =
            [(ShadingMode::Ltc, b), (ShadingMode::Ltc, c), (ShadingMode::Brdf, b), (ShadingMode::Brdf, c)]
                .iter()
                .map(|&(m, l)| f(m, l).map_or_else(|| "–".to_string(), |x| format!("{x:.0}")))
                .collect();
        let _ = writeln!(md, "| {name} | {} |", v.join(" | "));
    };
    cells("G-buffer, pixel and final store (the floor's brute-force set-up)", &|_, _| Some(floor_b));
    cells(
        "the mode's own: LTC table lookups and local frame, or the BRDF's set-up (over the floor's)",
        &|m, l| {
            let floor = if l == b { floor_b } else { floor_c };
            setup(m, l).map(|x| x - floor)
        },
    );
    cells("cluster index and list ranges (the floor's clustered over brute-force set-up)", &|_, l| {
        Some(if l == b { 0.0 } else { floor_c - floor_b })
    });
    cells("**total**", &|m, l| setup(m, l));
    md.push('\n');
    md
}

/// Formats the report as CSV, one row per GPU and kernel.
pub fn csv(rows: &[KernelRow]) -> String {
    let mut s = format!("gpu,kernel,{}\n", COLUMNS.join(","));
    for r in rows {
        let values: Vec<String> = r.values().iter().map(f64::to_string).collect();
        let _ = writeln!(s, "{},{},{}", r.gpu, r.kernel(), values.join(","));
    }
    s
}

/// Formats the budget file: `kernel,valu_cycles_per_light` for the gate GPU.
pub fn budget_csv(rows: &[KernelRow]) -> String {
    let mut s = format!(
        "# Per-light VALU-cycle budget of each lighting kernel on {GATE_GPU} (Mesa {}), checked by\n\
         # tests/isa_budget.rs within +{:.0} %. Lower it in the commit that makes a kernel cheaper:\n\
         # cargo run --release -p isa-report -- --write-budget\n\
         kernel,valu_cycles_per_light\n",
        driver::PACKAGES[0].1,
        TOLERANCE * 100.0
    );
    for r in rows.iter().filter(|r| r.gpu == GATE_GPU) {
        let _ = writeln!(s, "{},{}", r.kernel(), r.cost.per_light.valu_cycles());
    }
    s
}

/// Compares the gate GPU's rows with the committed budget: one line per kernel, and whether
/// every kernel is within it.
pub fn check_budget(rows: &[KernelRow], budget: &str) -> (Vec<String>, bool) {
    let mut lines = vec![];
    let mut ok = true;
    let entries: Vec<(String, f64)> = budget
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("kernel,"))
        .filter_map(|l| l.split_once(','))
        .filter_map(|(k, v)| Some((k.trim().to_string(), v.trim().parse().ok()?)))
        .collect();
    for r in rows.iter().filter(|r| r.gpu == GATE_GPU) {
        let got = r.cost.per_light.valu_cycles();
        match entries.iter().find(|(k, _)| *k == r.kernel()) {
            None => {
                ok = false;
                lines.push(format!("{}: {got:.1} VALU-cycles per light, no budget", r.kernel()));
            }
            Some((_, want)) => {
                let within = got <= want * (1.0 + TOLERANCE);
                ok &= within;
                let note = if !within {
                    "OVER BUDGET"
                } else if got < want * (1.0 - TOLERANCE) {
                    "cheaper: lower the budget"
                } else {
                    "ok"
                };
                lines.push(format!(
                    "{}: {got:.1} VALU-cycles per light, budget {want:.1}: {note}",
                    r.kernel()
                ));
            }
        }
    }
    let expected = ltc_render::LightingPass::KERNELS.len() * LightType::COUNT;
    if entries.len() != expected {
        ok = false;
        lines.push(format!("the budget lists {} kernels, not {expected}", entries.len()));
    }
    (lines, ok)
}
