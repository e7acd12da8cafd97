//! The FMI 2.0 Co-Simulation driver: its model of the state machine (section 4.2.4
//! of the standard), its calls of all 34 functions, and the reference runs.

mod driver;
mod target;
mod values;

pub use driver::Driver;
pub use target::Target;

use super::report::Status;
use super::session::Version;
use fmi2_export::{Causality, Initial, Variability, Variable};
use fmi2_host::Functions;
use std::ffi::{c_char, c_int, c_void};

/// The FMI 2.0 states (Co-Simulation, section 4.2.4): the export layer's enum of
/// the standard's states; which functions each allows is [`Group`]'s, the oracle's
/// own. The driver keeps only Co-Simulation instances, which never reach the Model
/// Exchange modes.
pub use fmi2_export::instance::FmuState as State;

/// What the driver knows of one instance (or of the instance an FMU state was
/// taken from).
pub type Mirror = adversary_core::Mirror<State>;

/// The functions of the standard's calling-sequence table, by the set of states
/// they are allowed in (FMI 2.0, table of section 4.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// fmi2SetDebugLogging, fmi2Reset, the FMU state functions.
    AnyButFatal,
    /// fmi2SetupExperiment, fmi2EnterInitializationMode.
    InstantiatedOnly,
    ExitInitialization,
    Terminate,
    /// fmi2Get{Real,Integer,Boolean,String}, fmi2GetDirectionalDerivative.
    Get,
    /// fmi2Set{Real,Integer,Boolean,String}, fmi2SetRealInputDerivatives.
    Set,
    GetOutputDerivatives,
    DoStep,
    /// Only while an asynchronous step is pending, which never happens.
    CancelStep,
    /// fmi2Get*Status.
    GetStatus,
}

impl Group {
    pub fn allows(self, s: State) -> bool {
        use State::*;
        match self {
            Group::AnyButFatal => s != Fatal,
            Group::InstantiatedOnly => s == Instantiated,
            Group::ExitInitialization => s == InitializationMode,
            Group::Terminate => matches!(s, StepComplete | StepFailed | StepCanceled),
            Group::Get => !matches!(s, Instantiated | Fatal),
            Group::Set => matches!(s, Instantiated | InitializationMode | StepComplete),
            Group::GetOutputDerivatives => {
                matches!(
                    s,
                    StepComplete | StepFailed | StepCanceled | Terminated | Error
                )
            }
            Group::DoStep => s == StepComplete,
            Group::CancelStep => false,
            Group::GetStatus => matches!(s, StepComplete | StepFailed | StepCanceled | Terminated),
        }
    }
}

/// What the standard says about setting a variable, from its attributes.
pub(crate) fn settable(v: &Variable, s: State) -> bool {
    match s {
        State::Instantiated | State::InitializationMode => {
            v.variability != Variability::Constant
                && (v.causality == Causality::Input
                    || matches!(v.initial, Some(Initial::Exact | Initial::Approx)))
        }
        State::StepComplete => {
            v.causality == Causality::Input
                || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
        _ => false,
    }
}

/// FMI 2.0 for the shared machinery.
pub struct Fmi2;

impl Version for Fmi2 {
    type Functions = Functions;
    type State = State;
    const PREFIX: &'static str = "fmi2";
    const NAMES: &'static [&'static str] = &fmi2_host::FUNCTION_NAMES;
    const FMU_STATE_FUNCTIONS: [usize; 6] = [18, 19, 20, 21, 22, 23];

    unsafe fn get_fmu_state(f: &Functions, c: *mut c_void, s: *mut *mut c_void) -> Status {
        (f.fmi2GetFMUstate)(c, s).into()
    }
    unsafe fn set_fmu_state(f: &Functions, c: *mut c_void, s: *mut c_void) -> Status {
        (f.fmi2SetFMUstate)(c, s).into()
    }
    unsafe fn free_fmu_state(f: &Functions, c: *mut c_void, s: *mut *mut c_void) -> Status {
        (f.fmi2FreeFMUstate)(c, s).into()
    }
    unsafe fn serialized_size(
        f: &Functions,
        c: *mut c_void,
        s: *mut c_void,
        size: *mut usize,
    ) -> Status {
        (f.fmi2SerializedFMUstateSize)(c, s, size).into()
    }
    unsafe fn serialize(
        f: &Functions,
        c: *mut c_void,
        s: *mut c_void,
        bytes: *mut u8,
        size: usize,
    ) -> Status {
        (f.fmi2SerializeFMUstate)(c, s, bytes as *mut c_char, size).into()
    }
    unsafe fn deserialize(
        f: &Functions,
        c: *mut c_void,
        bytes: *const u8,
        size: usize,
        s: *mut *mut c_void,
    ) -> Status {
        (f.fmi2DeSerializeFMUstate)(c, bytes as *const c_char, size, s).into()
    }
    unsafe fn free_instance(f: &Functions, c: *mut c_void) {
        (f.fmi2FreeInstance)(c)
    }
    const LOGGING_ON: &'static [c_int] = &[0, 1, 2, -1];
    const SET_DEBUG_LOGGING: usize = 2;
    const FREE_INSTANCE: usize = 4;
    unsafe fn set_debug_logging(
        f: &Functions,
        c: *mut c_void,
        on: c_int,
        n: usize,
        categories: *const *const c_char,
    ) -> Status {
        (f.fmi2SetDebugLogging)(c, on, n, categories).into()
    }
}
