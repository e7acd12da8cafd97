//! The closed loop of the interface page (plant and controller, one control update
//! per communication step), run two ways on the same parameters:
//! [`run_direct`] calls the models' Rust code with no FMI in between (the reference
//! and the benchmarks' floor), [`run_fmus`] drives the packaged FMUs through the C
//! ABI in the master order of the interface page.

use crate::master::{Fmu, Kind};
use fmi2_export::{Description, Logger, Model, Values, VarType};
use fmu_models::{AftcFmu, Puma560Fmu};

/// Parameters by name and value text (numbers, enumeration items, true/false).
pub type Parameters = Vec<(String, String)>;

/// One closed-loop run.
#[derive(Clone, Debug)]
pub struct Scenario {
    pub plant: Parameters,
    pub controller: Parameters,
    pub stop_time: f64,
    pub step: f64,
}

impl Scenario {
    /// The paper's set-up: 30 s at 1 ms, the controller's defaults, the plant's
    /// defaults (uncertainty on, no fault), the arm at rest at q = 0.
    pub fn paper() -> Self {
        Scenario {
            plant: Vec::new(),
            controller: Vec::new(),
            stop_time: 30.0,
            step: 1e-3,
        }
    }
    pub fn plant(mut self, name: &str, value: impl ToString) -> Self {
        self.plant.push((name.to_string(), value.to_string()));
        self
    }
    pub fn controller(mut self, name: &str, value: impl ToString) -> Self {
        self.controller.push((name.to_string(), value.to_string()));
        self
    }
    /// Starts the arm on the paper reference: q0 = q_ref(0) = 0, qd0 = qd_ref(0) = (0, -omega, 0).
    pub fn on_reference(self) -> Self {
        let omega = self
            .controller
            .iter()
            .rev()
            .find(|(n, _)| n == "omega")
            .and_then(|(_, v)| v.parse::<f64>().ok())
            .unwrap_or(std::f64::consts::PI / 5.0);
        self.plant("qd0[2]", -omega)
    }
    /// Number of communication steps (the last one shortened as fmpy does).
    pub fn steps(&self) -> usize {
        (self.stop_time / self.step - 1e-9).ceil() as usize
    }
}

/// What a run records at every communication point t_k (before the step from t_k).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    pub time: Vec<f64>,
    pub q: Vec<[f64; 3]>,
    pub qd: Vec<[f64; 3]>,
    pub tau: Vec<[f64; 3]>,
    pub error: Vec<[f64; 3]>,
    pub residual: Vec<[f64; 3]>,
    pub fault_estimate: Vec<[f64; 3]>,
    pub sliding: Vec<[f64; 3]>,
    pub detected: Vec<[bool; 3]>,
    /// Set when the run stopped early (a discard), with the message.
    pub stopped: Option<String>,
}

impl Trace {
    /// RMSE of the tracking error per link over the samples with time >= `from`.
    pub fn rmse(&self, from: f64) -> [f64; 3] {
        let mut sum = [0.0; 3];
        let mut n = 0usize;
        for (t, e) in self.time.iter().zip(&self.error) {
            if *t >= from - 1e-12 {
                for i in 0..3 {
                    sum[i] += e[i] * e[i];
                }
                n += 1;
            }
        }
        sum.map(|s| (s / n.max(1) as f64).sqrt())
    }
    /// Largest |error| per link over the samples with time >= `from`.
    pub fn max_error(&self, from: f64) -> [f64; 3] {
        let mut m = [0.0f64; 3];
        for (t, e) in self.time.iter().zip(&self.error) {
            if *t >= from - 1e-12 {
                for i in 0..3 {
                    m[i] = m[i].max(e[i].abs());
                }
            }
        }
        m
    }
    /// The first time each joint's detection flag is up at or after `from`.
    pub fn first_detection(&self, from: f64) -> [Option<f64>; 3] {
        let mut first = [None; 3];
        for (t, d) in self.time.iter().zip(&self.detected) {
            if *t >= from - 1e-12 {
                for i in 0..3 {
                    if d[i] && first[i].is_none() {
                        first[i] = Some(*t);
                    }
                }
            }
        }
        first
    }
    /// Largest |fault_estimate| and |residual| per joint over [from, to).
    pub fn max_residuals(&self, from: f64, to: f64) -> ([f64; 3], [f64; 3]) {
        let mut torque = [0.0f64; 3];
        let mut accel = [0.0f64; 3];
        for ((t, f), r) in self.time.iter().zip(&self.fault_estimate).zip(&self.residual) {
            if *t >= from && *t < to {
                for i in 0..3 {
                    torque[i] = torque[i].max(f[i].abs());
                    accel[i] = accel[i].max(r[i].abs());
                }
            }
        }
        (torque, accel)
    }
}

/// Start values of a model with `parameters` applied, through the same description
/// (and so the same names, enumeration items and checks) the FMU uses.
pub fn values_for<M: Model>(parameters: &Parameters) -> Result<(Description, Values), String> {
    let d = Description::new(M::definition())?;
    let mut values = d.start_values.clone();
    for (name, text) in parameters {
        let v = d
            .by_name(name)
            .ok_or_else(|| format!("no parameter named {name}"))?;
        let bad = |e: &dyn std::fmt::Display| format!("{name} = {text}: {e}");
        let vr = v.value_reference as usize;
        match &v.ty {
            VarType::Real { .. } => values.reals[vr] = text.parse().map_err(|e| bad(&e))?,
            VarType::Integer => values.integers[vr] = text.parse().map_err(|e| bad(&e))?,
            VarType::Boolean => values.booleans[vr] = text.parse().map_err(|e| bad(&e))?,
            VarType::Enumeration(t) => {
                values.integers[vr] = d
                    .enumeration(t)
                    .and_then(|e| e.value_of(text))
                    .ok_or_else(|| format!("{text} is not an item of {t}"))?
            }
        }
    }
    Ok((d, values))
}

fn get3(values: &Values, d: &Description, name: &str) -> [f64; 3] {
    let vr = |i: usize| {
        d.by_name(&format!("{name}[{i}]"))
            .expect("the interface names exist")
            .value_reference
    };
    [values.real(vr(1)), values.real(vr(2)), values.real(vr(3))]
}

/// The closed loop on the models' Rust code, with no FMI in between.
pub fn run_direct(s: &Scenario) -> Result<Trace, String> {
    let (pd, mut pv) = values_for::<Puma560Fmu>(&s.plant)?;
    let (cd, mut cv) = values_for::<AftcFmu>(&s.controller)?;
    let log = Logger::silent();
    let mut plant = Puma560Fmu::new();
    let mut ctrl = AftcFmu::new();
    plant.initialize(0.0, &pv, &log).map_err(|e| e.message)?;
    ctrl.initialize(0.0, &cv, &log).map_err(|e| e.message)?;
    let vr = |d: &Description, n: &str| d.by_name(n).expect("interface name").value_reference;
    let plant_q = [1, 2, 3].map(|i| vr(&pd, &format!("q[{i}]")));
    let plant_qd = [1, 2, 3].map(|i| vr(&pd, &format!("qd[{i}]")));
    let plant_tau = [1, 2, 3].map(|i| vr(&pd, &format!("tau[{i}]")));
    let ctrl_q = [1, 2, 3].map(|i| vr(&cd, &format!("q[{i}]")));
    let ctrl_qd = [1, 2, 3].map(|i| vr(&cd, &format!("qd[{i}]")));
    let ctrl_tau = [1, 2, 3].map(|i| vr(&cd, &format!("tau[{i}]")));
    let detected = [1, 2, 3].map(|i| vr(&cd, &format!("fault_detected[{i}]")));
    let mut trace = Trace::default();
    let n = s.steps();
    // As in an FMU: the master passes communication points k h, the models compute
    // their outputs at their own time, the previous point plus the step.
    let mut t = 0.0;
    let mut model_time = 0.0;
    for k in 0..n {
        let h = if k + 1 == n { s.stop_time - t } else { s.step };
        if let Err(e) = plant.calculate_outputs(model_time, &mut pv, &log) {
            trace.stopped = Some(e.message);
            break;
        }
        cv.set_real3(ctrl_q, pv.real3(plant_q));
        cv.set_real3(ctrl_qd, pv.real3(plant_qd));
        if let Err(e) = ctrl.calculate_outputs(model_time, &mut cv, &log) {
            trace.stopped = Some(e.message);
            break;
        }
        pv.set_real3(plant_tau, cv.real3(ctrl_tau));
        record(&mut trace, t, &pv, &pd, &cv, &cd, detected.map(|r| cv.boolean(r)));
        if let Err(e) = plant.do_step(t, h, &pv, &log) {
            trace.stopped = Some(e.message);
            break;
        }
        ctrl.do_step(t, h, &cv, &log).map_err(|e| e.message)?;
        model_time = t + h;
        t = (k + 1) as f64 * s.step;
    }
    Ok(trace)
}

fn record(
    trace: &mut Trace,
    t: f64,
    pv: &Values,
    pd: &Description,
    cv: &Values,
    cd: &Description,
    detected: [bool; 3],
) {
    trace.time.push(t);
    trace.q.push(get3(pv, pd, "q"));
    trace.qd.push(get3(pv, pd, "qd"));
    trace.tau.push(get3(cv, cd, "tau"));
    trace.error.push(get3(cv, cd, "error"));
    trace.residual.push(get3(cv, cd, "residual"));
    trace.fault_estimate.push(get3(cv, cd, "fault_estimate"));
    trace.sliding.push(get3(cv, cd, "sliding"));
    trace.detected.push(detected);
}

fn set_parameters(inst: &mut crate::master::Instance<'_>, parameters: &Parameters) -> Result<(), String> {
    for (name, value) in parameters {
        inst.set_by_name(name, value)?;
    }
    Ok(())
}

/// The closed loop through the packaged FMUs' C ABI, in the master order of the
/// interface page: read q, qd from the plant; set them on the controller; read tau;
/// set it on the plant; step both.
pub fn run_fmus(plant_fmu: &Fmu, ctrl_fmu: &Fmu, s: &Scenario) -> Result<Trace, String> {
    let e = |x: crate::master::CallError| x.to_string();
    let mut plant = plant_fmu.instantiate("plant", false)?;
    let mut ctrl = ctrl_fmu.instantiate("controller", false)?;
    set_parameters(&mut plant, &s.plant)?;
    set_parameters(&mut ctrl, &s.controller)?;
    for inst in [&mut plant, &mut ctrl] {
        inst.setup_experiment(0.0, Some(s.stop_time)).map_err(e)?;
        inst.enter_initialization_mode().map_err(e)?;
        inst.exit_initialization_mode().map_err(e)?;
    }
    let pi = &plant_fmu.info;
    let ci = &ctrl_fmu.info;
    let mut plant_out = [0u32; 6];
    plant_out[..3].copy_from_slice(&pi.vr3("q")?);
    plant_out[3..].copy_from_slice(&pi.vr3("qd")?);
    let plant_tau = pi.vr3("tau")?;
    let mut ctrl_in = [0u32; 6];
    ctrl_in[..3].copy_from_slice(&ci.vr3("q")?);
    ctrl_in[3..].copy_from_slice(&ci.vr3("qd")?);
    let mut ctrl_out = Vec::new();
    for name in ["tau", "error", "residual", "fault_estimate", "sliding"] {
        ctrl_out.extend_from_slice(&ci.vr3(name)?);
    }
    let detected_vr = ci.vr3("fault_detected")?;
    debug_assert!(ci.variables.values().any(|v| v.kind == Kind::Boolean));
    let mut trace = Trace::default();
    let mut y = [0.0; 6];
    let mut u = [0.0; 15];
    let mut d = [false; 3];
    let n = s.steps();
    let mut t = 0.0;
    for k in 0..n {
        let h = if k + 1 == n { s.stop_time - t } else { s.step };
        if let Err(err) = plant.get_real(&plant_out, &mut y) {
            trace.stopped = Some(err.to_string());
            break;
        }
        ctrl.set_real(&ctrl_in, &y).map_err(e)?;
        if let Err(err) = ctrl.get_real(&ctrl_out, &mut u) {
            trace.stopped = Some(err.to_string());
            break;
        }
        ctrl.get_boolean(&detected_vr, &mut d).map_err(e)?;
        plant.set_real(&plant_tau, &u[..3]).map_err(e)?;
        trace.time.push(t);
        trace.q.push([y[0], y[1], y[2]]);
        trace.qd.push([y[3], y[4], y[5]]);
        let at = |i: usize| [u[3 * i], u[3 * i + 1], u[3 * i + 2]];
        trace.tau.push(at(0));
        trace.error.push(at(1));
        trace.residual.push(at(2));
        trace.fault_estimate.push(at(3));
        trace.sliding.push(at(4));
        trace.detected.push(d);
        if let Err(err) = plant.do_step(t, h) {
            trace.stopped = Some(err.to_string());
            break;
        }
        ctrl.do_step(t, h).map_err(e)?;
        t = (k + 1) as f64 * s.step;
    }
    let _ = plant.terminate();
    let _ = ctrl.terminate();
    Ok(trace)
}
