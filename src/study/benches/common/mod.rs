//! What the benchmarks share: the machine line, the mode, medians, the FMUs.
#![allow(dead_code)]

use fmi2_host::Fmu;
use fmi3_host::Fmu3;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// `nproc`, the CPU model of /proc/cpuinfo and the date (UTC): printed above every
/// table, since absolute times mean nothing without the machine.
pub fn machine() -> String {
    let nproc = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    format!(
        "machine: nproc {nproc}, {cpu}, {}",
        fmu_build::date_time_now()
    )
}

/// `cargo bench` passes `--bench`; `cargo test --benches` does not: then each
/// benchmark only checks that it runs, on a short scenario.
pub fn full_run() -> bool {
    std::env::args().any(|a| a == "--bench")
}

/// The value of `--name N` on the command line (after `cargo bench ... --`).
pub fn arg(name: &str) -> Option<usize> {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
}

pub fn median(xs: &[f64]) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

pub fn min(xs: &[f64]) -> f64 {
    xs.iter().copied().fold(f64::INFINITY, f64::min)
}

pub fn max(xs: &[f64]) -> f64 {
    xs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// Runs `f` and returns its result with the wall time in seconds.
pub fn timed<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let start = Instant::now();
    let r = f();
    (r, start.elapsed().as_secs_f64())
}

pub fn seconds(d: Duration) -> f64 {
    d.as_secs_f64()
}

/// The packaged Puma560.fmu and Aftc.fmu, built and packaged first
/// (`fmu_build::build_all`, as `cargo run --release -p fmu-build` does).
pub fn fmus() -> (Fmu, Fmu) {
    fmu_build::build_all().unwrap_or_else(|e| panic!("building the FMUs failed: {e}"));
    let plant = Fmu::load(&fmu_build::fmu_path(&fmu_build::PUMA560)).expect("load Puma560.fmu");
    let ctrl = Fmu::load(&fmu_build::fmu_path(&fmu_build::AFTC)).expect("load Aftc.fmu");
    (plant, ctrl)
}

/// The FMI 2.0 plant and controller packaged in `dir` (default `target/fmu`), and the
/// FMI 3.0 ones in its folder `fmi3` (default `target/fmu/fmi3`), packaged already.
pub fn packaged(dir: Option<&Path>) -> ((Fmu, Fmu), (Fmu3, Fmu3)) {
    let path = |spec: &fmu_build::FmuSpec, fmi3: bool| {
        let file = format!("{}.fmu", spec.model_identifier());
        match (dir, fmi3) {
            (Some(d), false) => d.join(file),
            (Some(d), true) => d.join("fmi3").join(file),
            (None, false) => fmu_build::fmu_path(spec),
            (None, true) => fmu_build::fmi3::fmu3_path(spec),
        }
    };
    let fail = |p: PathBuf, e: String| -> ! {
        panic!(
            "{}: {e} (run `cargo run --release -p fmu-build` first)",
            p.display()
        )
    };
    let load2 = |spec| {
        let p = path(spec, false);
        Fmu::load(&p).unwrap_or_else(|e| fail(p, e.to_string()))
    };
    let load3 = |spec| {
        let p = path(spec, true);
        Fmu3::load(&p).unwrap_or_else(|e| fail(p, e.to_string()))
    };
    (
        (load2(&fmu_build::PUMA560), load2(&fmu_build::AFTC)),
        (
            load3(&fmu_build::fmi3::PUMA560),
            load3(&fmu_build::fmi3::AFTC),
        ),
    )
}

/// The directory after `name` on the command line.
pub fn dir_arg(args: &[String], name: &str) -> Option<PathBuf> {
    let i = args.iter().position(|a| a == name)?;
    Some(PathBuf::from(
        args.get(i + 1)
            .unwrap_or_else(|| panic!("{name} needs a directory")),
    ))
}

/// `--instructions direct|fmi2|fmi3 STOP [DIR]`: one lean run of the paper's loop
/// (fault paper1) of STOP seconds, by the models' Rust code or through the FMI 2.0 or
/// FMI 3.0 FMUs packaged already (those of DIR, a copy of `target/fmu`, if given), for
/// counting instructions under `valgrind --tool=callgrind` (the callgrind scripts
/// take differences of two stop times, so that loading and set-up cancel out).
pub fn instructions(args: &[String]) {
    use cosim::closed_loop::{run_direct_summary, run_fmus_summary};
    let i = args
        .iter()
        .position(|a| a == "--instructions")
        .expect("called with --instructions");
    let mode = args.get(i + 1).map(String::as_str).unwrap_or("direct");
    let stop: f64 = args.get(i + 2).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let dir = args.get(i + 3).map(PathBuf::from);
    let mut scenario = paper1_scenario(true);
    scenario.stop_time = stop;
    let summary = match mode {
        "direct" => run_direct_summary(&scenario).expect("direct loop"),
        "fmi2" => {
            let ((plant, ctrl), _) = packaged(dir.as_deref());
            run_fmus_summary(&plant, &ctrl, &scenario).expect("FMI 2.0 loop")
        }
        "fmi3" => {
            let (_, (plant, ctrl)) = packaged(dir.as_deref());
            cosim::closed_loop3::run_fmus3_summary(&plant, &ctrl, &scenario).expect("FMI 3.0 loop")
        }
        other => panic!("--instructions {other}: use direct, fmi2 or fmi3"),
    };
    println!(
        "{mode} {stop} s: {} samples, RMSE {:?}",
        summary.samples,
        summary.rmse()
    );
}

/// What a tax benchmark runs: the command line, the repetitions (`--reps N`; 15 for a
/// full run, 1 otherwise), the scenario and the packaged FMI 2.0 FMUs (built first).
pub struct TaxRun {
    pub args: Vec<String>,
    pub reps: usize,
    pub scenario: cosim::closed_loop::Scenario,
    pub plant: Fmu,
    pub ctrl: Fmu,
}

/// The start of the tax benchmarks: `None` when the command line asks for one lean run
/// (`--instructions`, done here).
pub fn tax_setup() -> Option<TaxRun> {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--instructions") {
        instructions(&args);
        return None;
    }
    let full = full_run();
    let reps = arg("--reps").unwrap_or(if full { 15 } else { 1 });
    let (plant, ctrl) = fmus();
    Some(TaxRun {
        args,
        reps,
        scenario: paper1_scenario(full),
        plant,
        ctrl,
    })
}

/// The benchmarks' scenario: fault 1 of the paper from the reference, 30 s for a full
/// run (`cargo bench`), 1 s otherwise.
pub fn paper1_scenario(full: bool) -> cosim::closed_loop::Scenario {
    let mut scenario = cosim::closed_loop::Scenario::paper()
        .plant("fault_scenario", "paper1")
        .on_reference();
    if !full {
        scenario.stop_time = 1.0;
    }
    scenario
}

/// The median point estimate (ns) criterion stored for `group/id` under `dir`
/// (`<dir>/<group>/<id>/new/estimates.json`), if it ran.
pub fn criterion_median_ns(dir: &std::path::Path, group: &str, id: &str) -> Option<f64> {
    let path = dir.join(group).join(id).join("new").join("estimates.json");
    let text = std::fs::read_to_string(path).ok()?;
    let median = &text[text.find("\"median\"")?..];
    let value = &median[median.find("\"point_estimate\":")? + "\"point_estimate\":".len()..];
    let end = value.find([',', '}'])?;
    value[..end].trim().parse().ok()
}

/// The nominal model of the benchmarks' controllers: the plant's rigid-body terms
/// (`M`, `V + G`).
pub fn nominal(q: &puma560::Vec3, qd: &puma560::Vec3) -> (puma560::Mat3, puma560::Vec3) {
    let rb = puma560::rigid_body(q, qd);
    (rb.m, rb.v + rb.g)
}

/// The controller configuration of Aftc.fmu's start values (the default AFTC).
pub fn default_config() -> ftc::ControllerConfig {
    use fmi2_export::Model;
    let values = fmi2_export::fmi_export::Description::new(fmu_models::AftcFmu::definition())
        .expect("valid definition")
        .start_values;
    fmu_models::aftc::configuration(&values).expect("default configuration")
}

/// A controller in its steady regime, and the inputs of its next update.
pub struct Steady {
    pub controller: ftc::Controller,
    pub state: ftc::ControllerState,
    pub meas: ftc::Measurement,
    pub reference: ftc::Reference,
    pub dt: f64,
}

/// A controller of `config` after 200 samples at 1 ms along the paper's reference from
/// t = 12 s (after the fault of paper1), the angles off the reference by (1, −2, 3)e-4 rad
/// and rounded to `config.q_resolution` when it is positive; with the measurement and
/// the reference of the next sample.
pub fn steady(config: ftc::ControllerConfig) -> Steady {
    use ftc::{paper_reference, Controller, ControllerState, Measurement};
    let omega = std::f64::consts::PI / 5.0;
    let (t, dt) = (12.0, 1e-3);
    let controller = Controller::new(config).expect("valid configuration");
    let quantum = config.q_resolution;
    let meas_at = |k: usize| {
        let r = paper_reference(omega, t + k as f64 * dt);
        let q = r.q + puma560::Vec3::new(1e-4, -2e-4, 3e-4);
        Measurement {
            q: if quantum > 0.0 {
                q.map(|x| (x / quantum).round() * quantum)
            } else {
                q
            },
            qd: r.qd,
        }
    };
    let mut state = ControllerState::new();
    for k in 0..200 {
        let reference = paper_reference(omega, t + k as f64 * dt);
        state = controller
            .update(&nominal, &state, &meas_at(k), &reference, dt)
            .expect("update")
            .1;
    }
    Steady {
        controller,
        state,
        meas: meas_at(200),
        reference: paper_reference(omega, t + 200.0 * dt),
        dt,
    }
}
