//! One FMI 3.0 Co-Simulation instance: the calling sequence, argument checks and
//! value storage around an [`fmi2_export::Model`], the same model the FMI 2.0 layer
//! drives (same calls, same arithmetic).

use crate::description::Fmi3Description;
use fmi2_export::boundary::Guarded;
use fmi2_export::core::{Compute, Core, StepFailure, StepRefusal};
use fmi2_export::fmu_state::{SavesState, StateNames};
use fmi2_export::logger::Logger;
use fmi2_export::state::{Envelope, Writer};
use fmi2_export::Model;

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
const SAVED_MAGIC: u64 = 0x464d_4933_5354_4154; // "FMI3STAT"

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

/// What an FMU state of an instance holds (behind the shared header of
/// [`fmi2_export::fmu_state::Saved`]).
#[derive(Clone)]
pub struct Saved<M> {
    state: FmuState,
    core: Core<M>,
    model_exchange: bool,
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
}

/// FMU state get/set/serialize: the calls are the FMI 2.0 layer's
/// ([`fmi2_export::fmu_state`]); what a state holds and its serialized form are these.
impl<M: Model> SavesState for Instance<M> {
    type State = Saved<M>;
    const MAGIC: u64 = SAVED_MAGIC;
    const NAMES: StateNames = StateNames {
        pointer: "FMUState",
        get: "fmi3GetFMUState",
        identity: "instantiation token",
    };

    fn identity(&self) -> &'static str {
        &self.description.instantiation_token
    }
    fn add_user(&self) {
        self.description.base.add_user();
    }
    fn remove_user(&self) {
        self.description.base.remove_user();
    }

    fn save(&self) -> Saved<M> {
        Saved {
            state: self.state,
            core: self.core.clone(),
            model_exchange: self.model_exchange,
        }
    }

    /// A Model Exchange state holds modes a Co-Simulation instance does not have, and
    /// vice versa: only a state of this instance's interface is restored.
    fn restore(&mut self, s: &Saved<M>) -> Result<(), String> {
        if s.model_exchange != self.model_exchange {
            return Err("the FMU state was taken in the other interface (Model Exchange or Co-Simulation) of this FMU".into());
        }
        self.state = s.state;
        self.core.clone_from(&s.core);
        Ok(())
    }

    /// The state code, the interface, then the core's payload ([`Core::write`]).
    fn serialize(&self, s: &Saved<M>) -> Vec<u8> {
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
    fn deserialize(&self, data: &[u8]) -> Result<Saved<M>, String> {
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
        Ok(Saved {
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

pub use crate::values::Family;
