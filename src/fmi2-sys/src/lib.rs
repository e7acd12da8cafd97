//! The C types of FMI 2.0 Co-Simulation (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`),
//! written once for both sides of the C ABI: the export layer (`fmi2-export`) defines
//! the functions, the importer (`fmi2-host`) calls them.
//!
//! The 34 functions of the common and Co-Simulation parts are one list,
//! [`with_fmi2_functions!`], from which the [`Functions`] table, [`FUNCTION_NAMES`] and
//! [`SIGNATURES`] are generated here, the `#[no_mangle]` symbols and the in-process
//! table in `fmi2-export`, and the dlsym binding in `fmi2-host`. A test
//! (`tests/headers.rs`) checks every declaration against the official headers
//! (vendored in `headers/` under their BSD license); a signature that differs fails it.
//!
//! Hand-written rather than generated with bindgen (the `fmi-sys` crate): bindgen
//! needs libclang at build time on every machine that builds the FMUs, for forty
//! lines that change never; the test gives the same guarantee.

#![no_std]
#![forbid(unsafe_code)]

use core::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the pointer to an FMU instance.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's pointer handed back to its callbacks.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: the pointer to a saved FMU state.
pub type Fmi2FMUstate = *mut c_void;
pub type Fmi2ValueReference = c_uint;
pub type Fmi2Real = f64;
pub type Fmi2Integer = c_int;
pub type Fmi2Boolean = c_int;
pub type Fmi2Char = c_char;
pub type Fmi2String = *const Fmi2Char;
pub type Fmi2Byte = c_char;
/// `fmi2Type` (an enum in C, passed as an int): [`FMI2_MODEL_EXCHANGE`] or [`FMI2_CO_SIMULATION`].
pub type Fmi2Type = c_int;
/// `fmi2StatusKind` (an enum in C, passed as an int).
pub type Fmi2StatusKind = c_int;

pub const FMI2_TRUE: Fmi2Boolean = 1;
pub const FMI2_FALSE: Fmi2Boolean = 0;

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi2Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

/// fmi2Type: fmi2ModelExchange = 0, fmi2CoSimulation = 1.
pub const FMI2_MODEL_EXCHANGE: Fmi2Type = 0;
pub const FMI2_CO_SIMULATION: Fmi2Type = 1;

/// fmi2StatusKind.
pub const FMI2_DO_STEP_STATUS: Fmi2StatusKind = 0;
pub const FMI2_PENDING_STATUS: Fmi2StatusKind = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
pub const FMI2_TERMINATED: Fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: variadic in C; the message is a printf format.
pub type Fmi2CallbackLogger = unsafe extern "C" fn(
    environment: Fmi2ComponentEnvironment,
    instance_name: Fmi2String,
    status: c_int,
    category: Fmi2String,
    message: Fmi2String,
    ...
);

#[repr(C)]
pub struct Fmi2CallbackFunctions {
    pub logger: Option<Fmi2CallbackLogger>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>,
    pub component_environment: Fmi2ComponentEnvironment,
}

/// The one list of the FMI 2.0 common and Co-Simulation functions: calls the macro
/// named by its arguments (a path, optionally followed by `; tokens` passed in
/// front of the list) with one entry per function, in the order of the standard:
///
/// ```text
/// callback! { tokens fmi2GetReal as get_real(c: Fmi2Component, ...) -> Fmi2Status; ... }
/// ```
///
/// `as` names the export layer's generic implementation (`fmi2_export::ffi`); a
/// function without a result returns `()`.
#[macro_export]
macro_rules! with_fmi2_functions {
    ($($callback:ident)::+ $(; $($prefix:tt)*)?) => {
        $($callback)::+! {
            $($($prefix)*)?
            fmi2GetTypesPlatform as get_types_platform() -> *const ::core::ffi::c_char;
            fmi2GetVersion as get_version() -> *const ::core::ffi::c_char;
            fmi2SetDebugLogging as set_debug_logging(
                c: $crate::Fmi2Component,
                logging_on: $crate::Fmi2Boolean,
                n_categories: usize,
                categories: *const $crate::Fmi2String
            ) -> $crate::Fmi2Status;
            fmi2Instantiate as instantiate(
                instance_name: $crate::Fmi2String,
                fmu_type: $crate::Fmi2Type,
                fmu_guid: $crate::Fmi2String,
                fmu_resource_location: $crate::Fmi2String,
                functions: *const $crate::Fmi2CallbackFunctions,
                visible: $crate::Fmi2Boolean,
                logging_on: $crate::Fmi2Boolean
            ) -> $crate::Fmi2Component;
            fmi2FreeInstance as free_instance(c: $crate::Fmi2Component) -> ();
            fmi2SetupExperiment as setup_experiment(
                c: $crate::Fmi2Component,
                tolerance_defined: $crate::Fmi2Boolean,
                tolerance: $crate::Fmi2Real,
                start_time: $crate::Fmi2Real,
                stop_time_defined: $crate::Fmi2Boolean,
                stop_time: $crate::Fmi2Real
            ) -> $crate::Fmi2Status;
            fmi2EnterInitializationMode as enter_initialization_mode(
                c: $crate::Fmi2Component
            ) -> $crate::Fmi2Status;
            fmi2ExitInitializationMode as exit_initialization_mode(
                c: $crate::Fmi2Component
            ) -> $crate::Fmi2Status;
            fmi2Terminate as terminate(c: $crate::Fmi2Component) -> $crate::Fmi2Status;
            fmi2Reset as reset(c: $crate::Fmi2Component) -> $crate::Fmi2Status;
            fmi2GetReal as get_real(
                c: $crate::Fmi2Component,
                vr: *const $crate::Fmi2ValueReference,
                nvr: usize,
                value: *mut $crate::Fmi2Real
            ) -> $crate::Fmi2Status;
            fmi2GetInteger as get_integer(
                c: $crate::Fmi2Component,
                vr: *const $crate::Fmi2ValueReference,
                nvr: usize,
                value: *mut $crate::Fmi2Integer
            ) -> $crate::Fmi2Status;
            fmi2GetBoolean as get_boolean(
                c: $crate::Fmi2Component,
                vr: *const $crate::Fmi2ValueReference,
                nvr: usize,
                value: *mut $crate::Fmi2Boolean
            ) -> $crate::Fmi2Status;
            fmi2GetString as get_string(
                c: $crate::Fmi2Component,
                vr: *const $crate::Fmi2ValueReference,
                nvr: usize,
                value: *mut $crate::Fmi2String
            ) -> $crate::Fmi2Status;
            fmi2SetReal as set_real(
                c: $crate::Fmi2Component,
                vr: *const $crate::Fmi2ValueReference,
                nvr: usize,
                value: *const $crate::Fmi2Real
            ) -> $crate::Fmi2Status;
            fmi2SetInteger as set_integer(
                c: $crate::Fmi2Component,
                vr: *const $crate::Fmi2ValueReference,
                nvr: usize,
                value: *const $crate::Fmi2Integer
            ) -> $crate::Fmi2Status;
            fmi2SetBoolean as set_boolean(
                c: $crate::Fmi2Component,
                vr: *const $crate::Fmi2ValueReference,
                nvr: usize,
                value: *const $crate::Fmi2Boolean
            ) -> $crate::Fmi2Status;
            fmi2SetString as set_string(
                c: $crate::Fmi2Component,
                vr: *const $crate::Fmi2ValueReference,
                nvr: usize,
                value: *const $crate::Fmi2String
            ) -> $crate::Fmi2Status;
            fmi2GetFMUstate as get_fmu_state(
                c: $crate::Fmi2Component,
                fmu_state: *mut $crate::Fmi2FMUstate
            ) -> $crate::Fmi2Status;
            fmi2SetFMUstate as set_fmu_state(
                c: $crate::Fmi2Component,
                fmu_state: $crate::Fmi2FMUstate
            ) -> $crate::Fmi2Status;
            fmi2FreeFMUstate as free_fmu_state(
                c: $crate::Fmi2Component,
                fmu_state: *mut $crate::Fmi2FMUstate
            ) -> $crate::Fmi2Status;
            fmi2SerializedFMUstateSize as serialized_fmu_state_size(
                c: $crate::Fmi2Component,
                fmu_state: $crate::Fmi2FMUstate,
                size: *mut usize
            ) -> $crate::Fmi2Status;
            fmi2SerializeFMUstate as serialize_fmu_state(
                c: $crate::Fmi2Component,
                fmu_state: $crate::Fmi2FMUstate,
                serialized_state: *mut $crate::Fmi2Byte,
                size: usize
            ) -> $crate::Fmi2Status;
            fmi2DeSerializeFMUstate as deserialize_fmu_state(
                c: $crate::Fmi2Component,
                serialized_state: *const $crate::Fmi2Byte,
                size: usize,
                fmu_state: *mut $crate::Fmi2FMUstate
            ) -> $crate::Fmi2Status;
            fmi2GetDirectionalDerivative as get_directional_derivative(
                c: $crate::Fmi2Component,
                v_unknown_ref: *const $crate::Fmi2ValueReference,
                n_unknown: usize,
                v_known_ref: *const $crate::Fmi2ValueReference,
                n_known: usize,
                dv_known: *const $crate::Fmi2Real,
                dv_unknown: *mut $crate::Fmi2Real
            ) -> $crate::Fmi2Status;
            fmi2SetRealInputDerivatives as set_real_input_derivatives(
                c: $crate::Fmi2Component,
                vr: *const $crate::Fmi2ValueReference,
                nvr: usize,
                order: *const $crate::Fmi2Integer,
                value: *const $crate::Fmi2Real
            ) -> $crate::Fmi2Status;
            fmi2GetRealOutputDerivatives as get_real_output_derivatives(
                c: $crate::Fmi2Component,
                vr: *const $crate::Fmi2ValueReference,
                nvr: usize,
                order: *const $crate::Fmi2Integer,
                value: *mut $crate::Fmi2Real
            ) -> $crate::Fmi2Status;
            fmi2DoStep as do_step(
                c: $crate::Fmi2Component,
                current_communication_point: $crate::Fmi2Real,
                communication_step_size: $crate::Fmi2Real,
                no_set_fmu_state_prior_to_current_point: $crate::Fmi2Boolean
            ) -> $crate::Fmi2Status;
            fmi2CancelStep as cancel_step(c: $crate::Fmi2Component) -> $crate::Fmi2Status;
            fmi2GetStatus as get_status(
                c: $crate::Fmi2Component,
                s: $crate::Fmi2StatusKind,
                value: *mut $crate::Fmi2Status
            ) -> $crate::Fmi2Status;
            fmi2GetRealStatus as get_real_status(
                c: $crate::Fmi2Component,
                s: $crate::Fmi2StatusKind,
                value: *mut $crate::Fmi2Real
            ) -> $crate::Fmi2Status;
            fmi2GetIntegerStatus as get_integer_status(
                c: $crate::Fmi2Component,
                s: $crate::Fmi2StatusKind,
                value: *mut $crate::Fmi2Integer
            ) -> $crate::Fmi2Status;
            fmi2GetBooleanStatus as get_boolean_status(
                c: $crate::Fmi2Component,
                s: $crate::Fmi2StatusKind,
                value: *mut $crate::Fmi2Boolean
            ) -> $crate::Fmi2Status;
            fmi2GetStringStatus as get_string_status(
                c: $crate::Fmi2Component,
                s: $crate::Fmi2StatusKind,
                value: *mut $crate::Fmi2String
            ) -> $crate::Fmi2Status;
        }
    };
}

/// How many functions [`with_fmi2_functions!`] lists.
pub const FUNCTION_COUNT: usize = 34;

macro_rules! declarations {
    ($($name:ident as $rust:ident ($($arg:ident : $ty:ty),*) -> $ret:ty;)*) => {
        /// The C functions of an FMI 2.0 Co-Simulation binary, one field per function
        /// of [`with_fmi2_functions!`].
        #[allow(non_snake_case)]
        #[derive(Clone, Copy)]
        pub struct Functions {
            $(pub $name: unsafe extern "C" fn($($ty),*) -> $ret,)*
        }

        /// The names of the functions, in the order of [`with_fmi2_functions!`].
        pub const FUNCTION_NAMES: [&str; FUNCTION_COUNT] = [$(stringify!($name)),*];

        /// Each function's name, parameter types and result type as written in
        /// [`with_fmi2_functions!`] (for the test against the headers).
        pub const SIGNATURES: [(&str, &[&str], &str); FUNCTION_COUNT] =
            [$((stringify!($name), &[$(stringify!($ty)),*], stringify!($ret))),*];
    };
}

with_fmi2_functions!(declarations);
