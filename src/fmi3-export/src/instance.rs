//! One FMI 3.0 Co-Simulation instance: the calling sequence, argument checks and
//! value storage around an [`fmi2_export::Model`], the same model the FMI 2.0 layer
//! drives (same calls, same arithmetic).

use crate::description::{Fmi3Description, Fmi3Type, Fmi3Variable, TIME_VALUE_REFERENCE};
use fmi2_export::boundary::Guarded;
use fmi2_export::core::{Compute, Core, StepFailure, StepRefusal};
use fmi2_export::logger::Logger;
use fmi2_export::state::{Envelope, Writer};
use fmi2_export::{Model, Values};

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

pub use fmi2_export::boundary::Status;

pub(crate) const INSTANCE_MAGIC: u64 = 0x464d_4933_494e_5354; // "FMI3INST"
pub(crate) const SNAPSHOT_MAGIC: u64 = 0x464d_4933_5354_4154; // "FMI3STAT"

/// The serialized state: magic, format version, total size, instantiation token,
/// payload, FNV-1a checksum; the FMI 2.0 layer's envelope
/// ([`fmi2_export::state::Envelope`]). Version 2: the payload is the state code, the
/// interface, then the shared core's (stale output groups as in FMI 2.0 format 3).
pub const STATE_MAGIC: &[u8; 8] = b"FMI3STAT";
pub const STATE_FORMAT_VERSION: u32 = 2;
const ENVELOPE: Envelope = Envelope {
    magic: STATE_MAGIC,
    version: STATE_FORMAT_VERSION,
    identity_name: "instantiation token",
    kind: "FMI 3.0 FMU state",
};

/// Everything that makes up the state of an instance, for FMU state get/set.
/// `repr(C)` with `magic` and `token` first, the same offsets for every model, so
/// that another FMU's state is recognized as foreign before it is read.
#[derive(Clone)]
#[repr(C)]
pub(crate) struct Snapshot<M> {
    pub magic: u64,
    pub token: &'static str,
    state: FmuState,
    core: Core<M>,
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
    /// Values, model, time and stale output groups, shared with the FMI 2.0 layer
    /// (`fmi2_export::core`). `core.halted` is set when a step was discarded: the
    /// model cannot go on from this point, fmi3DoStep answered terminateSimulation.
    pub(crate) core: Core<M>,
    /// Instantiated for Model Exchange (else Co-Simulation).
    pub(crate) model_exchange: bool,
}

fmi2_export::impl_guarded!(Instance, FmuState, "the FMI 3.0 state machines");

impl<M: Model> Instance<M> {
    pub fn new(description: &'static Fmi3Description, logger: Logger) -> Self {
        Instance {
            magic: INSTANCE_MAGIC,
            model_type: std::any::TypeId::of::<M>(),
            description,
            logger,
            state: FmuState::Instantiated,
            core: Core::new(&description.base),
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
        self.core.time
    }
    pub fn logger(&self) -> &Logger {
        &self.logger
    }
    pub fn logger_mut(&mut self) -> &mut Logger {
        &mut self.logger
    }

    /// fmi3EnterInitializationMode carries FMI 2.0's fmi2SetupExperiment arguments.
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        if let Err(message) = self.core.setup(tolerance, start_time, stop_time) {
            return self.fail("fmi3EnterInitializationMode", &message);
        }
        self.state = FmuState::InitializationMode;
        Status::Ok
    }

    /// The outputs are computed when read (or before the first step when it uses
    /// them), as in the FMI 2.0 layer.
    pub fn exit_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi3ExitInitializationMode";
        if let Err(e) = self.core.initialize(&self.logger) {
            return self.fail(F, &e.message);
        }
        self.state = if self.model_exchange {
            FmuState::EventMode
        } else {
            FmuState::StepMode
        };
        Status::Ok
    }

    /// The model and its time stay as they were: a read after fmi3Terminate computes
    /// what a read just before it would have (the final values), also for outputs
    /// never read during the run.
    pub fn terminate(&mut self) -> Status {
        self.state = FmuState::Terminated;
        Status::Ok
    }

    pub fn reset(&mut self) -> Status {
        self.core.reset(&self.description.base);
        self.state = FmuState::Instantiated;
        Status::Ok
    }

    /// What a read may compute in the current state.
    fn compute(&self) -> Compute {
        match self.state {
            FmuState::InitializationMode => Compute::Initialize,
            FmuState::StepMode
            | FmuState::EventMode
            | FmuState::ContinuousTimeMode
            | FmuState::Terminated
                if !self.core.halted =>
            {
                Compute::Current
            }
            _ => Compute::Nothing,
        }
    }

    /// Brings the output groups in `needs` up to date where the state allows
    /// computing ([`Core::refresh`]); a group that cannot be computed answers with the
    /// model's refusal, the state of the instance unchanged (other groups can still be
    /// read, a step that needs the group fails on its own).
    #[inline]
    pub(crate) fn refresh(&mut self, function: &str, needs: u64) -> Result<(), Status> {
        let compute = self.compute();
        match self.core.refresh(needs, compute, &self.logger) {
            Ok(()) => Ok(()),
            Err(e) => Err(self.model_failure(function, e)),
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
        let mut needs = 0;
        let mut total = 0usize;
        for &vr in vrs {
            if family == Family::Float64 && vr == TIME_VALUE_REFERENCE {
                total += 1;
                continue;
            }
            let v = self.variable(function, vr, family)?;
            computed |= v.computed;
            needs |= self.description.access(vr).needs;
            total += v.len();
        }
        if total != n_values {
            return Err(self.wrong_count(function, vrs.len(), total, n_values));
        }
        if computed {
            if self.state == FmuState::Instantiated {
                return Err(self.not_computed_yet(function, vrs));
            }
            self.refresh(function, needs)?;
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
        let mut needs = 0;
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
            needs |= a.needs;
        }
        if total != n_values {
            return Err(self.wrong_count(function, vrs.len(), total, n_values));
        }
        if computed {
            if self.state == FmuState::Instantiated {
                return Err(self.not_computed_yet(function, vrs));
            }
            self.refresh(function, needs)?;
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
                out[k] = self.core.time;
                k += 1;
                continue;
            }
            let elements = d.elements_of(a);
            for (o, &e) in out[k..k + elements.len()].iter_mut().zip(elements) {
                *o = self.core.values.reals[e as usize];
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
                out[k] = T::from(self.core.values.integers[e as usize]);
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
                *o = self.core.values.booleans[e as usize] as u8;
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
        let (mut invalidates, mut tunes) = (0, false);
        for &vr in vrs {
            let a = d.access(vr);
            invalidates |= a.invalidates;
            tunes |= a.tunable;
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
        let writes = vrs
            .iter()
            .flat_map(|&vr| d.elements_of(d.access(vr)))
            .zip(values)
            .map(|(&e, &x)| (e as usize, x));
        self.commit(F, (invalidates, tunes), writes, |v| &mut v.reals)
    }

    /// The output groups a set of `vrs` makes stale, and whether it tunes a parameter.
    fn effect(&self, vrs: &[u32]) -> (u64, bool) {
        vrs.iter().fold((0, false), |(invalidates, tunes), &vr| {
            let a = self.description.access(vr);
            (invalidates | a.invalidates, tunes | a.tunable)
        })
    }

    /// Stores checked values and marks the output groups that depend on them stale
    /// ([`Core::commit`]). Tunable parameters set in Step Mode or Event Mode are handed
    /// to [`Model::tune`] first; when it refuses them, the old values are put back,
    /// nothing changed and the call answers fmi3Error with the model's message, the
    /// instance staying in its mode (the previous values remain in force).
    #[inline]
    fn commit<T: Copy>(
        &mut self,
        function: &str,
        (invalidates, tunes): (u64, bool),
        writes: impl Iterator<Item = (usize, T)> + Clone,
        slot: impl Fn(&mut Values) -> &mut Vec<T>,
    ) -> Status {
        let tunes = tunes && matches!(self.state, FmuState::StepMode | FmuState::EventMode);
        match self
            .core
            .commit(tunes, invalidates, writes, slot, &self.logger)
        {
            Ok(()) => Status::Ok,
            Err(e) => self.refuse_tuning(function, &e.message),
        }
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
        let d = self.description;
        let writes = vrs
            .iter()
            .flat_map(|&vr| d.elements_of(d.access(vr)))
            .zip(values)
            .map(|(&e, &x)| (e as usize, x.into() as i32));
        self.commit(function, self.effect(vrs), writes, |v| &mut v.integers)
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
        let d = self.description;
        let writes = vrs
            .iter()
            .flat_map(|&vr| d.elements_of(d.access(vr)))
            .zip(values)
            .map(|(&e, &x)| (e as usize, x != 0));
        self.commit(F, self.effect(vrs), writes, |v| &mut v.booleans)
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
        if self.core.halted {
            let s = self.fail(
                F,
                &format!(
                    "the step from t = {} s was discarded (terminateSimulation); restore an FMU state, reset or terminate",
                    self.core.time
                ),
            );
            return (s, true, self.core.time);
        }
        let status = match self.core.step(point, step, &self.logger) {
            Ok(()) => Status::Ok,
            Err(StepFailure::Refused(r)) => self.step_refused(&r, point, step),
            Err(StepFailure::Model(e)) => self.model_failure(F, e),
        };
        (status, self.core.halted, self.core.time)
    }

    #[cold]
    #[inline(never)]
    fn step_refused(&mut self, r: &StepRefusal, point: f64, step: f64) -> Status {
        self.fail("fmi3DoStep", &r.message(point, step))
    }

    pub(crate) fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            magic: SNAPSHOT_MAGIC,
            token: &self.description.instantiation_token,
            state: self.state,
            core: self.core.clone(),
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
        self.core.clone_from(&s.core);
    }

    /// The state code, the interface, then the core's payload ([`Core::write`]).
    pub(crate) fn serialize(&self, s: &Snapshot<M>) -> Vec<u8> {
        let mut payload = Vec::with_capacity(1024);
        let mut w = Writer(&mut payload);
        w.u32(s.state as u32);
        w.bool(s.model_exchange);
        s.core.write(&mut w);
        ENVELOPE.seal(&self.description.instantiation_token, &payload)
    }

    /// Parses and checks serialized bytes as the FMI 2.0 layer does: header, token,
    /// sizes, every input and parameter as a set would check it, the model's own
    /// state, then the checksum.
    pub(crate) fn deserialize(&self, data: &[u8]) -> Result<Snapshot<M>, String> {
        let mut opened = ENVELOPE.open(data, &self.description.instantiation_token)?;
        let r = &mut opened.payload;
        let state = r.u32()?;
        let state = FmuState::from_bits(state).ok_or(format!("invalid FMU state code {state}"))?;
        if state == FmuState::Fatal {
            return Err("no FMU state is ever taken in state 'Fatal'".into());
        }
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
        let initialized = !matches!(state, FmuState::Instantiated | FmuState::InitializationMode);
        let core = Core::read(
            r,
            &self.description.base,
            initialized,
            ["Float64 values", "integer values", "Boolean values"],
        )?;
        opened.verify()?;
        Ok(Snapshot {
            magic: SNAPSHOT_MAGIC,
            token: &self.description.instantiation_token,
            state,
            core,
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
