//! Runs the closed loop of the packaged FMUs (target/fmu/Puma560.fmu and Aftc.fmu)
//! through their C ABI and writes its trajectory as CSV: the Rust reference the
//! importer tests (tests/python) compare fmpy, Ecos and libcosim with.
//!
//! ```text
//! cargo run --release -p fmu-build --bin closed-loop -- --out FILE.csv
//!     [--plant NAME=VALUE]... [--controller NAME=VALUE]... [--stop T] [--step H]
//!     [--steps H1,H2,...]
//!     [--jacobi [--as fmpy-ssp|ecos|libcosim] [--jacobi-start outputs|zero]
//!     [--clock product|sum|ns]] [--fmu-dir DIR]
//! ```
//!
//! - default: the master order of the interface page (Gauss-Seidel,
//!   [`fmu_build::closed_loop::run_fmus`]);
//! - `--jacobi`: both FMUs stepped on the values exchanged after the previous step, as
//!   the SSP runners do ([`fmu_build::closed_loop::run_fmus_jacobi`]). `--as` takes a
//!   runner's conventions ([`fmu_build::closed_loop::JacobiMaster`]); `--jacobi-start`
//!   says what is exchanged before the first step: the FMUs' outputs after
//!   initialization (`outputs`, the default: Ecos, libcosim) or zeros (`zero`: fmpy's
//!   `simulate_ssp`); `--clock` how t_k is computed: `product` k h (the default),
//!   `sum` t + h (fmpy's `simulate_ssp`, Ecos), `ns` whole nanoseconds (libcosim).
//!   `--as` implies `--jacobi`; options after it override its choices;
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

use fmu_build::closed_loop::{
    run_fmus, run_fmus_jacobi, Clock, JacobiMaster, JacobiStart, Scenario, Trace,
};
use fmu_build::master::Fmu;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const USAGE: &str = "usage: closed-loop --out FILE.csv [--plant NAME=VALUE]... [--controller NAME=VALUE]... [--stop T] [--step H] [--steps H1,H2,...] [--jacobi [--as fmpy-ssp|ecos|libcosim] [--jacobi-start outputs|zero] [--clock product|sum|ns]] [--fmu-dir DIR]";

struct Options {
    out: PathBuf,
    scenario: Scenario,
    jacobi: Option<JacobiMaster>,
    fmu_dir: PathBuf,
}

fn parse(args: &[String]) -> Result<Options, String> {
    let mut out = None;
    let mut scenario = Scenario::paper();
    let mut jacobi = false;
    let mut master = JacobiMaster::PLAIN;
    let mut fmu_dir = fmu_build::fmu_dir();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let mut value = |what: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{arg} needs {what}"))
        };
        let pair = |text: String| -> Result<(String, String), String> {
            text.split_once('=')
                .map(|(n, v)| (n.to_string(), v.to_string()))
                .filter(|(n, _)| !n.is_empty())
                .ok_or_else(|| format!("{arg} {text}: expected NAME=VALUE"))
        };
        let number = |text: String| -> Result<f64, String> {
            text.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| format!("{arg} {text}: expected a positive number"))
        };
        match arg.as_str() {
            "--out" => out = Some(PathBuf::from(value("a file")?)),
            "--plant" => scenario.plant.push(pair(value("NAME=VALUE")?)?),
            "--controller" => scenario.controller.push(pair(value("NAME=VALUE")?)?),
            "--stop" => scenario.stop_time = number(value("a time")?)?,
            "--step" => scenario.step = number(value("a step size")?)?,
            "--steps" => {
                scenario.step_pattern = value("step sizes H1,H2,...")?
                    .split(',')
                    .map(|h| number(h.to_string()))
                    .collect::<Result<_, _>>()?
            }
            "--jacobi" => jacobi = true,
            "--as" => {
                jacobi = true;
                master = match value("a runner")?.as_str() {
                    "fmpy-ssp" => JacobiMaster::FMPY_SSP,
                    "ecos" => JacobiMaster::ECOS,
                    "libcosim" => JacobiMaster::LIBCOSIM,
                    other => return Err(format!("--as {other}: use fmpy-ssp, ecos or libcosim")),
                }
            }
            "--jacobi-start" => {
                master.start = match value("outputs or zero")?.as_str() {
                    "outputs" => JacobiStart::Outputs,
                    "zero" => JacobiStart::Zero,
                    other => return Err(format!("--jacobi-start {other}: use outputs or zero")),
                }
            }
            "--clock" => {
                master.clock = match value("product, sum or ns")?.as_str() {
                    "product" => Clock::Product,
                    "sum" => Clock::Sum,
                    "ns" => Clock::Nanoseconds,
                    other => return Err(format!("--clock {other}: use product, sum or ns")),
                }
            }
            "--fmu-dir" => fmu_dir = PathBuf::from(value("a folder")?),
            "-h" | "--help" => return Err(USAGE.to_string()),
            other => return Err(format!("unknown argument {other}\n{USAGE}")),
        }
    }
    let out = out.ok_or_else(|| format!("--out is required\n{USAGE}"))?;
    if jacobi && !scenario.step_pattern.is_empty() {
        return Err("--steps: the Jacobi loop steps at a fixed size (--step)".into());
    }
    Ok(Options {
        out,
        scenario,
        jacobi: jacobi.then_some(master),
        fmu_dir,
    })
}

fn write_csv(path: &Path, trace: &Trace) -> Result<(), String> {
    let err = |e: std::io::Error| format!("{}: {e}", path.display());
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

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let o = parse(&args)?;
    let load = |spec: &fmu_build::FmuSpec| {
        let path = o.fmu_dir.join(format!("{}.fmu", spec.model_identifier()));
        if !path.is_file() {
            return Err(format!(
                "{} not found: run `cargo run --release -p fmu-build` first",
                path.display()
            ));
        }
        Fmu::load(&path)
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
        return Err(format!("the run stopped early: {msg}"));
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("closed-loop: {e}");
            ExitCode::FAILURE
        }
    }
}
