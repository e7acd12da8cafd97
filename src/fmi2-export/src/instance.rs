//! One FMU instance: the FMI 2.0 Co-Simulation state machine, argument checks and
//! value storage around a [`Model`].

use crate::description::{Access, Description};
use crate::logger::{Category, Logger};
use crate::state::{checksum, Reader, Writer, FORMAT_VERSION, MAGIC};
use crate::variables::{Store, Values, VarType, Variable};
use crate::{Failure, Model, ModelError};

/// The states of the FMI 2.0 Co-Simulation state machine (spec 4.2.4), as bits so
/// that each function's allowed states are one mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum FmuState {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 4,
    StepFailed = 8,
    StepCanceled = 16,
    Terminated = 32,
    Error = 64,
    Fatal = 128,
}

impl FmuState {
    fn name(self) -> &'static str {
        match self {
            FmuState::Instantiated => "instantiated",
            FmuState::InitializationMode => "initialization mode",
            FmuState::StepComplete => "step complete",
            FmuState::StepFailed => "step failed",
            FmuState::StepCanceled => "step canceled",
            FmuState::Terminated => "terminated",
            FmuState::Error => "error",
            FmuState::Fatal => "fatal",
        }
    }
    fn from_bits(b: u32) -> Option<Self> {
        [
            FmuState::Instantiated,
            FmuState::InitializationMode,
            FmuState::StepComplete,
            FmuState::StepFailed,
            FmuState::StepCanceled,
            FmuState::Terminated,
            FmuState::Error,
            FmuState::Fatal,
        ]
        .into_iter()
        .find(|s| *s as u32 == b)
    }
}

/// Allowed states per function (FMI 2.0 Co-Simulation, table of section 4.2.4).
pub mod mask {
    use super::FmuState::*;
    const fn m(states: &[super::FmuState]) -> u32 {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= states[i] as u32;
            i += 1;
        }
        bits
    }
    pub const SET_DEBUG_LOGGING: u32 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
    ]);
    pub const SETUP_EXPERIMENT: u32 = m(&[Instantiated]);
    pub const ENTER_INITIALIZATION_MODE: u32 = m(&[Instantiated]);
    pub const EXIT_INITIALIZATION_MODE: u32 = m(&[InitializationMode]);
    pub const TERMINATE: u32 = m(&[StepComplete, StepFailed, StepCanceled]);
    pub const RESET: u32 = SET_DEBUG_LOGGING;
    pub const GET: u32 = m(&[
        InitializationMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
    ]);
    pub const SET: u32 = m(&[Instantiated, InitializationMode, StepComplete]);
    pub const FMU_STATE: u32 = SET_DEBUG_LOGGING;
    pub const DIRECTIONAL_DERIVATIVE: u32 = GET;
    pub const SET_INPUT_DERIVATIVES: u32 = SET;
    pub const GET_OUTPUT_DERIVATIVES: u32 =
        m(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]);
    pub const DO_STEP: u32 = m(&[StepComplete]);
    /// fmi2CancelStep is only allowed while an asynchronous step is pending, which
    /// never happens here.
    pub const CANCEL_STEP: u32 = 0;
    pub const GET_STATUS: u32 = m(&[StepComplete, StepFailed, StepCanceled, Terminated]);
}

/// What a set of checked values does besides storing them: the output groups it
/// makes stale, and whether it tunes a parameter.
#[derive(Clone, Copy, Default)]
struct Effect {
    invalidates: u64,
    tunes: bool,
}

impl Effect {
    #[inline]
    fn add(&mut self, a: &Access) {
        self.invalidates |= a.invalidates;
        self.tunes |= a.tunable;
    }
}

/// Outcome of a call, mapped to fmi2Status by the C layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

pub(crate) const INSTANCE_MAGIC: u64 = 0x464d_4932_494e_5354; // "FMI2INST"

/// Everything that makes up the state of an instance, for FMU state get/set.
///
/// `repr(C)` with `magic` and `guid` first, as in [`SnapshotHeader`]: an FMUstate
/// pointer is checked through the header before it is taken for a `Snapshot<M>`,
/// and the header lies at the same offsets whatever the model, so a state of
/// another FMU (another `M`, another layout) is recognized as foreign instead of
/// being read, serialized or freed as ours.
#[derive(Clone)]
#[repr(C)]
pub(crate) struct Snapshot<M> {
    pub magic: u64,
    pub guid: &'static str,
    state: FmuState,
    values: Values,
    model: M,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    stale: u64,
    terminated: bool,
}

pub(crate) const SNAPSHOT_MAGIC: u64 = 0x464d_4932_5354_4154; // "FMI2STAT"

/// The first two fields of every [`Snapshot`], whatever its model.
#[repr(C)]
pub(crate) struct SnapshotHeader {
    pub magic: u64,
    pub guid: &'static str,
}

#[repr(C)]
pub struct Instance<M: Model> {
    pub(crate) magic: u64,
    /// The model type, checked with the magic: a component pointer of another FMU
    /// loaded in the same process (whose instances share the magic) is refused.
    pub(crate) model_type: std::any::TypeId,
    pub(crate) description: &'static Description,
    pub(crate) logger: Logger,
    pub(crate) state: FmuState,
    values: Values,
    model: M,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    /// One bit per output group whose outputs in `values` do not belong to the
    /// current inputs, parameters and time (see [`Model::calculate_outputs`]).
    stale: u64,
    /// Set when a step was discarded: the model cannot go on from this point.
    terminated: bool,
}

impl<M: Model> Instance<M> {
    pub fn new(description: &'static Description, logger: Logger) -> Self {
        Instance {
            magic: INSTANCE_MAGIC,
            model_type: std::any::TypeId::of::<M>(),
            description,
            logger,
            state: FmuState::Instantiated,
            values: description.start_values.clone(),
            model: M::new(),
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            stale: description.all_groups,
            terminated: false,
        }
    }

    pub fn state(&self) -> FmuState {
        self.state
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn values(&self) -> &Values {
        &self.values
    }
    pub fn logger(&self) -> &Logger {
        &self.logger
    }
    pub fn logger_mut(&mut self) -> &mut Logger {
        &mut self.logger
    }

    /// Logs `message` as an error, enters the error state, returns Error.
    #[cold]
    pub fn fail(&mut self, function: &str, message: &str) -> Status {
        self.logger
            .log(Category::StatusError, &format!("{function}: {message}"));
        if self.state != FmuState::Fatal {
            self.state = FmuState::Error;
        }
        Status::Error
    }

    /// Checks that `function` may be called in the current state.
    ///
    /// This and the other checks of every get, set and step are inlined into the
    /// calls, with their refusals (which format messages) out of line and cold: the
    /// path of a valid call is a few comparisons per value.
    #[inline]
    pub fn allowed(&mut self, function: &str, mask: u32) -> Result<(), Status> {
        if self.state as u32 & mask != 0 {
            self.logger.log(Category::Calls, function);
            Ok(())
        } else {
            Err(self.not_allowed(function))
        }
    }

    #[cold]
    #[inline(never)]
    fn not_allowed(&mut self, function: &str) -> Status {
        let state = self.state.name();
        self.fail(
            function,
            &format!("not allowed in state '{state}' (see the FMI 2.0 calling sequence)"),
        )
    }

    fn model_failure(&mut self, function: &str, e: ModelError) -> Status {
        match e.failure {
            Failure::Discard => {
                self.logger.log(
                    Category::StatusDiscard,
                    &format!("{function}: {}", e.message),
                );
                Status::Discard
            }
            Failure::Error => self.fail(function, &e.message),
        }
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        const F: &str = "fmi2SetupExperiment";
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return self.fail(
                    F,
                    &format!("tolerance {tol} is not a positive finite number"),
                );
            }
        }
        if !start_time.is_finite() {
            return self.fail(F, &format!("startTime {start_time} is not finite"));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return self.fail(
                    F,
                    &format!(
                        "stopTime {stop} is not a finite time at or after startTime {start_time}"
                    ),
                );
            }
        }
        self.start_time = start_time;
        self.time = start_time;
        self.stop_time = stop_time;
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.state = FmuState::InitializationMode;
        self.stale = self.description.all_groups;
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi2ExitInitializationMode";
        if let Err(e) = self
            .model
            .initialize(self.start_time, &self.values, &self.logger)
        {
            // Invalid parameters cannot be stepped: an error, whatever the model said.
            return self.fail(F, &e.message);
        }
        // Initializing again rebuilt the model: what outputs computed during
        // initialization mode prepared is gone. They are computed when read (or
        // before the first step when it uses them).
        self.stale = self.description.all_groups;
        self.state = FmuState::StepComplete;
        Status::Ok
    }

    /// The model and its time stay as they were: a read after fmi2Terminate computes
    /// what a read just before it would have (the final values), also for outputs
    /// never read during the run.
    pub fn terminate(&mut self) -> Status {
        self.state = FmuState::Terminated;
        Status::Ok
    }

    pub fn reset(&mut self) -> Status {
        self.values = self.description.start_values.clone();
        self.model = M::new();
        self.state = FmuState::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.stale = self.description.all_groups;
        self.terminated = false;
        Status::Ok
    }

    /// Brings the output groups in `needs` up to date with the inputs, parameters
    /// and time, where the state allows computing; elsewhere the last values stand.
    /// A group that cannot be computed stays stale and the call answers with the
    /// model's refusal; the state of the instance does not change (the model's state
    /// is intact: other inputs may be set, other groups read; a step that needs the
    /// group fails on its own).
    fn refresh(&mut self, function: &str, needs: u64) -> Result<(), Status> {
        let mut todo = needs & self.stale;
        if todo == 0 {
            return Ok(());
        }
        match self.state {
            FmuState::InitializationMode => {
                if let Err(e) = self
                    .model
                    .initialize(self.start_time, &self.values, &self.logger)
                {
                    return Err(self.model_failure(function, e));
                }
            }
            FmuState::StepComplete => {}
            // Terminated after a successful step: the model is where it ended, and
            // computes the final values. After a failed step nothing is computed.
            FmuState::Terminated if !self.terminated => {}
            _ => return Ok(()),
        }
        while todo != 0 {
            let group = todo.trailing_zeros() as usize;
            if let Err(e) =
                self.model
                    .calculate_outputs(group, self.time, &mut self.values, &self.logger)
            {
                return Err(self.model_failure(function, e));
            }
            let bit = 1u64 << group;
            self.stale &= !bit;
            todo &= !bit;
        }
        Ok(())
    }

    /// What the call checks of `vr` (precomputed in the description).
    #[inline]
    fn access(&mut self, function: &str, store: Store, vr: u32) -> Result<&'static Access, Status> {
        match self.description.access(store, vr) {
            Some(a) => Ok(a),
            None => Err(self.unknown_reference(function, store, vr)),
        }
    }

    fn variable_of(&self, a: &Access) -> &'static Variable {
        &self.description.definition.variables[a.variable as usize]
    }

    #[cold]
    #[inline(never)]
    fn unknown_reference(&mut self, function: &str, store: Store, vr: u32) -> Status {
        self.fail(
            function,
            &format!("no {store:?} variable has value reference {vr}"),
        )
    }

    /// Checks every value reference of a get and brings the output groups of the
    /// computed ones up to date.
    fn prepare_get(&mut self, function: &str, store: Store, vrs: &[u32]) -> Result<(), Status> {
        let mut needs = 0;
        for &vr in vrs {
            needs |= self.access(function, store, vr)?.needs;
        }
        self.refresh(function, needs)
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        if let Err(s) = self.prepare_get("fmi2GetReal", Store::Real, vrs) {
            return s;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = self.values.reals[vr as usize];
        }
        Status::Ok
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        if let Err(s) = self.prepare_get("fmi2GetInteger", Store::Integer, vrs) {
            return s;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = self.values.integers[vr as usize];
        }
        Status::Ok
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        if let Err(s) = self.prepare_get("fmi2GetBoolean", Store::Boolean, vrs) {
            return s;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = self.values.booleans[vr as usize] as i32;
        }
        Status::Ok
    }

    /// Checks that the variable may be set now.
    #[inline]
    fn check_settable(&mut self, function: &str, a: &Access) -> Result<(), Status> {
        let ok = match self.state {
            FmuState::Instantiated | FmuState::InitializationMode => a.settable_before_init,
            FmuState::StepComplete => a.settable_after_init,
            _ => false,
        };
        if ok {
            Ok(())
        } else {
            Err(self.not_settable(function, self.variable_of(a)))
        }
    }

    #[cold]
    #[inline(never)]
    fn not_settable(&mut self, function: &str, v: &Variable) -> Status {
        let state = self.state.name();
        self.fail(
            function,
            &format!(
                "{} ({:?} {:?}) cannot be set in state '{state}'",
                v.name, v.causality, v.variability
            ),
        )
    }

    /// The refusal of a Real that is not finite or outside the declared range.
    #[cold]
    #[inline(never)]
    fn refuse_real(&mut self, function: &str, v: &Variable, x: f64) -> Status {
        if !x.is_finite() {
            return self.fail(
                function,
                &format!("{} = {x} is not a finite number", v.name),
            );
        }
        let (min, max) = match v.ty {
            VarType::Real { min, max, .. } => (min, max),
            _ => (None, None),
        };
        self.fail(
            function,
            &format!(
                "{} = {x} is outside its declared range [{}, {}]",
                v.name,
                min.unwrap_or(f64::NEG_INFINITY),
                max.unwrap_or(f64::INFINITY)
            ),
        )
    }

    /// All values are checked before any is stored, so a refused call changes nothing.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        const F: &str = "fmi2SetReal";
        let mut effect = Effect::default();
        for (&vr, &x) in vrs.iter().zip(values) {
            let a = match self.access(F, Store::Real, vr) {
                Ok(a) => a,
                Err(s) => return s,
            };
            effect.add(a);
            if let Err(s) = self.check_settable(F, a) {
                return s;
            }
            if !(x.is_finite() && x >= a.min && x <= a.max) {
                return self.refuse_real(F, self.variable_of(a), x);
            }
        }
        self.commit(F, effect, vrs, |k| values[k], |v| &mut v.reals)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        const F: &str = "fmi2SetInteger";
        let mut effect = Effect::default();
        for (&vr, &x) in vrs.iter().zip(values) {
            let a = match self.access(F, Store::Integer, vr) {
                Ok(a) => a,
                Err(s) => return s,
            };
            effect.add(a);
            if let Err(s) = self.check_settable(F, a) {
                return s;
            }
            let v = self.variable_of(a);
            if let VarType::Enumeration(t) = v.ty {
                let e = self
                    .description
                    .enumeration(t)
                    .expect("enumeration types are checked when the description is built");
                if !e.contains(x) {
                    let items: Vec<String> = e
                        .items
                        .iter()
                        .enumerate()
                        .map(|(i, (n, _))| format!("{}={n}", i + 1))
                        .collect();
                    return self.fail(
                        F,
                        &format!(
                            "{} = {x} is not an item of {t} ({})",
                            v.name,
                            items.join(", ")
                        ),
                    );
                }
            }
        }
        self.commit(F, effect, vrs, |k| values[k], |v| &mut v.integers)
    }

    /// Any non-zero fmi2Boolean is true, as in C.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        const F: &str = "fmi2SetBoolean";
        let mut effect = Effect::default();
        for &vr in vrs {
            let a = match self.access(F, Store::Boolean, vr) {
                Ok(a) => a,
                Err(s) => return s,
            };
            effect.add(a);
            if let Err(s) = self.check_settable(F, a) {
                return s;
            }
        }
        self.commit(F, effect, vrs, |k| values[k] != 0, |v| &mut v.booleans)
    }

    /// Stores checked values and marks the output groups that depend on them stale.
    /// Tunable parameters set after initialization are handed to [`Model::tune`]
    /// first; when it refuses them, the old values are put back, nothing changed and
    /// the call answers fmi2Error with the model's message, the instance staying in
    /// step complete (the previous values remain in force).
    #[inline]
    fn commit<T: Copy>(
        &mut self,
        function: &str,
        effect: Effect,
        vrs: &[u32],
        value: impl Fn(usize) -> T,
        slot: impl Fn(&mut Values) -> &mut Vec<T>,
    ) -> Status {
        let Effect { invalidates, tunes } = effect;
        let tunes = tunes && self.state == FmuState::StepComplete;
        // Only a tuning keeps the old values (no allocation for the inputs of a step).
        let old: Vec<T> = if tunes {
            vrs.iter()
                .map(|&vr| slot(&mut self.values)[vr as usize])
                .collect()
        } else {
            Vec::new()
        };
        for (k, &vr) in vrs.iter().enumerate() {
            slot(&mut self.values)[vr as usize] = value(k);
        }
        if tunes {
            if let Err(e) = self.model.tune(self.time, &self.values, &self.logger) {
                // In reverse, so that a reference given twice gets its first old value.
                for (k, &vr) in vrs.iter().enumerate().rev() {
                    slot(&mut self.values)[vr as usize] = old[k];
                }
                return self.refuse_tuning(function, &e.message);
            }
        }
        self.stale |= invalidates;
        Status::Ok
    }

    /// The refusal of an invalid tuning: an error with a message, but the instance
    /// stays usable with the values it had (the call changed nothing).
    #[cold]
    #[inline(never)]
    fn refuse_tuning(&mut self, function: &str, message: &str) -> Status {
        self.logger.log(
            Category::StatusError,
            &format!("{function}: {message}; the previous values stay in force"),
        );
        Status::Error
    }

    pub fn do_step(&mut self, point: f64, step: f64) -> Status {
        const F: &str = "fmi2DoStep";
        if !point.is_finite() {
            return self.fail(
                F,
                &format!("currentCommunicationPoint {point} is not finite"),
            );
        }
        if !(step.is_finite() && step > 0.0) {
            return self.fail(
                F,
                &format!("communicationStepSize {step} is not a positive finite number"),
            );
        }
        // The point must be the FMU's time up to what the master's own time arithmetic
        // can produce (crate::time); the FMU then adopts the master's point.
        if (point - self.time).abs()
            > crate::time::point_tolerance(self.time, point, self.start_time, step)
        {
            return self.point_refused(point, step);
        }
        let end = point + step;
        if end == point || end - point < M::MIN_STEP {
            return self.step_too_short(point, step);
        }
        if let Some(stop) = self.stop_time {
            if crate::time::ends_after(point, step, self.start_time, stop) {
                return self.fail(F, &format!("the step to {end} goes past stopTime {stop}"));
            }
        }
        // A step that reads only the state and the inputs needs no outputs: those of
        // the new inputs are computed when read (the values keep the last ones).
        if M::STEP_USES_OUTPUTS {
            if let Err(s) = self.refresh(F, self.description.all_groups) {
                if s == Status::Discard {
                    self.state = FmuState::StepFailed;
                    self.terminated = true;
                }
                return s;
            }
        }
        match self.model.do_step(point, step, &self.values, &self.logger) {
            Ok(()) => {
                self.time = point + step;
                self.stale = self.description.all_groups;
                Status::Ok
            }
            Err(e) => {
                if e.failure == Failure::Discard {
                    self.state = FmuState::StepFailed;
                    self.terminated = true;
                }
                self.model_failure(F, e)
            }
        }
    }

    #[cold]
    #[inline(never)]
    fn point_refused(&mut self, point: f64, step: f64) -> Status {
        let tolerance = crate::time::point_tolerance(self.time, point, self.start_time, step);
        let expected = self.time;
        self.fail(
            "fmi2DoStep",
            &format!(
                "currentCommunicationPoint {point} does not match the FMU's time: expected \
                 {expected} (the end of the last step, or the start time), given {point}, \
                 {:e} s off; rounding of the master's time accounts for at most {tolerance:e} s",
                point - expected
            ),
        )
    }

    #[cold]
    #[inline(never)]
    fn step_too_short(&mut self, point: f64, step: f64) -> Status {
        let end = point + step;
        let message = if end == point {
            format!(
                "communicationStepSize {step} does not advance the time: {point} + {step} \
                 rounds to {point} in double precision"
            )
        } else {
            format!(
                "communicationStepSize {step} at {point} advances the time by {:e} s, \
                 less than this model's smallest step {:e} s",
                end - point,
                M::MIN_STEP
            )
        };
        self.fail("fmi2DoStep", &message)
    }

    pub fn last_successful_time(&self) -> f64 {
        self.time
    }
    pub fn terminated(&self) -> bool {
        self.terminated
    }

    pub(crate) fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            magic: SNAPSHOT_MAGIC,
            guid: &self.description.guid,
            state: self.state,
            values: self.values.clone(),
            model: self.model.clone(),
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            stale: self.stale,
            terminated: self.terminated,
        }
    }

    pub(crate) fn restore(&mut self, s: &Snapshot<M>) {
        self.state = s.state;
        self.values.clone_from(&s.values);
        self.model = s.model.clone();
        self.time = s.time;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.stale = s.stale;
        self.terminated = s.terminated;
    }

    pub(crate) fn serialize(&self, s: &Snapshot<M>) -> Vec<u8> {
        let mut payload = Vec::with_capacity(1024);
        {
            let mut w = Writer(&mut payload);
            w.u32(s.state as u32);
            w.f64(s.time);
            w.f64(s.start_time);
            w.bool(s.stop_time.is_some());
            w.f64(s.stop_time.unwrap_or(0.0));
            w.u64(s.stale);
            w.bool(s.terminated);
            w.u64(s.values.reals.len() as u64);
            w.f64s(&s.values.reals);
            w.u64(s.values.integers.len() as u64);
            for x in &s.values.integers {
                w.i32(*x);
            }
            w.u64(s.values.booleans.len() as u64);
            for x in &s.values.booleans {
                w.bool(*x);
            }
            let mut model = Vec::new();
            s.model.save_state(&mut model);
            w.bytes(&model);
        }
        let guid = self.description.guid.as_bytes();
        let total = MAGIC.len() + 4 + 8 + 8 + guid.len() + payload.len() + 8;
        let mut out = Vec::with_capacity(total);
        out.extend_from_slice(MAGIC);
        let mut w = Writer(&mut out);
        w.u32(FORMAT_VERSION);
        w.u64(total as u64);
        w.bytes(guid);
        out.extend_from_slice(&payload);
        let sum = checksum(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        debug_assert_eq!(out.len(), total);
        out
    }

    pub(crate) fn deserialize(&self, data: &[u8]) -> Result<Snapshot<M>, String> {
        if data.len() < MAGIC.len() || &data[..MAGIC.len()] != MAGIC {
            return Err("not an FMU state of this exporter (bad magic bytes)".into());
        }
        let mut r = Reader::new(&data[MAGIC.len()..]);
        let version = r.u32()?;
        if version != FORMAT_VERSION {
            return Err(format!(
                "state format version {version}, this FMU reads version {FORMAT_VERSION}"
            ));
        }
        let total = r.u64()?;
        if total != data.len() as u64 {
            return Err(format!(
                "state header says {total} bytes, {} were given",
                data.len()
            ));
        }
        // The size is right: the last 8 bytes are the checksum, verified once the
        // contents have been parsed and checked (so that a damaged value is named).
        let header = MAGIC.len() + 4 + 8;
        if data.len() < header + 8 {
            return Err(format!("truncated: {} bytes hold no checksum", data.len()));
        }
        let (body, sum) = data.split_at(data.len() - 8);
        let mut r = Reader::new(&body[header..]);
        let guid = r.bytes()?;
        if guid != self.description.guid.as_bytes() {
            return Err(format!(
                "state belongs to the FMU with GUID {}, not {}",
                String::from_utf8_lossy(guid),
                self.description.guid
            ));
        }
        let state = r.u32()?;
        let state = FmuState::from_bits(state).ok_or(format!("invalid FMU state code {state}"))?;
        // fmi2GetFMUstate is not allowed in the fatal state and no step is ever
        // pending: a state claiming either was not made by us (and a restored
        // 'fatal' would leave the instance good for nothing but fmi2FreeInstance).
        if matches!(state, FmuState::Fatal | FmuState::StepCanceled) {
            return Err(format!(
                "no FMU state is ever taken in state '{}'",
                state.name()
            ));
        }
        let time = r.f64()?;
        let start_time = r.f64()?;
        let has_stop = r.bool()?;
        let stop = r.f64()?;
        let stale = r.u64()?;
        if stale & !self.description.all_groups != 0 {
            return Err(format!(
                "stale output groups {stale:#x}: this FMU has groups {:#x}",
                self.description.all_groups
            ));
        }
        let terminated = r.bool()?;
        let start = &self.description.start_values;
        let mut values = start.clone();
        let n = r.u64()?;
        if n != start.reals.len() as u64 {
            return Err(format!(
                "state has {n} Reals, this FMU {}",
                start.reals.len()
            ));
        }
        r.f64_into(&mut values.reals)?;
        let n = r.u64()?;
        if n != start.integers.len() as u64 {
            return Err(format!(
                "state has {n} Integers, this FMU {}",
                start.integers.len()
            ));
        }
        for x in values.integers.iter_mut() {
            *x = r.i32()?;
        }
        let n = r.u64()?;
        if n != start.booleans.len() as u64 {
            return Err(format!(
                "state has {n} Booleans, this FMU {}",
                start.booleans.len()
            ));
        }
        for x in values.booleans.iter_mut() {
            *x = r.bool()?;
        }
        let model_bytes = r.bytes()?;
        r.finish()?;
        // Inputs and parameters are checked as fmi2SetReal/fmi2SetInteger check them,
        // so that corrupted bytes are refused here and never reach the model.
        for v in &self.description.definition.variables {
            let vr = v.value_reference as usize;
            if v.is_computed() {
                // Computed values are restored as they were and, when the state says
                // their group is current, read back without computing: a state made by
                // fmi2GetFMUstate never holds a non-finite one.
                if matches!(v.ty, VarType::Real { .. }) && !values.reals[vr].is_finite() {
                    return Err(format!(
                        "{} = {} is not a valid value",
                        v.name, values.reals[vr]
                    ));
                }
                continue;
            }
            match v.ty {
                VarType::Real { min, max, .. } => {
                    let x = values.reals[vr];
                    if !x.is_finite() || min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
                        return Err(format!("{} = {x} is not a valid value", v.name));
                    }
                }
                VarType::Enumeration(t) => {
                    let x = values.integers[vr];
                    if !self
                        .description
                        .enumeration(t)
                        .is_some_and(|e| e.contains(x))
                    {
                        return Err(format!("{} = {x} is not an item of {t}", v.name));
                    }
                }
                VarType::Integer | VarType::Boolean => {}
            }
        }
        // The model's configuration follows from the parameters, which are among the
        // values: rebuild it, then load the dynamic state over it.
        let mut model = M::new();
        if !matches!(state, FmuState::Instantiated | FmuState::InitializationMode) {
            model
                .initialize(start_time, &values, &Logger::silent())
                .map_err(|e| format!("its parameters are refused: {}", e.message))?;
        }
        let mut mr = Reader::new(model_bytes);
        model.load_state(&mut mr)?;
        mr.finish()?;
        if !(time.is_finite() && start_time.is_finite() && (!has_stop || stop.is_finite())) {
            return Err("state holds a non-finite time".into());
        }
        let expected = u64::from_le_bytes(sum.try_into().expect("8 bytes"));
        if checksum(body) != expected {
            return Err(
                "checksum mismatch: the bytes were altered after they were serialized".into(),
            );
        }
        Ok(Snapshot {
            magic: SNAPSHOT_MAGIC,
            guid: &self.description.guid,
            state,
            values,
            model,
            time,
            start_time,
            stop_time: has_stop.then_some(stop),
            stale,
            terminated,
        })
    }
}
