//! The closed loop of the interface page (plant and controller, one control update
//! per communication step), run two ways on the same parameters:
//! [`run_direct`] calls the models' Rust code with no FMI in between (the reference
//! and the benchmarks' floor), [`run_fmus`] drives the packaged FMUs through the C
//! ABI in the master order of the interface page.

use fmi2_export::{Description, Logger, Model, Values, VarType};
use fmi2_host::Fmu;
use fmu_models::{AftcFmu, Puma560Fmu};

use crate::exchange::{Exchanged, LoopInstance, CONTROLLER_OUTPUTS};
use crate::Error;

/// Parameters by name and value text (numbers, enumeration items, true/false).
pub type Parameters = Vec<(String, String)>;

/// One closed-loop run.
#[derive(Clone, Debug)]
pub struct Scenario {
    pub plant: Parameters,
    pub controller: Parameters,
    pub stop_time: f64,
    pub step: f64,
    /// Variable communication steps: when not empty, the master steps these sizes in
    /// turn (t_{k+1} = t_k + pattern[k mod n], the last step shortened to end on the
    /// stop time) and `step` is unused; empty: fixed steps of `step`.
    pub step_pattern: Vec<f64>,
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
            step_pattern: Vec::new(),
        }
    }
    /// Steps of these sizes in turn (see [`Scenario::step_pattern`]).
    pub fn steps_of(mut self, pattern: &[f64]) -> Self {
        self.step_pattern = pattern.to_vec();
        self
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
        if self.step_pattern.is_empty() {
            return (self.stop_time / self.step - 1e-9).ceil() as usize;
        }
        let (mut t, mut k) = (0.0, 0);
        while t < self.stop_time - 1e-9 * self.step_pattern[0] {
            t += self.step_pattern[k % self.step_pattern.len()];
            k += 1;
        }
        k
    }
    /// The step from communication point `t` (the `k`-th of `n` = [`Scenario::steps`]) and
    /// the next communication point.
    pub fn step_from(&self, k: usize, n: usize, t: f64) -> (f64, f64) {
        if self.step_pattern.is_empty() {
            let h = if k + 1 == n {
                self.stop_time - t
            } else {
                self.step
            };
            return (h, (k + 1) as f64 * self.step);
        }
        let h = self.step_pattern[k % self.step_pattern.len()];
        if k + 1 == n {
            (self.stop_time - t, self.stop_time)
        } else {
            (h, t + h)
        }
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
        self.max_error_in(from, f64::INFINITY)
    }
    /// Largest |error| per link over the samples with `from` <= time < `to`.
    pub fn max_error_in(&self, from: f64, to: f64) -> [f64; 3] {
        let mut m = [0.0f64; 3];
        for (t, e) in self.time.iter().zip(&self.error) {
            if *t >= from - 1e-12 && *t < to {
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
        for ((t, f), r) in self
            .time
            .iter()
            .zip(&self.fault_estimate)
            .zip(&self.residual)
        {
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
pub fn values_for<M: Model>(parameters: &Parameters) -> Result<(Description, Values), Error> {
    let d = Description::new(M::definition()).map_err(Error::Parameter)?;
    let mut values = d.start_values.clone();
    for (name, text) in parameters {
        let v = d
            .by_name(name)
            .ok_or_else(|| Error::Parameter(format!("no parameter named {name}")))?;
        let bad = |e: &dyn std::fmt::Display| Error::Parameter(format!("{name} = {text}: {e}"));
        let vr = v.value_reference as usize;
        match &v.ty {
            VarType::Real { .. } => values.reals[vr] = text.parse().map_err(|e| bad(&e))?,
            VarType::Integer => values.integers[vr] = text.parse().map_err(|e| bad(&e))?,
            VarType::Boolean => values.booleans[vr] = text.parse().map_err(|e| bad(&e))?,
            VarType::Enumeration(t) => {
                values.integers[vr] = d
                    .enumeration(t)
                    .and_then(|e| e.value_of(text))
                    .ok_or_else(|| Error::Parameter(format!("{text} is not an item of {t}")))?
            }
        }
    }
    Ok((d, values))
}

/// What a closed loop keeps of each communication point t_k (before the step from
/// t_k): the plant's outputs `y` = (q, qd), the controller's outputs `u` = (tau,
/// error, residual, fault_estimate, sliding) and its detection flags. [`Trace`]
/// keeps everything, [`Summary`] what the benchmarks compare; the loops are generic
/// over it, so that a lean run makes exactly the calls of a recorded one.
pub trait Recorder {
    fn record(&mut self, t: f64, y: &[f64; 6], u: &[f64; 15], detected: [bool; 3]);
    /// The run stopped early (a discard), with the message.
    fn stop(&mut self, message: String);
}

impl Recorder for Trace {
    fn record(&mut self, t: f64, y: &[f64; 6], u: &[f64; 15], detected: [bool; 3]) {
        self.time.push(t);
        self.q.push([y[0], y[1], y[2]]);
        self.qd.push([y[3], y[4], y[5]]);
        let at = |i: usize| [u[3 * i], u[3 * i + 1], u[3 * i + 2]];
        self.tau.push(at(0));
        self.error.push(at(1));
        self.residual.push(at(2));
        self.fault_estimate.push(at(3));
        self.sliding.push(at(4));
        self.detected.push(detected);
    }
    fn stop(&mut self, message: String) {
        self.stopped = Some(message);
    }
}

/// A run reduced to what the benchmarks compare, with no per-step storage: the
/// number of samples, the last sample and the sums behind the RMSE.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    /// Communication points recorded (`Trace::time.len()`).
    pub samples: usize,
    /// The last communication point recorded, with the plant's q, qd and the torque there.
    pub last_time: f64,
    pub last_q: [f64; 3],
    pub last_qd: [f64; 3],
    pub last_tau: [f64; 3],
    /// Sum over all samples of the squared tracking error, per link.
    pub error_squares: [f64; 3],
    /// Communication points at which a detection flag was up, per joint.
    pub detections: [usize; 3],
    pub stopped: Option<String>,
}

impl Summary {
    /// RMSE of the tracking error per link over all samples: [`Trace::rmse`]`(0.0)`, to the bit.
    pub fn rmse(&self) -> [f64; 3] {
        self.error_squares
            .map(|s| (s / self.samples.max(1) as f64).sqrt())
    }

    /// The summary of a recorded run (to check a lean run against a recorded one).
    pub fn of(trace: &Trace) -> Summary {
        let mut s = Summary::default();
        for k in 0..trace.time.len() {
            let mut y = [0.0; 6];
            y[..3].copy_from_slice(&trace.q[k]);
            y[3..].copy_from_slice(&trace.qd[k]);
            let mut u = [0.0; 15];
            for (j, x) in [
                &trace.tau,
                &trace.error,
                &trace.residual,
                &trace.fault_estimate,
                &trace.sliding,
            ]
            .into_iter()
            .enumerate()
            {
                u[3 * j..3 * j + 3].copy_from_slice(&x[k]);
            }
            s.record(trace.time[k], &y, &u, trace.detected[k]);
        }
        s.stopped = trace.stopped.clone();
        s
    }
}

impl Recorder for Summary {
    #[inline]
    fn record(&mut self, t: f64, y: &[f64; 6], u: &[f64; 15], detected: [bool; 3]) {
        self.samples += 1;
        self.last_time = t;
        self.last_q = [y[0], y[1], y[2]];
        self.last_qd = [y[3], y[4], y[5]];
        self.last_tau = [u[0], u[1], u[2]];
        for i in 0..3 {
            self.error_squares[i] += u[3 + i] * u[3 + i];
            self.detections[i] += detected[i] as usize;
        }
    }
    fn stop(&mut self, message: String) {
        self.stopped = Some(message);
    }
}

/// The closed loop on the models' Rust code, with no FMI in between.
pub fn run_direct(s: &Scenario) -> Result<Trace, Error> {
    let mut trace = Trace::default();
    direct_loop(s, &mut trace)?;
    Ok(trace)
}

/// [`run_direct`] recording only a [`Summary`] (the benchmarks' floor).
pub fn run_direct_summary(s: &Scenario) -> Result<Summary, Error> {
    let mut summary = Summary::default();
    direct_loop(s, &mut summary)?;
    Ok(summary)
}

/// Value references of `name[1..3]`.
fn vr3_of(d: &Description, name: &str) -> [u32; 3] {
    [1, 2, 3].map(|i| {
        d.by_name(&format!("{name}[{i}]"))
            .expect("the interface names exist")
            .value_reference
    })
}

fn direct_loop<R: Recorder>(s: &Scenario, rec: &mut R) -> Result<(), Error> {
    let (pd, mut pv) = values_for::<Puma560Fmu>(&s.plant)?;
    let (cd, mut cv) = values_for::<AftcFmu>(&s.controller)?;
    let log = Logger::silent();
    let mut plant = Puma560Fmu::new();
    let mut ctrl = AftcFmu::new();
    plant
        .initialize(0.0, &pv, &log)
        .map_err(|e| Error::Model(e.message))?;
    ctrl.initialize(0.0, &cv, &log)
        .map_err(|e| Error::Model(e.message))?;
    let plant_q = vr3_of(&pd, "q");
    let plant_qd = vr3_of(&pd, "qd");
    let plant_tau = vr3_of(&pd, "tau");
    let ctrl_q = vr3_of(&cd, "q");
    let ctrl_qd = vr3_of(&cd, "qd");
    let ctrl_out = CONTROLLER_OUTPUTS.map(|name| vr3_of(&cd, name));
    let ctrl_tau = ctrl_out[0];
    let detected = vr3_of(&cd, "fault_detected");
    let mut y = [0.0; 6];
    let mut u = [0.0; 15];
    let n = s.steps();
    // As in an FMU: the master passes communication points k h, the models compute
    // their outputs at their own time, the previous point plus the step.
    let mut t = 0.0;
    let mut model_time = 0.0;
    for k in 0..n {
        let (h, next) = s.step_from(k, n, t);
        // The loop reads only the plant's state (q, qd), as the FMU loop does: the
        // plant's dynamics group (qdd, tau_actual) is not computed.
        let state = fmu_models::puma::group::STATE as usize;
        if let Err(e) = plant.calculate_outputs(state, model_time, &mut pv, &log) {
            rec.stop(e.message);
            break;
        }
        cv.set_real3(ctrl_q, pv.real3(plant_q));
        cv.set_real3(ctrl_qd, pv.real3(plant_qd));
        if let Err(e) = ctrl.calculate_outputs(0, model_time, &mut cv, &log) {
            rec.stop(e.message);
            break;
        }
        pv.set_real3(plant_tau, cv.real3(ctrl_tau));
        y[..3].copy_from_slice(&pv.real3(plant_q));
        y[3..].copy_from_slice(&pv.real3(plant_qd));
        for (j, vr) in ctrl_out.iter().enumerate() {
            u[3 * j..3 * j + 3].copy_from_slice(&cv.real3(*vr));
        }
        rec.record(t, &y, &u, detected.map(|r| cv.boolean(r)));
        if let Err(e) = plant.do_step(t, h, &pv, &log) {
            rec.stop(e.message);
            break;
        }
        ctrl.do_step(t, h, &cv, &log)
            .map_err(|e| Error::Model(e.message))?;
        model_time = t + h;
        t = next;
    }
    Ok(())
}

/// Both FMUs of a run instantiated ("plant", "controller"), `plant` and `controller`
/// parameters set, and initialized for a run from 0 to `stop_time`: the start of
/// every closed loop through the C ABI.
pub fn initialized_pair<'a>(
    plant_fmu: &'a Fmu,
    ctrl_fmu: &'a Fmu,
    plant_parameters: &[(String, String)],
    controller_parameters: &[(String, String)],
    stop_time: f64,
) -> Result<(fmi2_host::Instance<'a>, fmi2_host::Instance<'a>), Error> {
    let mut plant = plant_fmu.instantiate("plant", false)?;
    let mut ctrl = ctrl_fmu.instantiate("controller", false)?;
    for (inst, parameters) in [
        (&mut plant, plant_parameters),
        (&mut ctrl, controller_parameters),
    ] {
        for (name, value) in parameters {
            inst.set_by_name(name, value)?;
        }
    }
    for inst in [&mut plant, &mut ctrl] {
        inst.setup_experiment(0.0, Some(stop_time))?;
        inst.enter_initialization_mode()?;
        inst.exit_initialization_mode()?;
    }
    Ok((plant, ctrl))
}

/// The value references of the joint vectors `names` (`name[1]`..`name[3]` each),
/// one vector after the other: `["q", "qd"]` gives those of q[1..3], qd[1..3].
pub fn joint_vectors<const N: usize>(
    info: &fmi2_host::ModelInfo,
    names: &[&str],
) -> Result<[u32; N], Error> {
    assert_eq!(N, 3 * names.len(), "three value references per name");
    let mut vrs = [0; N];
    for (chunk, name) in vrs.chunks_exact_mut(3).zip(names) {
        chunk.copy_from_slice(&info.vr3(name)?);
    }
    Ok(vrs)
}

/// The closed loop through the packaged FMUs' C ABI, in the master order of the
/// interface page: read q, qd from the plant; set them on the controller; read tau;
/// set it on the plant; step both.
pub fn run_fmus(plant_fmu: &Fmu, ctrl_fmu: &Fmu, s: &Scenario) -> Result<Trace, Error> {
    let mut trace = Trace::default();
    fmu_loop(plant_fmu, ctrl_fmu, s, &mut trace)?;
    Ok(trace)
}

/// [`run_fmus`] recording only a [`Summary`] (the benchmarks' FMI loop).
pub fn run_fmus_summary(plant_fmu: &Fmu, ctrl_fmu: &Fmu, s: &Scenario) -> Result<Summary, Error> {
    let mut summary = Summary::default();
    fmu_loop(plant_fmu, ctrl_fmu, s, &mut summary)?;
    Ok(summary)
}

/// Both FMUs of a scenario, instantiated, parameterized and initialized, with the
/// value references a closed loop exchanges (one per vector element).
struct FmuPair<'a> {
    plant: fmi2_host::Instance<'a>,
    ctrl: fmi2_host::Instance<'a>,
    vr: Exchanged<3>,
}

impl<'a> FmuPair<'a> {
    fn open(plant_fmu: &'a Fmu, ctrl_fmu: &'a Fmu, s: &Scenario) -> Result<Self, Error> {
        let (plant, ctrl) =
            initialized_pair(plant_fmu, ctrl_fmu, &s.plant, &s.controller, s.stop_time)?;
        let (pi, ci) = (&plant_fmu.info, &ctrl_fmu.info);
        let vr = Exchanged::of(|name| Ok(pi.vr3(name)?), |name| Ok(ci.vr3(name)?))?;
        Ok(FmuPair { plant, ctrl, vr })
    }
}

fn fmu_loop<R: Recorder>(
    plant_fmu: &Fmu,
    ctrl_fmu: &Fmu,
    s: &Scenario,
    rec: &mut R,
) -> Result<(), Error> {
    let FmuPair { plant, ctrl, vr } = FmuPair::open(plant_fmu, ctrl_fmu, s)?;
    gauss_seidel(plant, ctrl, &vr, s, rec)
}

/// The loop in the master order of the interface page, on two initialized instances:
/// read q, qd from the plant; set them on the controller; read its outputs; set tau
/// on the plant; step both. A refused read of the plant's or the controller's
/// outputs, or a refused plant step, ends the run there (recorded as a stop) and
/// both instances are terminated; any other refusal is the run's error.
pub(crate) fn gauss_seidel<I: LoopInstance, R: Recorder, const J: usize>(
    mut plant: I,
    mut ctrl: I,
    vr: &Exchanged<J>,
    s: &Scenario,
    rec: &mut R,
) -> Result<(), Error> {
    let mut y = [0.0; 6];
    let mut u = [0.0; 15];
    let mut d = [false; 3];
    let n = s.steps();
    let mut t = 0.0;
    for k in 0..n {
        let (h, next) = s.step_from(k, n, t);
        if let Err(err) = plant.get_reals(vr.plant_out(), &mut y) {
            rec.stop(err.to_string());
            break;
        }
        ctrl.set_reals(vr.ctrl_in(), &y).map_err(Into::into)?;
        if let Err(err) = ctrl.get_reals(vr.ctrl_out(), &mut u) {
            rec.stop(err.to_string());
            break;
        }
        ctrl.get_booleans(&vr.detected, &mut d)
            .map_err(Into::into)?;
        plant
            .set_reals(&vr.plant_tau, &u[..3])
            .map_err(Into::into)?;
        rec.record(t, &y, &u, d);
        if let Err(err) = plant.step(t, h) {
            rec.stop(err.to_string());
            break;
        }
        ctrl.step(t, h).map_err(Into::into)?;
        t = next;
    }
    plant.end();
    ctrl.end();
    Ok(())
}

/// What a Jacobi master exchanges before the first step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JacobiStart {
    /// The FMUs' outputs after initialization (Ecos, libcosim): the plant's first
    /// torque is the controller's command for q(0), as in [`run_fmus`].
    Outputs,
    /// Zeros (fmpy's `simulate_ssp` starts every connector at 0): the plant gets
    /// tau = 0 on the first step, the controller q = qd = 0.
    Zero,
}

/// How a master computes its communication points t_k and step sizes. The Jacobi
/// loop amplifies differences of one ulp in t_k into differences of 1e-3 rad within
/// 30 s, so a reference for a master must reproduce its clock to the bit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Clock {
    /// t_k = k h, steps of h, the last one ending on the stop time ([`run_fmus`]).
    Product,
    /// t_{k+1} = t_k + h, every step h (fmpy's `simulate_ssp`, Ecos).
    Sum,
    /// Integer nanoseconds: t_k = (k round(h / 1 ns)) / 1e9, steps t_{k+1} - t_k (libcosim).
    Nanoseconds,
}

/// A Jacobi master: what it exchanges before the first step and how it keeps time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct JacobiMaster {
    pub start: JacobiStart,
    pub clock: Clock,
}

impl JacobiMaster {
    /// The plain Jacobi loop on the grid of [`run_fmus`].
    pub const PLAIN: JacobiMaster = JacobiMaster {
        start: JacobiStart::Outputs,
        clock: Clock::Product,
    };
    /// fmpy 0.3's `fmpy.ssp.simulation.simulate_ssp`.
    pub const FMPY_SSP: JacobiMaster = JacobiMaster {
        start: JacobiStart::Zero,
        clock: Clock::Sum,
    };
    /// Ecos (ecospy 0.7), `fixed_step_algorithm`.
    pub const ECOS: JacobiMaster = JacobiMaster {
        start: JacobiStart::Outputs,
        clock: Clock::Sum,
    };
    /// libcosim (libcosimpy 0.0.6), `fixed_step_algorithm`.
    pub const LIBCOSIM: JacobiMaster = JacobiMaster {
        start: JacobiStart::Outputs,
        clock: Clock::Nanoseconds,
    };
}

/// The closed loop as a Jacobi master (fmpy's SSP runner, Ecos, libcosim) runs it:
/// at each t_k both FMUs get the values exchanged after the previous step, both
/// step, then the outputs read after the steps are exchanged. The controller's
/// `tau` read after its step (at t_k + h, still with the measurement of t_k) is what
/// the plant gets on the next step: one step of delay on the measurement. A trace
/// point t_k holds the plant's outputs at t_k, the torque the plant gets on
/// [t_k, t_k + h] and the controller's other outputs read with it.
pub fn run_fmus_jacobi(
    plant_fmu: &Fmu,
    ctrl_fmu: &Fmu,
    s: &Scenario,
    master: JacobiMaster,
) -> Result<Trace, Error> {
    let start = master.start;
    let FmuPair {
        mut plant,
        mut ctrl,
        vr,
    } = FmuPair::open(plant_fmu, ctrl_fmu, s)?;
    // y: the plant's outputs at t_k; y_in: the measurement the controller gets at
    // t_k (y, except on the first step of a zero start); u: the controller's outputs
    // read after its previous step, the plant's torque for [t_k, t_k + h].
    let mut y = [0.0; 6];
    let mut u = [0.0; 15];
    let mut d = [false; 3];
    plant.get_real(vr.plant_out(), &mut y)?;
    let mut y_in = match start {
        JacobiStart::Outputs => y,
        JacobiStart::Zero => [0.0; 6],
    };
    ctrl.set_real(vr.ctrl_in(), &y_in)?;
    ctrl.get_real(vr.ctrl_out(), &mut u)?;
    ctrl.get_boolean(&vr.detected, &mut d)?;
    if start == JacobiStart::Zero {
        u[..3].fill(0.0);
    }
    let mut trace = Trace::default();
    let n = s.steps();
    let step_ns = (s.step * 1e9).round() as i64;
    let ns_time = |k: usize| (k as i64 * step_ns) as f64 / 1e9;
    let mut t = 0.0;
    for k in 0..n {
        let h = match master.clock {
            Clock::Product if k + 1 == n => s.stop_time - t,
            Clock::Product | Clock::Sum => s.step,
            Clock::Nanoseconds => ns_time(k + 1) - t,
        };
        trace.record(t, &y, &u, d);
        plant.set_real(&vr.plant_tau, &u[..3])?;
        ctrl.set_real(vr.ctrl_in(), &y_in)?;
        // Both steps, then both reads: the first that fails ends the run there.
        let mut y_next = [0.0; 6];
        let stepped = (|| {
            plant.do_step(t, h)?;
            ctrl.do_step(t, h)?;
            plant.get_real(vr.plant_out(), &mut y_next)?;
            ctrl.get_real(vr.ctrl_out(), &mut u)
        })();
        if let Err(err) = stepped {
            trace.stopped = Some(err.to_string());
            break;
        }
        ctrl.get_boolean(&vr.detected, &mut d)?;
        y = y_next;
        y_in = y;
        t = match master.clock {
            Clock::Product => (k + 1) as f64 * s.step,
            Clock::Sum => t + s.step,
            Clock::Nanoseconds => ns_time(k + 1),
        };
    }
    let _ = plant.terminate();
    let _ = ctrl.terminate();
    Ok(trace)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_summary_is_the_recorded_run_without_the_trace() {
        let mut s = Scenario::paper()
            .plant("fault_scenario", "paper1")
            .on_reference();
        s.stop_time = 0.5;
        let trace = run_direct(&s).expect("direct loop");
        let summary = run_direct_summary(&s).expect("direct loop");
        assert_eq!(summary, Summary::of(&trace));
        assert_eq!(summary.samples, 500);
        assert_eq!(summary.rmse(), trace.rmse(0.0));
        assert_eq!(Some(&summary.last_q), trace.q.last());
    }
}
