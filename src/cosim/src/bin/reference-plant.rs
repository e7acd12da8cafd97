//! The plant's physics run directly (no FMI) for a documented input:
//!
//! ```text
//! cargo run --release -p cosim --bin reference-plant -- <out.csv> [--signal sine|step] [--stop <s>] [--step <s>]
//! ```
//!
//! See [`cosim::reference`]; the importer tests compare the FMU against it.

use clap::Parser;
use cosim::reference::{write_reference, Experiment, Signal};
use std::path::PathBuf;
use std::process::ExitCode;

/// The reference run of the plant's physics without FMI, written as CSV
/// (time,q1,q2,q3,qd1,qd2,qd3 at every communication point).
#[derive(Parser)]
#[command(name = "reference-plant")]
struct Cli {
    /// The CSV file to write
    out: PathBuf,
    /// The torque input: sine or step
    #[arg(long, value_parser = Signal::parse, default_value = "sine")]
    signal: Signal,
    /// Stop time (s; default that of the documented experiment)
    #[arg(long)]
    stop: Option<f64>,
    /// Communication step size (s; default that of the documented experiment)
    #[arg(long)]
    step: Option<f64>,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let mut experiment = Experiment {
        signal: cli.signal,
        ..Experiment::default()
    };
    if let Some(stop) = cli.stop {
        experiment.stop = stop;
    }
    if let Some(step) = cli.step {
        experiment.step = step;
    }
    match write_reference(&experiment, &cli.out) {
        Ok(text) => {
            println!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("reference-plant: {e}");
            ExitCode::FAILURE
        }
    }
}
