//! One FMI 3.0 Co-Simulation instance: the calling sequence, argument checks and
//! value storage around an [`fmi_model::Model`], the same model the FMI 2.0 layer
//! drives (same calls, same arithmetic).

use crate::description::Fmi3Description;
use fmi_export::boundary::Guarded;
use fmi_export::core::Core;
use fmi_export::envelope::Envelope;
use fmi_export::fmu_state::{SavesState, StateNames};
use fmi_export::session::{interface_mismatch, interface_name, Session, Snapshot, StateMachine};
use fmi_export::value_table::{Calls, ValueTable};
use fmi_model::state::Writer;
use fmi_model::{Logger, Model};

fmi_export::state_machine! {
    /// The states of the FMI 3.0 state machines (Co-Simulation, 4.3; Model Exchange,
    /// 3.2) this FMU reaches. Co-Simulation declares `hasEventMode="false"`, and there
    /// are no structural parameters: Event Mode is reached in Model Exchange only,
    /// Configuration Mode never. The bits are the serialized codes.
    pub enum FmuState: "the FMI 3.0 state machines",
    stepping StepMode, discarded StepMode,
    computing [StepMode, EventMode, ContinuousTimeMode, Terminated]
    {
        Instantiated = 1 "Instantiated",
        InitializationMode = 2 "Initialization Mode",
        StepMode = 4 "Step Mode",
        Terminated = 8 "Terminated",
        Error = 16 "Error",
        Fatal = 32 "Fatal",
        /// Model Exchange only.
        EventMode = 64 "Event Mode",
        ContinuousTimeMode = 128 "Continuous-Time Mode",
    }
}

/// Allowed states per function (FMI 3.0, the state machine of section 4.3 without
/// the modes this FMU does not declare).
pub mod mask {
    use super::FmuState::{self, *};
    const fn m(states: &[FmuState]) -> u32 {
        FmuState::mask(states)
    }
    /// Every state but Fatal.
    pub const SET_DEBUG_LOGGING: u32 = FmuState::ALL & !(Fatal as u32);
    pub const ENTER_INITIALIZATION_MODE: u32 = m(&[Instantiated]);
    pub const EXIT_INITIALIZATION_MODE: u32 = m(&[InitializationMode]);
    pub const TERMINATE: u32 = m(&[StepMode, EventMode, ContinuousTimeMode]);
    pub const RESET: u32 = SET_DEBUG_LOGGING;
    /// In Instantiated, only values that are not computed (parameters, inputs). Not in
    /// Error: after fmi3Error only a restored FMU state, fmi3Reset or fmi3FreeInstance
    /// go on (FMI 3.0, 2.2.3), unlike FMI 2.0, whose error state allows the getters.
    pub const GET: u32 = SET_DEBUG_LOGGING & !(Error as u32);
    pub const SET: u32 = GET & !(Terminated as u32);
    pub const FMU_STATE: u32 = SET_DEBUG_LOGGING;
    pub const DO_STEP: u32 = m(&[StepMode]);
    /// Model Exchange (FMI 3.0, 3.2).
    pub const ENTER_EVENT_MODE: u32 = m(&[ContinuousTimeMode]);
    pub const UPDATE_DISCRETE_STATES: u32 = m(&[EventMode]);
    pub const ENTER_CONTINUOUS_TIME_MODE: u32 = m(&[EventMode]);
    pub const COMPLETED_INTEGRATOR_STEP: u32 = m(&[ContinuousTimeMode]);
    pub const SET_TIME: u32 = m(&[EventMode, ContinuousTimeMode]);
    pub const SET_CONTINUOUS_STATES: u32 = m(&[ContinuousTimeMode]);
    /// From Initialization Mode on, in Model Exchange's states, not after an error.
    pub const GET_CONTINUOUS: u32 = GET & !m(&[Instantiated, StepMode]);
    /// fmi3GetNumberOfContinuousStates and fmi3GetNumberOfEventIndicators (Model
    /// Exchange only, FMI 3.0, 2.3.2): from Instantiated on, not after an error.
    pub const NUMBER_OF: u32 = GET & !(StepMode as u32);
}

pub use fmi_export::boundary::Status;

pub(crate) const INSTANCE_MAGIC: u64 = 0x464d_4933_494e_5354; // "FMI3INST"
const SAVED_MAGIC: u64 = 0x464d_4933_5354_4154; // "FMI3STAT"

/// The serialized state: magic, format version, total size, instantiation token,
/// payload, FNV-1a checksum; the envelope both versions share
/// ([`fmi_export::envelope::Envelope`]). Version 2: the payload is the state code, the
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
/// [`fmi_export::fmu_state::Saved`]).
pub type Saved<M> = Snapshot<M, FmuState>;

#[repr(C)]
pub struct Instance<M: Model> {
    pub(crate) magic: u64,
    /// The model type, checked with the magic (another FMU's instance pointer is refused).
    pub(crate) model_type: std::any::TypeId,
    pub(crate) description: &'static Fmi3Description,
    /// Logger, state, values, model, time and interface, shared with the FMI 2.0 layer
    /// ([`fmi_export::session`]). `session.core.halted` is set when a step was
    /// discarded: the model cannot go on from this point, fmi3DoStep answered
    /// terminateSimulation.
    pub(crate) session: Session<M, FmuState>,
    /// What the get and set calls check of each value reference, and where its values
    /// are ([`fmi_export::value_table`], built by [`crate::value_table`]).
    pub(crate) table: ValueTable,
    /// The last checked references of the hot gets and sets
    /// ([`fmi_export::value_table::Checked`]).
    pub(crate) calls: Calls,
}

fmi_export::impl_guarded!(Instance, FmuState);

impl<M: Model> Instance<M> {
    pub fn new(description: &'static Fmi3Description, logger: Logger) -> Self {
        Self::with_interface(description, logger, false)
    }

    /// An instance for Model Exchange: initialization leads to Event Mode.
    pub fn new_model_exchange(description: &'static Fmi3Description, logger: Logger) -> Self {
        Self::with_interface(description, logger, true)
    }

    fn with_interface(description: &'static Fmi3Description, logger: Logger, me: bool) -> Self {
        Instance {
            magic: INSTANCE_MAGIC,
            model_type: std::any::TypeId::of::<M>(),
            description,
            session: Session::new(&description.base, logger, me),
            table: crate::value_table::table::<FmuState>(description),
            calls: Calls::default(),
        }
    }

    pub fn state(&self) -> FmuState {
        self.session.state
    }
    pub fn time(&self) -> f64 {
        self.session.core.time
    }

    /// fmi3EnterInitializationMode carries FMI 2.0's fmi2SetupExperiment arguments.
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        if let Err(message) = self.session.core.setup(tolerance, start_time, stop_time) {
            return self.fail("fmi3EnterInitializationMode", &message);
        }
        self.session.enter_initialization_mode()
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        self.session
            .exit_initialization_mode("fmi3ExitInitializationMode")
    }

    pub fn terminate(&mut self) -> Status {
        self.session.terminate()
    }

    pub fn reset(&mut self) -> Status {
        self.session.reset(&self.description.base)
    }

    /// fmi3DoStep: returns the status and (terminateSimulation, lastSuccessfulTime).
    pub fn do_step(&mut self, point: f64, step: f64) -> (Status, bool, f64) {
        const F: &str = "fmi3DoStep";
        if self.session.core.halted {
            let s = self.fail(
                F,
                &format!(
                    "the step from t = {} s was discarded (terminateSimulation); restore an FMU state, reset or terminate",
                    self.session.core.time
                ),
            );
            return (s, true, self.session.core.time);
        }
        let status = self.session.step(F, point, step);
        (status, self.session.core.halted, self.session.core.time)
    }
}

/// FMU state get/set/serialize: the calls both versions share
/// ([`fmi_export::fmu_state`]); what a state holds and its serialized form are these.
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
        self.session.save()
    }
    fn restore(&mut self, s: &Saved<M>) -> Result<(), String> {
        self.session.restore(s)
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
        if model_exchange != self.session.model_exchange {
            return Err(interface_mismatch(
                model_exchange,
                self.session.model_exchange,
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
