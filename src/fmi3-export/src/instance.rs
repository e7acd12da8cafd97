//! One FMI 3.0 Co-Simulation instance: the calling sequence, argument checks and
//! value storage around an [`fmi2_export::Model`], the same model the FMI 2.0 layer
//! drives (same calls, same arithmetic).

use crate::description::{Fmi3Description, Fmi3Type, Fmi3Variable, TIME_VALUE_REFERENCE};
use fmi2_export::logger::{Category, Logger};
use fmi2_export::state::{checksum, Reader, Writer};
use fmi2_export::{Failure, Model, ModelError, Values, VarType};

/// The states of the FMI 3.0 state machines (Co-Simulation, 4.3; Model Exchange, 3.2)
/// this FMU reaches, as bits so that each function's allowed states are one mask.
/// Co-Simulation declares `hasEventMode="false"`, and there are no structural
/// parameters: Event Mode is reached in Model Exchange only, Configuration Mode never.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum FmuState {
    Instantiated = 1,
    InitializationMode = 2,
    StepMode = 4,
    Terminated = 8,
    Error = 16,
    Fatal = 32,
    /// Model Exchange only.
    EventMode = 64,
    ContinuousTimeMode = 128,
}

impl FmuState {
    pub fn name(self) -> &'static str {
        match self {
            FmuState::Instantiated => "Instantiated",
            FmuState::InitializationMode => "Initialization Mode",
            FmuState::StepMode => "Step Mode",
            FmuState::Terminated => "Terminated",
            FmuState::Error => "Error",
            FmuState::Fatal => "Fatal",
            FmuState::EventMode => "Event Mode",
            FmuState::ContinuousTimeMode => "Continuous-Time Mode",
        }
    }
    fn from_bits(b: u32) -> Option<Self> {
        [
            FmuState::Instantiated,
            FmuState::InitializationMode,
            FmuState::StepMode,
            FmuState::Terminated,
            FmuState::Error,
            FmuState::Fatal,
            FmuState::EventMode,
            FmuState::ContinuousTimeMode,
        ]
        .into_iter()
        .find(|s| *s as u32 == b)
    }
}

/// Allowed states per function (FMI 3.0, the state machine of section 4.3 without
/// the modes this FMU does not declare).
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
        StepMode,
        EventMode,
        ContinuousTimeMode,
        Terminated,
        Error,
    ]);
    pub const ENTER_INITIALIZATION_MODE: u32 = m(&[Instantiated]);
    pub const EXIT_INITIALIZATION_MODE: u32 = m(&[InitializationMode]);
    pub const TERMINATE: u32 = m(&[StepMode, EventMode, ContinuousTimeMode]);
    pub const RESET: u32 = SET_DEBUG_LOGGING;
    /// In Instantiated, only values that are not computed (parameters, inputs).
    pub const GET: u32 = m(&[
        Instantiated,
        InitializationMode,
        StepMode,
        EventMode,
        ContinuousTimeMode,
        Terminated,
        Error,
    ]);
    pub const SET: u32 = m(&[
        Instantiated,
        InitializationMode,
        StepMode,
        EventMode,
        ContinuousTimeMode,
    ]);
    pub const FMU_STATE: u32 = SET_DEBUG_LOGGING;
    pub const DO_STEP: u32 = m(&[StepMode]);
    /// Model Exchange (FMI 3.0, 3.2).
    pub const ENTER_EVENT_MODE: u32 = m(&[ContinuousTimeMode]);
    pub const UPDATE_DISCRETE_STATES: u32 = m(&[EventMode]);
    pub const ENTER_CONTINUOUS_TIME_MODE: u32 = m(&[EventMode]);
    pub const COMPLETED_INTEGRATOR_STEP: u32 = m(&[ContinuousTimeMode]);
    pub const SET_TIME: u32 = m(&[EventMode, ContinuousTimeMode]);
    pub const SET_CONTINUOUS_STATES: u32 = m(&[ContinuousTimeMode]);
    pub const GET_CONTINUOUS: u32 = m(&[
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        Terminated,
    ]);
    pub const ANY: u32 = SET_DEBUG_LOGGING;
}

/// Outcome of a call, mapped to fmi3Status by the C layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

pub(crate) const INSTANCE_MAGIC: u64 = 0x464d_4933_494e_5354; // "FMI3INST"
pub(crate) const SNAPSHOT_MAGIC: u64 = 0x464d_4933_5354_4154; // "FMI3STAT"

/// The serialized state: magic, format version, total size, instantiation token,
/// payload, FNV-1a checksum; the layout of the FMI 2.0 layer's states.
pub const STATE_MAGIC: &[u8; 8] = b"FMI3STAT";
pub const STATE_FORMAT_VERSION: u32 = 1;

/// Everything that makes up the state of an instance, for FMU state get/set.
/// `repr(C)` with `magic` and `token` first, the same offsets for every model, so
/// that another FMU's state is recognized as foreign before it is read.
#[derive(Clone)]
#[repr(C)]
pub(crate) struct Snapshot<M> {
    pub magic: u64,
    pub token: &'static str,
    state: FmuState,
    values: Values,
    model: M,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    outputs_current: bool,
    discarded: bool,
    model_exchange: bool,
}

/// The first two fields of every [`Snapshot`].
#[repr(C)]
pub(crate) struct SnapshotHeader {
    pub magic: u64,
    pub token: &'static str,
}

#[repr(C)]
pub struct Instance<M: Model> {
    pub(crate) magic: u64,
    /// The model type, checked with the magic (another FMU's instance pointer is refused).
    pub(crate) model_type: std::any::TypeId,
    pub(crate) description: &'static Fmi3Description,
    pub(crate) logger: Logger,
    pub(crate) state: FmuState,
    pub(crate) values: Values,
    pub(crate) model: M,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    stop_time: Option<f64>,
    /// Whether the computed values belong to the current inputs and time.
    pub(crate) outputs_current: bool,
    /// Set when a step (or a computation) was discarded: the model cannot go on from
    /// this point, fmi3DoStep answered terminateSimulation = true.
    discarded: bool,
    /// Instantiated for Model Exchange (else Co-Simulation).
    pub(crate) model_exchange: bool,
}

impl<M: Model> Instance<M> {
    pub fn new(description: &'static Fmi3Description, logger: Logger) -> Self {
        Instance {
            magic: INSTANCE_MAGIC,
            model_type: std::any::TypeId::of::<M>(),
            description,
            logger,
            state: FmuState::Instantiated,
            values: description.base.start_values.clone(),
            model: M::new(),
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            outputs_current: false,
            discarded: false,
            model_exchange: false,
        }
    }

    /// An instance for Model Exchange: initialization leads to Event Mode.
    pub fn new_model_exchange(description: &'static Fmi3Description, logger: Logger) -> Self {
        let mut inst = Instance::new(description, logger);
        inst.model_exchange = true;
        inst
    }

    pub fn state(&self) -> FmuState {
        self.state
    }
    pub fn time(&self) -> f64 {
        self.time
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
            &format!("not allowed in state '{state}' (see the FMI 3.0 state machines)"),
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

    /// fmi3EnterInitializationMode carries FMI 2.0's fmi2SetupExperiment arguments.
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        const F: &str = "fmi3EnterInitializationMode";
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
        self.state = FmuState::InitializationMode;
        self.outputs_current = false;
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi3ExitInitializationMode";
        if let Err(e) = self
            .model
            .initialize(self.start_time, &self.values, &self.logger)
        {
            return self.fail(F, &e.message);
        }
        if let Err(e) = crate::instance::calculate_all(
            &mut self.model,
            self.description.base.group_count(),
            self.time,
            &mut self.values,
            &self.logger,
        ) {
            return self.fail(F, &e.message);
        }
        self.outputs_current = true;
        self.state = if self.model_exchange {
            FmuState::EventMode
        } else {
            FmuState::StepMode
        };
        Status::Ok
    }

    pub fn terminate(&mut self) -> Status {
        self.state = FmuState::Terminated;
        Status::Ok
    }

    pub fn reset(&mut self) -> Status {
        self.values = self.description.base.start_values.clone();
        self.model = M::new();
        self.state = FmuState::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.outputs_current = false;
        self.discarded = false;
        Status::Ok
    }

    /// Brings the computed variables up to date with the inputs where the state
    /// allows computing; elsewhere the last values stand.
    fn refresh(&mut self, function: &str) -> Result<(), Status> {
        if self.outputs_current {
            return Ok(());
        }
        let result = match self.state {
            FmuState::InitializationMode => self
                .model
                .initialize(self.start_time, &self.values, &self.logger)
                .and_then(|()| {
                    crate::instance::calculate_all(
                        &mut self.model,
                        self.description.base.group_count(),
                        self.time,
                        &mut self.values,
                        &self.logger,
                    )
                }),
            FmuState::StepMode | FmuState::EventMode | FmuState::ContinuousTimeMode
                if !self.discarded =>
            {
                crate::instance::calculate_all(
                    &mut self.model,
                    self.description.base.group_count(),
                    self.time,
                    &mut self.values,
                    &self.logger,
                )
            }
            _ => return Ok(()),
        };
        match result {
            Ok(()) => {
                self.outputs_current = true;
                Ok(())
            }
            Err(e) => {
                if e.failure == Failure::Discard && self.state == FmuState::StepMode {
                    self.discarded = true;
                }
                Err(self.model_failure(function, e))
            }
        }
    }

    /// The variable of `vr`, checked to be of type `ty` (a family of get/set calls).
    #[inline]
    fn variable(
        &mut self,
        function: &str,
        vr: u32,
        family: Family,
    ) -> Result<&'static Fmi3Variable, Status> {
        match self.description.variable(vr) {
            Some(v) if family.accepts(v.ty) => Ok(v),
            other => Err(self.wrong_reference(function, vr, family, other)),
        }
    }

    #[cold]
    #[inline(never)]
    fn wrong_reference(
        &mut self,
        function: &str,
        vr: u32,
        family: Family,
        found: Option<&'static Fmi3Variable>,
    ) -> Status {
        let message = match found {
            Some(v) => format!(
                "value reference {vr} is {} ({}), not a variable of this function ({})",
                v.name,
                type_name(v.ty),
                family.name()
            ),
            None if vr == TIME_VALUE_REFERENCE => {
                format!("value reference {vr} is the independent variable time (Float64, get only)")
            }
            None => format!("no variable has value reference {vr}"),
        };
        self.fail(function, &message)
    }

    /// Checks every value reference and the number of values; refreshes the outputs
    /// if one of them is computed. Returns the number of values.
    fn prepare_get(
        &mut self,
        function: &str,
        family: Family,
        vrs: &[u32],
        n_values: usize,
    ) -> Result<(), Status> {
        let mut computed = false;
        let mut total = 0usize;
        for &vr in vrs {
            if family == Family::Float64 && vr == TIME_VALUE_REFERENCE {
                total += 1;
                continue;
            }
            let v = self.variable(function, vr, family)?;
            computed |= v.computed;
            total += v.len();
        }
        if total != n_values {
            return Err(self.wrong_count(function, vrs.len(), total, n_values));
        }
        if computed {
            if self.state == FmuState::Instantiated {
                return Err(self.not_computed_yet(function, vrs));
            }
            self.refresh(function)?;
        }
        Ok(())
    }

    #[cold]
    #[inline(never)]
    fn not_computed_yet(&mut self, function: &str, vrs: &[u32]) -> Status {
        let names: Vec<&str> = vrs
            .iter()
            .filter_map(|&vr| self.description.variable(vr))
            .filter(|v| v.computed)
            .map(|v| v.name.as_str())
            .collect();
        self.fail(
            function,
            &format!(
                "{} computed only from Initialization Mode on (state 'Instantiated')",
                names.join(", ")
            ),
        )
    }

    #[cold]
    #[inline(never)]
    fn wrong_count(&mut self, function: &str, nvr: usize, total: usize, n_values: usize) -> Status {
        self.fail(
            function,
            &format!(
                "nValues = {n_values}, but the {nvr} value references hold {total} values (arrays count all their elements)"
            ),
        )
    }

    /// The hot path of the Float64 and Boolean gets: one [`crate::description::Access3`]
    /// per value reference, checked first (type, count), then the outputs refreshed if
    /// one is computed. Other families take [`Instance::prepare_get`].
    #[inline]
    fn prepare_fast_get(
        &mut self,
        function: &str,
        ty: Fmi3Type,
        vrs: &[u32],
        n_values: usize,
    ) -> Result<(), Status> {
        let d = self.description;
        let mut total = 0usize;
        let mut computed = false;
        for &vr in vrs {
            let a = d.access(vr);
            if a.ty != Some(ty) {
                let family = if ty == Fmi3Type::Float64 {
                    Family::Float64
                } else {
                    Family::Boolean
                };
                return Err(self.wrong_reference(function, vr, family, d.variable(vr)));
            }
            total += a.len as usize;
            computed |= a.computed;
        }
        if total != n_values {
            return Err(self.wrong_count(function, vrs.len(), total, n_values));
        }
        if computed {
            if self.state == FmuState::Instantiated {
                return Err(self.not_computed_yet(function, vrs));
            }
            self.refresh(function)?;
        }
        Ok(())
    }

    pub fn get_float64(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        if let Err(s) = self.prepare_fast_get("fmi3GetFloat64", Fmi3Type::Float64, vrs, out.len()) {
            return s;
        }
        let d = self.description;
        let mut k = 0;
        for &vr in vrs {
            let a = d.access(vr);
            if a.time {
                out[k] = self.time;
                k += 1;
                continue;
            }
            let elements = d.elements_of(a);
            for (o, &e) in out[k..k + elements.len()].iter_mut().zip(elements) {
                *o = self.values.reals[e as usize];
            }
            k += elements.len();
        }
        Status::Ok
    }

    /// Int32 (FMI 2.0 Integers) and Int64 (enumerations) share the integer store.
    pub fn get_integers<T: From<i32>>(
        &mut self,
        function: &str,
        family: Family,
        vrs: &[u32],
        out: &mut [T],
    ) -> Status {
        if let Err(s) = self.prepare_get(function, family, vrs, out.len()) {
            return s;
        }
        let mut k = 0;
        for &vr in vrs {
            let v = self.description.variable(vr).expect("checked");
            for &e in &v.elements {
                out[k] = T::from(self.values.integers[e as usize]);
                k += 1;
            }
        }
        Status::Ok
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [u8]) -> Status {
        if let Err(s) = self.prepare_fast_get("fmi3GetBoolean", Fmi3Type::Boolean, vrs, out.len()) {
            return s;
        }
        let d = self.description;
        let mut k = 0;
        for &vr in vrs {
            let elements = d.elements_of(d.access(vr));
            for (o, &e) in out[k..k + elements.len()].iter_mut().zip(elements) {
                *o = self.values.booleans[e as usize] as u8;
            }
            k += elements.len();
        }
        Status::Ok
    }

    /// Checks that the variable may be set now.
    #[inline]
    fn check_settable(&mut self, function: &str, v: &'static Fmi3Variable) -> Result<(), Status> {
        let ok = match self.state {
            FmuState::Instantiated | FmuState::InitializationMode => v.settable_before_init,
            FmuState::StepMode | FmuState::EventMode => v.settable_after_init,
            // Between events only continuous inputs change (FMI 3.0, 3.2.1).
            FmuState::ContinuousTimeMode => {
                v.settable_after_init
                    && self.description.source(v).causality == fmi2_export::Causality::Input
            }
            _ => false,
        };
        if ok {
            Ok(())
        } else {
            Err(self.not_settable(function, v))
        }
    }

    #[cold]
    #[inline(never)]
    fn not_settable(&mut self, function: &str, v: &Fmi3Variable) -> Status {
        let s = self.description.source(v);
        let state = self.state.name();
        self.fail(
            function,
            &format!(
                "{} ({:?} {:?}) cannot be set in state '{state}'",
                v.name, s.causality, s.variability
            ),
        )
    }

    /// Checks the references, settability and count of a set, and each value with
    /// `check` (its variable, element index from 1, value), in one pass over the value
    /// references, before anything is stored.
    #[inline]
    fn prepare_set<T: Copy>(
        &mut self,
        function: &str,
        family: Family,
        vrs: &[u32],
        values: &[T],
        mut check: impl FnMut(&mut Self, &'static Fmi3Variable, usize, T) -> Result<(), Status>,
    ) -> Result<(), Status> {
        let mut k = 0usize;
        for &vr in vrs {
            let v = self.variable(function, vr, family)?;
            self.check_settable(function, v)?;
            let Some(xs) = values.get(k..k + v.len()) else {
                return Err(self.wrong_set_count(function, family, vrs, values.len()));
            };
            for (i, &x) in xs.iter().enumerate() {
                check(self, v, i + 1, x)?;
            }
            k += v.len();
        }
        if k != values.len() {
            return Err(self.wrong_set_count(function, family, vrs, values.len()));
        }
        Ok(())
    }

    #[cold]
    #[inline(never)]
    fn wrong_set_count(&mut self, function: &str, family: Family, vrs: &[u32], n: usize) -> Status {
        let total: usize = vrs
            .iter()
            .filter_map(|&vr| self.description.variable(vr))
            .filter(|v| family.accepts(v.ty))
            .map(|v| v.len())
            .sum();
        self.wrong_count(function, vrs.len(), total, n)
    }

    /// The name of element `i` of `v` as a user writes it (`q[2]`, or the scalar's name).
    fn element_name(v: &Fmi3Variable, i: usize) -> String {
        match v.dimension {
            Some(_) => format!("{}[{i}]", v.name),
            None => v.name.clone(),
        }
    }

    /// All values are checked before any is stored, so a refused call changes nothing.
    pub fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        const F: &str = "fmi3SetFloat64";
        let d = self.description;
        let mut k = 0usize;
        for &vr in vrs {
            let a = d.access(vr);
            if a.ty != Some(Fmi3Type::Float64) || a.time {
                return self.wrong_reference(F, vr, Family::Float64, d.variable(vr));
            }
            let settable = match self.state {
                FmuState::Instantiated | FmuState::InitializationMode => a.settable_before_init,
                FmuState::StepMode | FmuState::EventMode => a.settable_after_init,
                FmuState::ContinuousTimeMode => a.settable_after_init && a.input,
                _ => false,
            };
            if !settable {
                let v = d.variable(vr).expect("a variable");
                return self.not_settable(F, v);
            }
            let len = a.len as usize;
            let Some(xs) = values.get(k..k + len) else {
                return self.wrong_set_count(F, Family::Float64, vrs, values.len());
            };
            for (i, &x) in xs.iter().enumerate() {
                if !(x.is_finite() && x >= a.min && x <= a.max) {
                    let v = d.variable(vr).expect("a variable");
                    return self.refuse_real(F, v, i + 1, x);
                }
            }
            k += len;
        }
        if k != values.len() {
            return self.wrong_set_count(F, Family::Float64, vrs, values.len());
        }
        let mut k = 0;
        for &vr in vrs {
            let elements = d.elements_of(d.access(vr));
            for (&e, &x) in elements.iter().zip(&values[k..k + elements.len()]) {
                self.values.reals[e as usize] = x;
            }
            k += elements.len();
        }
        if !vrs.is_empty() {
            self.outputs_current = false;
        }
        Status::Ok
    }

    #[cold]
    #[inline(never)]
    fn refuse_real(&mut self, function: &str, v: &Fmi3Variable, i: usize, x: f64) -> Status {
        let name = Self::element_name(v, i);
        if !x.is_finite() {
            return self.fail(function, &format!("{name} = {x} is not a finite number"));
        }
        self.fail(
            function,
            &format!(
                "{name} = {x} is outside its declared range [{}, {}]",
                v.min, v.max
            ),
        )
    }

    /// Int32 and Int64 (enumerations, whose values must be items of their type).
    pub fn set_integers<T: Copy + Into<i64>>(
        &mut self,
        function: &str,
        family: Family,
        vrs: &[u32],
        values: &[T],
    ) -> Status {
        let description = self.description;
        let checked = self.prepare_set(function, family, vrs, values, |inst, v, i, x| {
            let x: i64 = x.into();
            let fits = match v.ty {
                Fmi3Type::Enumeration(t) => {
                    let e = description
                        .base
                        .enumeration(t)
                        .expect("enumeration types are checked when the description is built");
                    i32::try_from(x).is_ok_and(|x| e.contains(x))
                }
                _ => i32::try_from(x).is_ok(),
            };
            if fits {
                Ok(())
            } else {
                Err(inst.refuse_integer(function, v, i, x))
            }
        });
        if let Err(s) = checked {
            return s;
        }
        let mut k = 0;
        for &vr in vrs {
            let v = self.description.variable(vr).expect("checked");
            for &e in &v.elements {
                let x: i64 = values[k].into();
                self.values.integers[e as usize] = x as i32;
                k += 1;
            }
        }
        if !vrs.is_empty() {
            self.outputs_current = false;
        }
        Status::Ok
    }

    #[cold]
    #[inline(never)]
    fn refuse_integer(&mut self, function: &str, v: &Fmi3Variable, i: usize, x: i64) -> Status {
        let name = Self::element_name(v, i);
        let message = match v.ty {
            Fmi3Type::Enumeration(t) => {
                let items: Vec<String> = self
                    .description
                    .base
                    .enumeration(t)
                    .map(|e| {
                        e.items
                            .iter()
                            .enumerate()
                            .map(|(i, (n, _))| format!("{}={n}", i + 1))
                            .collect()
                    })
                    .unwrap_or_default();
                format!("{name} = {x} is not an item of {t} ({})", items.join(", "))
            }
            _ => format!("{name} = {x} does not fit a 32-bit integer"),
        };
        self.fail(function, &message)
    }

    /// Any non-zero byte is true, as in C.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[u8]) -> Status {
        const F: &str = "fmi3SetBoolean";
        if let Err(s) = self.prepare_set(F, Family::Boolean, vrs, values, |_, _, _, _| Ok(())) {
            return s;
        }
        let mut k = 0;
        for &vr in vrs {
            let v = self.description.variable(vr).expect("checked");
            for &e in &v.elements {
                self.values.booleans[e as usize] = values[k] != 0;
                k += 1;
            }
        }
        if !vrs.is_empty() {
            self.outputs_current = false;
        }
        Status::Ok
    }

    /// A call of a type family no variable has: only the empty call succeeds.
    pub fn no_variables(&mut self, function: &str, vrs: &[u32], family: Family) -> Status {
        match vrs.first() {
            None => Status::Ok,
            Some(&vr) => match self.variable(function, vr, family) {
                Ok(_) => unreachable!("no variable is of this family"),
                Err(s) => s,
            },
        }
    }

    /// fmi3DoStep: returns the status and (terminateSimulation, lastSuccessfulTime).
    pub fn do_step(&mut self, point: f64, step: f64) -> (Status, bool, f64) {
        const F: &str = "fmi3DoStep";
        if self.discarded {
            let s = self.fail(
                F,
                &format!(
                    "the step from t = {} s was discarded (terminateSimulation); restore an FMU state, reset or terminate",
                    self.time
                ),
            );
            return (s, true, self.time);
        }
        if !point.is_finite() {
            let s = self.fail(
                F,
                &format!("currentCommunicationPoint {point} is not finite"),
            );
            return (s, false, self.time);
        }
        if !(step.is_finite() && step > 0.0) {
            let s = self.fail(
                F,
                &format!("communicationStepSize {step} is not a positive finite number"),
            );
            return (s, false, self.time);
        }
        // The FMI 2.0 layer's tolerance: masters that accumulate t += h drift by ulps.
        let tolerance = 1e-9 * self.time.abs().max(step).max(1.0);
        if (point - self.time).abs() > tolerance {
            let s = self.fail(
                F,
                &format!(
                    "currentCommunicationPoint {point} does not match the FMU's time {}",
                    self.time
                ),
            );
            return (s, false, self.time);
        }
        if let Some(stop) = self.stop_time {
            if point + step > stop + tolerance {
                let s = self.fail(
                    F,
                    &format!("the step to {} goes past stopTime {stop}", point + step),
                );
                return (s, false, self.time);
            }
        }
        if M::STEP_USES_OUTPUTS {
            if let Err(s) = self.refresh(F) {
                return (s, self.discarded, self.time);
            }
        }
        match self.model.do_step(point, step, &self.values, &self.logger) {
            Ok(()) => {
                self.time = point + step;
                self.outputs_current = false;
                (Status::Ok, false, self.time)
            }
            Err(e) => {
                let discard = e.failure == Failure::Discard;
                if discard {
                    self.discarded = true;
                }
                (self.model_failure(F, e), discard, self.time)
            }
        }
    }

    pub(crate) fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            magic: SNAPSHOT_MAGIC,
            token: &self.description.instantiation_token,
            state: self.state,
            values: self.values.clone(),
            model: self.model.clone(),
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            outputs_current: self.outputs_current,
            discarded: self.discarded,
            model_exchange: self.model_exchange,
        }
    }

    /// Whether a snapshot was taken in this instance's interface (a Model Exchange
    /// state holds modes a Co-Simulation instance does not have, and vice versa).
    pub(crate) fn same_interface(&self, s: &Snapshot<M>) -> bool {
        s.model_exchange == self.model_exchange
    }

    pub(crate) fn restore(&mut self, s: &Snapshot<M>) {
        self.state = s.state;
        self.values.clone_from(&s.values);
        self.model = s.model.clone();
        self.time = s.time;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.outputs_current = s.outputs_current;
        self.discarded = s.discarded;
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
            w.bool(s.outputs_current);
            w.bool(s.discarded);
            w.bool(s.model_exchange);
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
        let token = self.description.instantiation_token.as_bytes();
        let total = STATE_MAGIC.len() + 4 + 8 + 8 + token.len() + payload.len() + 8;
        let mut out = Vec::with_capacity(total);
        out.extend_from_slice(STATE_MAGIC);
        let mut w = Writer(&mut out);
        w.u32(STATE_FORMAT_VERSION);
        w.u64(total as u64);
        w.bytes(token);
        out.extend_from_slice(&payload);
        let sum = checksum(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        debug_assert_eq!(out.len(), total);
        out
    }

    /// Parses and checks serialized bytes as the FMI 2.0 layer does: header, token,
    /// sizes, every input and parameter as a set would check it, the model's own
    /// state, then the checksum.
    pub(crate) fn deserialize(&self, data: &[u8]) -> Result<Snapshot<M>, String> {
        if data.len() < STATE_MAGIC.len() || &data[..STATE_MAGIC.len()] != STATE_MAGIC {
            return Err("not an FMI 3.0 FMU state of this exporter (bad magic bytes)".into());
        }
        let mut r = Reader::new(&data[STATE_MAGIC.len()..]);
        let version = r.u32()?;
        if version != STATE_FORMAT_VERSION {
            return Err(format!(
                "state format version {version}, this FMU reads version {STATE_FORMAT_VERSION}"
            ));
        }
        let total = r.u64()?;
        if total != data.len() as u64 {
            return Err(format!(
                "state header says {total} bytes, {} were given",
                data.len()
            ));
        }
        let header = STATE_MAGIC.len() + 4 + 8;
        if data.len() < header + 8 {
            return Err(format!("truncated: {} bytes hold no checksum", data.len()));
        }
        let (body, sum) = data.split_at(data.len() - 8);
        let mut r = Reader::new(&body[header..]);
        let token = r.bytes()?;
        if token != self.description.instantiation_token.as_bytes() {
            return Err(format!(
                "state belongs to the FMU with instantiation token {}, not {}",
                String::from_utf8_lossy(token),
                self.description.instantiation_token
            ));
        }
        let state = r.u32()?;
        let state = FmuState::from_bits(state).ok_or(format!("invalid FMU state code {state}"))?;
        if state == FmuState::Fatal {
            return Err("no FMU state is ever taken in state 'Fatal'".into());
        }
        let time = r.f64()?;
        let start_time = r.f64()?;
        let has_stop = r.bool()?;
        let stop = r.f64()?;
        let outputs_current = r.bool()?;
        let discarded = r.bool()?;
        let model_exchange = r.bool()?;
        if model_exchange != self.model_exchange {
            return Err(format!(
                "the state was taken in {}, this instance runs {}",
                interface_name(model_exchange),
                interface_name(self.model_exchange)
            ));
        }
        let valid_here = if model_exchange {
            !matches!(state, FmuState::StepMode)
        } else {
            !matches!(state, FmuState::EventMode | FmuState::ContinuousTimeMode)
        };
        if !valid_here {
            return Err(format!(
                "state '{}' does not exist in {}",
                state.name(),
                interface_name(model_exchange)
            ));
        }
        let start = &self.description.base.start_values;
        let mut values = start.clone();
        let n = r.u64()?;
        if n != start.reals.len() as u64 {
            return Err(format!(
                "state has {n} Float64 values, this FMU {}",
                start.reals.len()
            ));
        }
        r.f64_into(&mut values.reals)?;
        let n = r.u64()?;
        if n != start.integers.len() as u64 {
            return Err(format!(
                "state has {n} integer values, this FMU {}",
                start.integers.len()
            ));
        }
        for x in values.integers.iter_mut() {
            *x = r.i32()?;
        }
        let n = r.u64()?;
        if n != start.booleans.len() as u64 {
            return Err(format!(
                "state has {n} Boolean values, this FMU {}",
                start.booleans.len()
            ));
        }
        for x in values.booleans.iter_mut() {
            *x = r.bool()?;
        }
        let model_bytes = r.bytes()?;
        r.finish()?;
        let base = &self.description.base;
        for v in &base.definition.variables {
            let vr = v.value_reference as usize;
            if v.is_computed() {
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
                    if !base.enumeration(t).is_some_and(|e| e.contains(x)) {
                        return Err(format!("{} = {x} is not an item of {t}", v.name));
                    }
                }
                VarType::Integer | VarType::Boolean => {}
            }
        }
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
            token: &self.description.instantiation_token,
            state,
            values,
            model,
            time,
            start_time,
            stop_time: has_stop.then_some(stop),
            outputs_current,
            discarded,
            model_exchange,
        })
    }
}

fn interface_name(model_exchange: bool) -> &'static str {
    if model_exchange {
        "Model Exchange"
    } else {
        "Co-Simulation"
    }
}

/// The get/set function families of FMI 3.0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    /// fmi3GetInt64/fmi3SetInt64: Int64 variables and enumerations.
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Clock,
}

impl Family {
    fn accepts(self, ty: Fmi3Type) -> bool {
        matches!(
            (self, ty),
            (Family::Float64, Fmi3Type::Float64)
                | (Family::Int32, Fmi3Type::Int32)
                | (Family::Int64, Fmi3Type::Enumeration(_))
                | (Family::Boolean, Fmi3Type::Boolean)
        )
    }
    fn name(self) -> &'static str {
        match self {
            Family::Float32 => "Float32",
            Family::Float64 => "Float64",
            Family::Int8 => "Int8",
            Family::UInt8 => "UInt8",
            Family::Int16 => "Int16",
            Family::UInt16 => "UInt16",
            Family::Int32 => "Int32",
            Family::UInt32 => "UInt32",
            Family::Int64 => "Int64 and Enumeration",
            Family::UInt64 => "UInt64",
            Family::Boolean => "Boolean",
            Family::String => "String",
            Family::Binary => "Binary",
            Family::Clock => "Clock",
        }
    }
}

fn type_name(ty: Fmi3Type) -> &'static str {
    match ty {
        Fmi3Type::Float64 => "Float64",
        Fmi3Type::Int32 => "Int32",
        Fmi3Type::Boolean => "Boolean",
        Fmi3Type::Enumeration(_) => "Enumeration, read and written with fmi3GetInt64/fmi3SetInt64",
    }
}

/// Every output group of `model` (until the FMI 3.0 layer computes them lazily, group
/// by group, as the FMI 2.0 layer does).
pub(crate) fn calculate_all<M: Model>(
    model: &mut M,
    groups: usize,
    time: f64,
    values: &mut fmi2_export::Values,
    logger: &fmi2_export::Logger,
) -> Result<(), fmi2_export::ModelError> {
    for group in 0..groups {
        model.calculate_outputs(group, time, values, logger)?;
    }
    Ok(())
}
