//! Runs the closed loop of the packaged FMUs (target/fmu/Puma560.fmu and Aftc.fmu)
//! through their C ABI and writes its trajectory as CSV: the Rust reference the
//! importer tests (tests/python) compare fmpy, Ecos and libcosim with.
//!
//! ```text
//! cargo run --release -p cosim --bin closed-loop -- --out FILE.csv
//!     [--plant NAME=VALUE]... [--controller NAME=VALUE]... [--stop T] [--step H]
//!     [--steps H1,H2,...]
//!     [--jacobi [--as fmpy-ssp|ecos|libcosim] [--jacobi-start outputs|zero]
//!     [--clock product|sum|ns]] [--fmu-dir DIR]
//! ```
//!
//! - default: the master order of the interface page (Gauss-Seidel,
//!   [`cosim::closed_loop::run_fmus`]);
//! - `--jacobi`: both FMUs stepped on the values exchanged after the previous step, as
//!   the SSP runners do ([`cosim::closed_loop::run_fmus_jacobi`]). `--as` takes a
//!   runner's conventions ([`cosim::closed_loop::JacobiMaster`]); `--jacobi-start`
//!   says what is exchanged before the first step: the FMUs' outputs after
//!   initialization (`outputs`, the default: Ecos, libcosim) or zeros (`zero`: fmpy's
//!   `simulate_ssp`); `--clock` how t_k is computed: `product` k h (the default),
//!   `sum` t + h (fmpy's `simulate_ssp`, Ecos), `ns` whole nanoseconds (libcosim).
//!   `--as` implies `--jacobi`; `--jacobi-start` and `--clock` override its choices;
//! - `--steps`: variable steps, these sizes in turn (t_{k+1} = t_k + H, the last step
//!   shortened to end on the stop time; Gauss-Seidel only);
//! - `--fmu-dir`: where Puma560.fmu and Aftc.fmu are (default target/fmu, made by
//!   `cargo run --release -p fmu-build`).
//!
//! Parameters take the FMUs' names and value texts (`--plant fault_scenario=paper1
//! --plant qd0[2]=-0.6283185307179586`). Defaults: 30 s at 1 ms, every parameter at
//! its start value. The CSV has one row per communication point t_k (before the step
//! from t_k): `time,q1,q2,q3,tau1,tau2,tau3,detected1,detected2,detected3`, reals with
//! 17 significant digits, the flags as 0/1; tau is the torque the plant gets on
//! [t_k, t_k + h].

use cosim::closed_loop::{
    run_fmus, run_fmus_jacobi, Clock, JacobiMaster, JacobiStart, Scenario, Trace,
};
use fmi2_host::Fmu;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The SSP runners whose conventions `--as` takes.
#[derive(Clone, Copy, clap::ValueEnum)]
enum Runner {
    FmpySsp,
    Ecos,
    Libcosim,
}

/// What a Jacobi master exchanges before the first step.
#[derive(Clone, Copy, clap::ValueEnum)]
enum Start {
    Outputs,
    Zero,
}

/// How a Jacobi master computes t_k.
#[derive(Clone, Copy, clap::ValueEnum)]
enum ClockArg {
    Product,
    Sum,
    Ns,
}

/// The closed loop of the packaged FMUs through their C ABI, written as CSV.
#[derive(clap::Parser)]
#[command(name = "closed-loop")]
struct Cli {
    /// The CSV file to write
    #[arg(long, value_name = "FILE.csv")]
    out: PathBuf,
    /// A plant parameter (the FMU's name and value text); may be repeated
    #[arg(long, value_name = "NAME=VALUE", value_parser = pair)]
    plant: Vec<(String, String)>,
    /// A controller parameter; may be repeated
    #[arg(long, value_name = "NAME=VALUE", value_parser = pair)]
    controller: Vec<(String, String)>,
    /// Stop time (s; default 30)
    #[arg(long, value_name = "T", value_parser = positive)]
    stop: Option<f64>,
    /// Communication step size (s; default 1 ms)
    #[arg(long, value_name = "H", value_parser = positive)]
    step: Option<f64>,
    /// Variable steps: these sizes in turn, the last step shortened to end on the
    /// stop time (Gauss-Seidel only)
    #[arg(long, value_name = "H1,H2,...", value_delimiter = ',', value_parser = positive,
          conflicts_with_all = ["jacobi", "runner"])]
    steps: Vec<f64>,
    /// Step both FMUs on the values exchanged after the previous step (SSP runners)
    #[arg(long)]
    jacobi: bool,
    /// A runner's Jacobi conventions (implies --jacobi; --jacobi-start and --clock
    /// override its choices)
    #[arg(long = "as", value_name = "RUNNER")]
    runner: Option<Runner>,
    /// What is exchanged before the first step (default outputs)
    #[arg(long, value_name = "WHAT")]
    jacobi_start: Option<Start>,
    /// How t_k is computed (default product)
    #[arg(long)]
    clock: Option<ClockArg>,
    /// Where Puma560.fmu and Aftc.fmu are (default target/fmu)
    #[arg(long, value_name = "DIR")]
    fmu_dir: Option<PathBuf>,
}

/// A command-line value that does not parse.
#[derive(Debug, thiserror::Error)]
enum ArgError {
    #[error("expected NAME=VALUE")]
    NotAPair,
    #[error("expected a positive number")]
    NotPositive,
}

fn pair(text: &str) -> Result<(String, String), ArgError> {
    text.split_once('=')
        .map(|(n, v)| (n.to_string(), v.to_string()))
        .filter(|(n, _)| !n.is_empty())
        .ok_or(ArgError::NotAPair)
}

fn positive(text: &str) -> Result<f64, ArgError> {
    text.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite() && *x > 0.0)
        .ok_or(ArgError::NotPositive)
}

struct Options {
    out: PathBuf,
    scenario: Scenario,
    jacobi: Option<JacobiMaster>,
    fmu_dir: PathBuf,
}

fn options(cli: Cli) -> Options {
    let mut scenario = Scenario::paper();
    scenario.plant.extend(cli.plant);
    scenario.controller.extend(cli.controller);
    if let Some(stop) = cli.stop {
        scenario.stop_time = stop;
    }
    if let Some(step) = cli.step {
        scenario.step = step;
    }
    scenario.step_pattern = cli.steps;
    let mut master = match cli.runner {
        None => JacobiMaster::PLAIN,
        Some(Runner::FmpySsp) => JacobiMaster::FMPY_SSP,
        Some(Runner::Ecos) => JacobiMaster::ECOS,
        Some(Runner::Libcosim) => JacobiMaster::LIBCOSIM,
    };
    if let Some(start) = cli.jacobi_start {
        master.start = match start {
            Start::Outputs => JacobiStart::Outputs,
            Start::Zero => JacobiStart::Zero,
        };
    }
    if let Some(clock) = cli.clock {
        master.clock = match clock {
            ClockArg::Product => Clock::Product,
            ClockArg::Sum => Clock::Sum,
            ClockArg::Ns => Clock::Nanoseconds,
        };
    }
    let jacobi = cli.jacobi || cli.runner.is_some();
    Options {
        out: cli.out,
        scenario,
        jacobi: jacobi.then_some(master),
        fmu_dir: cli.fmu_dir.unwrap_or_else(fmu_build::fmu_dir),
    }
}

fn write_csv(path: &Path, trace: &Trace) -> Result<(), cosim::Error> {
    let err = |e: std::io::Error| cosim::Error::io(path)(e);
    let file = std::fs::File::create(path).map_err(err)?;
    let mut w = std::io::BufWriter::new(file);
    writeln!(
        w,
        "time,q1,q2,q3,tau1,tau2,tau3,detected1,detected2,detected3"
    )
    .map_err(err)?;
    let rows = trace
        .time
        .iter()
        .zip(&trace.q)
        .zip(&trace.tau)
        .zip(&trace.detected);
    for (((t, q), tau), d) in rows {
        writeln!(
            w,
            "{t:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{},{},{}",
            q[0], q[1], q[2], tau[0], tau[1], tau[2], d[0] as u8, d[1] as u8, d[2] as u8
        )
        .map_err(err)?;
    }
    w.flush().map_err(err)
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let o = options(<Cli as clap::Parser>::parse());
    let load = |spec: &fmu_build::FmuSpec| {
        let path = o.fmu_dir.join(format!("{}.fmu", spec.model_identifier()));
        if !path.is_file() {
            return Err(format!(
                "{} not found: run `cargo run --release -p fmu-build` first",
                path.display()
            ));
        }
        Fmu::load(&path).map_err(|e| e.to_string())
    };
    let plant = load(&fmu_build::PUMA560)?;
    let ctrl = load(&fmu_build::AFTC)?;
    let trace = match o.jacobi {
        None => run_fmus(&plant, &ctrl, &o.scenario)?,
        Some(master) => run_fmus_jacobi(&plant, &ctrl, &o.scenario, master)?,
    };
    write_csv(&o.out, &trace)?;
    let first = trace.first_detection(0.0);
    println!(
        "wrote {} ({} points, {} master); first detections {:?}",
        o.out.display(),
        trace.time.len(),
        match o.jacobi {
            None => "Gauss-Seidel".to_string(),
            Some(m) => format!("Jacobi ({:?} start, {:?} clock)", m.start, m.clock),
        },
        first
    );
    if let Some(msg) = &trace.stopped {
        return Err(format!("the run stopped early: {msg}").into());
    }
    Ok(())
}

fn main() -> ExitCode {
    cosim::exit_with("closed-loop", run())
}
