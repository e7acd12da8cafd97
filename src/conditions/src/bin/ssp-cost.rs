//! Prints ssp/README.md's "What it costs" table: fault 1 of the paper, the arm on the
//! reference, run through the packaged FMUs (target/fmu) by each master of
//! [`conditions::ssp_cost::MASTERS`], measured against the thresholds of Aftc.fmu's
//! defaults.
//!
//! ```text
//! cargo run --release -p fmu-build && cargo run --release -p conditions --bin ssp-cost
//! ```

use conditions::ssp_cost::{markdown, run, ControllerDefaults, Cost, MASTERS};
use fmi2_host::Fmu;
use std::process::ExitCode;

fn table() -> Result<String, Box<dyn std::error::Error>> {
    let load = |spec: &fmu_build::FmuSpec| {
        let path = fmu_build::fmu_path(spec);
        Fmu::load(&path).map_err(|e| {
            format!(
                "{}: {e} (`cargo run --release -p fmu-build` packages it)",
                path.display()
            )
        })
    };
    let (plant, ctrl) = (load(&fmu_build::PUMA560)?, load(&fmu_build::AFTC)?);
    let defaults = ControllerDefaults::of(&ctrl)?;
    let mut rows = Vec::new();
    for master in &MASTERS {
        let trace = run(&plant, &ctrl, master)?;
        rows.push((master.label, Cost::of(&trace, &defaults)));
    }
    Ok(markdown(&rows, &defaults))
}

fn main() -> ExitCode {
    fmu_build::exit_with("ssp-cost", table().map(|text| print!("{text}")))
}
