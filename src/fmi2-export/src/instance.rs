//! One FMU instance: the FMI 2.0 state machines (Co-Simulation; Model Exchange, whose
//! own calls are in [`crate::me`]), argument checks and value storage around a [`Model`].

use crate::description::Description;
use fmi_export::boundary::Guarded;
use fmi_export::core::Core;
use fmi_export::envelope::Envelope;
use fmi_export::fmu_state::{SavesState, StateNames};
use fmi_export::session::{interface_mismatch, interface_name, Session, Snapshot, StateMachine};
use fmi_export::value_table::{continuous_input, settable_states, Calls, Hot, ValueTable, FLOAT64};
use fmi_export::Access;
use fmi_model::state::Writer;
use fmi_model::{Logger, Model, Store, Values, VarType, Variable};

fmi_export::state_machine! {
    /// The states of the FMI 2.0 state machines (Co-Simulation, 4.2.4; Model Exchange,
    /// 3.2.3). A Co-Simulation instance never reaches event or continuous-time mode, a
    /// Model Exchange instance never a step state. The bits are the serialized codes.
    pub enum FmuState: "the FMI 2.0 calling sequence",
    stepping StepComplete, discarded StepFailed,
    computing [StepComplete, EventMode, ContinuousTimeMode, Terminated]
    {
        Instantiated = 1 "instantiated",
        InitializationMode = 2 "initialization mode",
        StepComplete = 4 "step complete",
        StepFailed = 8 "step failed",
        StepCanceled = 16 "step canceled",
        Terminated = 32 "terminated",
        Error = 64 "error",
        Fatal = 128 "fatal",
        /// Model Exchange only.
        EventMode = 256 "event mode",
        ContinuousTimeMode = 512 "continuous-time mode",
    }
}

/// Allowed states per function (FMI 2.0, the tables of sections 4.2.4 for
/// Co-Simulation and 3.2.3 for Model Exchange).
pub mod mask {
    use super::FmuState::{self, *};
    const fn m(states: &[FmuState]) -> u32 {
        FmuState::mask(states)
    }
    /// Every state but fatal.
    pub const SET_DEBUG_LOGGING: u32 = FmuState::ALL & !(Fatal as u32);
    pub const SETUP_EXPERIMENT: u32 = m(&[Instantiated]);
    pub const ENTER_INITIALIZATION_MODE: u32 = m(&[Instantiated]);
    pub const EXIT_INITIALIZATION_MODE: u32 = m(&[InitializationMode]);
    /// After initialization, until terminated (not in error).
    pub const TERMINATE: u32 = GET & !m(&[InitializationMode, Terminated, Error]);
    pub const RESET: u32 = SET_DEBUG_LOGGING;
    /// From initialization mode on, also after an error.
    pub const GET: u32 = SET_DEBUG_LOGGING & !(Instantiated as u32);
    /// In continuous-time mode only continuous inputs (checked per variable).
    pub const SET: u32 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        EventMode,
        ContinuousTimeMode,
    ]);
    pub const FMU_STATE: u32 = SET_DEBUG_LOGGING;
    pub const DIRECTIONAL_DERIVATIVE: u32 = GET;
    pub const SET_INPUT_DERIVATIVES: u32 = m(&[Instantiated, InitializationMode, StepComplete]);
    pub const GET_OUTPUT_DERIVATIVES: u32 =
        m(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]);
    pub const DO_STEP: u32 = m(&[StepComplete]);
    /// fmi2CancelStep is only allowed while an asynchronous step is pending, which
    /// never happens here.
    pub const CANCEL_STEP: u32 = 0;
    pub const GET_STATUS: u32 = m(&[StepComplete, StepFailed, StepCanceled, Terminated]);
    // Model Exchange (section 3.2.3).
    pub const ENTER_EVENT_MODE: u32 = m(&[EventMode, ContinuousTimeMode]);
    pub const NEW_DISCRETE_STATES: u32 = m(&[EventMode]);
    pub const ENTER_CONTINUOUS_TIME_MODE: u32 = m(&[EventMode]);
    pub const COMPLETED_INTEGRATOR_STEP: u32 = m(&[ContinuousTimeMode]);
    pub const SET_TIME: u32 = m(&[EventMode, ContinuousTimeMode]);
    pub const SET_CONTINUOUS_STATES: u32 = m(&[ContinuousTimeMode]);
    /// Model Exchange's states from initialization mode on, also after an error.
    pub const GET_EVENT_INDICATORS: u32 = GET & !m(&[StepComplete, StepFailed, StepCanceled]);
    pub const GET_CONTINUOUS_STATES: u32 = GET_EVENT_INDICATORS;
    pub const GET_DERIVATIVES: u32 = GET_EVENT_INDICATORS & !(InitializationMode as u32);
    pub const GET_NOMINALS: u32 = GET_DERIVATIVES | Instantiated as u32;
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

pub use fmi_export::boundary::Status;

pub(crate) const INSTANCE_MAGIC: u64 = 0x464d_4932_494e_5354; // "FMI2INST"

/// What an FMU state of an instance holds (behind the header of
/// [`fmi_export::fmu_state::Saved`], shared with the FMI 3.0 layer).
pub type Saved<M> = Snapshot<M, FmuState>;

const SAVED_MAGIC: u64 = 0x464d_4932_5354_4154; // "FMI2STAT"

#[repr(C)]
pub struct Instance<M: Model> {
    pub(crate) magic: u64,
    /// The model type, checked with the magic: a component pointer of another FMU
    /// loaded in the same process (whose instances share the magic) is refused.
    pub(crate) model_type: std::any::TypeId,
    pub(crate) description: &'static Description,
    /// Logger, state, values, model, time and interface (shared with the FMI 3.0 layer).
    pub(crate) session: Session<M, FmuState>,
    /// What the hot gets and sets check of each Real and Boolean value reference
    /// ([`fmi_export::value_table`], shared with the FMI 3.0 layer), by [`Hot::CALL`].
    pub(crate) tables: [ValueTable; 2],
    /// The last checked references of the hot gets and sets.
    pub(crate) calls: Calls,
}

fmi_export::impl_guarded!(Instance, FmuState);

impl<M: Model> Instance<M> {
    pub fn new(description: &'static Description, logger: Logger) -> Self {
        Self::with_interface(description, logger, false)
    }

    /// An instance for Model Exchange: initialization leads to event mode.
    pub fn new_model_exchange(description: &'static Description, logger: Logger) -> Self {
        Self::with_interface(description, logger, true)
    }

    fn with_interface(description: &'static Description, logger: Logger, me: bool) -> Self {
        Instance {
            magic: INSTANCE_MAGIC,
            model_type: std::any::TypeId::of::<M>(),
            description,
            session: Session::new(description, logger, me),
            tables: [Store::Real, Store::Boolean]
                .map(|store| ValueTable::of_store::<FmuState>(description, store)),
            calls: Calls::default(),
        }
    }

    pub fn is_model_exchange(&self) -> bool {
        self.session.model_exchange
    }

    pub fn state(&self) -> FmuState {
        self.session.state
    }
    pub fn time(&self) -> f64 {
        self.session.core.time
    }
    pub fn values(&self) -> &Values {
        &self.session.core.values
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        match self.session.core.setup(tolerance, start_time, stop_time) {
            Ok(()) => Status::Ok,
            Err(message) => self.fail("fmi2SetupExperiment", &message),
        }
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.session.enter_initialization_mode()
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        self.session
            .exit_initialization_mode("fmi2ExitInitializationMode")
    }

    pub fn terminate(&mut self) -> Status {
        self.session.terminate()
    }

    pub fn reset(&mut self) -> Status {
        self.session.reset(self.description)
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
        self.session.refresh(function, needs)
    }

    /// References checked by the last call go the short way
    /// ([`Session::get_remembered`]), others are checked in full and remembered.
    #[inline(always)]
    fn get_hot<T: Hot>(
        &mut self,
        function: &str,
        store: Store,
        vrs: &[u32],
        out: &mut [T],
    ) -> Status {
        if let Some(s) = self.session.get_remembered(function, &self.calls, vrs, out) {
            return s;
        }
        if let Err(s) = self.prepare_get(function, store, vrs) {
            return s;
        }
        let values = T::store(&self.session.core.values);
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = T::read(values[vr as usize]);
        }
        self.calls.remember_get::<T>(&self.tables[T::CALL], vrs);
        Status::Ok
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        self.get_hot("fmi2GetReal", Store::Real, vrs, out)
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        if let Err(s) = self.prepare_get("fmi2GetInteger", Store::Integer, vrs) {
            return s;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = self.session.core.values.integers[vr as usize];
        }
        Status::Ok
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        self.get_hot("fmi2GetBoolean", Store::Boolean, vrs, out)
    }

    /// The access entry of `vr` if it may be set now, its effect added to `effect`.
    /// Inlined into each set's loop over its value references (a call per value
    /// reference costs the FMI 2.0 loop about 290 instructions a step).
    #[inline(always)]
    fn settable(
        &mut self,
        function: &str,
        store: Store,
        vr: u32,
        effect: &mut Effect,
    ) -> Result<&'static Access, Status> {
        let a = self.access(function, store, vr)?;
        effect.add(a);
        self.check_settable(function, a)?;
        Ok(a)
    }

    /// Checks that the variable may be set now.
    #[inline]
    fn check_settable(&mut self, function: &str, a: &Access) -> Result<(), Status> {
        let states = settable_states::<FmuState>(
            a.settable_before_init,
            a.settable_after_init,
            continuous_input(self.variable_of(a)),
        );
        if states & self.session.state.bits() != 0 {
            Ok(())
        } else {
            Err(self.not_settable(function, self.variable_of(a)))
        }
    }

    #[cold]
    #[inline(never)]
    fn not_settable(&mut self, function: &str, v: &Variable) -> Status {
        let state = self.session.state.name();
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
    /// References checked by the last call go the short way
    /// ([`Session::set_remembered`]), others are checked in full and remembered.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        const F: &str = "fmi2SetReal";
        if self.set_remembered(vrs, values) {
            return Status::Ok;
        }
        let mut effect = Effect::default();
        for (&vr, &x) in vrs.iter().zip(values) {
            let a = match self.settable(F, Store::Real, vr, &mut effect) {
                Ok(a) => a,
                Err(s) => return s,
            };
            if !(x.is_finite() && x >= a.min && x <= a.max) {
                return self.refuse_real(F, self.variable_of(a), x);
            }
        }
        self.commit_hot(F, effect, vrs, values)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        const F: &str = "fmi2SetInteger";
        let mut effect = Effect::default();
        for (&vr, &x) in vrs.iter().zip(values) {
            let a = match self.settable(F, Store::Integer, vr, &mut effect) {
                Ok(a) => a,
                Err(s) => return s,
            };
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
        if self.set_remembered(vrs, values) {
            return Status::Ok;
        }
        let mut effect = Effect::default();
        for &vr in vrs {
            if let Err(s) = self.settable(F, Store::Boolean, vr, &mut effect) {
                return s;
            }
        }
        self.commit_hot(F, effect, vrs, values)
    }

    /// The short way of a hot set ([`Session::set_remembered`]; FMI 2.0's tables are
    /// of family [`FLOAT64`], index 0).
    #[inline(always)]
    fn set_remembered<T: Hot>(&mut self, vrs: &[u32], values: &[T]) -> bool {
        (self.session).set_remembered(&self.calls, FLOAT64, vrs, values)
    }

    /// [`Self::commit`] for a hot set, whose references are remembered when it succeeds.
    #[inline(always)]
    fn commit_hot<T: Hot>(
        &mut self,
        function: &str,
        effect: Effect,
        vrs: &[u32],
        values: &[T],
    ) -> Status {
        let status = self.commit(function, effect, vrs, |k| values[k].write(), T::store_mut);
        if status == Status::Ok {
            self.calls.remember_set::<T>(&self.tables[T::CALL], vrs);
        }
        status
    }

    /// Stores checked values ([`Session::commit`]).
    #[inline]
    fn commit<T: Copy>(
        &mut self,
        function: &str,
        effect: Effect,
        vrs: &[u32],
        value: impl Fn(usize) -> T,
        slot: impl Fn(&mut Values) -> &mut Vec<T>,
    ) -> Status {
        let writes = vrs
            .iter()
            .enumerate()
            .map(|(k, &vr)| (vr as usize, value(k)));
        self.session
            .commit(function, effect.invalidates, effect.tunes, writes, slot)
    }

    pub fn do_step(&mut self, point: f64, step: f64) -> Status {
        self.session.step("fmi2DoStep", point, step)
    }

    pub fn last_successful_time(&self) -> f64 {
        self.session.core.time
    }
    pub fn terminated(&self) -> bool {
        self.session.core.halted
    }
}

/// FMU state get/set/serialize ([`fmi_export::fmu_state`], shared with the FMI 3.0 layer):
/// what a state holds and its serialized form (format 3).
impl<M: Model> SavesState for Instance<M> {
    type State = Saved<M>;
    const MAGIC: u64 = SAVED_MAGIC;
    const NAMES: StateNames = StateNames {
        pointer: "FMUstate",
        get: "fmi2GetFMUstate",
        identity: "GUID",
    };

    fn identity(&self) -> &'static str {
        &self.description.guid
    }
    fn add_user(&self) {
        self.description.add_user();
    }
    fn remove_user(&self) {
        self.description.remove_user();
    }

    fn save(&self) -> Saved<M> {
        self.session.save()
    }
    fn restore(&mut self, s: &Saved<M>) -> Result<(), String> {
        self.session.restore(s)
    }

    /// Format 3: the state code (with [`MODEL_EXCHANGE_BIT`] for a Model Exchange
    /// instance, so a Co-Simulation state is what it always was), then the core's
    /// payload ([`Core::write`]).
    fn serialize(&self, s: &Saved<M>) -> Vec<u8> {
        let mut payload = Vec::with_capacity(1024);
        let mut w = Writer(&mut payload);
        w.u32(
            s.state as u32
                | if s.model_exchange {
                    MODEL_EXCHANGE_BIT
                } else {
                    0
                },
        );
        s.core.write(&mut w);
        FMI2_ENVELOPE.seal(&self.description.guid, &payload)
    }

    fn deserialize(&self, data: &[u8]) -> Result<Saved<M>, String> {
        let mut opened = FMI2_ENVELOPE.open(data, &self.description.guid)?;
        let r = &mut opened.payload;
        let code = r.u32()?;
        let model_exchange = code & MODEL_EXCHANGE_BIT != 0;
        if model_exchange != self.session.model_exchange {
            return Err(interface_mismatch(
                model_exchange,
                self.session.model_exchange,
            ));
        }
        let state = code & !MODEL_EXCHANGE_BIT;
        let state = FmuState::from_bits(state).ok_or(format!("invalid FMU state code {code}"))?;
        let me_only = matches!(state, FmuState::EventMode | FmuState::ContinuousTimeMode);
        let cs_only = matches!(
            state,
            FmuState::StepComplete | FmuState::StepFailed | FmuState::StepCanceled
        );
        if (me_only && !model_exchange) || (cs_only && model_exchange) {
            return Err(format!(
                "state '{}' is not a state of {}",
                state.name(),
                interface_name(model_exchange)
            ));
        }
        // fmi2GetFMUstate is not allowed in the fatal state and no step is ever
        // pending: a state claiming either was not made by us (and a restored
        // 'fatal' would leave the instance good for nothing but fmi2FreeInstance).
        if matches!(state, FmuState::Fatal | FmuState::StepCanceled) {
            return Err(format!(
                "no FMU state is ever taken in state '{}'",
                state.name()
            ));
        }
        let initialized = !matches!(state, FmuState::Instantiated | FmuState::InitializationMode);
        let core = Core::read(
            r,
            self.description,
            initialized,
            ["Reals", "Integers", "Booleans"],
        )?;
        opened.verify()?;
        Ok(Saved {
            state,
            core,
            model_exchange,
        })
    }
}

/// The serialized state's format. Increment when the layout of the payload changes.
/// Version 2 added the checksum; version 3 replaced the one "outputs current" flag by
/// the stale output groups (u64), and its values carry the tunable parameters as tuned.
pub const FORMAT_VERSION: u32 = 3;
pub const MAGIC: &[u8; 8] = b"FMI2STAT";

/// The FMI 2.0 layer's envelope.
pub const FMI2_ENVELOPE: Envelope = Envelope {
    magic: MAGIC,
    version: FORMAT_VERSION,
    identity_name: "GUID",
    kind: "FMU state",
};

/// Set in a serialized state's code when it was taken from a Model Exchange instance.
pub const MODEL_EXCHANGE_BIT: u32 = 1 << 16;
