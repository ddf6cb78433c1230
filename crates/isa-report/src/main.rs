//! The per-light ISA report of the lighting kernels on AMD GPUs, without a GPU.
//!
//! `cargo run --release -p isa-report` fetches Mesa's RADV and its no-op DRM shim once (Debian's
//! backports, unpacked under `target/isa/driver/`, the system's Mesa untouched), compiles the
//! lighting pass for RDNA3 (navi31), RDNA2 (navi21) and GCN 5 (vega10), and writes
//! `target/isa/report.md`, `report.csv` and the raw dumps `target/isa/raw/<gpu>.txt`.
//!
//! Flags: `--gpus navi31,navi21` (any `AMDGPU_GPU_ID` the shim knows), `--check` (fail when a
//! navi31 kernel is over `crates/isa-report/budget_navi31.csv`), `--write-budget` (rewrite that
//! file from this run). The child that compiles under the shim is this executable again, started
//! with `--isa-child`.

use isa_report as isa;
use std::process::ExitCode;

fn main() -> ExitCode {
    if let Some(code) = isa::run_child_if_asked() {
        return code;
    }
    let args: Vec<String> = std::env::args().skip(1).collect();
    match report(&args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn report(args: &[String]) -> Result<bool, String> {
    let gpus: Vec<String> = match args.iter().position(|a| a == "--gpus") {
        Some(i) => args.get(i + 1).ok_or("--gpus needs a list")?.split(',').map(str::to_string).collect(),
        None => isa::GPUS.iter().map(|(g, _)| g.to_string()).collect(),
    };
    let out = isa::out_dir();
    let driver = isa::driver::Driver::ensure(&out.join("driver"))?;
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    std::fs::create_dir_all(out.join("raw")).map_err(|e| e.to_string())?;
    let mut rows = vec![];
    for gpu in &gpus {
        let dump = isa::compile(&driver, gpu, &exe)?;
        std::fs::write(out.join("raw").join(format!("{gpu}.txt")), &dump).map_err(|e| e.to_string())?;
        rows.extend(isa::kernels(gpu, &dump)?);
    }
    let write = |name: &str, text: String| {
        std::fs::write(out.join(name), text).map_err(|e| format!("{}: {e}", out.join(name).display()))
    };
    write("report.md", isa::markdown(&rows, isa::driver::PACKAGES[0].1))?;
    write("report.csv", isa::csv(&rows))?;
    println!("wrote {}", out.join("report.md").display());
    if args.iter().any(|a| a == "--write-budget") {
        std::fs::write(isa::budget_path(), isa::budget_csv(&rows)).map_err(|e| e.to_string())?;
        println!("wrote {}", isa::budget_path().display());
    }
    if args.iter().any(|a| a == "--check") {
        let budget = std::fs::read_to_string(isa::budget_path()).map_err(|e| e.to_string())?;
        let (lines, ok) = isa::check_budget(&rows, &budget);
        for l in lines {
            println!("{l}");
        }
        return Ok(ok);
    }
    Ok(true)
}
