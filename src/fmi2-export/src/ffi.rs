//! The C ABI of FMI 2.0 Co-Simulation. Every entry point checks its pointers,
//! the instance and the calling sequence, and runs behind a panic firewall: no
//! panic crosses into the importer's process.
//!
//! The functions here are generic over the model; [`crate::export_fmi2!`] stamps
//! out the `#[no_mangle]` symbols for one model in its cdylib (see `export.rs`).

use crate::description::Description;
use crate::instance::{mask, Instance, Status, INSTANCE_MAGIC};
use fmi_export::boundary::{
    c_str, set_debug_logging as set_debug_logging_checked, slice, slice_mut, Guarded,
};
use fmi_export::log::callback_logger;
use fmi_model::{Category, Model};
use std::ffi::{c_char, c_int};
use std::panic::{catch_unwind, AssertUnwindSafe};

// The C types, defined once in fmi2-sys; re-exported here for the layer's users.
pub use fmi2_sys::{
    Fmi2Boolean, Fmi2CallbackFunctions, Fmi2CallbackLogger, Fmi2Component, Fmi2Status, Fmi2String,
    Fmi2ValueReference, FMI2_CO_SIMULATION, FMI2_DO_STEP_STATUS, FMI2_LAST_SUCCESSFUL_TIME,
    FMI2_MODEL_EXCHANGE, FMI2_PENDING_STATUS, FMI2_TERMINATED,
};

/// The fmi2Status of a call's outcome.
#[inline]
pub fn fmi2_status(s: Status) -> Fmi2Status {
    match s {
        Status::Ok => Fmi2Status::Ok,
        Status::Warning => Fmi2Status::Warning,
        Status::Discard => Fmi2Status::Discard,
        Status::Error => Fmi2Status::Error,
        Status::Fatal => Fmi2Status::Fatal,
    }
}

// `instance` (the component pointer resolved to our instance) and `call` (the
// firewall around every instance function).
fmi_export::firewall!(
    Fmi2Component,
    Fmi2Status,
    fmi2_status,
    INSTANCE_MAGIC,
    "fmi2FreeInstance"
);

/// Decodes a percent-encoded `file:` URI (`file:///a%20b`, `file:/a`,
/// `file://localhost/a`) into a path.
pub fn file_uri_to_path(uri: &str) -> Result<String, String> {
    let rest = uri
        .strip_prefix("file:")
        .ok_or_else(|| format!("resource location '{uri}' is not a file: URI"))?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        let (authority, path) = after.split_at(after.find('/').unwrap_or(after.len()));
        if !(authority.is_empty() || authority.eq_ignore_ascii_case("localhost")) {
            return Err(format!(
                "resource location '{uri}' names the remote host '{authority}'"
            ));
        }
        path
    } else {
        rest
    };
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("resource location '{uri}' has a bad percent escape"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("resource location '{uri}' is not UTF-8"))
}

/// fmi2Instantiate for model `M`.
///
/// # Safety
/// Pointers as the FMI 2.0 standard defines them (or null, which is refused).
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    description: fn() -> &'static Description,
    instance_name: Fmi2String,
    fmu_type: c_int,
    guid: Fmi2String,
    resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        let functions = &*functions;
        let name = c_str(instance_name);
        let logger = callback_logger(
            (functions.logger, functions.component_environment),
            crate::logger::SEND,
            name.unwrap_or(""),
            logging_on != 0,
        );
        let refuse = |why: String| {
            logger.error(&format!("fmi2Instantiate: {why}"));
            std::ptr::null_mut()
        };
        let description = description();
        let Some(name) = name else {
            return refuse("instanceName is null or not UTF-8".into());
        };
        if name.is_empty() {
            return refuse("instanceName is empty".into());
        }
        let model_exchange = match fmu_type {
            FMI2_CO_SIMULATION => false,
            FMI2_MODEL_EXCHANGE if description.model_exchange.is_some() => true,
            _ if description.model_exchange.is_some() => {
                return refuse(format!(
                    "fmuType {fmu_type} requested; this FMU implements Model Exchange (0) and Co-Simulation (1)"
                ))
            }
            _ => {
                return refuse(format!(
                    "fmuType {fmu_type} requested; this FMU implements Co-Simulation (1) only"
                ))
            }
        };
        match c_str(guid) {
            Some(g) if g == description.guid => {}
            Some(g) => {
                return refuse(format!(
                    "GUID {g} does not match this FMU's GUID {}",
                    description.guid
                ))
            }
            None => return refuse("fmuGUID is null".into()),
        }
        if !resource_location.is_null() {
            let Some(uri) = c_str(resource_location) else {
                return refuse("fmuResourceLocation is not UTF-8".into());
            };
            if let Err(e) = file_uri_to_path(uri) {
                return refuse(e);
            }
        }
        let inst: Instance<M> = if model_exchange {
            Instance::new_model_exchange(description, logger)
        } else {
            Instance::new(description, logger)
        };
        description.add_user();
        Box::into_raw(Box::new(inst)) as Fmi2Component
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// FMI 2.0 pointer rules.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    call::<M>(c, F, mask::SET_DEBUG_LOGGING, |inst| {
        match slice(categories, n) {
            Some(cats) => set_debug_logging_checked(inst, F, logging_on != 0, cats),
            None => inst.fail(F, "categories is null but nCategories > 0"),
        }
    })
}

/// # Safety
/// FMI 2.0 pointer rules.
pub unsafe fn setup_experiment<M: Model>(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> Fmi2Status {
    call::<M>(c, "fmi2SetupExperiment", mask::SETUP_EXPERIMENT, |inst| {
        inst.setup_experiment(
            (tolerance_defined != 0).then_some(tolerance),
            start_time,
            (stop_time_defined != 0).then_some(stop_time),
        )
    })
}

// The calls that are one firewalled call of the instance (`|inst, f|`: `f` the C name).
fmi_export::firewalled_entry_points! {
    call, Fmi2Component, Fmi2Status, Model;
    enter_initialization_mode() = "fmi2EnterInitializationMode", mask::ENTER_INITIALIZATION_MODE
        => |inst| inst.enter_initialization_mode();
    exit_initialization_mode() = "fmi2ExitInitializationMode", mask::EXIT_INITIALIZATION_MODE
        => |inst| inst.exit_initialization_mode();
    terminate() = "fmi2Terminate", mask::TERMINATE => |inst| inst.terminate();
    reset() = "fmi2Reset", mask::RESET => |inst| inst.reset();
    /// The model has no String variables: any value reference is unknown.
    get_string(vr: *const Fmi2ValueReference, n: usize, _value: *mut Fmi2String)
        = "fmi2GetString", mask::GET => |inst, f| no_strings(inst, f, vr, n);
    set_string(vr: *const Fmi2ValueReference, n: usize, _value: *const Fmi2String)
        = "fmi2SetString", mask::SET => |inst, f| no_strings(inst, f, vr, n);
    do_step(point: f64, step: f64, _no_set_fmu_state_prior: Fmi2Boolean)
        = "fmi2DoStep", mask::DO_STEP => |inst| inst.do_step(point, step);
    // Declared unsupported in the model description; bound so importers can load us
    // (only the instance is looked at).
    /// fmi2GetDirectionalDerivative: declared unsupported.
    get_directional_derivative() = "fmi2GetDirectionalDerivative", mask::DIRECTIONAL_DERIVATIVE
        => |inst, f| not_supported(inst, f, "providesDirectionalDerivative is false");
    /// fmi2SetRealInputDerivatives: declared unsupported.
    set_real_input_derivatives() = "fmi2SetRealInputDerivatives", mask::SET_INPUT_DERIVATIVES
        => |inst, f| not_supported(inst, f, "canInterpolateInputs is false");
    /// fmi2GetRealOutputDerivatives: declared unsupported.
    get_real_output_derivatives() = "fmi2GetRealOutputDerivatives", mask::GET_OUTPUT_DERIVATIVES
        => |inst, f| not_supported(inst, f, "maxOutputDerivativeOrder is 0");
    /// fmi2CancelStep: never a step to cancel.
    cancel_step() = "fmi2CancelStep", mask::CANCEL_STEP
        => |inst, f| not_supported(inst, f, "steps are never asynchronous");
}

/// The get and set of the variable types the models have: the arrays checked, then
/// the instance's get or set of the type.
macro_rules! values {
    ($($name:ident($pointer:tt $ty:ty, $slice:ident) = $fname:literal, $mask:ident;)*) => {
        fmi_export::firewalled_entry_points! {
            call, Fmi2Component, Fmi2Status, Model;
            $(
                $name(vr: *const Fmi2ValueReference, n: usize, value: *$pointer $ty)
                    = $fname, mask::$mask => |inst, f| {
                        let (Some(vrs), Some(values)) = (slice(vr, n), $slice(value, n)) else {
                            return inst.fail(f, "vr or value is null but nvr > 0");
                        };
                        inst.$name(vrs, values)
                    };
            )*
        }
    };
}

values! {
    get_real(mut f64, slice_mut) = "fmi2GetReal", GET;
    get_integer(mut c_int, slice_mut) = "fmi2GetInteger", GET;
    get_boolean(mut Fmi2Boolean, slice_mut) = "fmi2GetBoolean", GET;
    set_real(const f64, slice) = "fmi2SetReal", SET;
    set_integer(const c_int, slice) = "fmi2SetInteger", SET;
    set_boolean(const Fmi2Boolean, slice) = "fmi2SetBoolean", SET;
}

unsafe fn no_strings<M: Model>(
    inst: &mut Instance<M>,
    function: &str,
    vr: *const Fmi2ValueReference,
    n: usize,
) -> Status {
    match slice(vr, n) {
        Some([]) => Status::Ok,
        Some(vrs) => inst.fail(
            function,
            &format!("no String variable has value reference {}", vrs[0]),
        ),
        None => inst.fail(function, "vr is null but nvr > 0"),
    }
}

/// A function declared unsupported: an error naming why.
fn not_supported<M: Model>(inst: &mut Instance<M>, function: &str, why: &str) -> Status {
    inst.fail(function, &format!("not supported: {why}"))
}

/// fmi2GetTypesPlatform and fmi2GetVersion.
pub const TYPES_PLATFORM: &std::ffi::CStr = c"default";
pub const VERSION: &std::ffi::CStr = c"2.0";

/// The fmi2Get*Status calls: the value of a status kind that has one here
/// (`answer`), else Discard with a message saying why (`missing`); no asynchronous step
/// is ever pending.
///
/// # Safety
/// `value` is null or valid for a write.
unsafe fn status<M: Model, T>(
    inst: &mut Instance<M>,
    function: &str,
    value: *mut T,
    answer: Option<T>,
    missing: impl FnOnce() -> String,
) -> Status {
    if value.is_null() {
        return inst.fail(function, "value is null");
    }
    match answer {
        Some(v) => {
            *value = v;
            Status::Ok
        }
        None => {
            let why = missing();
            inst.logger()
                .log(Category::StatusDiscard, &format!("{function}: {why}"));
            Status::Discard
        }
    }
}

fmi_export::firewalled_entry_points! {
    call, Fmi2Component, Fmi2Status, Model;
    get_status(kind: c_int, value: *mut Fmi2Status) = "fmi2GetStatus", mask::GET_STATUS
        => |inst, f| status(inst, f, value, None, || match kind {
            FMI2_DO_STEP_STATUS | FMI2_PENDING_STATUS => {
                "no asynchronous step is ever pending".into()
            }
            _ => format!("status kind {kind} has no fmi2Status value"),
        });
    get_real_status(kind: c_int, value: *mut f64) = "fmi2GetRealStatus", mask::GET_STATUS
        => |inst, f| {
            let answer = (kind == FMI2_LAST_SUCCESSFUL_TIME).then(|| inst.last_successful_time());
            status(inst, f, value, answer, || {
                format!("status kind {kind} has no Real value (fmi2LastSuccessfulTime = 2 has)")
            })
        };
    get_integer_status(kind: c_int, value: *mut c_int) = "fmi2GetIntegerStatus", mask::GET_STATUS
        => |inst, f| status(inst, f, value, None, || {
            format!("status kind {kind} has no Integer value")
        });
    get_boolean_status(kind: c_int, value: *mut Fmi2Boolean)
        = "fmi2GetBooleanStatus", mask::GET_STATUS
        => |inst, f| {
            let answer = (kind == FMI2_TERMINATED).then(|| inst.terminated() as Fmi2Boolean);
            status(inst, f, value, answer, || {
                format!("status kind {kind} has no Boolean value (fmi2Terminated = 3 has)")
            })
        };
    get_string_status(kind: c_int, value: *mut Fmi2String) = "fmi2GetStringStatus", mask::GET_STATUS
        => |inst, f| status(inst, f, value, None, || {
            format!("status kind {kind} has no String value")
        });
}

// FMU state: the calls shared with the FMI 3.0 layer (`fmi_export::fmu_state`), on
// what `Instance` saves (its `SavesState`).
fmi_export::fmu_state_entry_points!(
    Fmi2Component,
    Fmi2Status,
    c_char,
    mask::FMU_STATE,
    [
        "fmi2GetFMUstate",
        "fmi2SetFMUstate",
        "fmi2FreeFMUstate",
        "fmi2SerializedFMUstateSize",
        "fmi2SerializeFMUstate",
        "fmi2DeSerializeFMUstate"
    ]
);
