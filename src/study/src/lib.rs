//! The paper's section V study, run through the packaged FMUs.
//!
//! [`run_study`] builds and packages `Puma560.fmu` and `Aftc.fmu` if needed, loads
//! them with the master of [`fmi2_host`] (unzip, dlopen, C ABI), runs every
//! scenario of section V in parallel through [`crate::closed_loop::run_fmus`] (each
//! scenario with its own instances), and evaluates the runs: Tables I and II (RMSE of
//! the tracking error per link against the published values), the fault detection
//! and isolation of Figs. 2, 4 and 6, the BD / SOED comparison of Fig. 7, the surface
//! comparison of Fig. 11, and the paper's claims, each judged HOLDS or FAILS with the
//! numbers behind it. [`write_outputs`] writes `tables.csv`, `tables.md`,
//! `claims.md`, `study.json` and one decimated time series per scenario
//! (`series/<id>.csv`), which `scripts/plot_study.py` turns into the figures.
//!
//! Every number comes from the FMUs' outputs; the model crates are not called.
//!
//! Readings (see the paper's equations page, section 5): the arm starts at rest at
//! q = 0 (so joint 2 starts with an error rate of ω, since qd_ref(0) = (0, -ω, 0)),
//! 30 s at h = 1 ms, the controller's defaults except what a scenario selects.

// Per-joint arrays are indexed side by side (error, flags, onsets of joint i).
#![allow(clippy::needless_range_loop)]
// The study only calls the FMUs through fmi2-host's safe API.
#![forbid(unsafe_code)]

pub mod closed_loop;
pub mod closed_loop3;
pub mod conditions;
pub mod reference;

use crate::closed_loop::{run_fmus, Parameters, Scenario, Trace};
use fmi2_host::Fmu;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Fault onsets of the paper's scenarios (s).
pub const FAULT_1_TIME: f64 = 10.0;
pub const FAULT_2_TIMES: [f64; 2] = [10.0, 20.0];

/// Bound of the convergence time (rad): the error has converged at the first time
/// after which |e_i| < this on every link (until the fault, or the end of the run).
pub const CONVERGENCE_BOUND: f64 = 1e-3;

/// A detection counts as timely when it comes within this long after the onset (s).
pub const DETECTION_WINDOW: f64 = 0.5;

/// The start-up from rest (s): the differentiator and the TDE settle from the
/// mismatch between the arm at rest and the moving reference; detection flags in
/// this window are reported apart from the isolation claims.
pub const STARTUP: f64 = 0.5;

/// The quantization step of the second BD / SOED pair of Fig. 7 (rad): an 18-bit
/// encoder, 2π / 2^18. The paper does not say what its measurements were; with an
/// ideal angle, backward differences are nearly exact at 1 ms.
pub const ENCODER_RESOLUTION: f64 = std::f64::consts::TAU / 262_144.0;

/// The initial angle of every joint in the second set of Fig. 11 (rad): the arm at
/// rest away from the reference, so that the surfaces' nonlinear terms matter (from
/// q = 0 only joint 2 has an error, of at most 0.02 rad, where NTSM and NFTSM differ
/// by sigma1 |e|^phi, which is negligible).
pub const OFFSET: f64 = 0.3;

/// The time series are written every this long (s).
pub const DECIMATION: f64 = 0.01;

/// The rows of Tables I and II: display name, `controller`, `reaching` (None: CTC).
pub const VARIANTS: [(&str, &str, Option<&str>); 7] = [
    ("CTC", "CTC", None),
    ("PFTC-Continuous", "PFTC", Some("continuous")),
    ("AFTC-Continuous", "AFTC", Some("continuous")),
    ("PFTC-Sigmoid", "PFTC", Some("sigmoid")),
    ("AFTC-Sigmoid", "AFTC", Some("sigmoid")),
    ("PFTC-STW", "PFTC", Some("superTwisting")),
    ("AFTC-STW", "AFTC", Some("superTwisting")),
];

/// The index of AFTC-STW, the default controller, in [`VARIANTS`].
pub const AFTC_STW: usize = 6;

/// The published RMSE values (rad) of Table I (fault δτ1), links 1..3, in the order
/// of [`VARIANTS`]: reference data of the paper.
pub const PAPER_TABLE_I: [[f64; 3]; 7] = [
    [0.1764, 0.0203, 0.0831],
    [0.0728, 0.0024, 0.0222],
    [5.8044e-4, 5.4804e-4, 5.7779e-4],
    [0.0016, 3.9113e-4, 6.3513e-4],
    [5.2023e-4, 5.1494e-4, 5.2716e-4],
    [0.0015, 3.3972e-4, 4.0745e-4],
    [4.3931e-4, 3.4311e-4, 4.0185e-4],
];

/// The published RMSE values (rad) of Table II (fault δτ2).
pub const PAPER_TABLE_II: [[f64; 3]; 7] = [
    [0.0191, 0.1204, 0.1650],
    [0.0021, 0.0423, 0.0788],
    [5.8002e-4, 5.4817e-4, 5.7931e-4],
    [6.2305e-4, 8.1293e-4, 0.3315],
    [5.2099e-4, 5.1482e-4, 4.7869e-4],
    [4.3993e-4, 8.9438e-4, 0.0020],
    [4.3930e-4, 3.4318e-4, 4.3169e-4],
];

/// The fault of a scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    None,
    /// δτ1: 12 N.m bias on actuator 1 from 10 s.
    Paper1,
    /// δτ2: actuator 2 from 10 s, actuator 3 from 20 s (`paper2`, or `paper2Loss`).
    Paper2,
}

impl Fault {
    /// The plant's `fault_scenario` item.
    pub fn item(self, loss: bool) -> &'static str {
        match self {
            Fault::None => "none",
            Fault::Paper1 => "paper1",
            Fault::Paper2 if loss => "paper2Loss",
            Fault::Paper2 => "paper2",
        }
    }
    /// The onset of the fault on each actuator (None: that actuator stays healthy).
    pub fn onsets(self) -> [Option<f64>; 3] {
        match self {
            Fault::None => [None; 3],
            Fault::Paper1 => [Some(FAULT_1_TIME), None, None],
            Fault::Paper2 => [None, Some(FAULT_2_TIMES[0]), Some(FAULT_2_TIMES[1])],
        }
    }
    /// The first onset, if any.
    pub fn first_onset(self) -> Option<f64> {
        self.onsets().iter().flatten().copied().reduce(f64::min)
    }
    fn label(self) -> &'static str {
        match self {
            Fault::None => "fault-free",
            Fault::Paper1 => "δτ1",
            Fault::Paper2 => "δτ2",
        }
    }
}

/// What a case is for (a case may serve several figures; these are its main one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Purpose {
    /// A row of Table I / II (or of the fault-free table); index into [`VARIANTS`].
    Table(usize),
    /// Fig. 7: the default controller with another `velocity_source`.
    Velocity,
    /// Fig. 11: the default controller with another `surface`.
    Surface,
}

/// One scenario of the study.
#[derive(Clone, Debug)]
pub struct Case {
    /// File-safe identifier, e.g. `AFTC-STW_paper1`.
    pub id: String,
    /// Human-readable name, e.g. `AFTC-STW, δτ1`.
    pub label: String,
    pub fault: Fault,
    pub purpose: Purpose,
    /// `surface` of the controller.
    pub surface: &'static str,
    /// `velocity_source` of the controller.
    pub velocity_source: &'static str,
    /// The plant's `encoder_resolution` when the case sets one (Fig. 7's quantized pair).
    pub encoder: Option<f64>,
    /// The initial angle of every joint when the case sets one (Fig. 11's offset start).
    pub q0: Option<f64>,
    pub scenario: Scenario,
}

/// Command-line options of the study (see [`Options::parse`]).
#[derive(Clone, Debug)]
pub struct Options {
    /// Output folder.
    pub out: PathBuf,
    /// ω of the reference for every scenario (None: the controller's default π/5).
    pub omega: Option<f64>,
    /// δτ2 as the 75 % loss the text describes (`paper2Loss`) instead of as printed.
    pub loss: bool,
    /// Worker threads (None: the available parallelism).
    pub jobs: Option<usize>,
    /// Short runs (12 s) for tests.
    pub quick: bool,
    /// Applied to every scenario's plant, before the scenario's own selections.
    pub plant: Parameters,
    /// Applied to every scenario's controller, before the scenario's own selections.
    pub controller: Parameters,
    /// Report progress on stderr.
    pub progress: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            out: fmu_build::target_dir().join("study"),
            omega: None,
            loss: false,
            jobs: None,
            quick: false,
            plant: Vec::new(),
            controller: Vec::new(),
            progress: true,
        }
    }
}

/// The study's command line, parsed by clap ([`Options::parse`] turns it into
/// [`Options`]).
#[derive(clap::Parser, Debug)]
#[command(
    name = "study",
    about = "The paper's section V study through the packaged FMUs (Tables I and II, the claims, series and figures)"
)]
struct Cli {
    /// Output folder (default: target/study)
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Frequency of the reference for every scenario (rad/s; default pi/5)
    #[arg(long, value_name = "X", value_parser = positive_number)]
    omega: Option<f64>,
    /// Fault 2 as the 75 % loss of the text (paper2Loss) instead of as printed (paper2)
    #[arg(long)]
    loss: bool,
    /// Worker threads (default: the available cores)
    #[arg(long, value_name = "N", value_parser = at_least_one)]
    jobs: Option<usize>,
    /// 12 s runs instead of 30 s (for tests)
    #[arg(long)]
    quick: bool,
    /// Lines controller.NAME=VALUE or plant.NAME=VALUE, applied to every scenario (a
    /// scenario's own selections of controller, reaching, surface, velocity_source and
    /// fault_scenario take precedence; # starts a comment); may be repeated
    #[arg(long, value_name = "FILE")]
    params: Vec<PathBuf>,
}

fn positive_number(text: &str) -> Result<f64, String> {
    let x: f64 = text.parse().map_err(|e| format!("{e}"))?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err("must be a positive number".into())
    }
}

fn at_least_one(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(0) => Err("must be at least 1".into()),
        Ok(n) => Ok(n),
        Err(e) => Err(format!("{e}")),
    }
}

/// The help text of the study's command line.
pub fn usage() -> String {
    <Cli as clap::CommandFactory>::command()
        .render_help()
        .to_string()
}

impl Options {
    /// Parses the command line (without the program name). `Ok(None)` for `--help`.
    pub fn parse(args: &[String]) -> Result<Option<Options>, String> {
        use clap::error::ErrorKind;
        let argv = std::iter::once("study".to_string()).chain(args.iter().cloned());
        let cli = match <Cli as clap::Parser>::try_parse_from(argv) {
            Ok(cli) => cli,
            Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => {
                return Ok(None)
            }
            Err(e) => return Err(e.to_string()),
        };
        let mut o = Options::default();
        if let Some(out) = cli.out {
            o.out = out;
        }
        o.omega = cli.omega;
        o.loss = cli.loss;
        o.jobs = cli.jobs;
        o.quick = cli.quick;
        for file in &cli.params {
            let text =
                std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
            let (plant, controller) =
                parse_params(&text).map_err(|e| format!("{}: {e}", file.display()))?;
            o.plant.extend(plant);
            o.controller.extend(controller);
        }
        Ok(Some(o))
    }

    /// Length of every run (s).
    pub fn stop_time(&self) -> f64 {
        if self.quick {
            12.0
        } else {
            30.0
        }
    }

    /// The controller parameters every scenario gets: the file's, then `--omega`.
    fn common_controller(&self) -> Parameters {
        let mut c = self.controller.clone();
        if let Some(w) = self.omega {
            c.push(("omega".into(), format!("{w}")));
        }
        c
    }
}

/// Parses a `--params` file: `controller.NAME=VALUE` and `plant.NAME=VALUE` lines;
/// blank lines and `#` comments are skipped. Returns (plant, controller).
pub fn parse_params(text: &str) -> Result<(Parameters, Parameters), String> {
    let mut plant = Vec::new();
    let mut controller = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let bad = || {
            format!(
                "line {}: expected controller.NAME=VALUE or plant.NAME=VALUE, got {raw:?}",
                n + 1
            )
        };
        let (key, value) = line.split_once('=').ok_or_else(bad)?;
        let (which, name) = key.trim().split_once('.').ok_or_else(bad)?;
        let entry = (name.trim().to_string(), value.trim().to_string());
        if entry.0.is_empty() || entry.1.is_empty() {
            return Err(bad());
        }
        match which {
            "controller" => controller.push(entry),
            "plant" => plant.push(entry),
            _ => return Err(bad()),
        }
    }
    Ok((plant, controller))
}

/// The scenarios of section V, each once (a run that serves several figures is not
/// repeated): the seven controllers fault-free, under δτ1 and under δτ2 (Tables I,
/// II; Figs. 2-6, 8-10 use the AFTC-STW and other rows of these), the default
/// controller with backward differences under δτ1 (Fig. 7, against the SOED row), the
/// same pair with a quantized encoder ([`ENCODER_RESOLUTION`]), and the default
/// controller with NTSM and FTSM under δτ1 (Fig. 11, against the NFTSM row), and the
/// three surfaces again from rest at q0 = [`OFFSET`] on every joint.
pub fn cases(o: &Options) -> Vec<Case> {
    let stop_time = o.stop_time();
    let common = o.common_controller();
    let base = |fault: Fault| {
        let mut s = Scenario {
            stop_time,
            ..Scenario::paper()
        };
        s.plant.extend(o.plant.iter().cloned());
        s.controller.extend(common.iter().cloned());
        s.plant("fault_scenario", fault.item(o.loss))
    };
    let mut out = Vec::new();
    for fault in [Fault::None, Fault::Paper1, Fault::Paper2] {
        for (k, (name, controller, reaching)) in VARIANTS.iter().enumerate() {
            let mut s = base(fault)
                .controller("controller", controller)
                .controller("surface", "NFTSM")
                .controller("velocity_source", "SOED");
            if let Some(r) = reaching {
                s = s.controller("reaching", r);
            }
            out.push(Case {
                id: format!("{name}_{}", fault.item(o.loss)),
                label: format!("{name}, {}", fault.label()),
                fault,
                purpose: Purpose::Table(k),
                surface: "NFTSM",
                velocity_source: "SOED",
                encoder: None,
                q0: None,
                scenario: s,
            });
        }
    }
    let default = |s: Scenario| {
        s.controller("controller", "AFTC")
            .controller("reaching", "superTwisting")
    };
    out.push(Case {
        id: format!("AFTC-STW-BD_{}", Fault::Paper1.item(o.loss)),
        label: "AFTC-STW with backward differences, δτ1".into(),
        fault: Fault::Paper1,
        purpose: Purpose::Velocity,
        surface: "NFTSM",
        velocity_source: "backwardDifference",
        encoder: None,
        q0: None,
        scenario: default(base(Fault::Paper1))
            .controller("surface", "NFTSM")
            .controller("velocity_source", "backwardDifference"),
    });
    for (source, short) in [("backwardDifference", "BD"), ("SOED", "SOED")] {
        out.push(Case {
            id: format!("AFTC-STW-{short}-encoder_{}", Fault::Paper1.item(o.loss)),
            label: format!("AFTC-STW with {short} and an 18-bit encoder, δτ1"),
            fault: Fault::Paper1,
            purpose: Purpose::Velocity,
            surface: "NFTSM",
            velocity_source: source,
            encoder: Some(ENCODER_RESOLUTION),
            q0: None,
            scenario: default(base(Fault::Paper1))
                .plant("encoder_resolution", ENCODER_RESOLUTION)
                .controller("surface", "NFTSM")
                .controller("velocity_source", source),
        });
    }
    for (q0, surfaces) in [
        (None, &["NTSM", "FTSM"][..]),
        (Some(OFFSET), &["NTSM", "FTSM", "NFTSM"][..]),
    ] {
        for &surface in surfaces {
            let mut scenario = default(base(Fault::Paper1));
            let (id, label) = match q0 {
                None => (
                    format!("AFTC-STW-{surface}_{}", Fault::Paper1.item(o.loss)),
                    format!("AFTC-STW with {surface}, δτ1"),
                ),
                Some(x) => {
                    for j in 1..=3 {
                        scenario = scenario.plant(&format!("q0[{j}]"), x);
                    }
                    (
                        format!("AFTC-STW-{surface}-offset_{}", Fault::Paper1.item(o.loss)),
                        format!("AFTC-STW with {surface}, δτ1, from q0 = {x} rad"),
                    )
                }
            };
            out.push(Case {
                id,
                label,
                fault: Fault::Paper1,
                purpose: Purpose::Surface,
                surface,
                velocity_source: "SOED",
                encoder: None,
                q0,
                scenario: scenario
                    .controller("surface", surface)
                    .controller("velocity_source", "SOED"),
            });
        }
    }
    out
}

/// A finished case.
#[derive(Clone, Debug)]
pub struct CaseResult {
    pub case: Case,
    pub trace: Trace,
    /// Wall-clock time of the run.
    pub elapsed: Duration,
}

/// Controller parameters the evaluation needs, read back from an `Aftc` instance
/// (with the study's common parameters applied) through fmi2GetReal.
#[derive(Clone, Debug, Default)]
pub struct ControllerSettings {
    pub omega: f64,
    /// `threshold[i]` (rad/s2), the paper's (30).
    pub threshold: [f64; 3],
    /// `torque_threshold[i]` (N.m).
    pub torque_threshold: [f64; 3],
    /// `detection` item.
    pub detection: String,
    pub sigma1: f64,
    pub sigma2: f64,
    pub phi: f64,
    pub l: f64,
    pub p: f64,
    pub ntsm_k: f64,
    pub ntsm_a: f64,
    pub ftsm_k1: f64,
    pub ftsm_a1: f64,
    pub ftsm_k2: f64,
    pub ftsm_a2: f64,
}

/// Reads the parameters the evaluation needs back from an `Aftc` instance with
/// `parameters` applied (initialized, as a master would, then fmi2GetReal).
pub fn controller_settings(
    ctrl: &Fmu,
    parameters: &Parameters,
) -> Result<ControllerSettings, String> {
    let e = |x: fmi2_host::CallError| x.to_string();
    let mut inst = ctrl.instantiate("settings", false)?;
    for (n, v) in parameters {
        inst.set_by_name(n, v)?;
    }
    inst.setup_experiment(0.0, None).map_err(e)?;
    inst.enter_initialization_mode().map_err(e)?;
    inst.exit_initialization_mode().map_err(e)?;
    let info = &ctrl.info;
    let mut get = |name: &str| -> Result<f64, String> {
        let mut v = [0.0];
        inst.get_real(&[info.vr(name)?], &mut v).map_err(e)?;
        Ok(v[0])
    };
    let mut s = ControllerSettings {
        omega: get("omega")?,
        sigma1: get("sigma1")?,
        sigma2: get("sigma2")?,
        phi: get("phi")?,
        l: get("l")?,
        p: get("p")?,
        ntsm_k: get("ntsm_k")?,
        ntsm_a: get("ntsm_a")?,
        ftsm_k1: get("ftsm_k1")?,
        ftsm_a1: get("ftsm_a1")?,
        ftsm_k2: get("ftsm_k2")?,
        ftsm_a2: get("ftsm_a2")?,
        ..Default::default()
    };
    for i in 0..3 {
        s.threshold[i] = get(&format!("threshold[{}]", i + 1))?;
        s.torque_threshold[i] = get(&format!("torque_threshold[{}]", i + 1))?;
    }
    let mut d = [0];
    inst.get_integer(&[info.vr("detection")?], &mut d)
        .map_err(e)?;
    let ty = info
        .variable("detection")?
        .declared_type
        .clone()
        .unwrap_or_default();
    s.detection = info
        .enumerations
        .get(&ty)
        .and_then(|items| {
            items
                .iter()
                .find(|(_, v)| **v == d[0])
                .map(|(k, _)| k.clone())
        })
        .unwrap_or_else(|| d[0].to_string());
    let _ = inst.terminate();
    Ok(s)
}

fn sig_pow(x: f64, a: f64) -> f64 {
    x.abs().powf(a) * x.signum()
}

impl ControllerSettings {
    /// The reference velocity of the paper trajectory at `t` (the derivative of
    /// `q_ref = (cos ωt - 1, cos(ωt + π/2), sin(ωt + π/2) - 1)`).
    pub fn qd_ref(&self, t: f64) -> [f64; 3] {
        let w = self.omega;
        let (s, c) = (w * t).sin_cos();
        [-w * s, -w * c, -w * s]
    }

    /// The controller's velocity estimate, recovered from its outputs: the error
    /// rate ė solved from the sliding variable s(e, ė) of the surface, plus qd_ref.
    /// The Aftc FMU has no velocity-estimate output; s is a strictly monotone
    /// function of ė for each surface, so ė is determined by `sliding` and `error`.
    pub fn velocity_estimate(&self, surface: &str, t: f64, e: [f64; 3], s: [f64; 3]) -> [f64; 3] {
        let r = self.qd_ref(t);
        let mut out = [0.0; 3];
        for i in 0..3 {
            let ed = match surface {
                "NTSM" => sig_pow((s[i] - e[i]) / self.ntsm_k, 1.0 / self.ntsm_a),
                "FTSM" => {
                    s[i] - self.ftsm_k1 * sig_pow(e[i], self.ftsm_a1)
                        - self.ftsm_k2 * sig_pow(e[i], self.ftsm_a2)
                }
                _ => sig_pow(
                    (s[i] - e[i] - self.sigma1 * sig_pow(e[i], self.phi)) / self.sigma2,
                    self.p / self.l,
                ),
            };
            out[i] = ed + r[i];
        }
        out
    }
}

/// A row of a table: measured and published RMSE per link.
#[derive(Clone, Debug)]
pub struct Row {
    pub controller: &'static str,
    pub measured: [f64; 3],
    /// None for the fault-free table (the paper prints none).
    pub paper: Option<[f64; 3]>,
    /// Set when the run ended early (the RMSE then covers the recorded part).
    pub stopped: Option<String>,
    /// Where it ended.
    pub stopped_at: Option<f64>,
}

impl Row {
    /// Mean RMSE over the links; infinite for a run that ended early (diverged).
    pub fn mean(&self) -> f64 {
        if self.stopped.is_some() {
            f64::INFINITY
        } else {
            self.measured.iter().sum::<f64>() / 3.0
        }
    }
    /// Largest RMSE over the links; infinite for a run that ended early.
    pub fn max(&self) -> f64 {
        if self.stopped.is_some() {
            f64::INFINITY
        } else {
            self.measured.iter().copied().fold(0.0, f64::max)
        }
    }
    /// "diverged at t s" for a run that ended early.
    pub fn status(&self) -> Option<String> {
        self.stopped.as_ref().map(|_| {
            format!(
                "diverged, fmi2Discard at t = {:.3} s",
                self.stopped_at.unwrap_or(f64::NAN)
            )
        })
    }
}

/// Table I, Table II, or the fault-free companion table.
#[derive(Clone, Debug)]
pub struct Table {
    /// `I`, `II` or `fault-free`.
    pub name: &'static str,
    pub fault: Fault,
    /// The plant's `fault_scenario` item of the runs.
    pub fault_item: &'static str,
    pub rows: Vec<Row>,
}

impl Table {
    pub fn row(&self, controller: &str) -> Option<&Row> {
        self.rows.iter().find(|r| r.controller == controller)
    }
}

/// A claim of the paper, as judged on the runs.
#[derive(Clone, Debug)]
pub struct Claim {
    pub statement: String,
    pub holds: bool,
    /// The numbers behind the verdict, one item a line.
    pub evidence: Vec<String>,
}

/// Detection summary of one AFTC run.
#[derive(Clone, Debug)]
pub struct Detection {
    pub case_id: String,
    pub fault: Fault,
    /// Flags during the start-up from rest, t < [`STARTUP`]: (first, last) time up.
    pub startup: [Option<(f64, f64)>; 3],
    /// First time the flag is up at or after [`STARTUP`] and before the joint's onset
    /// (for a healthy joint: at any time from [`STARTUP`] on): a false alarm.
    pub false_alarm: [Option<f64>; 3],
    /// First time the flag is up at or after the joint's onset.
    pub first_after_onset: [Option<f64>; 3],
    /// Total time each flag is up (s), start-up included.
    pub time_up: [f64; 3],
    /// Total time each flag is up from [`STARTUP`] on (s).
    pub time_up_after_startup: [f64; 3],
}

/// Convergence summary of one Fig. 11 run.
#[derive(Clone, Debug)]
pub struct Convergence {
    pub surface: &'static str,
    /// The initial angle of every joint (None: 0).
    pub q0: Option<f64>,
    pub case_id: String,
    /// Per link and for all links: the convergence time (None: not converged within
    /// the window).
    pub per_link: [Option<f64>; 3],
    pub all: Option<f64>,
    /// End of the window: the fault onset, or where the run stopped.
    pub window_end: f64,
    /// The discard message when the run stopped early.
    pub stopped: Option<String>,
    pub stopped_at: Option<f64>,
    /// Largest |e| per link over the window.
    pub max_error: [f64; 3],
    /// RMSE per link over the whole recorded run.
    pub rmse: [f64; 3],
}

/// Velocity estimation summary of one Fig. 7 run.
#[derive(Clone, Debug)]
pub struct VelocityEstimate {
    pub velocity_source: &'static str,
    /// The encoder resolution of the run (None: as the common parameters say, ideal by default).
    pub encoder: Option<f64>,
    pub case_id: String,
    /// RMS of the recovered velocity estimate minus the plant's qd over t >= 1 s.
    pub estimate_rms: [f64; 3],
    /// Largest |estimate - qd| over t >= 1 s.
    pub estimate_max: [f64; 3],
    /// RMSE of the tracking error (whole run).
    pub rmse: [f64; 3],
    /// RMS of the step-to-step change of `fault_estimate` over [1 s, 10 s) (N.m):
    /// the residual's noise in the healthy part.
    pub residual_noise: [f64; 3],
}

/// Everything the study produced.
#[derive(Clone, Debug)]
pub struct Study {
    pub options: Options,
    pub stop_time: f64,
    pub step: f64,
    pub settings: ControllerSettings,
    pub results: Vec<CaseResult>,
    /// Table I (δτ1), Table II (δτ2), then the fault-free table.
    pub tables: Vec<Table>,
    pub detections: Vec<Detection>,
    pub convergence: Vec<Convergence>,
    pub velocity: Vec<VelocityEstimate>,
    pub claims: Vec<Claim>,
    /// Wall-clock time of all runs (excluding the build).
    pub run_time: Duration,
    pub jobs: usize,
}

impl Study {
    pub fn result(&self, id: &str) -> Option<&CaseResult> {
        self.results.iter().find(|r| r.case.id == id)
    }
    pub fn table(&self, name: &str) -> Option<&Table> {
        self.tables.iter().find(|t| t.name == name)
    }
}

/// Runs `cases` on `jobs` threads through the loaded FMUs, in parallel, each case with
/// its own instances. Progress goes to stderr when `progress`.
pub fn run_cases(
    plant: &Fmu,
    ctrl: &Fmu,
    cases: &[Case],
    jobs: usize,
    progress: bool,
) -> Result<Vec<CaseResult>, String> {
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<Result<CaseResult, String>>>> = Mutex::new(vec![None; cases.len()]);
    let n = cases.len();
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, n.max(1)) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= n {
                    break;
                }
                let case = &cases[k];
                let start = Instant::now();
                let r = match run_fmus(plant, ctrl, &case.scenario) {
                    Ok(trace) => Ok(trace),
                    // FTSM refuses to initialize where its equivalent control is
                    // singular (e = 0 with de/dt != 0): a finding about the surface,
                    // recorded as a run that stopped at its start, not an error.
                    Err(e) if is_singularity(&e) => Ok(Trace {
                        stopped: Some(e),
                        ..Trace::default()
                    }),
                    Err(e) => Err(format!("{}: {e}", case.id)),
                }
                .map(|trace| CaseResult {
                    case: case.clone(),
                    trace,
                    elapsed: start.elapsed(),
                });
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                if progress {
                    match &r {
                        Ok(res) => {
                            let note = match &res.trace.stopped {
                                Some(m) => format!(
                                    " (stopped at t = {:.3} s: {})",
                                    res.trace.time.last().copied().unwrap_or(0.0),
                                    if is_singularity(m) {
                                        "FTSM singularity"
                                    } else {
                                        "discard"
                                    }
                                ),
                                None => String::new(),
                            };
                            eprintln!(
                                "[{d}/{n}] {} done in {:.1} s{note}",
                                case.id,
                                res.elapsed.as_secs_f64()
                            );
                        }
                        Err(e) => eprintln!("[{d}/{n}] {} FAILED: {e}", case.id),
                    }
                }
                slots.lock().expect("no worker panics holding the lock")[k] = Some(r);
            });
        }
    });
    slots
        .into_inner()
        .expect("no worker panicked holding the lock")
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err("a case was not run".into())))
        .collect()
}

/// Whether an FMU's refusal is the FTSM singularity (see the Aftc FMU's messages).
fn is_singularity(message: &str) -> bool {
    message.contains("FTSM") && message.contains("singular")
}

/// Builds and packages the FMUs, loads them, runs every case of [`cases`] and
/// evaluates the study.
pub fn run_study(o: &Options) -> Result<Study, String> {
    fmu_build::build_all()?;
    let load = |spec: &fmu_build::FmuSpec| Fmu::load(&fmu_build::fmu_path(spec));
    let plant = load(&fmu_build::PUMA560).map_err(|e| e.to_string())?;
    let ctrl = load(&fmu_build::AFTC).map_err(|e| e.to_string())?;
    run_study_with(&plant, &ctrl, o)
}

/// [`run_study`] on FMUs already loaded.
pub fn run_study_with(plant: &Fmu, ctrl: &Fmu, o: &Options) -> Result<Study, String> {
    let settings = controller_settings(ctrl, &o.common_controller())?;
    let cases = cases(o);
    let jobs = o.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    if o.progress {
        eprintln!(
            "running {} scenarios of {} s at h = 1 ms on {jobs} thread(s) through Puma560.fmu and Aftc.fmu",
            cases.len(),
            o.stop_time()
        );
    }
    let start = Instant::now();
    let results = run_cases(plant, ctrl, &cases, jobs, o.progress)?;
    let run_time = start.elapsed();
    Ok(evaluate(o.clone(), settings, results, run_time, jobs))
}

fn find(results: &[CaseResult], pred: impl Fn(&Case) -> bool) -> Option<&CaseResult> {
    results.iter().find(|r| pred(&r.case))
}

fn table_result(results: &[CaseResult], fault: Fault, k: usize) -> Option<&CaseResult> {
    find(results, |c| {
        c.fault == fault && c.purpose == Purpose::Table(k)
    })
}

fn tables(o: &Options, results: &[CaseResult]) -> Vec<Table> {
    type Published = Option<&'static [[f64; 3]; 7]>;
    let specs: [(&str, Fault, Published); 3] = [
        ("I", Fault::Paper1, Some(&PAPER_TABLE_I)),
        ("II", Fault::Paper2, Some(&PAPER_TABLE_II)),
        ("fault-free", Fault::None, None),
    ];
    specs
        .iter()
        .map(|(name, fault, paper)| Table {
            name,
            fault: *fault,
            fault_item: fault.item(o.loss),
            rows: VARIANTS
                .iter()
                .enumerate()
                .filter_map(|(k, (v, _, _))| {
                    let r = table_result(results, *fault, k)?;
                    Some(Row {
                        controller: v,
                        measured: r.trace.rmse(0.0),
                        paper: paper.map(|p| p[k]),
                        stopped: r.trace.stopped.clone(),
                        stopped_at: r
                            .trace
                            .stopped
                            .as_ref()
                            .map(|_| r.trace.time.last().copied().unwrap_or(0.0)),
                    })
                })
                .collect(),
        })
        .collect()
}

fn detection(r: &CaseResult) -> Detection {
    let t = &r.trace;
    let onsets = r.case.fault.onsets();
    let mut d = Detection {
        case_id: r.case.id.clone(),
        fault: r.case.fault,
        startup: [None; 3],
        false_alarm: [None; 3],
        first_after_onset: [None; 3],
        time_up: [0.0; 3],
        time_up_after_startup: [0.0; 3],
    };
    let dt = if t.time.len() > 1 {
        t.time[1] - t.time[0]
    } else {
        0.0
    };
    for (&time, flags) in t.time.iter().zip(&t.detected) {
        for i in 0..3 {
            if !flags[i] {
                continue;
            }
            d.time_up[i] += dt;
            if time < STARTUP - 1e-9 {
                let (first, _) = d.startup[i].unwrap_or((time, time));
                d.startup[i] = Some((first, time));
                continue;
            }
            d.time_up_after_startup[i] += dt;
            match onsets[i] {
                Some(on) if time >= on - 1e-9 => {
                    d.first_after_onset[i].get_or_insert(time);
                }
                _ => {
                    d.false_alarm[i].get_or_insert(time);
                }
            }
        }
    }
    d
}

/// The convergence time of the error from rest over [0, window_end): the first
/// sample time after which |e_i| < bound for every later sample in the window.
pub fn convergence_time(t: &Trace, bound: f64, window_end: f64) -> ([Option<f64>; 3], Option<f64>) {
    let n = t
        .time
        .iter()
        .take_while(|x| **x < window_end - 1e-12)
        .count();
    let mut per = [None; 3];
    for (i, out) in per.iter_mut().enumerate() {
        let last_bad = (0..n).rev().find(|&k| t.error[k][i].abs() >= bound);
        *out = match last_bad {
            None => Some(0.0),
            Some(k) if k + 1 < n => Some(t.time[k + 1]),
            Some(_) => None,
        };
    }
    let all = if per.iter().all(|x| x.is_some()) {
        per.iter().flatten().copied().reduce(f64::max)
    } else {
        None
    };
    (per, all)
}

fn convergence_summary(r: &CaseResult, stop_time: f64) -> Convergence {
    let t = &r.trace;
    let stopped_at = t
        .stopped
        .as_ref()
        .map(|_| t.time.last().copied().unwrap_or(0.0));
    let onset = r.case.fault.first_onset().unwrap_or(stop_time);
    let window_end = stopped_at.map_or(onset, |s| s.min(onset));
    let (per_link, all) = convergence_time(t, CONVERGENCE_BOUND, window_end);
    let mut max_error = [0.0f64; 3];
    for (time, e) in t.time.iter().zip(&t.error) {
        if *time < window_end {
            for i in 0..3 {
                max_error[i] = max_error[i].max(e[i].abs());
            }
        }
    }
    Convergence {
        surface: r.case.surface,
        q0: r.case.q0,
        case_id: r.case.id.clone(),
        per_link,
        all,
        window_end,
        stopped: t.stopped.clone(),
        stopped_at,
        max_error,
        rmse: t.rmse(0.0),
    }
}

fn velocity_summary(r: &CaseResult, s: &ControllerSettings) -> VelocityEstimate {
    let t = &r.trace;
    let mut sum = [0.0; 3];
    let mut max = [0.0f64; 3];
    let mut n = 0usize;
    let mut noise = [0.0; 3];
    let mut m = 0usize;
    for k in 0..t.time.len() {
        let time = t.time[k];
        if time >= 1.0 {
            let est = s.velocity_estimate(r.case.surface, time, t.error[k], t.sliding[k]);
            for i in 0..3 {
                let d = est[i] - t.qd[k][i];
                sum[i] += d * d;
                max[i] = max[i].max(d.abs());
            }
            n += 1;
        }
        if (1.0..FAULT_1_TIME).contains(&time) && k > 0 {
            for i in 0..3 {
                let d = t.fault_estimate[k][i] - t.fault_estimate[k - 1][i];
                noise[i] += d * d;
            }
            m += 1;
        }
    }
    VelocityEstimate {
        velocity_source: r.case.velocity_source,
        encoder: r.case.encoder,
        case_id: r.case.id.clone(),
        estimate_rms: sum.map(|x| (x / n.max(1) as f64).sqrt()),
        estimate_max: max,
        rmse: t.rmse(0.0),
        residual_noise: noise.map(|x| (x / m.max(1) as f64).sqrt()),
    }
}

fn evaluate(
    o: Options,
    settings: ControllerSettings,
    results: Vec<CaseResult>,
    run_time: Duration,
    jobs: usize,
) -> Study {
    let stop_time = o.stop_time();
    let tables = tables(&o, &results);
    let detections: Vec<Detection> = [Fault::None, Fault::Paper1, Fault::Paper2]
        .iter()
        .filter_map(|f| table_result(&results, *f, AFTC_STW).map(detection))
        .collect();
    let mut convergence = Vec::new();
    for q0 in [None, Some(OFFSET)] {
        for surface in ["NTSM", "FTSM", "NFTSM"] {
            if let Some(r) = find(&results, |c| {
                c.fault == Fault::Paper1
                    && c.surface == surface
                    && c.velocity_source == "SOED"
                    && c.encoder.is_none()
                    && c.q0 == q0
                    && matches!(c.purpose, Purpose::Surface | Purpose::Table(AFTC_STW))
            }) {
                convergence.push(convergence_summary(r, stop_time));
            }
        }
    }
    let mut velocity = Vec::new();
    for encoder in [None, Some(ENCODER_RESOLUTION)] {
        for src in ["backwardDifference", "SOED"] {
            if let Some(r) = find(&results, |c| {
                c.fault == Fault::Paper1
                    && c.surface == "NFTSM"
                    && c.velocity_source == src
                    && c.encoder == encoder
                    && c.q0.is_none()
                    && matches!(c.purpose, Purpose::Velocity | Purpose::Table(AFTC_STW))
            }) {
                velocity.push(velocity_summary(r, &settings));
            }
        }
    }
    let mut study = Study {
        options: o,
        stop_time,
        step: 1e-3,
        settings,
        results,
        tables,
        detections,
        convergence,
        velocity,
        claims: Vec::new(),
        run_time,
        jobs,
    };
    study.claims = claims(&study);
    study
}

fn sci(x: f64) -> String {
    if x.is_infinite() {
        "diverged".into()
    } else if x.is_nan() {
        "-".into()
    } else if x == 0.0 {
        "0".into()
    } else if (1e-3..1e3).contains(&x.abs()) {
        format!("{x:.4}")
    } else {
        format!("{x:.3e}")
    }
}

fn opt_time(t: Option<f64>) -> String {
    t.map_or("never".into(), |x| format!("{x:.3} s"))
}

fn links(x: [f64; 3]) -> String {
    format!("[{}, {}, {}]", sci(x[0]), sci(x[1]), sci(x[2]))
}

/// The paper's claims, judged on the study's runs.
pub fn claims(study: &Study) -> Vec<Claim> {
    let mut out = Vec::new();
    let tables: Vec<&Table> = study.tables.iter().collect();
    // 1. AFTC beats its PFTC twin.
    for law in ["Continuous", "Sigmoid", "STW"] {
        let mut holds = true;
        let mut ev = Vec::new();
        for t in &tables {
            let (Some(a), Some(p)) = (t.row(&format!("AFTC-{law}")), t.row(&format!("PFTC-{law}")))
            else {
                continue;
            };
            let ok = a.mean() < p.mean();
            let per_link = (0..3).filter(|&i| a.measured[i] < p.measured[i]).count();
            holds &= ok;
            ev.push(format!(
                "table {}: mean RMSE AFTC {} vs PFTC {} ({}; lower on {per_link}/3 links; max {} vs {})",
                t.name,
                sci(a.mean()),
                sci(p.mean()),
                if ok { "lower" } else { "NOT lower" },
                sci(a.max()),
                sci(p.max())
            ));
        }
        if !ev.is_empty() {
            out.push(Claim {
                statement: format!(
                    "AFTC-{law} has a lower RMSE than PFTC-{law} (criterion: mean over the three links, in Tables I, II and the fault-free runs)"
                ),
                holds,
                evidence: ev,
            });
        }
    }
    // 2. Super-twisting beats the continuous and sigmoid laws.
    for family in ["PFTC", "AFTC"] {
        let mut holds = true;
        let mut ev = Vec::new();
        for t in tables.iter().filter(|t| t.fault != Fault::None) {
            let get = |law: &str| t.row(&format!("{family}-{law}"));
            let (Some(s), Some(c), Some(g)) = (get("STW"), get("Continuous"), get("Sigmoid"))
            else {
                continue;
            };
            let ok = s.mean() < c.mean() && s.mean() < g.mean();
            holds &= ok;
            ev.push(format!(
                "table {}: mean RMSE STW {} vs Continuous {}, Sigmoid {} ({})",
                t.name,
                sci(s.mean()),
                sci(c.mean()),
                sci(g.mean()),
                if ok { "lowest" } else { "NOT lowest" }
            ));
        }
        if !ev.is_empty() {
            out.push(Claim {
                statement: format!(
                    "within {family}, super-twisting beats the continuous and sigmoid laws (criterion: mean RMSE over the links, Tables I and II)"
                ),
                holds,
                evidence: ev,
            });
        }
    }
    // 3. CTC is worst.
    {
        let mut holds = true;
        let mut ev = Vec::new();
        for t in tables.iter().filter(|t| t.fault != Fault::None) {
            let Some(ctc) = t.row("CTC") else { continue };
            let worst_other = t
                .rows
                .iter()
                .filter(|r| r.controller != "CTC")
                .max_by(|a, b| a.mean().total_cmp(&b.mean()));
            if let Some(w) = worst_other {
                let ok = ctc.mean() > w.mean();
                holds &= ok;
                ev.push(format!(
                    "table {}: CTC mean RMSE {} vs the worst other, {} {} ({})",
                    t.name,
                    sci(ctc.mean()),
                    w.controller,
                    sci(w.mean()),
                    if ok { "CTC worst" } else { "CTC NOT worst" }
                ));
            }
        }
        if !ev.is_empty() {
            out.push(Claim {
                statement:
                    "CTC has the largest RMSE (criterion: mean over the links, Tables I and II)"
                        .into(),
                holds,
                evidence: ev,
            });
        }
    }
    // 4. Fault detection and isolation (AFTC-STW runs, fault_detected outputs).
    for d in &study.detections {
        let onsets = d.fault.onsets();
        let mut holds = true;
        let mut ev = Vec::new();
        for i in 0..3 {
            let alarm = d.false_alarm[i].map_or(String::new(), |t| {
                format!(
                    ", WRONGLY flagged at {t:.3} s ({:.3} s in all)",
                    d.time_up_after_startup[i]
                )
            });
            holds &= d.false_alarm[i].is_none();
            match onsets[i] {
                Some(on) if on < study.stop_time => {
                    let after = d.first_after_onset[i];
                    let timely = after.is_some_and(|t| t <= on + DETECTION_WINDOW);
                    holds &= timely;
                    ev.push(format!(
                        "joint {}: fault at {on} s, first flagged {}{}{alarm}",
                        i + 1,
                        opt_time(after),
                        after.map_or(String::new(), |t| format!(
                            " (delay {:.0} ms, up {:.2} s of the {:.2} s after the onset)",
                            (t - on) * 1e3,
                            d.time_up_after_startup[i],
                            study.stop_time - on
                        )),
                    ));
                }
                Some(on) => ev.push(format!(
                    "joint {}: fault at {on} s is after the end of the run ({} s), not checked{alarm}",
                    i + 1,
                    study.stop_time,
                )),
                None => ev.push(format!(
                    "joint {}: healthy, {}",
                    i + 1,
                    if alarm.is_empty() {
                        "never flagged after the start-up".to_string()
                    } else {
                        alarm.trim_start_matches(", ").to_string()
                    }
                )),
            }
        }
        let statement = match d.fault {
            Fault::None => "fault-free: no actuator is flagged".to_string(),
            Fault::Paper1 => "δτ1 is detected and isolated on joint 1 only".to_string(),
            Fault::Paper2 => format!(
                "δτ2 ({}) is detected and isolated on joints 2 (from 10 s) and 3 (from 20 s) only",
                d.fault.item(study.options.loss)
            ),
        };
        out.push(Claim {
            statement: format!(
                "{statement} (AFTC-STW, fault_detected with detection = {}, from t = {STARTUP} s; timely = within {DETECTION_WINDOW} s of the onset)",
                study.settings.detection
            ),
            holds,
            evidence: ev,
        });
    }
    // The start-up from rest, which the claims above leave out.
    if let Some(d) = study.detections.iter().find(|d| d.fault == Fault::None) {
        let flagged: Vec<String> = (0..3)
            .filter_map(|i| {
                d.startup[i]
                    .map(|(a, b)| format!("joint {}: flagged between {a:.3} s and {b:.3} s", i + 1))
            })
            .collect();
        out.push(Claim {
            statement: format!(
                "no false alarm during the start-up from rest (t < {STARTUP} s, fault-free AFTC-STW run; the paper's Fig. 2 shows no crossing, but its arm may not start from rest)"
            ),
            holds: flagged.is_empty(),
            evidence: if flagged.is_empty() {
                vec!["no flag is up before the start-up ends".into()]
            } else {
                flagged
            },
        });
    }
    // 5. Surfaces (Fig. 11), from q = 0 and from q0 = OFFSET.
    let describe = |c: &Convergence| {
        let mut s = format!(
            "{}: converged at {} (per link {}, {}, {}; largest |e| before the fault {})",
            c.surface,
            opt_time(c.all),
            opt_time(c.per_link[0]),
            opt_time(c.per_link[1]),
            opt_time(c.per_link[2]),
            links(c.max_error)
        );
        if let Some(t) = c.stopped_at {
            let _ = write!(s, ", stopped at t = {t:.3} s (the FMU refused to go on)");
        }
        s
    };
    for q0 in [None, Some(OFFSET)] {
        let conv = |s: &str| {
            study
                .convergence
                .iter()
                .find(|c| c.surface == s && c.q0 == q0)
        };
        let start = match q0 {
            None => "from rest at q = 0".to_string(),
            Some(x) => format!("from rest at q0 = {x} rad on every joint"),
        };
        if let (Some(nf), Some(nt)) = (conv("NFTSM"), conv("NTSM")) {
            let holds = match (nf.all, nt.all) {
                (Some(a), Some(b)) => a < b,
                (Some(_), None) => true,
                _ => false,
            };
            out.push(Claim {
                statement: format!(
                    "NFTSM converges faster than NTSM, {start}, under δτ1 (convergence time: first time after which |e| < {CONVERGENCE_BOUND} rad on all links, until the fault at 10 s)"
                ),
                holds,
                evidence: vec![describe(nf), describe(nt)],
            });
        }
        if let (Some(nf), Some(ft)) = (conv("NFTSM"), conv("FTSM")) {
            // "As fast as": within 20 % or 0.1 s of FTSM's time, whichever is larger.
            let (holds, note) = match (nf.all, ft.all) {
                (Some(a), Some(b)) => (
                    a <= b + (0.2 * b).max(0.1),
                    format!(
                        "criterion: NFTSM time <= FTSM time + max(20 %, 0.1 s); difference {:+.3} s",
                        a - b
                    ),
                ),
                (Some(a), None) if ft.stopped_at.is_some_and(|s| s <= a) => (
                    true,
                    "FTSM hit its singularity before NFTSM had converged; NFTSM converged without one"
                        .to_string(),
                ),
                (Some(_), None) => (true, "FTSM did not converge in the window".to_string()),
                (None, _) => (false, "NFTSM did not converge".to_string()),
            };
            out.push(Claim {
                statement: format!("NFTSM converges as fast as FTSM, {start}, under δτ1"),
                holds,
                evidence: vec![describe(nf), describe(ft), note],
            });
            out.push(Claim {
                statement: format!(
                    "NFTSM runs without FTSM's singularity, {start} (the NFTSM run completes; FTSM may end in fmi2Discard)"
                ),
                holds: nf.stopped.is_none(),
                evidence: vec![
                    match &nf.stopped {
                        None => "NFTSM: ran to the end".to_string(),
                        Some(m) => format!("NFTSM: stopped: {m}"),
                    },
                    match (&ft.stopped, ft.stopped_at) {
                        (Some(m), Some(t)) => format!(
                            "FTSM: stopped at t = {t:.3} s{}: {}",
                            if is_singularity(m) { " by its singularity" } else { "" },
                            m.lines().next().unwrap_or("")
                        ),
                        _ => "FTSM: ran to the end (no singularity met in this run)".to_string(),
                    },
                ],
            });
        }
    }
    // 6. SOED vs BD (Fig. 7).
    for encoder in [None, Some(ENCODER_RESOLUTION)] {
        let vel = |src: &str| {
            study
                .velocity
                .iter()
                .find(|v| v.velocity_source == src && v.encoder == encoder)
        };
        let (Some(so), Some(bd)) = (vel("SOED"), vel("backwardDifference")) else {
            continue;
        };
        let mean = |x: [f64; 3]| x.iter().sum::<f64>() / 3.0;
        let holds = mean(so.estimate_rms) < mean(bd.estimate_rms);
        let measurement = match encoder {
            None => "the ideal angle of the plant (no encoder_resolution)".to_string(),
            Some(r) => format!("an 18-bit encoder (encoder_resolution = {r:.4e} rad)"),
        };
        out.push(Claim {
            statement: format!(
                "SOED estimates the velocity better than backward differences, measuring {measurement} (criterion: mean over joints of the RMS velocity estimation error, t >= 1 s, δτ1; the estimate is recovered from the `sliding` and `error` outputs)"
            ),
            holds,
            evidence: vec![
                format!(
                    "RMS estimation error (rad/s): SOED {} vs BD {}",
                    links(so.estimate_rms),
                    links(bd.estimate_rms)
                ),
                format!(
                    "largest estimation error (rad/s): SOED {} vs BD {}",
                    links(so.estimate_max),
                    links(bd.estimate_max)
                ),
                format!(
                    "tracking RMSE (rad): SOED {} vs BD {}",
                    links(so.rmse),
                    links(bd.rmse)
                ),
                format!(
                    "residual noise (RMS step change of fault_estimate on [1, 10) s, N.m): SOED {} vs BD {}",
                    links(so.residual_noise),
                    links(bd.residual_noise)
                ),
            ],
        });
    }
    out
}

/// Table I, II and the fault-free table as Markdown.
pub fn tables_markdown(study: &Study) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# RMSE of the tracking error per link (rad)\n\nMeasured through Puma560.fmu and Aftc.fmu: {} s at h = 1 ms, the arm from rest at q = 0, omega = {} rad/s, RMSE over the whole run. Paper: Van, Ge, Ren, Tables I and II.\n",
        study.stop_time, study.settings.omega
    );
    for t in &study.tables {
        let title = match t.name {
            "I" => format!("Table I: fault δτ1 (`fault_scenario = {}`)", t.fault_item),
            "II" => format!("Table II: fault δτ2 (`fault_scenario = {}`)", t.fault_item),
            _ => "Fault-free runs (no table in the paper)".to_string(),
        };
        let _ = writeln!(s, "## {title}\n");
        if t.fault == Fault::None {
            let _ = writeln!(
                s,
                "| controller | link 1 | link 2 | link 3 | mean |\n|---|---|---|---|---|"
            );
        } else {
            let _ = writeln!(
                s,
                "| controller | link 1 | paper | link 2 | paper | link 3 | paper | mean | paper mean |\n|---|---|---|---|---|---|---|---|---|"
            );
        }
        for r in &t.rows {
            let mut line = format!(
                "| {}{} ",
                r.controller,
                r.status().map_or(String::new(), |st| format!(" ({st})"))
            );
            for i in 0..3 {
                let m = if r.stopped.is_some() {
                    f64::INFINITY
                } else {
                    r.measured[i]
                };
                let _ = write!(line, "| {} ", sci(m));
                if let Some(p) = r.paper {
                    let _ = write!(line, "| {} ", sci(p[i]));
                }
            }
            let _ = write!(line, "| {} ", sci(r.mean()));
            if let Some(p) = r.paper {
                let _ = write!(line, "| {} ", sci(p.iter().sum::<f64>() / 3.0));
            }
            let _ = writeln!(s, "{line}|");
        }
        let _ = writeln!(s);
    }
    s
}

/// The tables as CSV: table, fault_scenario, controller, link, measured, paper, ratio.
pub fn tables_csv(study: &Study) -> String {
    let mut s = String::from("table,fault_scenario,controller,link,rmse_measured,rmse_paper,ratio_measured_to_paper,stopped\n");
    for t in &study.tables {
        for r in &t.rows {
            for i in 0..3 {
                let (p, ratio) = match r.paper {
                    Some(p) => (
                        format!("{:e}", p[i]),
                        format!("{:.4}", r.measured[i] / p[i]),
                    ),
                    None => (String::new(), String::new()),
                };
                let _ = writeln!(
                    s,
                    "{},{},{},{},{:e},{p},{ratio},{}",
                    t.name,
                    t.fault_item,
                    r.controller,
                    i + 1,
                    r.measured[i],
                    r.stopped.is_some()
                );
            }
        }
    }
    s
}

/// The tables as plain text for the terminal.
pub fn tables_text(study: &Study) -> String {
    let mut s = String::new();
    for t in study.tables.iter().filter(|t| t.fault != Fault::None) {
        let _ = writeln!(
            s,
            "\nTable {} - RMSE (rad), fault {} (fault_scenario = {}), measured / paper",
            t.name,
            t.fault.label(),
            t.fault_item
        );
        let _ = writeln!(
            s,
            "{:<16} {:>21} {:>21} {:>21}",
            "controller", "link 1", "link 2", "link 3"
        );
        for r in &t.rows {
            let p = r.paper.unwrap_or([f64::NAN; 3]);
            let m = |i: usize| {
                if r.stopped.is_some() {
                    f64::INFINITY
                } else {
                    r.measured[i]
                }
            };
            let cell = |i: usize| format!("{:>10} / {:<10}", sci(m(i)), sci(p[i]));
            let _ = writeln!(
                s,
                "{:<16} {} {} {}{}",
                r.controller,
                cell(0),
                cell(1),
                cell(2),
                r.status().map_or(String::new(), |st| format!("  ({st})"))
            );
        }
    }
    if let Some(t) = study.tables.iter().find(|t| t.fault == Fault::None) {
        let _ = writeln!(s, "\nFault-free runs - RMSE (rad), no paper values");
        for r in &t.rows {
            let _ = writeln!(
                s,
                "{:<16} {}{}",
                r.controller,
                links(r.measured),
                r.status().map_or(String::new(), |st| format!("  ({st})"))
            );
        }
    }
    s
}

/// The claims as Markdown.
pub fn claims_markdown(study: &Study) -> String {
    let held = study.claims.iter().filter(|c| c.holds).count();
    let mut s = format!(
        "# The paper's claims, checked through the FMUs\n\n{held} of {} hold. Runs: {} s at h = 1 ms from rest at q = 0, omega = {} rad/s, fault 2 as `{}`. RMSE over the whole run.\n\n",
        study.claims.len(),
        study.stop_time,
        study.settings.omega,
        Fault::Paper2.item(study.options.loss)
    );
    let _ = writeln!(
        s,
        "Readings: a table row that ended early (fmi2Discard) counts as diverged, worse than any finite RMSE. \
         Detection is judged on `fault_detected` of the AFTC-STW runs from t = {STARTUP} s on (the start-up from rest is a claim of its own), \
         a fault counting as detected when its flag rises within {DETECTION_WINDOW} s of the onset. \
         The convergence time is the first time after which |e| < {CONVERGENCE_BOUND} rad on every link until the fault at 10 s. \
         The velocity estimate is recovered from the controller's `sliding` and `error` outputs (s is strictly monotone in de/dt).\n"
    );
    for c in &study.claims {
        let _ = writeln!(
            s,
            "- **{}**: {}\n  - {}",
            if c.holds { "HOLDS" } else { "FAILS" },
            c.statement,
            c.evidence.join("\n  - ")
        );
    }
    s
}

/// The claims as plain text for the terminal.
pub fn claims_text(study: &Study) -> String {
    let mut s = String::from("\nClaims of the paper\n");
    for c in &study.claims {
        let _ = writeln!(
            s,
            "{:<5} {}\n      {}",
            if c.holds { "HOLDS" } else { "FAILS" },
            c.statement,
            c.evidence.join("\n      ")
        );
    }
    s
}

/// The study's metadata for the plotting script (non-finite numbers become null).
pub fn study_json(study: &Study) -> String {
    use serde_json::json;
    let st = &study.settings;
    let cases: Vec<serde_json::Value> = study
        .results
        .iter()
        .map(|r| {
            let c = &r.case;
            let (purpose, variant) = match c.purpose {
                Purpose::Table(v) => ("table", VARIANTS[v].0),
                Purpose::Velocity => ("velocity", "AFTC-STW"),
                Purpose::Surface => ("surface", "AFTC-STW"),
            };
            json!({
                "id": c.id,
                "label": c.label,
                "purpose": purpose,
                "controller": variant,
                "fault": c.fault.item(study.options.loss),
                "surface": c.surface,
                "velocity_source": c.velocity_source,
                "encoder": c.encoder,
                "q0": c.q0,
                "stopped": r.trace.stopped,
                "stopped_at": r
                    .trace
                    .stopped
                    .as_ref()
                    .map(|_| r.trace.time.last().copied().unwrap_or(0.0)),
                "rmse": r.trace.rmse(0.0),
                "elapsed": r.elapsed.as_secs_f64(),
            })
        })
        .collect();
    let convergence: Vec<serde_json::Value> = study
        .convergence
        .iter()
        .map(|c| {
            json!({
                "surface": c.surface,
                "q0": c.q0,
                "id": c.case_id,
                "all": c.all,
                "per_link": c.per_link,
                "stopped_at": c.stopped_at,
            })
        })
        .collect();
    let document = json!({
        "stop_time": study.stop_time,
        "step": study.step,
        "decimation": DECIMATION,
        "omega": st.omega,
        "loss": study.options.loss,
        "detection": st.detection,
        "threshold": st.threshold,
        "torque_threshold": st.torque_threshold,
        "convergence_bound": CONVERGENCE_BOUND,
        "fault_times": {
            "none": [],
            "paper1": [10.0],
            "paper2": [10.0, 20.0],
            "paper2Loss": [10.0, 20.0],
        },
        "cases": cases,
        "convergence": convergence,
    });
    let mut text = serde_json::to_string_pretty(&document).expect("a JSON value serializes");
    text.push('\n');
    text
}

/// One case's time series, every [`DECIMATION`] s (and the last sample): time, q,
/// q_ref (= q - error), error, qd (plant), qd_est (the controller's estimate recovered
/// from `sliding`), tau, residual, fault_estimate, sliding, detected.
pub fn series_csv(r: &CaseResult, settings: &ControllerSettings, step: f64) -> String {
    let t = &r.trace;
    let stride = ((DECIMATION / step).round() as usize).max(1);
    let mut s = String::from("time");
    for name in [
        "q",
        "q_ref",
        "error",
        "qd",
        "qd_est",
        "tau",
        "residual",
        "fault_estimate",
        "sliding",
        "detected",
    ] {
        for i in 1..=3 {
            let _ = write!(s, ",{name}{i}");
        }
    }
    s.push('\n');
    let n = t.time.len();
    for k in (0..n).filter(|k| k % stride == 0 || k + 1 == n) {
        let e = t.error[k];
        let q = t.q[k];
        let est = settings.velocity_estimate(r.case.surface, t.time[k], e, t.sliding[k]);
        let _ = write!(s, "{}", t.time[k]);
        let mut put = |x: [f64; 3]| {
            for v in x {
                let _ = write!(s, ",{v:e}");
            }
        };
        put(q);
        put([q[0] - e[0], q[1] - e[1], q[2] - e[2]]);
        put(e);
        put(t.qd[k]);
        put(est);
        put(t.tau[k]);
        put(t.residual[k]);
        put(t.fault_estimate[k]);
        put(t.sliding[k]);
        for d in t.detected[k] {
            let _ = write!(s, ",{}", d as u8);
        }
        s.push('\n');
    }
    s
}

/// Writes tables.csv, tables.md, claims.md, study.json and series/<id>.csv into `out`.
pub fn write_outputs(study: &Study, out: &Path) -> Result<Vec<PathBuf>, String> {
    let series = out.join("series");
    std::fs::create_dir_all(&series).map_err(|e| format!("{}: {e}", series.display()))?;
    let mut written = Vec::new();
    let mut write = |path: PathBuf, text: String| -> Result<(), String> {
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        written.push(path);
        Ok(())
    };
    write(out.join("tables.csv"), tables_csv(study))?;
    write(out.join("tables.md"), tables_markdown(study))?;
    write(out.join("claims.md"), claims_markdown(study))?;
    write(out.join("study.json"), study_json(study))?;
    for r in &study.results {
        write(
            series.join(format!("{}.csv", r.case.id)),
            series_csv(r, &study.settings, study.step),
        )?;
    }
    Ok(written)
}
