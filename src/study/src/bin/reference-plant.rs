//! The plant's physics run directly (no FMI) for a documented input:
//!
//! ```text
//! cargo run --release -p study --bin reference-plant -- <out.csv> [--signal sine|step] [--stop <s>] [--step <s>]
//! ```
//!
//! See [`study::reference`]; the importer tests compare the FMU against it.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match study::reference::command(&args) {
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
