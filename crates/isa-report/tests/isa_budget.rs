//! The deterministic performance gate: the per-light VALU-cycle estimate of every lighting
//! kernel on navi31 (RDNA3), from the ISA Mesa's RADV generates without a GPU, stays within
//! +2 % of `crates/isa-report/budget_navi31.csv`. A test without the libtest harness: the
//! compiling child is this test executable again, started with `--isa-child`.
//!
//! It needs Debian's apt-get and dpkg to fetch the driver (cached under `target/isa/driver/`).
//! Where they are missing it says so and skips, except under CI (`CI` set), where that fails.

use isa_report as isa;
use std::process::ExitCode;

fn main() -> ExitCode {
    if let Some(code) = isa::run_child_if_asked() {
        return code;
    }
    let have_apt = ["apt-get", "dpkg"].iter().all(|t| {
        std::process::Command::new(t).arg("--version").output().map(|o| o.status.success()).unwrap_or(false)
    });
    if !have_apt && std::env::var_os("CI").is_none() {
        println!("isa_budget: skipped, this machine has no apt-get/dpkg to fetch Mesa's RADV");
        println!("0 passed, 0 failed, 1 skipped");
        return ExitCode::SUCCESS;
    }
    let result = (|| -> Result<bool, String> {
        let driver = isa::driver::Driver::ensure(&isa::out_dir().join("driver"))?;
        let exe = std::env::current_exe().map_err(|e| e.to_string())?;
        let dump = isa::compile(&driver, isa::GATE_GPU, &exe)?;
        let rows = isa::kernels(isa::GATE_GPU, &dump)?;
        let budget = std::fs::read_to_string(isa::budget_path()).map_err(|e| e.to_string())?;
        let (lines, ok) = isa::check_budget(&rows, &budget);
        for l in lines {
            println!("isa_budget: {l}");
        }
        Ok(ok)
    })();
    match result {
        Ok(true) => {
            println!("test lighting_kernels_within_their_navi31_isa_budget ... ok");
            println!("1 passed, 0 failed");
            ExitCode::SUCCESS
        }
        Ok(false) => {
            println!("test lighting_kernels_within_their_navi31_isa_budget ... FAILED");
            println!("0 passed, 1 failed");
            ExitCode::FAILURE
        }
        Err(e) => {
            println!("test lighting_kernels_within_their_navi31_isa_budget ... FAILED: {e}");
            println!("0 passed, 1 failed");
            ExitCode::FAILURE
        }
    }
}
