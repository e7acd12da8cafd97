//! The evaluation of the runs: the tables' rows, the detection, convergence and
//! velocity summaries, and the [`Study`] that holds them.

use crate::options::Options;
use crate::scenarios::{
    Case, Fault, Purpose, AFTC_STW, CONVERGENCE_BOUND, ENCODER_RESOLUTION, FAULT_1_TIME, OFFSET,
    PAPER_TABLE_I, PAPER_TABLE_II, STARTUP, VARIANTS,
};
use crate::settings::ControllerSettings;
use cosim::closed_loop::Trace;
use std::time::Duration;

/// A finished case.
#[derive(Clone, Debug)]
pub struct CaseResult {
    pub case: Case,
    pub trace: Trace,
    /// Wall-clock time of the run.
    pub elapsed: Duration,
}

/// Why and where a run ended before its stop time (the FMU refused a step).
#[derive(Clone, Debug, PartialEq)]
pub struct Stop {
    /// The FMU's message.
    pub message: String,
    /// The last time recorded.
    pub at: f64,
}

impl Stop {
    /// How `t` ended, when it ended early.
    pub fn of(t: &Trace) -> Option<Stop> {
        t.stopped.as_ref().map(|message| Stop {
            message: message.clone(),
            at: t.time.last().copied().unwrap_or(0.0),
        })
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
    pub stopped: Option<Stop>,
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
        self.stopped
            .as_ref()
            .map(|stop| format!("diverged, fmi2Discard at t = {:.3} s", stop.at))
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

impl Claim {
    /// "HOLDS" or "FAILS".
    pub fn verdict(&self) -> &'static str {
        if self.holds {
            "HOLDS"
        } else {
            "FAILS"
        }
    }
    /// The claim `statement` judged on `checks` (each a verdict and the line of
    /// evidence behind it): it holds when every check does; none when there is nothing
    /// to judge.
    pub fn judged(statement: String, checks: Vec<(bool, String)>) -> Option<Claim> {
        if checks.is_empty() {
            return None;
        }
        Some(Claim {
            statement,
            holds: checks.iter().all(|(ok, _)| *ok),
            evidence: checks.into_iter().map(|(_, line)| line).collect(),
        })
    }
    /// `verdict statement`, then each item of the evidence on a line of its own
    /// after `bullet`.
    pub fn render(&self, verdict: &str, bullet: &str) -> String {
        let items = self.evidence.join(&format!("\n{bullet}"));
        format!("{verdict} {}\n{bullet}{items}", self.statement)
    }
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
    /// Set when the run stopped early.
    pub stopped: Option<Stop>,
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
    /// RMS of the step-to-step change of the TDE residual H̄ (`residual`) over
    /// [1 s, 10 s) (rad/s²): the noise the velocity estimate puts into the residual in
    /// the healthy part (`fault_estimate`, the motion residual of the default test,
    /// does not use the estimate).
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

/// Whether an FMU's refusal is the FTSM singularity (see the Aftc FMU's messages).
pub(crate) fn is_singularity(message: &str) -> bool {
    message.contains("FTSM") && message.contains("singular")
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
                        stopped: Stop::of(&r.trace),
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
    let stopped = Stop::of(t);
    let onset = r.case.fault.first_onset().unwrap_or(stop_time);
    let window_end = stopped.as_ref().map_or(onset, |s| s.at.min(onset));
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
        stopped,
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
                let d = t.residual[k][i] - t.residual[k - 1][i];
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

pub(crate) fn evaluate(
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
    Study {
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
    }
}
