//! Prints ssp/README.md's "What it costs" table: fault 1 of the paper, the arm on the
//! reference, run through the packaged FMUs (built and packaged into target/fmu first,
//! as `cargo run --release -p fmu-build` does) by each master of
//! [`conditions::ssp_cost::MASTERS`], measured against the thresholds of Aftc.fmu's
//! defaults.
//!
//! ```text
//! cargo run --release -p conditions --bin ssp-cost
//! ```

use conditions::ssp_cost::{markdown, run, ControllerDefaults, Cost, MASTERS};
use std::process::ExitCode;

fn table() -> Result<String, conditions::Error> {
    let (plant, ctrl) = fmu_build::packaged_fmus();
    let defaults = ControllerDefaults::of(ctrl)?;
    let mut rows = Vec::new();
    for master in &MASTERS {
        let trace = run(plant, ctrl, master)?;
        rows.push((master.label, Cost::of(&trace, &defaults)));
    }
    Ok(markdown(&rows, &defaults))
}

fn main() -> ExitCode {
    fmu_build::exit_with("ssp-cost", table().map(|text| print!("{text}")))
}
