//! The macro that stamps out the `#[no_mangle]` FMI 3.0 symbols of one model in its
//! cdylib ([`crate::export_fmi3!`]), each a one-line call of the generic entry point
//! in [`crate::ffi`] (or [`crate::me`] for Model Exchange).

/// Stamps out all FMI 3.0 symbols for one model type. Use once, in the model's FMI
/// 3.0 cdylib crate: `fmi3_export::export_fmi3!(MyModel);`
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        $crate::export_fmi3!(@module $model, __fmi3_cs_only);
    };
    ($model:ty, model_exchange) => {
        $crate::export_fmi3!(@module $model, __fmi3_model_exchange);
    };
    (@module $model:ty, $interfaces:ident) => {
        mod __fmi3_exports {
            use super::*;
            use std::ffi::{c_char, c_void};
            use $crate::ffi as f;
            use $crate::ffi::{Fmi3BooleanByte, Fmi3Instance, Fmi3Status, Fmi3String};
            use $crate::instance::mask;
            use $crate::values::Family;
            type M = $model;
            type Vr = u32;
            type Log = Option<$crate::ffi::LogCallback>;

            // The description, fmi3ExitInitializationMode and the Model Exchange
            // functions: implemented, or refused when the model is Co-Simulation only.
            $crate::$interfaces!();

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                f::VERSION.as_ptr()
            }
            $crate::__fmi3_forward!(
                fmi3SetDebugLogging(c: Fmi3Instance, on: bool, n: usize, cats: *const Fmi3String)
                    -> Fmi3Status => f::set_debug_logging;
            );

            $crate::__fmi3_instantiate!(
                fmi3InstantiateCoSimulation(
                    event_mode_used: bool,
                    early_return_allowed: bool,
                    required: *const Vr,
                    n_required: usize;
                    intermediate: *const c_void
                ) => |args| f::instantiate_co_simulation::<M>(
                    description,
                    args,
                    event_mode_used,
                    early_return_allowed,
                    required,
                    n_required,
                    intermediate,
                );
                fmi3InstantiateScheduledExecution(
                    ;
                    _clock_update: *const c_void,
                    _lock: *const c_void,
                    _unlock: *const c_void
                ) => |args| f::instantiate_not_declared(args, "Scheduled Execution");
            );
            $crate::__fmi3_forward!(
                fmi3FreeInstance(c: Fmi3Instance) -> () => f::free_instance;
                fmi3EnterInitializationMode(
                    c: Fmi3Instance,
                    tol_defined: bool,
                    tol: f64,
                    start: f64,
                    stop_defined: bool,
                    stop: f64
                ) -> Fmi3Status => f::enter_initialization_mode;
                fmi3Terminate(c: Fmi3Instance) -> Fmi3Status => f::terminate;
                fmi3Reset(c: Fmi3Instance) -> Fmi3Status => f::reset;
            );

            // The types the models' variables have.
            $crate::__fmi3_get_set!(
                fmi3GetFloat64, fmi3SetFloat64, f64;
                fmi3GetInt32, fmi3SetInt32, i32;
                fmi3GetInt64, fmi3SetInt64, i64;
                fmi3GetBoolean, fmi3SetBoolean, Fmi3BooleanByte
            );

            // The types no variable of the model has (with the C arguments after the
            // value references, unread): the empty call succeeds, any value reference
            // is refused.
            $crate::__fmi3_no_variables!(
                fmi3GetFloat32(_v: *mut c_void, _n: usize) => GET, Float32;
                fmi3SetFloat32(_v: *const c_void, _n: usize) => SET, Float32;
                fmi3GetInt8(_v: *mut c_void, _n: usize) => GET, Int8;
                fmi3SetInt8(_v: *const c_void, _n: usize) => SET, Int8;
                fmi3GetUInt8(_v: *mut c_void, _n: usize) => GET, UInt8;
                fmi3SetUInt8(_v: *const c_void, _n: usize) => SET, UInt8;
                fmi3GetInt16(_v: *mut c_void, _n: usize) => GET, Int16;
                fmi3SetInt16(_v: *const c_void, _n: usize) => SET, Int16;
                fmi3GetUInt16(_v: *mut c_void, _n: usize) => GET, UInt16;
                fmi3SetUInt16(_v: *const c_void, _n: usize) => SET, UInt16;
                fmi3GetUInt32(_v: *mut c_void, _n: usize) => GET, UInt32;
                fmi3SetUInt32(_v: *const c_void, _n: usize) => SET, UInt32;
                fmi3GetUInt64(_v: *mut c_void, _n: usize) => GET, UInt64;
                fmi3SetUInt64(_v: *const c_void, _n: usize) => SET, UInt64;
                fmi3GetString(_v: *mut c_void, _n: usize) => GET, String;
                fmi3SetString(_v: *const c_void, _n: usize) => SET, String;
                fmi3GetBinary(_sizes: *mut usize, _v: *mut *const u8, _n: usize) => GET, Binary;
                fmi3SetBinary(_sizes: *const usize, _v: *const *const u8, _n: usize) => SET, Binary;
                fmi3GetClock(_v: *mut bool) => GET, Clock;
                fmi3SetClock(_v: *const bool) => SET, Clock;
            );

            $crate::__fmi3_unsupported!(
                fmi3GetNumberOfVariableDependencies(_vr: Vr, _n: *mut usize) => "providesPerElementDependencies is false; the ModelStructure declares the dependencies";
                fmi3GetVariableDependencies(_dependent: Vr, _element_dependent: *mut usize, _independents: *mut Vr, _element_independents: *mut usize, _kinds: *mut i32, _n: usize) => "providesPerElementDependencies is false; the ModelStructure declares the dependencies";
            );

            // FMU state (`fmi_export::fmu_state`).
            $crate::__fmi3_forward!(
                fmi3GetFMUState(c: Fmi3Instance, s: *mut *mut c_void) -> Fmi3Status
                    => f::get_fmu_state;
                fmi3SetFMUState(c: Fmi3Instance, s: *mut c_void) -> Fmi3Status => f::set_fmu_state;
                fmi3FreeFMUState(c: Fmi3Instance, s: *mut *mut c_void) -> Fmi3Status
                    => f::free_fmu_state;
                fmi3SerializedFMUStateSize(c: Fmi3Instance, s: *mut c_void, size: *mut usize)
                    -> Fmi3Status => f::serialized_fmu_state_size;
                fmi3SerializeFMUState(c: Fmi3Instance, s: *mut c_void, bytes: *mut u8, size: usize)
                    -> Fmi3Status => f::serialize_fmu_state;
                fmi3DeserializeFMUState(
                    c: Fmi3Instance,
                    bytes: *const u8,
                    size: usize,
                    s: *mut *mut c_void
                ) -> Fmi3Status => f::deserialize_fmu_state;
            );

            $crate::__fmi3_unsupported!(
                fmi3GetDirectionalDerivative(_unknowns: *const Vr, _nu: usize, _knowns: *const Vr, _nk: usize, _seed: *const f64, _ns: usize, _sensitivity: *mut f64, _nsens: usize) => "providesDirectionalDerivatives is false";
                fmi3GetAdjointDerivative(_unknowns: *const Vr, _nu: usize, _knowns: *const Vr, _nk: usize, _seed: *const f64, _ns: usize, _sensitivity: *mut f64, _nsens: usize) => "providesAdjointDerivatives is false";
                fmi3EnterConfigurationMode() => "the FMU has no structural parameters";
                fmi3ExitConfigurationMode() => "the FMU has no structural parameters";
                fmi3GetIntervalDecimal(_vr: *const Vr, _nvr: usize, _intervals: *mut f64, _qualifiers: *mut i32) => "the FMU has no clocks";
                fmi3GetIntervalFraction(_vr: *const Vr, _nvr: usize, _counters: *mut u64, _resolutions: *mut u64, _qualifiers: *mut i32) => "the FMU has no clocks";
                fmi3GetShiftDecimal(_vr: *const Vr, _nvr: usize, _shifts: *mut f64) => "the FMU has no clocks";
                fmi3GetShiftFraction(_vr: *const Vr, _nvr: usize, _counters: *mut u64, _resolutions: *mut u64) => "the FMU has no clocks";
                fmi3SetIntervalDecimal(_vr: *const Vr, _nvr: usize, _intervals: *const f64) => "the FMU has no clocks";
                fmi3SetIntervalFraction(_vr: *const Vr, _nvr: usize, _counters: *const u64, _resolutions: *const u64) => "the FMU has no clocks";
                fmi3SetShiftDecimal(_vr: *const Vr, _nvr: usize, _shifts: *const f64) => "the FMU has no clocks";
                fmi3SetShiftFraction(_vr: *const Vr, _nvr: usize, _counters: *const u64, _resolutions: *const u64) => "the FMU has no clocks";
                fmi3EvaluateDiscreteStates() => "providesEvaluateDiscreteStates is false";
                fmi3EnterStepMode() => "hasEventMode is false: Initialization Mode leads to Step Mode";
                fmi3GetOutputDerivatives(_vr: *const Vr, _nvr: usize, _orders: *const i32, _v: *mut f64, _n: usize) => "maxOutputDerivativeOrder is 0";
            );
            $crate::__fmi3_forward!(
                fmi3DoStep(
                    c: Fmi3Instance,
                    t: f64,
                    h: f64,
                    no_prior: bool,
                    event_handling_needed: *mut bool,
                    terminate: *mut bool,
                    early_return: *mut bool,
                    last_successful_time: *mut f64
                ) -> Fmi3Status => f::do_step;
            );
            $crate::__fmi3_unsupported!(
                fmi3ActivateModelPartition(_clock: Vr, _t: f64) => "Scheduled Execution is not declared";
            );
        }
    };
}

/// The description and the Model Exchange entry points of a Co-Simulation-only model.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_cs_only {
    () => {
        fn build_description() -> $crate::Fmi3Description {
            $crate::Fmi3Description::new(<M as $crate::fmi_model::Model>::definition())
                .expect("the model definition is checked by the model's tests")
        }
        $crate::fmi_export::description_cache!($crate::Fmi3Description, build_description);

        $crate::__fmi3_instantiate!(
            fmi3InstantiateModelExchange(;)
                => |args| f::instantiate_not_declared(args, "Model Exchange");
        );
        $crate::__fmi3_forward!(
            fmi3ExitInitializationMode(c: Fmi3Instance) -> Fmi3Status => f::exit_initialization_mode;
        );
        $crate::__fmi3_unsupported!(
            fmi3EnterEventMode() => "hasEventMode is false";
            fmi3UpdateDiscreteStates(_need_update: *mut bool, _terminate: *mut bool, _nominals_changed: *mut bool, _values_changed: *mut bool, _next_defined: *mut bool, _next: *mut f64) => "the FMU has no Event Mode";
            fmi3EnterContinuousTimeMode() => "Model Exchange is not declared";
            fmi3CompletedIntegratorStep(_no_prior: bool, _enter_event_mode: *mut bool, _terminate: *mut bool) => "Model Exchange is not declared";
            fmi3SetTime(_t: f64) => "Model Exchange is not declared";
            fmi3SetContinuousStates(_x: *const f64, _n: usize) => "Model Exchange is not declared";
            fmi3GetContinuousStateDerivatives(_dx: *mut f64, _n: usize) => "Model Exchange is not declared";
            fmi3GetEventIndicators(_z: *mut f64, _n: usize) => "Model Exchange is not declared";
            fmi3GetContinuousStates(_x: *mut f64, _n: usize) => "Model Exchange is not declared";
            fmi3GetNominalsOfContinuousStates(_x: *mut f64, _n: usize) => "Model Exchange is not declared";
            fmi3GetNumberOfEventIndicators(_n: *mut usize) => "Model Exchange is not declared";
            fmi3GetNumberOfContinuousStates(_n: *mut usize) => "Model Exchange is not declared";
        );
    };
}

/// The get and set symbols of the families the models' variables have: each a call of
/// [`crate::ffi::get`] or [`crate::ffi::set`] of its element type.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_get_set {
    ($($get:ident, $set:ident, $ty:ty);*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $get(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                v: *mut $ty,
                n: usize,
            ) -> Fmi3Status {
                f::get::<M, $ty>(c, vr, nvr, v, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn $set(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                v: *const $ty,
                n: usize,
            ) -> Fmi3Status {
                f::set::<M, $ty>(c, vr, nvr, v, n)
            }
        )*
    };
}

/// The get and set symbols of the families no variable of the model has: each a call
/// of [`crate::ffi::no_variables`] with the function's mask and family.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_variables {
    ($($name:ident($($arg:ident: $ty:ty),*) => $mask:ident, $family:ident;)*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                $($arg: $ty),*
            ) -> Fmi3Status {
                f::no_variables::<M>(c, stringify!($name), mask::$mask, Family::$family, vr, nvr)
            }
        )*
    };
}

/// Functions of modes or capabilities the FMU does not declare: each an error naming
/// why ([`crate::ffi::unsupported`]), with the C signature of the standard (the
/// instance first, then the arguments, unread).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_unsupported {
    ($($name:ident($($arg:ident: $ty:ty),*) => $why:expr;)*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(c: Fmi3Instance, $($arg: $ty),*) -> Fmi3Status {
                f::unsupported::<M>(c, stringify!($name), $why)
            }
        )*
    };
}

/// Symbols that are each the call of a generic entry point (`module::function`, of
/// [`crate::ffi`] or [`crate::me`]) for the model `M` with the C arguments, in order.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_forward {
    ($($name:ident($($arg:ident: $ty:ty),*) -> $ret:ty => $module:ident::$function:ident;)*) => {
        $(
            #[no_mangle]
            #[allow(clippy::too_many_arguments, clippy::unused_unit)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
                $module::$function::<M>($($arg),*)
            }
        )*
    };
}

/// The fmi3Instantiate* symbols: the arguments every one has (instance name,
/// instantiation token, resource path, visible, logging on; environment and logger
/// after the interface's own, given before and after the `;`) made one
/// [`crate::ffi::InstantiateArgs`] (`args`) for the body.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_instantiate {
    ($(
        $name:ident($($before:ident: $bt:ty),*; $($after:ident: $at:ty),*)
            => |$args:ident| $body:expr;
    )*) => {
        $(
            #[no_mangle]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn $name(
                name: Fmi3String,
                token: Fmi3String,
                resources: Fmi3String,
                _visible: bool,
                logging_on: bool,
                $($before: $bt,)*
                env: *mut c_void,
                log: Log,
                $($after: $at),*
            ) -> Fmi3Instance {
                let $args = $crate::ffi::InstantiateArgs {
                    function: stringify!($name),
                    instance_name: name,
                    token,
                    resource_path: resources,
                    logging_on,
                    environment: env,
                    log_message: log,
                };
                $body
            }
        )*
    };
}
