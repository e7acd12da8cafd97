//! What an instance does whatever the FMI version, written once for the FMI 2.0 layer
//! (`fmi2-export`) and the FMI 3.0 layer (`fmi3-export`): a [`Session`] holds
//! the logger, the state machine's state, the [`Core`] (values, model, time, output
//! groups) and the interface (Model Exchange or Co-Simulation), and makes the
//! transitions both state machines share (initialization, terminate, reset, Event and
//! Continuous-Time Mode), the refreshes a read needs, the outcome of a step, the FMU
//! state it saves and restores, and the Model Exchange bookkeeping of the continuous
//! states (the time, the state vector, its derivatives and nominals).
//!
//! Each version keeps what is its own: the states and their names ([`StateMachine`],
//! stamped out by [`crate::state_machine!`]), the masks of its functions, the C ABI, its
//! value references and the serialized form of its FMU state. The instance types of
//! both versions are a C-ABI prefix (magic number, model type), the version's
//! description and a `Session`.

use crate::boundary::{Guarded, Status};
use crate::core::{Compute, Core, StepFailure};
use crate::description::Description;
use fmi_model::logger::Logger;
use fmi_model::variables::Values;
use fmi_model::{ContinuousModel, Failure, Model};

/// A version's state machine: one bit per state (so that a function's allowed states
/// are one mask), with the states the shared transitions go to. The variants
/// `Instantiated`, `InitializationMode`, `EventMode`, `ContinuousTimeMode`,
/// `Terminated`, `Error` and `Fatal` exist in both versions.
pub trait StateMachine: Copy + Eq + std::fmt::Debug + 'static {
    /// How the refusal of a call out of sequence names the rules.
    const SEQUENCE: &'static str;
    const INSTANTIATED: Self;
    const INITIALIZATION_MODE: Self;
    /// Where Co-Simulation goes after initialization: step complete (2.0), Step Mode (3.0).
    const STEPPING: Self;
    /// Where a discarded step leaves Co-Simulation: step failed (2.0), Step Mode with
    /// terminateSimulation (3.0).
    const DISCARDED: Self;
    const EVENT_MODE: Self;
    const CONTINUOUS_TIME_MODE: Self;
    const TERMINATED: Self;
    const ERROR: Self;
    const FATAL: Self;
    /// The states in which a read computes what is stale from the model as it stands
    /// (unless a step was discarded: [`Core::halted`]).
    const COMPUTING: u32;
    fn bits(self) -> u32;
    fn name(self) -> &'static str;
    fn from_bits(bits: u32) -> Option<Self>;
}

/// A version's state machine enum, one bit per state in declaration order, and its
/// [`StateMachine`]: `state_machine! { pub enum FmuState: "the FMI 2.0 calling
/// sequence", stepping StepComplete, discarded StepFailed, computing [StepComplete,
/// ...] { Instantiated = 1 "instantiated", ... } }`.
#[doc(hidden)]
#[macro_export]
macro_rules! state_machine {
    (
        $(#[$meta:meta])*
        pub enum $name:ident: $sequence:literal,
        stepping $stepping:ident, discarded $discarded:ident,
        computing [$($computing:ident),*]
        { $($(#[$vmeta:meta])* $variant:ident = $bits:literal $text:literal,)* }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[repr(u32)]
        pub enum $name {
            $($(#[$vmeta])* $variant = $bits,)*
        }

        impl $name {
            /// Every state.
            pub const ALL: u32 = $name::mask(&[$($name::$variant),*]);
            /// The mask of `states` (a function's allowed states).
            pub const fn mask(states: &[$name]) -> u32 {
                let mut bits = 0;
                let mut i = 0;
                while i < states.len() {
                    bits |= states[i] as u32;
                    i += 1;
                }
                bits
            }
            pub fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)*
                }
            }
        }

        impl $crate::session::StateMachine for $name {
            const SEQUENCE: &'static str = $sequence;
            const INSTANTIATED: Self = $name::Instantiated;
            const INITIALIZATION_MODE: Self = $name::InitializationMode;
            const STEPPING: Self = $name::$stepping;
            const DISCARDED: Self = $name::$discarded;
            const EVENT_MODE: Self = $name::EventMode;
            const CONTINUOUS_TIME_MODE: Self = $name::ContinuousTimeMode;
            const TERMINATED: Self = $name::Terminated;
            const ERROR: Self = $name::Error;
            const FATAL: Self = $name::Fatal;
            const COMPUTING: u32 = $name::mask(&[$($name::$computing),*]);
            #[inline]
            fn bits(self) -> u32 {
                self as u32
            }
            fn name(self) -> &'static str {
                $name::name(self)
            }
            fn from_bits(bits: u32) -> Option<Self> {
                [$($name::$variant),*].into_iter().find(|s| *s as u32 == bits)
            }
        }
    };
}

/// The version-neutral part of an instance.
pub struct Session<M, S> {
    pub logger: Logger,
    pub state: S,
    /// Values, model, time and stale output groups; `core.halted` is set when a step
    /// was discarded.
    pub core: Core<M>,
    /// Instantiated for Model Exchange, else Co-Simulation.
    pub model_exchange: bool,
}

/// What an FMU state of a session holds (behind the header of
/// [`crate::fmu_state::Saved`]).
#[derive(Clone)]
pub struct Snapshot<M, S> {
    pub state: S,
    pub core: Core<M>,
    /// Taken from a Model Exchange instance: restored only into one.
    pub model_exchange: bool,
}

impl<M: Model, S: StateMachine> Guarded for Session<M, S> {
    const SEQUENCE: &'static str = S::SEQUENCE;
    fn logger(&self) -> &Logger {
        &self.logger
    }
    fn logger_mut(&mut self) -> &mut Logger {
        &mut self.logger
    }
    #[inline]
    fn state_bits(&self) -> u32 {
        self.state.bits()
    }
    fn state_name(&self) -> &'static str {
        self.state.name()
    }
    fn enter_error(&mut self) {
        if self.state != S::FATAL {
            self.state = S::ERROR;
        }
    }
}

/// [`Guarded`] for an instance type `$ty<M>` whose field `session` is a
/// [`Session`] with the state machine `$state`.
#[doc(hidden)]
#[macro_export]
macro_rules! impl_guarded {
    ($ty:ident, $state:ty) => {
        impl<M: $crate::fmi_model::Model> $crate::boundary::Guarded for $ty<M> {
            const SEQUENCE: &'static str = <$state as $crate::session::StateMachine>::SEQUENCE;
            fn logger(&self) -> &$crate::fmi_model::Logger {
                &self.session.logger
            }
            fn logger_mut(&mut self) -> &mut $crate::fmi_model::Logger {
                &mut self.session.logger
            }
            #[inline]
            fn state_bits(&self) -> u32 {
                self.session.state_bits()
            }
            fn state_name(&self) -> &'static str {
                self.session.state_name()
            }
            fn enter_error(&mut self) {
                self.session.enter_error()
            }
        }
    };
}

impl<M: Model, S: StateMachine> Session<M, S> {
    pub fn new(description: &Description, logger: Logger, model_exchange: bool) -> Self {
        Session {
            logger,
            state: S::INSTANTIATED,
            core: Core::new(description),
            model_exchange,
        }
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.state = S::INITIALIZATION_MODE;
        self.core.stale = self.core.all_groups;
        Status::Ok
    }

    /// Initializes the model from the parameters (invalid ones are an error, whatever
    /// the model said), then Step Mode, or Event Mode for Model Exchange. Initializing
    /// rebuilt the model: the outputs are computed when read (or before the first step
    /// when it uses them).
    pub fn exit_initialization_mode(&mut self, function: &str) -> Status {
        match self.core.initialize(&self.logger) {
            Ok(()) => self.initialized(),
            Err(e) => self.fail(function, &e.message),
        }
    }

    fn initialized(&mut self) -> Status {
        self.state = if self.model_exchange {
            S::EVENT_MODE
        } else {
            S::STEPPING
        };
        Status::Ok
    }

    /// The model and its time stay as they were: a read after terminate computes what
    /// a read just before it would have (the final values), also for outputs never
    /// read during the run.
    pub fn terminate(&mut self) -> Status {
        self.state = S::TERMINATED;
        Status::Ok
    }

    /// Back to the state after instantiation, in the same interface.
    pub fn reset(&mut self, description: &Description) -> Status {
        self.core.reset(description);
        self.state = S::INSTANTIATED;
        Status::Ok
    }

    /// What a read may compute in the current state.
    #[inline]
    fn compute(&self) -> Compute {
        if self.state == S::INITIALIZATION_MODE {
            Compute::Initialize
        } else if self.state.bits() & S::COMPUTING != 0 && !self.core.halted {
            Compute::Current
        } else {
            Compute::Nothing
        }
    }

    /// Brings the output groups in `needs` up to date where the state allows computing
    /// ([`Core::refresh`]); a group that cannot be computed answers with the model's
    /// refusal and the state of the instance does not change (other groups can still be
    /// read, a step that needs the group fails on its own).
    /// A read of current groups (every read between two steps but the first) costs
    /// one test: what the state allows is looked at only when something is stale.
    #[inline]
    pub fn refresh(&mut self, function: &str, needs: u64) -> Result<(), Status> {
        if needs & self.core.stale == 0 {
            return Ok(());
        }
        self.refresh_stale(function, needs)
    }

    #[inline(never)]
    fn refresh_stale(&mut self, function: &str, needs: u64) -> Result<(), Status> {
        let compute = self.compute();
        match self.core.refresh(needs, compute, &self.logger) {
            Ok(()) => Ok(()),
            Err(e) => Err(self.model_failure(function, e)),
        }
    }

    /// A step from `point` by `step` ([`Core::step`]): refused before the model sees
    /// it, or the model's refusal (a discard leaves Co-Simulation in
    /// [`StateMachine::DISCARDED`]).
    #[inline]
    pub fn step(&mut self, function: &str, point: f64, step: f64) -> Status {
        match self.core.step(point, step, &self.logger) {
            Ok(()) => Status::Ok,
            Err(failure) => self.step_failed(function, failure, point, step),
        }
    }

    #[cold]
    #[inline(never)]
    fn step_failed(
        &mut self,
        function: &str,
        failure: StepFailure,
        point: f64,
        step: f64,
    ) -> Status {
        match failure {
            StepFailure::Refused(r) => self.fail(function, &r.message(point, step)),
            StepFailure::Model(e) => {
                if e.failure == Failure::Discard {
                    self.state = S::DISCARDED;
                }
                self.model_failure(function, e)
            }
        }
    }

    /// Stores checked values and marks the output groups that depend on them stale
    /// ([`Core::commit`]). Tunable parameters set after initialization (step complete
    /// or Step Mode, Event Mode) are handed to [`Model::tune`] first; when it refuses
    /// them, the old values are put back, nothing changed and the call answers Error
    /// with the model's message, the instance staying where it was (the previous
    /// values remain in force).
    #[inline]
    pub fn commit<T: Copy>(
        &mut self,
        function: &str,
        invalidates: u64,
        tunes: bool,
        writes: impl Iterator<Item = (usize, T)> + Clone,
        slot: impl Fn(&mut Values) -> &mut Vec<T>,
    ) -> Status {
        let tunes = tunes && (self.state == S::STEPPING || self.state == S::EVENT_MODE);
        match self
            .core
            .commit(tunes, invalidates, writes, slot, &self.logger)
        {
            Ok(()) => Status::Ok,
            Err(e) => self.refuse_tuning(function, &e.message),
        }
    }

    pub fn save(&self) -> Snapshot<M, S> {
        Snapshot {
            state: self.state,
            core: self.core.clone(),
            model_exchange: self.model_exchange,
        }
    }

    /// Restores a state of this FMU; one taken from an instance of the other interface
    /// (Model Exchange, Co-Simulation) is refused with the message.
    pub fn restore(&mut self, s: &Snapshot<M, S>) -> Result<(), String> {
        if s.model_exchange != self.model_exchange {
            return Err(interface_mismatch(s.model_exchange, self.model_exchange));
        }
        self.state = s.state;
        self.core.clone_from(&s.core);
        Ok(())
    }
}

pub fn interface_name(model_exchange: bool) -> &'static str {
    if model_exchange {
        "Model Exchange"
    } else {
        "Co-Simulation"
    }
}

/// Why a state of one interface is not restored into an instance of the other.
#[cold]
pub fn interface_mismatch(state_is_me: bool, instance_is_me: bool) -> String {
    format!(
        "the FMU state was taken from a {} instance; this instance runs {}",
        interface_name(state_is_me),
        interface_name(instance_is_me)
    )
}

/// The continuous states of a description that declares Model Exchange, as each
/// version resolves them: the FMI 2.0 Real value references of the derivatives, in
/// state-vector order, and the output groups they are computed in.
#[derive(Clone, Copy)]
pub struct Continuous<'a> {
    /// The number of continuous states.
    pub states: usize,
    /// The version's names of the array sizes in messages: of the state vector (`nx`,
    /// `nContinuousStates`) and of the event indicators (`ni`, `nEventIndicators`).
    pub count: &'static str,
    pub indicators: &'static str,
    /// The version's name of the state vector argument (`x`, `continuousStates`).
    pub array: &'static str,
    pub derivatives: &'a [u32],
    pub derivative_needs: u64,
}

/// The Model Exchange part of the description of a Model Exchange instance.
pub fn declared<T>(model_exchange: &Option<T>) -> &T {
    model_exchange
        .as_ref()
        .expect("Model Exchange instances exist only for descriptions that declare it")
}

/// The arrays of one element per continuous state a Model Exchange importer reads
/// ([`Session::get_state_array`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateArray {
    /// The state vector as the model holds it.
    States,
    /// The state vector, the model initialized first in initialization mode.
    StatesInitialized,
    Derivatives,
    Nominals,
    /// The event indicators (the model declares none; only the empty call succeeds).
    EventIndicators,
}

/// Model Exchange (FMI 2.0 chapter 3, FMI 3.0 section 3): the calls on the continuous
/// states, with the version's function names and the names of its array size
/// arguments ([`Continuous`]) in the messages.
impl<M: ContinuousModel, S: StateMachine> Session<M, S> {
    /// A Model Exchange function on a Co-Simulation instance: refused by name.
    pub fn model_exchange_only(&mut self, function: &str) -> Result<(), Status> {
        if self.model_exchange {
            Ok(())
        } else {
            Err(self.fail(
                function,
                "a Model Exchange function, and this instance runs Co-Simulation",
            ))
        }
    }

    /// Leaving initialization mode: the model initializes once, as for Co-Simulation,
    /// and a Model Exchange instance then refuses what only Co-Simulation supports.
    pub fn exit_initialization_mode_either(&mut self, function: &str) -> Status {
        if !self.model_exchange {
            return self.exit_initialization_mode(function);
        }
        let core = &mut self.core;
        let checked = core
            .initialize(&self.logger)
            .and_then(|()| core.model.check_model_exchange(&core.values));
        match checked {
            Ok(()) => self.initialized(),
            Err(e) => self.fail(function, &e.message),
        }
    }

    pub fn enter_event_mode(&mut self) -> Status {
        self.state = S::EVENT_MODE;
        Status::Ok
    }

    pub fn enter_continuous_time_mode(&mut self) -> Status {
        self.state = S::CONTINUOUS_TIME_MODE;
        Status::Ok
    }

    /// The next time event (a fault onset); no discrete state of the model changes at
    /// an event (the faults are functions of time).
    pub fn next_time_event(&self) -> Option<f64> {
        self.core.model.next_time_event(self.core.time)
    }

    /// A call on the state vector: `given` elements, as many as the model has states,
    /// or the refusal naming the version's size argument.
    fn on_states(
        &mut self,
        function: &str,
        states: Continuous<'_>,
        given: usize,
        body: impl FnOnce(&mut Self) -> Status,
    ) -> Status {
        if given == states.states {
            body(self)
        } else {
            let (what, n) = (states.count, states.states);
            self.fail(function, &format!("{what} = {given}, the model has {n}"))
        }
    }

    /// Any finite time from the start time on (a solver may go back within a step it
    /// retries); every output is computed anew.
    pub fn set_time(&mut self, function: &str, time: f64) -> Status {
        if !time.is_finite() || time < self.core.start_time {
            let start = self.core.start_time;
            return self.fail(
                function,
                &format!("time {time} is not a finite time at or after startTime {start}"),
            );
        }
        self.core.time = time;
        self.core.stale = self.core.all_groups;
        Status::Ok
    }

    pub fn set_continuous_states(
        &mut self,
        function: &str,
        states: Continuous<'_>,
        x: Option<&[f64]>,
    ) -> Status {
        let Some(x) = x else {
            let (array, count) = (states.array, states.count);
            return self.fail(function, &format!("{array} is null but {count} > 0"));
        };
        self.on_states(function, states, x.len(), |s| {
            match s.core.model.set_continuous_states(x) {
                Ok(()) => {
                    s.core.stale = s.core.all_groups;
                    Status::Ok
                }
                Err(e) => s.model_failure(function, e),
            }
        })
    }

    /// One of the arrays a Model Exchange importer reads per continuous state
    /// (`which`), into `out`: as many elements as the model has states, else the
    /// refusal naming the version's size argument; no array (a null pointer) is
    /// refused with `null`.
    pub fn get_state_array(
        &mut self,
        function: &str,
        states: Continuous<'_>,
        which: StateArray,
        out: Option<&mut [f64]>,
        null: &str,
    ) -> Status {
        let Some(out) = out else {
            return self.fail(function, null);
        };
        match which {
            StateArray::StatesInitialized => {
                return self.get_continuous_states_initialized(function, states, out)
            }
            StateArray::EventIndicators => return self.get_event_indicators(function, states, out),
            _ => {}
        }
        self.on_states(function, states, out.len(), |s| match which {
            // Computed as a get of the derivative variables computes them: a discard
            // (an acceleration the dynamics cannot give) is reported, not hidden.
            StateArray::Derivatives => {
                if let Err(status) = s.refresh(function, states.derivative_needs) {
                    return status;
                }
                for (d, &vr) in out.iter_mut().zip(states.derivatives) {
                    *d = s.core.values.reals[vr as usize];
                }
                Status::Ok
            }
            // The model has no information on the scale of its states: 1.0 each.
            StateArray::Nominals => {
                out.fill(1.0);
                Status::Ok
            }
            _ => {
                s.core.model.get_continuous_states(out);
                Status::Ok
            }
        })
    }

    /// The state vector, but in initialization mode the states follow the parameters
    /// set so far (q0, qd0): the model initializes first (the FMI 2.0 layer; the FMI
    /// 3.0 layer answers the states as they stand).
    fn get_continuous_states_initialized(
        &mut self,
        function: &str,
        states: Continuous<'_>,
        x: &mut [f64],
    ) -> Status {
        if self.state == S::INITIALIZATION_MODE && x.len() == states.states {
            let core = &mut self.core;
            if let Err(e) = core
                .model
                .initialize(core.start_time, &core.values, &self.logger)
            {
                return self.model_failure(function, e);
            }
        }
        self.get_state_array(function, states, StateArray::States, Some(x), "")
    }

    /// The model declares no event indicators (numberOfEventIndicators = 0): only the
    /// empty call succeeds.
    fn get_event_indicators(
        &mut self,
        function: &str,
        states: Continuous<'_>,
        z: &mut [f64],
    ) -> Status {
        match z.len() {
            0 => Status::Ok,
            n => self.fail(
                function,
                &format!(
                    "{} = {n}, the model has 0 event indicators",
                    states.indicators
                ),
            ),
        }
    }
}
