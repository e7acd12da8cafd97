//! The C types of FMI 2.0 (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), written once
//! for both sides of the C ABI: the export layer (`fmi2-export`) defines the functions,
//! the importer (`fmi2-host`) calls them.
//!
//! The 44 functions of the standard are one list, [`with_fmi2_functions!`], in three
//! groups as the header has them: the 25 common functions, the 10 of Model Exchange and
//! the 9 of Co-Simulation. From it come the [`Functions`] table (common and
//! Co-Simulation, what every FMU of the project exports), the
//! [`ModelExchangeFunctions`] table, [`FUNCTION_NAMES`], [`MODEL_EXCHANGE_FUNCTION_NAMES`]
//! and [`SIGNATURES`] here, the `#[no_mangle]` symbols and the in-process tables in
//! `fmi2-export`, and the dlsym binding in `fmi2-host`. A test
//! (`tests/headers.rs`) checks every declaration against the official headers
//! (vendored, unchanged, in `vendor/fmi2-headers/` under their BSD license); a
//! signature that differs fails it.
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

/// `fmi2EventInfo`: what fmi2NewDiscreteStates reports (Model Exchange).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Fmi2EventInfo {
    pub new_discrete_states_needed: Fmi2Boolean,
    pub terminate_simulation: Fmi2Boolean,
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    pub values_of_continuous_states_changed: Fmi2Boolean,
    pub next_event_time_defined: Fmi2Boolean,
    pub next_event_time: Fmi2Real,
}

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

/// The one list of the FMI 2.0 functions: calls the macro named by its arguments (a
/// path, optionally followed by `; tokens` passed in front of the list) with the
/// functions in three groups, each in the order of the standard's header:
///
/// ```text
/// callback! {
///     tokens
///     common { fmi2GetReal as get_real(c: Fmi2Component, ...) -> Fmi2Status; ... }
///     model_exchange { fmi2SetTime as set_time(...) -> Fmi2Status; ... }
///     co_simulation { fmi2DoStep as do_step(...) -> Fmi2Status; ... }
/// }
/// ```
///
/// `as` names the export layer's generic implementation (`fmi2_export::ffi`, and
/// `fmi2_export::me` for Model Exchange); a function without a result returns `()`.
#[macro_export]
macro_rules! with_fmi2_functions {
    ($($callback:ident)::+ $(; $($prefix:tt)*)?) => {
        $($callback)::+! {
            $($($prefix)*)?
            common {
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
            }
            model_exchange {
            fmi2EnterEventMode as enter_event_mode(c: $crate::Fmi2Component) -> $crate::Fmi2Status;
            fmi2NewDiscreteStates as new_discrete_states(
                c: $crate::Fmi2Component,
                event_info: *mut $crate::Fmi2EventInfo
            ) -> $crate::Fmi2Status;
            fmi2EnterContinuousTimeMode as enter_continuous_time_mode(
                c: $crate::Fmi2Component
            ) -> $crate::Fmi2Status;
            fmi2CompletedIntegratorStep as completed_integrator_step(
                c: $crate::Fmi2Component,
                no_set_fmu_state_prior_to_current_point: $crate::Fmi2Boolean,
                enter_event_mode: *mut $crate::Fmi2Boolean,
                terminate_simulation: *mut $crate::Fmi2Boolean
            ) -> $crate::Fmi2Status;
            fmi2SetTime as set_time(c: $crate::Fmi2Component, time: $crate::Fmi2Real) -> $crate::Fmi2Status;
            fmi2SetContinuousStates as set_continuous_states(
                c: $crate::Fmi2Component,
                x: *const $crate::Fmi2Real,
                nx: usize
            ) -> $crate::Fmi2Status;
            fmi2GetDerivatives as get_derivatives(
                c: $crate::Fmi2Component,
                derivatives: *mut $crate::Fmi2Real,
                nx: usize
            ) -> $crate::Fmi2Status;
            fmi2GetEventIndicators as get_event_indicators(
                c: $crate::Fmi2Component,
                event_indicators: *mut $crate::Fmi2Real,
                ni: usize
            ) -> $crate::Fmi2Status;
            fmi2GetContinuousStates as get_continuous_states(
                c: $crate::Fmi2Component,
                x: *mut $crate::Fmi2Real,
                nx: usize
            ) -> $crate::Fmi2Status;
            fmi2GetNominalsOfContinuousStates as get_nominals_of_continuous_states(
                c: $crate::Fmi2Component,
                x_nominal: *mut $crate::Fmi2Real,
                nx: usize
            ) -> $crate::Fmi2Status;
            }
            co_simulation {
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
        }
    };
}

/// How many common and Co-Simulation functions [`with_fmi2_functions!`] lists: what a
/// Co-Simulation FMU exports.
pub const FUNCTION_COUNT: usize = 34;
/// How many Model Exchange functions it lists.
pub const MODEL_EXCHANGE_FUNCTION_COUNT: usize = 10;

macro_rules! declarations {
    (
        common { $($c:ident as $cr:ident ($($ca:ident : $ct:ty),*) -> $cret:ty;)* }
        model_exchange { $($m:ident as $mr:ident ($($ma:ident : $mt:ty),*) -> $mret:ty;)* }
        co_simulation { $($s:ident as $sr:ident ($($sa:ident : $st:ty),*) -> $sret:ty;)* }
    ) => {
        /// The common and Co-Simulation functions of an FMI 2.0 binary, one field per
        /// function of [`with_fmi2_functions!`].
        #[allow(non_snake_case)]
        #[derive(Clone, Copy)]
        pub struct Functions {
            $(pub $c: unsafe extern "C" fn($($ct),*) -> $cret,)*
            $(pub $s: unsafe extern "C" fn($($st),*) -> $sret,)*
        }

        /// The Model Exchange functions of an FMI 2.0 binary that declares Model
        /// Exchange (a Co-Simulation-only binary need not export them).
        #[allow(non_snake_case)]
        #[derive(Clone, Copy)]
        pub struct ModelExchangeFunctions {
            $(pub $m: unsafe extern "C" fn($($mt),*) -> $mret,)*
        }

        /// The names of the common and Co-Simulation functions, in the order of
        /// [`with_fmi2_functions!`] (the fields of [`Functions`]).
        pub const FUNCTION_NAMES: [&str; FUNCTION_COUNT] =
            [$(stringify!($c),)* $(stringify!($s)),*];

        /// The names of the Model Exchange functions (the fields of
        /// [`ModelExchangeFunctions`]).
        pub const MODEL_EXCHANGE_FUNCTION_NAMES: [&str; MODEL_EXCHANGE_FUNCTION_COUNT] =
            [$(stringify!($m)),*];

        /// Each function's name, parameter types and result type as written in
        /// [`with_fmi2_functions!`], all 44 in the header's order (for the test
        /// against the headers).
        pub const SIGNATURES: [(&str, &[&str], &str); FUNCTION_COUNT + MODEL_EXCHANGE_FUNCTION_COUNT] = [
            $((stringify!($c), &[$(stringify!($ct)),*], stringify!($cret)),)*
            $((stringify!($m), &[$(stringify!($mt)),*], stringify!($mret)),)*
            $((stringify!($s), &[$(stringify!($st)),*], stringify!($sret))),*
        ];
    };
}

with_fmi2_functions!(declarations);
