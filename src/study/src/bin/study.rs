//! The paper's section V study through the packaged FMUs (the project's main job):
//!
//! ```text
//! cargo run --release -p study --bin study -- [--out DIR] [--omega X] [--loss] [--jobs N] [--quick] [--params FILE]
//! ```
//!
//! Builds and packages Puma560.fmu and Aftc.fmu, runs every scenario in parallel
//! through the FMI 2.0 C ABI, prints Tables I and II against the paper and the
//! paper's claims as HOLDS / FAILS, writes tables.csv, tables.md, claims.md,
//! study.json and series/*.csv into the output folder (default target/study), and
//! draws the figures with scripts/plot_study.py when .venv/bin/python exists.
//! Exits 0 whether or not the claims hold (they are findings); non-zero on errors.

use std::process::{Command, ExitCode};
use std::time::Instant;
use study::{self, Options};

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(options) = Options::parse(&args)? else {
        print!("{}", study::usage());
        return Ok(());
    };
    let start = Instant::now();
    eprintln!("building and packaging the FMUs ...");
    let s = study::run_study(&options)?;
    let out = &options.out;
    let written = study::write_outputs(&s, out)?;
    print!("{}", study::tables_text(&s));
    print!("{}", study::claims_text(&s));
    let held = s.claims.iter().filter(|c| c.holds).count();
    println!(
        "\n{held} of {} claims hold. {} scenarios in {:.1} s on {} thread(s) ({:.1} s with the build).",
        s.claims.len(),
        s.results.len(),
        s.run_time.as_secs_f64(),
        s.jobs,
        start.elapsed().as_secs_f64()
    );
    println!(
        "wrote {} files into {} (tables.csv, tables.md, claims.md, study.json, series/*.csv)",
        written.len(),
        out.display()
    );
    let root = fmu_build::workspace_root();
    let python = root.join(".venv/bin/python");
    let script = root.join("scripts/plot_study.py");
    if python.exists() {
        let status = Command::new(&python)
            .arg(&script)
            .arg(out)
            .status()
            .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
        if !status.success() {
            return Err(format!("scripts/plot_study.py failed: {status}").into());
        }
    } else {
        println!(
            "no .venv: for the figures run `bash tests/setup-venv.sh` then `.venv/bin/python scripts/plot_study.py {}` (or use ./run-study.sh)",
            out.display()
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    cosim::exit_with("study", run())
}
