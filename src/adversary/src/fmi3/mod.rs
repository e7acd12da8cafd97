//! The FMI 3.0 driver, for Co-Simulation and (where the FMU declares it) Model
//! Exchange: its model of the FMI 3.0 state machines, its calls of every FMI 3.0
//! function, and the reference runs.
//!
//! The oracle follows the standard (Co-Simulation, section 4.3; Model Exchange,
//! section 3.2; the common states of section 2.3) for what the FMUs declare:
//! `hasEventMode="false"` in Co-Simulation (initialization leads to Step Mode, Event
//! Mode is refused), no structural parameters (no Configuration Mode), no clocks, no
//! Scheduled Execution, no directional or adjoint derivatives. Where the standard
//! lets an FMU choose, it expects what the layer documents: getters of values that
//! are not computed work from Instantiated on, the FMU-state functions keep working in
//! the error state (a restore is the way out besides reset; getters do not, FMI 3.0,
//! 2.2.3), a discarded step leaves the
//! instance in Step Mode with terminateSimulation set, after which only a restore,
//! reset or terminate helps.

mod driver;
mod me;
mod target;
mod values;

pub use driver::Driver3;
pub use target::Target3;

use super::report::Status;
use super::session::Version;
use fmi3_host::{RawFunction as F, RawFunctions, RAW_FUNCTION_NAMES};
use std::ffi::{c_char, c_int, c_void};

/// The FMI 3.0 states the FMUs reach: the export layer's enum of the standard's
/// states; which functions each allows is [`Group3`]'s, the oracle's own.
pub use fmi3_export::instance::FmuState as State3;

/// What the driver knows of one instance (or of the instance an FMU state was
/// taken from).
pub type Mirror3 = adversary_core::Mirror<State3>;

/// A read of a computed value computes in the instance's state.
pub(crate) fn computes(m: &Mirror3) -> bool {
    use State3::*;
    matches!(
        m.state,
        InitializationMode | StepMode | EventMode | ContinuousTimeMode | Terminated
    ) && !m.halted
}

/// The functions by the set of states they are allowed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group3 {
    /// fmi3SetDebugLogging, fmi3Reset, the FMU-state functions.
    AnyButFatal,
    /// fmi3GetNumberOfContinuousStates, fmi3GetNumberOfEventIndicators.
    NumberOf,
    EnterInitialization,
    ExitInitialization,
    Terminate,
    /// fmi3Get{VariableType} (values that are computed: not in Instantiated).
    Get,
    Set,
    DoStep,
    /// fmi3EnterEventMode (Model Exchange; Co-Simulation has no Event Mode).
    EnterEventMode,
    /// fmi3UpdateDiscreteStates, fmi3EnterContinuousTimeMode.
    EventModeOnly,
    /// fmi3CompletedIntegratorStep, fmi3SetContinuousStates.
    ContinuousTimeModeOnly,
    SetTime,
    /// fmi3GetContinuousStates, fmi3GetContinuousStateDerivatives,
    /// fmi3GetEventIndicators, fmi3GetNominalsOfContinuousStates.
    GetContinuous,
}

impl Group3 {
    pub fn allows(self, s: State3) -> bool {
        use State3::*;
        match self {
            Group3::AnyButFatal => s != Fatal,
            Group3::EnterInitialization => s == Instantiated,
            Group3::ExitInitialization => s == InitializationMode,
            Group3::Terminate => matches!(s, StepMode | EventMode | ContinuousTimeMode),
            Group3::Get => !matches!(s, Error | Fatal),
            Group3::NumberOf => matches!(
                s,
                Instantiated | InitializationMode | EventMode | ContinuousTimeMode | Terminated
            ),
            Group3::Set => matches!(
                s,
                Instantiated | InitializationMode | StepMode | EventMode | ContinuousTimeMode
            ),
            Group3::DoStep => s == StepMode,
            Group3::EnterEventMode => s == ContinuousTimeMode,
            Group3::EventModeOnly => s == EventMode,
            Group3::ContinuousTimeModeOnly => s == ContinuousTimeMode,
            Group3::SetTime => matches!(s, EventMode | ContinuousTimeMode),
            Group3::GetContinuous => matches!(
                s,
                InitializationMode | EventMode | ContinuousTimeMode | Terminated
            ),
        }
    }
}

/// FMI 3.0 for the shared machinery.
pub struct Fmi3;

impl Version for Fmi3 {
    type Functions = RawFunctions;
    type State = State3;
    const PREFIX: &'static str = "fmi3";
    const NAMES: &'static [&'static str] = RAW_FUNCTION_NAMES;
    const FMU_STATE_FUNCTIONS: [usize; 6] = [
        F::fmi3GetFMUState as usize,
        F::fmi3SetFMUState as usize,
        F::fmi3FreeFMUState as usize,
        F::fmi3SerializedFMUStateSize as usize,
        F::fmi3SerializeFMUState as usize,
        F::fmi3DeserializeFMUState as usize,
    ];

    unsafe fn get_fmu_state(f: &RawFunctions, c: *mut c_void, s: *mut *mut c_void) -> Status {
        Status::from_fmi3((f.fmi3GetFMUState)(c, s))
    }
    unsafe fn set_fmu_state(f: &RawFunctions, c: *mut c_void, s: *mut c_void) -> Status {
        Status::from_fmi3((f.fmi3SetFMUState)(c, s))
    }
    unsafe fn free_fmu_state(f: &RawFunctions, c: *mut c_void, s: *mut *mut c_void) -> Status {
        Status::from_fmi3((f.fmi3FreeFMUState)(c, s))
    }
    unsafe fn serialized_size(
        f: &RawFunctions,
        c: *mut c_void,
        s: *mut c_void,
        size: *mut usize,
    ) -> Status {
        Status::from_fmi3((f.fmi3SerializedFMUStateSize)(c, s, size))
    }
    unsafe fn serialize(
        f: &RawFunctions,
        c: *mut c_void,
        s: *mut c_void,
        bytes: *mut u8,
        size: usize,
    ) -> Status {
        Status::from_fmi3((f.fmi3SerializeFMUState)(c, s, bytes, size))
    }
    unsafe fn deserialize(
        f: &RawFunctions,
        c: *mut c_void,
        bytes: *const u8,
        size: usize,
        s: *mut *mut c_void,
    ) -> Status {
        Status::from_fmi3((f.fmi3DeserializeFMUState)(c, bytes, size, s))
    }
    unsafe fn free_instance(f: &RawFunctions, c: *mut c_void) {
        (f.fmi3FreeInstance)(c)
    }
    const LOGGING_ON: &'static [c_int] = &[0, 1];
    const SET_DEBUG_LOGGING: usize = F::fmi3SetDebugLogging as usize;
    const FREE_INSTANCE: usize = F::fmi3FreeInstance as usize;
    unsafe fn set_debug_logging(
        f: &RawFunctions,
        c: *mut c_void,
        on: c_int,
        n: usize,
        categories: *const *const c_char,
    ) -> Status {
        Status::from_fmi3((f.fmi3SetDebugLogging)(c, on != 0, n, categories))
    }
}
