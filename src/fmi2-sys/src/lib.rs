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
///
/// The list writes each shape of signature once: `fn` a function written out, `call`
/// one on an instance (`c: Fmi2Component` first, an `Fmi2Status` back), and the
/// families of one shape by their names and element types (`instance`: the instance
/// alone; `values`: get and set of variables, with `order` of real derivatives;
/// `status`: the status kinds; `reals_out`: an array of continuous-state reals).
/// `__fmi2_expand!` writes them out before the callback sees them, so the callback
/// gets every function as `name as rust(arguments) -> result;`.
#[macro_export]
macro_rules! with_fmi2_functions {
    ($($callback:ident)::+ $(; $($prefix:tt)*)?) => {
        $crate::__fmi2_expand! {
            [$($callback)::+] [$($($prefix)*)?] []
            common [] {
                fn fmi2GetTypesPlatform as get_types_platform() -> *const ::core::ffi::c_char;
                fn fmi2GetVersion as get_version() -> *const ::core::ffi::c_char;
                call fmi2SetDebugLogging as set_debug_logging(
                    logging_on: $crate::Fmi2Boolean,
                    n_categories: usize,
                    categories: *const $crate::Fmi2String
                );
                fn fmi2Instantiate as instantiate(
                    instance_name: $crate::Fmi2String,
                    fmu_type: $crate::Fmi2Type,
                    fmu_guid: $crate::Fmi2String,
                    fmu_resource_location: $crate::Fmi2String,
                    functions: *const $crate::Fmi2CallbackFunctions,
                    visible: $crate::Fmi2Boolean,
                    logging_on: $crate::Fmi2Boolean
                ) -> $crate::Fmi2Component;
                fn fmi2FreeInstance as free_instance(c: $crate::Fmi2Component) -> ();
                call fmi2SetupExperiment as setup_experiment(
                    tolerance_defined: $crate::Fmi2Boolean,
                    tolerance: $crate::Fmi2Real,
                    start_time: $crate::Fmi2Real,
                    stop_time_defined: $crate::Fmi2Boolean,
                    stop_time: $crate::Fmi2Real
                );
                instance {
                    fmi2EnterInitializationMode as enter_initialization_mode,
                    fmi2ExitInitializationMode as exit_initialization_mode,
                    fmi2Terminate as terminate, fmi2Reset as reset,
                }
                values(mut) {
                    fmi2GetReal as get_real: Fmi2Real, fmi2GetInteger as get_integer: Fmi2Integer,
                    fmi2GetBoolean as get_boolean: Fmi2Boolean, fmi2GetString as get_string: Fmi2String,
                }
                values(const) {
                    fmi2SetReal as set_real: Fmi2Real, fmi2SetInteger as set_integer: Fmi2Integer,
                    fmi2SetBoolean as set_boolean: Fmi2Boolean, fmi2SetString as set_string: Fmi2String,
                }
                call fmi2GetFMUstate as get_fmu_state(fmu_state: *mut $crate::Fmi2FMUstate);
                call fmi2SetFMUstate as set_fmu_state(fmu_state: $crate::Fmi2FMUstate);
                call fmi2FreeFMUstate as free_fmu_state(fmu_state: *mut $crate::Fmi2FMUstate);
                call fmi2SerializedFMUstateSize as serialized_fmu_state_size(
                    fmu_state: $crate::Fmi2FMUstate,
                    size: *mut usize
                );
                call fmi2SerializeFMUstate as serialize_fmu_state(
                    fmu_state: $crate::Fmi2FMUstate,
                    serialized_state: *mut $crate::Fmi2Byte,
                    size: usize
                );
                call fmi2DeSerializeFMUstate as deserialize_fmu_state(
                    serialized_state: *const $crate::Fmi2Byte,
                    size: usize,
                    fmu_state: *mut $crate::Fmi2FMUstate
                );
                call fmi2GetDirectionalDerivative as get_directional_derivative(
                    v_unknown_ref: *const $crate::Fmi2ValueReference,
                    n_unknown: usize,
                    v_known_ref: *const $crate::Fmi2ValueReference,
                    n_known: usize,
                    dv_known: *const $crate::Fmi2Real,
                    dv_unknown: *mut $crate::Fmi2Real
                );
            }
            model_exchange [] {
                instance { fmi2EnterEventMode as enter_event_mode }
                call fmi2NewDiscreteStates as new_discrete_states(
                    event_info: *mut $crate::Fmi2EventInfo
                );
                instance { fmi2EnterContinuousTimeMode as enter_continuous_time_mode }
                call fmi2CompletedIntegratorStep as completed_integrator_step(
                    no_set_fmu_state_prior_to_current_point: $crate::Fmi2Boolean,
                    enter_event_mode: *mut $crate::Fmi2Boolean,
                    terminate_simulation: *mut $crate::Fmi2Boolean
                );
                call fmi2SetTime as set_time(time: $crate::Fmi2Real);
                call fmi2SetContinuousStates as set_continuous_states(
                    x: *const $crate::Fmi2Real,
                    nx: usize
                );
                reals_out {
                    fmi2GetDerivatives as get_derivatives(derivatives, nx),
                    fmi2GetEventIndicators as get_event_indicators(event_indicators, ni),
                    fmi2GetContinuousStates as get_continuous_states(x, nx),
                    fmi2GetNominalsOfContinuousStates
                        as get_nominals_of_continuous_states(x_nominal, nx),
                }
            }
            co_simulation [] {
                values(const, order) {
                    fmi2SetRealInputDerivatives as set_real_input_derivatives: Fmi2Real,
                }
                values(mut, order) {
                    fmi2GetRealOutputDerivatives as get_real_output_derivatives: Fmi2Real,
                }
                call fmi2DoStep as do_step(
                    current_communication_point: $crate::Fmi2Real,
                    communication_step_size: $crate::Fmi2Real,
                    no_set_fmu_state_prior_to_current_point: $crate::Fmi2Boolean
                );
                instance { fmi2CancelStep as cancel_step }
                status {
                    fmi2GetStatus as get_status: Fmi2Status,
                    fmi2GetRealStatus as get_real_status: Fmi2Real,
                    fmi2GetIntegerStatus as get_integer_status: Fmi2Integer,
                    fmi2GetBooleanStatus as get_boolean_status: Fmi2Boolean,
                    fmi2GetStringStatus as get_string_status: Fmi2String,
                }
            }
        }
    };
}

/// The list of [`with_fmi2_functions!`] written out, one statement at a time: `[the
/// callback] [its tokens] [the groups done] group [its functions done] { still to
/// write } the groups still to write`. A family is written out by
/// [`__fmi2_family!`], which pushes its functions back (`@push`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_expand {
    // The functions of a family, after those of the group done, and what is left of
    // the family (if it is written out a function at a time) in front of the rest.
    (
        @push [$($new:tt)*] [$($left:tt)*]
        $cb:tt $prefix:tt $done:tt $group:ident [$($acc:tt)*] { $($more:tt)* } $($groups:tt)*
    ) => {
        $crate::__fmi2_expand! {
            $cb $prefix $done $group [$($acc)* $($new)*] { $($left)* $($more)* } $($groups)*
        }
    };
    // Every group written out: the callback.
    ([$($callback:tt)*] [$($prefix:tt)*] [$($done:tt)*]) => {
        $($callback)*! { $($prefix)* $($done)* }
    };
    // A group written out.
    ($cb:tt $prefix:tt [$($done:tt)*] $group:ident [$($acc:tt)*] {} $($groups:tt)*) => {
        $crate::__fmi2_expand! { $cb $prefix [$($done)* $group { $($acc)* }] $($groups)* }
    };
    // A function of its own shape, as written.
    (
        $cb:tt $prefix:tt $done:tt $group:ident [$($acc:tt)*]
        { fn $n:ident as $r:ident ($($a:ident : $t:ty),*) -> $ret:ty; $($more:tt)* }
        $($groups:tt)*
    ) => {
        $crate::__fmi2_expand! {
            $cb $prefix $done $group [$($acc)* $n as $r ($($a : $t),*) -> $ret;]
            { $($more)* } $($groups)*
        }
    };
    // A call on an instance (`c`, first) with its arguments, answering a status.
    (
        $cb:tt $prefix:tt $done:tt $group:ident [$($acc:tt)*]
        { call $n:ident as $r:ident ($($a:ident : $t:ty),*); $($more:tt)* }
        $($groups:tt)*
    ) => {
        $crate::__fmi2_expand! {
            $cb $prefix $done $group
            [$($acc)* $n as $r (c: $crate::Fmi2Component $(, $a : $t)*) -> $crate::Fmi2Status;]
            { $($more)* } $($groups)*
        }
    };
    // A family: its functions from `__fmi2_family!`.
    (
        $cb:tt $prefix:tt $done:tt $group:ident $acc:tt
        { $kind:ident $(($($how:tt)*))? { $($family:tt)* } $($more:tt)* }
        $($groups:tt)*
    ) => {
        $crate::__fmi2_family! {
            $kind $(($($how)*))? { $($family)* }
            ($cb $prefix $done $group $acc { $($more)* } $($groups)*)
        }
    };
}

/// The families of [`with_fmi2_functions!`], each a shape written once: the names
/// (and element types) of its functions in, their signatures out (to
/// [`__fmi2_expand!`], with the state it passed).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_family {
    // Nothing (left) of a family.
    ($kind:ident $(($($how:tt)*))? {} ($($state:tt)*)) => {
        $crate::__fmi2_expand! { @push [] [] $($state)* }
    };
    // The instance alone.
    (instance { $($n:ident as $r:ident),* $(,)? } ($($state:tt)*)) => {
        $crate::__fmi2_expand! {
            @push [$($n as $r (c: $crate::Fmi2Component) -> $crate::Fmi2Status;)*] [] $($state)*
        }
    };
    // fmi2Get* (`values(mut)`) and fmi2Set* (`values(const)`) of one variable type:
    // the values of the value references, an array of `nvr`; with `order`, the
    // derivatives of real inputs or outputs, of the order of each.
    // (A function at a time: `order` is optional.)
    (
        values($pointer:tt $(, $order:ident)?)
        { $n:ident as $r:ident : $t:ident $(, $($rest:tt)*)? } ($($state:tt)*)
    ) => {
        $crate::__fmi2_expand! {
            @push [$n as $r (
                c: $crate::Fmi2Component,
                vr: *const $crate::Fmi2ValueReference,
                nvr: usize,
                $($order: *const $crate::Fmi2Integer,)?
                value: *$pointer $crate::$t
            ) -> $crate::Fmi2Status;]
            [values($pointer $(, $order)?) { $($($rest)*)? }] $($state)*
        }
    };
    // fmi2Get*Status: the status of one kind.
    (status { $($n:ident as $r:ident : $t:ident),* $(,)? } ($($state:tt)*)) => {
        $crate::__fmi2_expand! {
            @push [$($n as $r (
                c: $crate::Fmi2Component,
                s: $crate::Fmi2StatusKind,
                value: *mut $crate::$t
            ) -> $crate::Fmi2Status;)*] [] $($state)*
        }
    };
    // A real per continuous state (or event indicator), into an array of its size.
    (reals_out { $($n:ident as $r:ident ($array:ident, $size:ident)),* $(,)? } ($($state:tt)*)) => {
        $crate::__fmi2_expand! {
            @push [$($n as $r (
                c: $crate::Fmi2Component,
                $array: *mut $crate::Fmi2Real,
                $size: usize
            ) -> $crate::Fmi2Status;)*] [] $($state)*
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
