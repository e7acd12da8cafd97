//! The controller's internal state in an FMU state: the committed and pending
//! samples (measurement, controller state, outputs), checked when read back.

use super::Sample;
use fmi_model::state::{Reader, Writer};
use ftc::{
    BackwardDifferenceState, ControlOutput, ControllerState, EstimatorState, Measurement,
    QuantizedTdeState, SoedState, Stages, TdeMemory, Vec3,
};

/// The layout of the controller's part of an FMU state, written first: 2 added the
/// quantized-angle TDE's filters, 3 the motion residual's samples and commands, 4 the
/// differentiator's step length and the TDE's last acceleration with its filter interval
/// (states of layout 1 had no marker and are refused).
pub(super) const LAYOUT: u8 = 4;

pub(super) fn write_sample(w: &mut Writer<'_>, s: &Sample) {
    w.f64(s.time);
    write_vec(w, &s.measurement.q);
    write_vec(w, &s.measurement.qd);
    write_state(w, &s.state);
    write_output(w, &s.output);
}

pub(super) fn read_sample(r: &mut Reader<'_>) -> Result<Sample, String> {
    Ok(Sample {
        time: finite_time(r.f64()?)?,
        measurement: Measurement {
            q: read_vec(r)?,
            qd: read_vec(r)?,
        },
        state: read_state(r)?,
        output: read_output(r)?,
    })
}

fn finite_time(t: f64) -> Result<f64, String> {
    if t.is_finite() {
        Ok(t)
    } else {
        Err(format!(
            "the controller state holds a non-finite sample time {t}"
        ))
    }
}

fn write_output(w: &mut Writer<'_>, o: &ControlOutput) {
    for v in [
        &o.tau,
        &o.residual,
        &o.fault_estimate,
        &o.error,
        &o.sliding,
        &o.velocity,
        &o.acceleration,
        &o.threshold,
    ] {
        write_vec(w, v);
    }
    for d in o.fault_detected {
        w.bool(d);
    }
}

fn read_output(r: &mut Reader<'_>) -> Result<ControlOutput, String> {
    let mut o = ControlOutput {
        tau: read_vec(r)?,
        residual: read_vec(r)?,
        fault_estimate: read_vec(r)?,
        error: read_vec(r)?,
        sliding: read_vec(r)?,
        velocity: read_vec(r)?,
        acceleration: read_vec(r)?,
        threshold: read_vec(r)?,
        ..ControlOutput::default()
    };
    for d in o.fault_detected.iter_mut() {
        *d = r.bool()?;
    }
    Ok(o)
}

fn write_vec(w: &mut Writer<'_>, v: &Vec3) {
    w.f64s(v.as_slice());
}

fn read_vec(r: &mut Reader<'_>) -> Result<Vec3, String> {
    let mut x = [0.0; 3];
    r.f64_into(&mut x)?;
    if x.iter().any(|v| !v.is_finite()) {
        return Err("the controller state holds a non-finite value".into());
    }
    Ok(Vec3::from(x))
}

fn write_state(w: &mut Writer<'_>, s: &ControllerState) {
    match &s.estimator {
        None => w.u8(0),
        Some(EstimatorState::Measured { qd_prev }) => {
            w.u8(1);
            write_vec(w, qd_prev);
        }
        Some(EstimatorState::BackwardDifference { history, dt_prev }) => {
            w.u8(2);
            write_vec(w, &history.q1);
            write_vec(w, &history.q2);
            w.f64(*dt_prev);
        }
        Some(EstimatorState::SoedStart(z)) => {
            w.u8(4);
            write_vec(w, &z.z0);
            write_vec(w, &z.z1);
            write_vec(w, &z.z2);
        }
        Some(EstimatorState::Soed(z)) => {
            w.u8(3);
            write_vec(w, &z.z0);
            write_vec(w, &z.z1);
            write_vec(w, &z.z2);
        }
    }
    write_vec(w, &s.z);
    write_vec(w, &s.s_prev);
    w.bool(s.tde.is_some());
    let tde = s.tde.unwrap_or(TdeMemory {
        f: Vec3::zeros(),
        minv_u: Vec3::zeros(),
        qdd: Vec3::zeros(),
        qdd_step: 0.0,
    });
    write_vec(w, &tde.f);
    write_vec(w, &tde.minv_u);
    write_vec(w, &tde.qdd);
    w.f64(tde.qdd_step);
    write_vec(w, &s.hbar);
    for d in s.fault_detected {
        w.bool(d);
    }
    w.f64(s.dt_prev);
    write_vec(w, &s.soed_rates.v0);
    write_vec(w, &s.soed_rates.v1);
    write_vec(w, &s.soed_rates.w);
    w.bool(s.soed_rates.taylor);
    w.f64(s.soed_rates.step);
    write_vec(w, &s.widening);
    write_vec(w, &s.q_prev);
    write_vec(w, &s.detection_residual);
    write_vec(w, &s.prior_bound);
    write_vec(w, &s.q_prev2);
    write_vec(w, &s.tau_prev);
    write_vec(w, &s.tau_prev2);
    write_vec(w, &s.motion_residual);
    write_quantized(w, &s.quantized);
}

/// The quantized-angle TDE's filters (from layout 2 of the controller state).
fn write_quantized(w: &mut Writer<'_>, q: &QuantizedTdeState) {
    w.bool(q.started);
    for v in q.angle.0.iter().chain(&q.command.0) {
        write_vec(w, v);
    }
    write_vec(w, &q.prior.0);
    write_vec(w, &q.prior.1);
    w.f64(q.age);
}

fn read_quantized(r: &mut Reader<'_>) -> Result<QuantizedTdeState, String> {
    let started = r.bool()?;
    let mut stages = [Vec3::zeros(); 6];
    for v in stages.iter_mut() {
        *v = read_vec(r)?;
    }
    let prior = (read_vec(r)?, read_vec(r)?);
    let age = r.f64()?;
    if !(age.is_finite() && age >= 0.0) {
        return Err(format!(
            "the controller state holds an invalid filter age {age}"
        ));
    }
    Ok(QuantizedTdeState {
        started,
        angle: Stages([stages[0], stages[1], stages[2]]),
        command: Stages([stages[3], stages[4], stages[5]]),
        prior,
        age,
    })
}

/// A stored interval: finite and not negative (0 = none yet).
fn interval(dt: f64) -> Result<f64, String> {
    if dt.is_finite() && dt >= 0.0 {
        Ok(dt)
    } else {
        Err(format!(
            "the controller state holds an invalid sampling interval {dt}"
        ))
    }
}

fn read_soed(r: &mut Reader<'_>) -> Result<SoedState, String> {
    Ok(SoedState {
        z0: read_vec(r)?,
        z1: read_vec(r)?,
        z2: read_vec(r)?,
    })
}

fn read_state(r: &mut Reader<'_>) -> Result<ControllerState, String> {
    let estimator = match r.u8()? {
        0 => None,
        1 => Some(EstimatorState::Measured {
            qd_prev: read_vec(r)?,
        }),
        2 => Some(EstimatorState::BackwardDifference {
            history: BackwardDifferenceState {
                q1: read_vec(r)?,
                q2: read_vec(r)?,
            },
            dt_prev: r.f64()?,
        }),
        3 => Some(EstimatorState::Soed(read_soed(r)?)),
        4 => Some(EstimatorState::SoedStart(read_soed(r)?)),
        x => return Err(format!("unknown estimator tag {x}")),
    };
    let z = read_vec(r)?;
    let s_prev = read_vec(r)?;
    let has_tde = r.bool()?;
    let f = read_vec(r)?;
    let minv_u = read_vec(r)?;
    let qdd = read_vec(r)?;
    let qdd_step = interval(r.f64()?)?;
    let hbar = read_vec(r)?;
    let mut fault_detected = [false; 3];
    for d in fault_detected.iter_mut() {
        *d = r.bool()?;
    }
    let dt_prev = interval(r.f64()?)?;
    let soed_rates = ftc::SoedRates {
        v0: read_vec(r)?,
        v1: read_vec(r)?,
        w: read_vec(r)?,
        taylor: r.bool()?,
        step: interval(r.f64()?)?,
    };
    let widening = read_vec(r)?;
    let q_prev = read_vec(r)?;
    let detection_residual = read_vec(r)?;
    let prior_bound = read_vec(r)?;
    let q_prev2 = read_vec(r)?;
    let tau_prev = read_vec(r)?;
    let tau_prev2 = read_vec(r)?;
    let motion_residual = read_vec(r)?;
    let quantized = read_quantized(r)?;
    Ok(ControllerState {
        estimator,
        z,
        s_prev,
        tde: has_tde.then_some(TdeMemory {
            f,
            minv_u,
            qdd,
            qdd_step,
        }),
        hbar,
        fault_detected,
        dt_prev,
        soed_rates,
        widening,
        q_prev,
        detection_residual,
        prior_bound,
        q_prev2,
        tau_prev,
        tau_prev2,
        motion_residual,
        quantized,
    })
}
