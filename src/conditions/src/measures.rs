//! What a run of a case measures: the samples flagged, the isolation of a fault, and
//! how close the healthy residual comes to the thresholds.

use crate::{Condition, Error};
use cosim::closed_loop::{initialized_pair, joint_vectors, Scenario, Trace};
use fmi2_host::Fmu;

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
) -> Result<[f64; 3], Error> {
    largest_over_run(c, plant_fmu, ctrl_fmu, s, |residual, threshold| {
        Some(residual / threshold)
    })
    .map_err(Error::Loop)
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
) -> Result<[f64; 3], Error> {
    let mut i = 0;
    largest_over_run(c, plant_fmu, ctrl_fmu, s, move |residual, threshold| {
        let f = fixed[i % 3];
        i += 1;
        (threshold - f > 1e-9).then(|| (residual - f) / (threshold - f))
    })
    .map_err(Error::Loop)
}

/// The largest of `ratio(|fault_estimate[i]|, detection_threshold[i])` (joints in turn;
/// `None` skips a sample) per joint over a run of `s` under `c` in the interface
/// page's order (the plain Jacobi master's for a Jacobi condition). What the host
/// refuses is a [`cosim::Error`], as in the closed loops.
fn largest_over_run(
    c: &Condition,
    plant_fmu: &Fmu,
    ctrl_fmu: &Fmu,
    s: &Scenario,
    mut ratio_of: impl FnMut(f64, f64) -> Option<f64>,
) -> Result<[f64; 3], cosim::Error> {
    let s = c.apply(s.clone());
    let (mut plant, mut ctrl) =
        initialized_pair(plant_fmu, ctrl_fmu, &s.plant, &s.controller, s.stop_time)?;
    let (pi, ci) = (&plant_fmu.info, &ctrl_fmu.info);
    let y_vr: [u32; 6] = joint_vectors(pi, &["q", "qd"])?;
    let u_vr: [u32; 6] = joint_vectors(ci, &["q", "qd"])?;
    let d_vr: [u32; 6] = joint_vectors(ci, &["fault_estimate", "detection_threshold"])?;
    let (tau_c, tau_p) = (ci.vr3("tau")?, pi.vr3("tau")?);
    let (mut y, mut tau, mut d) = ([0.0; 6], [0.0; 3], [0.0; 6]);
    let mut ratio = [f64::NEG_INFINITY; 3];
    let n = s.steps();
    let mut t = 0.0;
    if c.jacobi {
        // Both stepped on the previous outputs (`run_fmus_jacobi`'s plain master): the
        // torque read after the controller's step drives the plant over the next step,
        // and the diagnosis read with it is the last measured sample's.
        plant.get_real(&y_vr, &mut y)?;
        ctrl.set_real(&u_vr, &y)?;
        ctrl.get_real(&tau_c, &mut tau)?;
        for k in 0..n {
            let (h, next) = s.step_from(k, n, t);
            plant.set_real(&tau_p, &tau)?;
            ctrl.set_real(&u_vr, &y)?;
            plant.do_step(t, h)?;
            ctrl.do_step(t, h)?;
            plant.get_real(&y_vr, &mut y)?;
            ctrl.get_real(&tau_c, &mut tau)?;
            ctrl.get_real(&d_vr, &mut d)?;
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
        plant.get_real(&y_vr, &mut y)?;
        ctrl.set_real(&u_vr, &y)?;
        ctrl.get_real(&tau_c, &mut tau)?;
        ctrl.get_real(&d_vr, &mut d)?;
        plant.set_real(&tau_p, &tau)?;
        for i in 0..3 {
            if let Some(r) = ratio_of(d[i].abs(), d[3 + i]) {
                ratio[i] = ratio[i].max(r);
            }
        }
        plant.do_step(t, h)?;
        ctrl.do_step(t, h)?;
        t = next;
    }
    let _ = plant.terminate();
    let _ = ctrl.terminate();
    Ok(ratio)
}
