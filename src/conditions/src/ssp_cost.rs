//! What the one-step delay of the SSP runners costs the closed loop (ssp/README.md,
//! "What it costs"): fault 1 of the paper with the arm on the reference, run through
//! the packaged FMUs by the interface page's Gauss-Seidel master and by the Jacobi
//! masters that replay each SSP runner ([`JacobiMaster`]: its first exchange and its
//! clock, which the importer tests check against the runners themselves), measured
//! against the controller's own defaults ([`ControllerDefaults`], read from Aftc.fmu).

use crate::{paper1, paper1_onset, Error};
use cosim::closed_loop::{run_fmus, run_fmus_jacobi, JacobiMaster, Trace};
use fmi2_host::Fmu;

/// How a row's master steps the loop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// The interface page's order ([`run_fmus`]).
    GaussSeidel,
    /// Both FMUs stepped on the values exchanged after the previous step ([`run_fmus_jacobi`]).
    Jacobi(JacobiMaster),
}

/// A row of the table: a master, and the controller parameters it sets (none: the
/// controller's defaults).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Master {
    pub label: &'static str,
    pub order: Order,
    pub controller: &'static [(&'static str, &'static str)],
}

const fn jacobi(label: &'static str, master: JacobiMaster) -> Master {
    Master {
        label,
        order: Order::Jacobi(master),
        controller: &[],
    }
}

/// The rows of the table, in its order.
pub const MASTERS: [Master; 6] = [
    Master {
        label: "Gauss-Seidel (interface order, the fmpy loop of `examples/`)",
        order: Order::GaussSeidel,
        controller: &[],
    },
    jacobi("Jacobi, plain (t_k = k h)", JacobiMaster::PLAIN),
    jacobi("Jacobi as Ecos", JacobiMaster::ECOS),
    jacobi("Jacobi as libcosim", JacobiMaster::LIBCOSIM),
    jacobi("Jacobi as fmpy `simulate_ssp`", JacobiMaster::FMPY_SSP),
    Master {
        controller: &[("predict_held_measurement", "false")],
        ..jacobi(
            "Jacobi as Ecos, `predict_held_measurement = false`",
            JacobiMaster::ECOS,
        )
    },
];

/// What the measures are judged against: the packaged controller's defaults, read
/// from an instance of Aftc.fmu on which nothing was set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerDefaults {
    /// `torque_threshold[1..3]` (N.m), what `fault_estimate` is compared with.
    pub torque_threshold: [f64; 3],
    /// `omega` (rad/s), the frequency of the reference it tracks.
    pub omega: f64,
}

impl ControllerDefaults {
    pub fn of(ctrl_fmu: &Fmu) -> Result<ControllerDefaults, Error> {
        let read = || -> Result<ControllerDefaults, cosim::Error> {
            let info = &ctrl_fmu.info;
            let mut c = ctrl_fmu.instantiate("controller", false)?;
            c.setup_experiment(0.0, None)?;
            c.enter_initialization_mode()?;
            let (mut torque_threshold, mut omega) = ([0.0; 3], [0.0]);
            c.get_real(&info.vr3("torque_threshold")?, &mut torque_threshold)?;
            c.get_real(&[info.vr("omega")?], &mut omega)?;
            Ok(ControllerDefaults {
                torque_threshold,
                omega: omega[0],
            })
        };
        Ok(read()?)
    }
}

/// Runs fault 1 of the paper, the arm starting on the reference, 30 s at 1 ms, under
/// `master`; a run that stopped before its end is an error.
pub fn run(plant: &Fmu, ctrl: &Fmu, master: &Master) -> Result<Trace, Error> {
    let mut s = paper1();
    for (name, value) in master.controller {
        s = s.controller(name, value);
    }
    let trace = match master.order {
        Order::GaussSeidel => run_fmus(plant, ctrl, &s)?,
        Order::Jacobi(m) => run_fmus_jacobi(plant, ctrl, &s, m)?,
    };
    Error::unless_stopped(master.label, trace)
}

/// A row's measures.
#[derive(Clone, Debug, PartialEq)]
pub struct Cost {
    /// RMSE over the run of the tracking error e = q - q_ref(t_k), the plant's q at the
    /// communication points against the reference (rad, per joint).
    pub rmse: [f64; 3],
    /// Largest |e| at and after the fault's onset (rad).
    pub max_error_after: [f64; 3],
    /// Largest |`fault_estimate[i]`| before the onset (N.m).
    pub healthy_residual: [f64; 3],
    /// Communication points with `fault_detected[i]` up before the onset.
    pub flagged_before: [usize; 3],
    /// The first communication point with `fault_detected[i]` up (s).
    pub first_detection: [Option<f64>; 3],
}

impl Cost {
    /// The measures of a run of fault 1, the tracking error taken from the plant's q
    /// (under a Jacobi master the controller's `error` output is that of the sample
    /// before); the flags as the master reads them, after each step.
    pub fn of(trace: &Trace, defaults: &ControllerDefaults) -> Cost {
        let onset = paper1_onset();
        let tracking = Trace {
            error: trace
                .time
                .iter()
                .zip(&trace.q)
                .map(|(t, q)| {
                    let r = ftc::paper_reference(defaults.omega, *t);
                    [0, 1, 2].map(|i| q[i] - r.q[i])
                })
                .collect(),
            time: trace.time.clone(),
            ..Trace::default()
        };
        let mut flagged_before = [0; 3];
        for (t, d) in trace.time.iter().zip(&trace.detected) {
            if *t < onset {
                for i in 0..3 {
                    flagged_before[i] += d[i] as usize;
                }
            }
        }
        Cost {
            rmse: tracking.rmse(0.0),
            max_error_after: tracking.max_error(onset),
            healthy_residual: trace.max_residuals(0.0, onset).0,
            flagged_before,
            first_detection: trace.first_detection(0.0),
        }
    }
}

/// The table of `rows` (label and measures) in Markdown, the thresholds in its header.
pub fn markdown(rows: &[(&str, Cost)], defaults: &ControllerDefaults) -> String {
    let three = |x: [f64; 3], scale: f64, digits: usize| {
        x.map(|v| format!("{:.digits$}", v * scale)).join(", ")
    };
    let [a, b, c] = defaults.torque_threshold;
    let mut out = format!(
        "| master | RMSE of e (mrad), joints 1, 2, 3 | max \\|e\\| after the fault (mrad) \
         | healthy residual (N.m; thresholds {a}, {b}, {c}) | samples flagged before the fault \
         | first `fault_detected[1]` |\n|---|---|---|---|---|---|\n"
    );
    for (label, cost) in rows {
        let first = match cost.first_detection[0] {
            Some(t) => format!("{t:.3} s"),
            None => "never".into(),
        };
        out += &format!(
            "| {label} | {} | {} | {} | {} | {first} |\n",
            three(cost.rmse, 1e3, 3),
            three(cost.max_error_after, 1e3, 2),
            three(cost.healthy_residual, 1.0, 2),
            cost.flagged_before.map(|n| n.to_string()).join(", "),
        );
    }
    out
}
