//! The host conditions the fault diagnosis must hold in (step sizes, variable steps,
//! a Jacobi master, a quantized encoder), the fault cases run in each, and what a
//! run of a case measures. The tests (`tests/conditions.rs`) judge the measures;
//! the `conditions` binary prints them as the README's table.

use crate::closed_loop::{run_fmus, run_fmus_jacobi, JacobiMaster, Scenario, Trace};
use fmi2_host::Fmu;

/// A 16-bit encoder: 2π / 2^16 rad.
pub const ENCODER_16_BIT: f64 = std::f64::consts::TAU / 65536.0;

/// How a host runs the closed loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Condition {
    pub name: &'static str,
    /// Fixed step (s) when `pattern` is empty.
    pub step: f64,
    /// Steps in turn (s), or empty.
    pub pattern: &'static [f64],
    /// A Jacobi master (both FMUs stepped on the previous outputs) instead of the
    /// interface page's Gauss-Seidel order.
    pub jacobi: bool,
    /// The plant's `encoder_resolution` and the controller's `q_resolution` (rad), 0 = ideal.
    pub encoder: f64,
}

const fn fixed(name: &'static str, step: f64) -> Condition {
    Condition {
        name,
        step,
        pattern: &[],
        jacobi: false,
        encoder: 0.0,
    }
}

/// The conditions of the matrix.
pub const CONDITIONS: [Condition; 8] = [
    fixed("h = 0.5 ms", 5e-4),
    fixed("h = 1 ms", 1e-3),
    fixed("h = 2 ms", 2e-3),
    fixed("h = 5 ms", 5e-3),
    Condition {
        pattern: &[1.0e-3, 1.1e-3],
        ..fixed("steps 1.0 / 1.1 ms", 1e-3)
    },
    Condition {
        pattern: &[1e-3, 3e-3],
        ..fixed("steps 1 / 3 ms", 1e-3)
    },
    Condition {
        jacobi: true,
        ..fixed("Jacobi, h = 1 ms", 1e-3)
    },
    Condition {
        encoder: ENCODER_16_BIT,
        ..fixed("16-bit encoder, h = 1 ms", 1e-3)
    },
];

impl Condition {
    /// The longest step of the condition.
    pub fn max_step(&self) -> f64 {
        self.pattern.iter().copied().fold(self.step, f64::max)
    }
    /// The detection delay allowed: 50 ms, 100 ms at steps of 5 ms.
    pub fn detection_window(&self) -> f64 {
        if self.max_step() >= 5e-3 {
            0.1
        } else {
            0.05
        }
    }
    /// The tracking RMSE bound of paper1 on the reference (rad, every link).
    pub fn rmse_bound(&self) -> f64 {
        if self.encoder > 0.0 {
            5e-4
        } else if self.max_step() >= 5e-3 {
            5e-3
        } else {
            1e-3
        }
    }
    /// `s` under this condition.
    pub fn apply(&self, s: Scenario) -> Scenario {
        let mut s = Scenario {
            step: self.step,
            ..s
        }
        .steps_of(self.pattern);
        if self.encoder > 0.0 {
            s = s
                .plant("encoder_resolution", self.encoder)
                .controller("q_resolution", self.encoder);
        }
        s
    }
    /// Runs `s` under this condition through the packaged FMUs.
    pub fn run(&self, plant: &Fmu, ctrl: &Fmu, s: &Scenario) -> Result<Trace, String> {
        let s = self.apply(s.clone());
        let t = if self.jacobi {
            run_fmus_jacobi(plant, ctrl, &s, JacobiMaster::PLAIN)?
        } else {
            run_fmus(plant, ctrl, &s)?
        };
        match &t.stopped {
            Some(m) => Err(format!("{}: the run stopped: {m}", self.name)),
            None => Ok(t),
        }
    }
}

/// A fault of one actuator (the plant's `fault[i].*` parameters, abrupt).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fault {
    /// 0-based joint.
    pub joint: usize,
    /// `"bias"` (N.m) or `"gain"` (times the commanded torque).
    pub kind: &'static str,
    pub value: f64,
    /// Onset (s), chosen off every step grid of the matrix.
    pub time: f64,
}

impl Fault {
    pub fn label(&self) -> String {
        format!("{} {} on joint {}", self.kind, self.value, self.joint + 1)
    }
    /// The scenario: on the reference, this fault alone, until 1.5 s after the onset.
    pub fn scenario(&self) -> Scenario {
        let j = self.joint + 1;
        Scenario {
            stop_time: self.time + 1.5,
            ..Scenario::paper().on_reference()
        }
        .plant("fault_scenario", "custom")
        .plant(&format!("fault[{j}].kind"), self.kind)
        .plant(&format!("fault[{j}].time"), self.time)
        .plant(&format!("fault[{j}].value"), self.value)
    }
}

/// The custom faults of the matrix, at onsets that are multiples of no step of the
/// matrix: a bias on each joint, and gain faults where the joint carries the torque
/// that makes them a fault at all. A gain fault `g τ0` is a fraction of the command,
/// and once the TDE compensates it the residual is `g / (1 + g)` times the torque the
/// joint needs. On the paper's reference joint 2 carries gravity (τ2 between −41 and
/// −9 N.m, never near 0): a 50 % loss (about 10 to 40 N.m of residual) and a doubling
/// at 8.31 s, where τ2 is about −30 to −41 N.m for the 1.5 s of the run (15 to 20 N.m);
/// joint 3 carries 8.5 to 10.7 N.m from 1.5 to 6.2 s (of every 10 s): a 75 % loss at
/// 3.21 s (about 27 N.m). Joint 1 needs at most 3 N.m and its torque changes sign
/// every few seconds: any gain fault on it is a few N.m that crosses zero with τ1,
/// below the healthy residual, so no residual test can flag it and keep the flag up;
/// it is left out.
pub const CUSTOM_FAULTS: [Fault; 6] = [
    Fault {
        joint: 0,
        kind: "bias",
        value: -12.0,
        time: 3.14137,
    },
    Fault {
        joint: 1,
        kind: "bias",
        value: 20.0,
        time: 4.27183,
    },
    Fault {
        joint: 2,
        kind: "bias",
        value: 10.0,
        time: 5.52341,
    },
    Fault {
        joint: 1,
        kind: "gain",
        value: 1.0,
        time: 8.31173,
    },
    Fault {
        joint: 1,
        kind: "gain",
        value: -0.5,
        time: 6.11037,
    },
    Fault {
        joint: 2,
        kind: "gain",
        value: -0.75,
        time: 3.21337,
    },
];

/// The fault-free run from rest (the paper's start: q = qd = 0, the reference moving).
pub fn fault_free_from_rest() -> Scenario {
    Scenario::paper()
}

/// The fault-free run on the reference.
pub fn fault_free_on_reference() -> Scenario {
    Scenario::paper().on_reference()
}

/// Fault 1 of the paper on the reference.
pub fn paper1() -> Scenario {
    Scenario::paper()
        .plant("fault_scenario", "paper1")
        .on_reference()
}

/// The start-up case: a 12 N.m bias on joint 1 from t = 0.1 s, from rest.
pub const STARTUP_FAULT_TIME: f64 = 0.1;
pub fn startup_bias() -> Scenario {
    Scenario {
        stop_time: 1.0,
        ..Scenario::paper()
    }
    .plant("fault_scenario", "custom")
    .plant("fault[1].kind", "bias")
    .plant("fault[1].time", STARTUP_FAULT_TIME)
    .plant("fault[1].value", 12.0)
}

/// Samples of a trace with any flag up, and the fraction of all samples.
pub fn flagged_samples(t: &Trace) -> (usize, f64) {
    let n = t.detected.iter().filter(|d| d.iter().any(|x| *x)).count();
    (n, n as f64 / t.time.len().max(1) as f64)
}

/// What a faulty run shows for a fault on `joint` from `onset`.
#[derive(Clone, Debug, PartialEq)]
pub struct Isolation {
    /// First flag of the faulty joint at or after the onset, minus the onset.
    pub delay: Option<f64>,
    /// Whether that flag stays up to the end of the run.
    pub stays: bool,
    /// The first time any flag was up before the onset.
    pub flagged_before: Option<f64>,
    /// The first time another joint's flag was up.
    pub other_joint: Option<(usize, f64)>,
}

impl Isolation {
    pub fn of(t: &Trace, joint: usize, onset: f64) -> Isolation {
        let mut iso = Isolation {
            delay: None,
            stays: false,
            flagged_before: None,
            other_joint: None,
        };
        let mut since = None;
        for (k, (time, d)) in t.time.iter().zip(&t.detected).enumerate() {
            if *time < onset {
                if iso.flagged_before.is_none() && d.iter().any(|x| *x) {
                    iso.flagged_before = Some(*time);
                }
            } else if d[joint] && since.is_none() {
                since = Some(k);
                iso.delay = Some(time - onset);
            }
            for (j, up) in d.iter().enumerate() {
                if j != joint && *up && iso.other_joint.is_none() {
                    iso.other_joint = Some((j, *time));
                }
            }
        }
        iso.stays = since.is_some_and(|k| t.detected[k..].iter().all(|d| d[joint]));
        iso
    }
    /// Detected within `window`, staying up, nothing before, no other joint.
    pub fn holds(&self, window: f64) -> bool {
        self.delay.is_some_and(|d| d <= window)
            && self.stays
            && self.flagged_before.is_none()
            && self.other_joint.is_none()
    }
}

/// The largest ratio, per joint, of the torque residual `|fault_estimate[i]|` to the
/// threshold it is compared with (`detection_threshold[i]`) over a run of `s` under
/// `c` (in the interface page's order, or under the plain Jacobi master): below 1
/// when no flag is raised; how close to 1 says how much margin the thresholds leave.
pub fn threshold_ratio(
    c: &Condition,
    plant_fmu: &Fmu,
    ctrl_fmu: &Fmu,
    s: &Scenario,
) -> Result<[f64; 3], String> {
    largest_over_run(c, plant_fmu, ctrl_fmu, s, |residual, threshold| {
        Some(residual / threshold)
    })
}

/// The largest share, per joint, of the thresholds' widening `detection_threshold[i] −
/// fixed[i]` that the healthy torque residual uses beyond the fixed part
/// `fixed[i]` (`torque_threshold[i]`): `(|fault_estimate[i]| − fixed[i]) / (widening)`
/// over the samples where the threshold is widened (by more than 1e-9 N.m), in the
/// interface page's order (the plain Jacobi master's for a Jacobi condition). Above 1 exactly when such a sample is flagged; how far
/// below 1 says how much margin the widening leaves. `−∞` when nothing widened.
pub fn widening_use(
    c: &Condition,
    plant_fmu: &Fmu,
    ctrl_fmu: &Fmu,
    s: &Scenario,
    fixed: [f64; 3],
) -> Result<[f64; 3], String> {
    let mut i = 0;
    largest_over_run(c, plant_fmu, ctrl_fmu, s, move |residual, threshold| {
        let f = fixed[i % 3];
        i += 1;
        (threshold - f > 1e-9).then(|| (residual - f) / (threshold - f))
    })
}

/// The largest of `ratio(|fault_estimate[i]|, detection_threshold[i])` (joints in turn;
/// `None` skips a sample) per joint over a run of `s` under `c` in the interface
/// page's order (the plain Jacobi master's for a Jacobi condition).
fn largest_over_run(
    c: &Condition,
    plant_fmu: &Fmu,
    ctrl_fmu: &Fmu,
    s: &Scenario,
    mut ratio_of: impl FnMut(f64, f64) -> Option<f64>,
) -> Result<[f64; 3], String> {
    let s = c.apply(s.clone());
    let e = |x: fmi2_host::CallError| x.to_string();
    let mut plant = plant_fmu.instantiate("plant", false)?;
    let mut ctrl = ctrl_fmu.instantiate("controller", false)?;
    for (name, value) in &s.plant {
        plant.set_by_name(name, value)?;
    }
    for (name, value) in &s.controller {
        ctrl.set_by_name(name, value)?;
    }
    for inst in [&mut plant, &mut ctrl] {
        inst.setup_experiment(0.0, Some(s.stop_time)).map_err(e)?;
        inst.enter_initialization_mode().map_err(e)?;
        inst.exit_initialization_mode().map_err(e)?;
    }
    let (pi, ci) = (&plant_fmu.info, &ctrl_fmu.info);
    let mut y_vr = [0u32; 6];
    y_vr[..3].copy_from_slice(&pi.vr3("q")?);
    y_vr[3..].copy_from_slice(&pi.vr3("qd")?);
    let mut u_vr = [0u32; 6];
    u_vr[..3].copy_from_slice(&ci.vr3("q")?);
    u_vr[3..].copy_from_slice(&ci.vr3("qd")?);
    let mut d_vr = [0u32; 6];
    d_vr[..3].copy_from_slice(&ci.vr3("fault_estimate")?);
    d_vr[3..].copy_from_slice(&ci.vr3("detection_threshold")?);
    let (tau_c, tau_p) = (ci.vr3("tau")?, pi.vr3("tau")?);
    let (mut y, mut tau, mut d) = ([0.0; 6], [0.0; 3], [0.0; 6]);
    let mut ratio = [f64::NEG_INFINITY; 3];
    let n = s.steps();
    let mut t = 0.0;
    if c.jacobi {
        // Both stepped on the previous outputs (`run_fmus_jacobi`'s plain master): the
        // torque read after the controller's step drives the plant over the next step,
        // and the diagnosis read with it is the last measured sample's.
        plant.get_real(&y_vr, &mut y).map_err(e)?;
        ctrl.set_real(&u_vr, &y).map_err(e)?;
        ctrl.get_real(&tau_c, &mut tau).map_err(e)?;
        for k in 0..n {
            let (h, next) = s.step_from(k, n, t);
            plant.set_real(&tau_p, &tau).map_err(e)?;
            ctrl.set_real(&u_vr, &y).map_err(e)?;
            plant.do_step(t, h).map_err(e)?;
            ctrl.do_step(t, h).map_err(e)?;
            plant.get_real(&y_vr, &mut y).map_err(e)?;
            ctrl.get_real(&tau_c, &mut tau).map_err(e)?;
            ctrl.get_real(&d_vr, &mut d).map_err(e)?;
            for i in 0..3 {
                if let Some(r) = ratio_of(d[i].abs(), d[3 + i]) {
                    ratio[i] = ratio[i].max(r);
                }
            }
            t = next;
        }
        let _ = plant.terminate();
        let _ = ctrl.terminate();
        return Ok(ratio);
    }
    for k in 0..n {
        let (h, next) = s.step_from(k, n, t);
        plant.get_real(&y_vr, &mut y).map_err(e)?;
        ctrl.set_real(&u_vr, &y).map_err(e)?;
        ctrl.get_real(&tau_c, &mut tau).map_err(e)?;
        ctrl.get_real(&d_vr, &mut d).map_err(e)?;
        plant.set_real(&tau_p, &tau).map_err(e)?;
        for i in 0..3 {
            if let Some(r) = ratio_of(d[i].abs(), d[3 + i]) {
                ratio[i] = ratio[i].max(r);
            }
        }
        plant.do_step(t, h).map_err(e)?;
        ctrl.do_step(t, h).map_err(e)?;
        t = next;
    }
    let _ = plant.terminate();
    let _ = ctrl.terminate();
    Ok(ratio)
}
