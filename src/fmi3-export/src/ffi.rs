//! The C ABI of FMI 3.0 Co-Simulation. Every entry point checks its pointers, the
//! instance and the calling sequence, and runs behind a panic firewall: no panic
//! crosses into the importer's process.
//!
//! The functions here are generic over the model; [`crate::export_fmi3!`]
//! (`export.rs`) stamps out the `#[no_mangle]` symbols for one model in its cdylib.

use crate::description::Fmi3Description;
use crate::instance::{mask, Instance, Status, INSTANCE_MAGIC};
use crate::logger::{Fmi3LogMessageCallback, SEND};
use crate::values::Family;
use fmi_export::boundary::{
    c_str, set_debug_logging as set_debug_logging_checked, slice, slice_mut, Guarded,
};
use fmi_export::log::callback_logger;
use fmi_model::{Logger, Model};
use std::ffi::{c_char, c_int, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

pub type Fmi3Instance = *mut c_void;
pub type Fmi3ValueReference = u32;
pub type Fmi3String = *const c_char;
/// `fmi3Boolean` is C's `bool`. Arrays of it are read as bytes (any non-zero byte is
/// true, never an invalid Rust `bool`); by-value arguments are C `bool`s.
pub type Fmi3BooleanByte = u8;

/// `fmi3Status`: the outcome of a call as the layer has it (`fmi_export::Status`,
/// `#[repr(C)]` with FMI 3.0's values).
pub type Fmi3Status = Status;

/// fmi3GetVersion.
pub const VERSION: &CStr = c"3.0";

// `instance` (the instance pointer resolved to our instance) and `call` (the
// firewall around every instance function).
fmi_export::firewall!(
    Fmi3Instance,
    Fmi3Status,
    std::convert::identity,
    INSTANCE_MAGIC,
    "fmi3FreeInstance"
);

/// The arguments every fmi3Instantiate* has (the interface's own come apart), with
/// the function's name.
pub struct InstantiateArgs {
    pub function: &'static str,
    pub instance_name: Fmi3String,
    pub token: Fmi3String,
    pub resource_path: Fmi3String,
    pub logging_on: bool,
    pub environment: *mut c_void,
    pub log_message: Option<Fmi3LogMessageCallback>,
}

/// What every fmi3Instantiate* checks alike (instance name, instantiation token,
/// resource path), done: the logger and the description, to which the interface adds
/// its own checks ([`Instantiation::refuse`]) before [`Instantiation::create`].
pub(crate) struct Instantiation {
    function: &'static str,
    pub logger: Logger,
    pub description: &'static Fmi3Description,
}

impl Instantiation {
    /// Behind the panic firewall: the common checks of `args`, then `finish` (the
    /// interface's checks and the new instance); null when either refuses.
    ///
    /// # Safety
    /// Pointers as the FMI 3.0 standard defines them (null where a value is required
    /// is refused).
    pub(crate) unsafe fn guarded(
        description: fn() -> &'static Fmi3Description,
        args: InstantiateArgs,
        finish: impl FnOnce(Self) -> Option<Fmi3Instance>,
    ) -> Fmi3Instance {
        let result = catch_unwind(AssertUnwindSafe(|| {
            Self::begin(description, &args).and_then(finish)
        }));
        result.ok().flatten().unwrap_or(std::ptr::null_mut())
    }

    /// Checks the arguments; `None` when they are refused (the refusal is logged).
    ///
    /// # Safety
    /// As for [`Instantiation::guarded`].
    unsafe fn begin(
        description: fn() -> &'static Fmi3Description,
        args: &InstantiateArgs,
    ) -> Option<Self> {
        let name = c_str(args.instance_name);
        let logger = callback_logger(
            (args.log_message, args.environment),
            SEND,
            name.unwrap_or(""),
            args.logging_on,
        );
        let this = Instantiation {
            function: args.function,
            logger,
            description: description(),
        };
        let Some(name) = name else {
            return this.refuse("instanceName is null or not UTF-8");
        };
        if name.is_empty() {
            return this.refuse("instanceName is empty");
        }
        let expected = &this.description.instantiation_token;
        match c_str(args.token) {
            Some(t) if t == expected => {}
            Some(t) => {
                return this.refuse(&format!(
                    "instantiationToken {t} does not match this FMU's {expected}"
                ))
            }
            None => return this.refuse("instantiationToken is null or not UTF-8"),
        }
        if !args.resource_path.is_null() && c_str(args.resource_path).is_none() {
            return this.refuse("resourcePath is not UTF-8");
        }
        Some(this)
    }

    /// Logs why the instantiation is refused.
    pub(crate) fn refuse<T>(&self, why: &str) -> Option<T> {
        self.logger.error(&format!("{}: {why}", self.function));
        None
    }

    /// The new instance, counted as a user of the description.
    pub(crate) fn create<M: Model>(self, model_exchange: bool) -> Fmi3Instance {
        let inst: Instance<M> = if model_exchange {
            Instance::new_model_exchange(self.description, self.logger)
        } else {
            Instance::new(self.description, self.logger)
        };
        self.description.base.add_user();
        Box::into_raw(Box::new(inst)) as Fmi3Instance
    }
}

/// fmi3InstantiateCoSimulation for model `M`.
///
/// # Safety
/// Pointers as the FMI 3.0 standard defines them (null where a value is required is
/// refused).
pub unsafe fn instantiate_co_simulation<M: Model>(
    description: fn() -> &'static Fmi3Description,
    args: InstantiateArgs,
    event_mode_used: bool,
    early_return_allowed: bool,
    required_intermediate: *const Fmi3ValueReference,
    n_required_intermediate: usize,
    intermediate_update: *const c_void,
) -> Fmi3Instance {
    Instantiation::guarded(description, args, |this| {
        if event_mode_used {
            return this
                .refuse("eventModeUsed is true, but this FMU declares hasEventMode=\"false\"");
        }
        // Early return is allowed but never used: a step always runs to its end.
        let _ = early_return_allowed;
        let _ = intermediate_update;
        if n_required_intermediate > 0 {
            let vr = slice(required_intermediate, n_required_intermediate)
                .and_then(|s| s.first().copied());
            return this.refuse(&format!(
                "requiredIntermediateVariables ({}) given, but this FMU provides no intermediate update",
                vr.map_or("null".to_string(), |v| format!("value reference {v}, ..."))
            ));
        }
        Some(this.create::<M>(false))
    })
}

/// Model Exchange and Scheduled Execution are not declared: instantiation is refused
/// with a message to the logger.
///
/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn instantiate_not_declared(args: InstantiateArgs, interface: &str) -> Fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let name = c_str(args.instance_name).unwrap_or("");
        let logger = callback_logger((args.log_message, args.environment), SEND, name, false);
        logger.error(&format!(
            "{}: this FMU does not declare {interface}; use fmi3InstantiateCoSimulation",
            args.function
        ));
    }));
    std::ptr::null_mut()
}

// The calls that are one firewalled call of the instance (`|inst, f|`: `f` the C name).
fmi_export::firewalled_entry_points! {
    call, Fmi3Instance, Fmi3Status, Model;
    set_debug_logging(logging_on: bool, n: usize, categories: *const Fmi3String)
        = "fmi3SetDebugLogging", mask::SET_DEBUG_LOGGING => |inst, f| match slice(categories, n) {
            Some(cats) => set_debug_logging_checked(inst, f, logging_on, cats),
            None => inst.fail(f, "categories is null but nCategories > 0"),
        };
    enter_initialization_mode(
        tolerance_defined: bool,
        tolerance: f64,
        start_time: f64,
        stop_time_defined: bool,
        stop_time: f64
    ) = "fmi3EnterInitializationMode", mask::ENTER_INITIALIZATION_MODE
        => |inst| inst.enter_initialization_mode(
            tolerance_defined.then_some(tolerance),
            start_time,
            stop_time_defined.then_some(stop_time),
        );
    exit_initialization_mode() = "fmi3ExitInitializationMode", mask::EXIT_INITIALIZATION_MODE
        => |inst| inst.exit_initialization_mode();
    terminate() = "fmi3Terminate", mask::TERMINATE => |inst| inst.terminate();
    reset() = "fmi3Reset", mask::RESET => |inst| inst.reset();
}

/// A function of a mode or capability this FMU does not declare: an error naming why.
///
/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn unsupported<M: Model>(c: Fmi3Instance, function: &str, why: &str) -> Fmi3Status {
    let Some(inst) = instance::<M>(c) else {
        return Fmi3Status::Error;
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        inst.fail(function, &format!("not supported: {why}"))
    }));
    result.unwrap_or(Status::Error)
}

/// The element type of a get/set family the models have (Float64, Int32, Int64 for
/// the enumerations, Boolean as bytes), with the instance's checked get and set of it:
/// the C entry points of the four families are [`get`] and [`set`] of their type.
pub trait Fmi3Value: Copy {
    const GET: &'static str;
    const SET: &'static str;
    fn get<M: Model>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [Self]) -> Status;
    fn set<M: Model>(inst: &mut Instance<M>, vrs: &[u32], values: &[Self]) -> Status;
}

impl Fmi3Value for f64 {
    const GET: &'static str = "fmi3GetFloat64";
    const SET: &'static str = "fmi3SetFloat64";
    #[inline]
    fn get<M: Model>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [f64]) -> Status {
        inst.get_float64(vrs, out)
    }
    #[inline]
    fn set<M: Model>(inst: &mut Instance<M>, vrs: &[u32], values: &[f64]) -> Status {
        inst.set_float64(vrs, values)
    }
}

/// The Int32 and Int64 (enumeration) families.
macro_rules! integer_family {
    ($ty:ty, $family:ident, $get:literal, $set:literal) => {
        impl Fmi3Value for $ty {
            const GET: &'static str = $get;
            const SET: &'static str = $set;
            fn get<M: Model>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [$ty]) -> Status {
                inst.get_integers(Self::GET, Family::$family, vrs, out)
            }
            fn set<M: Model>(inst: &mut Instance<M>, vrs: &[u32], values: &[$ty]) -> Status {
                inst.set_integers(Self::SET, Family::$family, vrs, values)
            }
        }
    };
}
integer_family!(i32, Int32, "fmi3GetInt32", "fmi3SetInt32");
integer_family!(i64, Int64, "fmi3GetInt64", "fmi3SetInt64");

impl Fmi3Value for Fmi3BooleanByte {
    const GET: &'static str = "fmi3GetBoolean";
    const SET: &'static str = "fmi3SetBoolean";
    #[inline]
    fn get<M: Model>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [u8]) -> Status {
        inst.get_boolean(vrs, out)
    }
    #[inline]
    fn set<M: Model>(inst: &mut Instance<M>, vrs: &[u32], values: &[u8]) -> Status {
        inst.set_boolean(vrs, values)
    }
}

#[cold]
#[inline(never)]
fn null_arrays<M: Model>(inst: &mut Instance<M>, function: &str) -> Status {
    inst.fail(
        function,
        "valueReferences or values is null but nValueReferences or nValues > 0",
    )
}

/// fmi3GetFloat64, fmi3GetInt32, fmi3GetInt64, fmi3GetBoolean.
///
/// # Safety
/// FMI 3.0 pointer rules.
#[inline]
pub unsafe fn get<M: Model, T: Fmi3Value>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n: usize,
) -> Fmi3Status {
    call::<M>(c, T::GET, mask::GET, |inst| {
        match (slice(vr, nvr), slice_mut(values, n)) {
            (Some(vrs), Some(out)) => T::get(inst, vrs, out),
            _ => null_arrays(inst, T::GET),
        }
    })
}

/// fmi3SetFloat64, fmi3SetInt32, fmi3SetInt64, fmi3SetBoolean.
///
/// # Safety
/// FMI 3.0 pointer rules.
#[inline]
pub unsafe fn set<M: Model, T: Fmi3Value>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n: usize,
) -> Fmi3Status {
    call::<M>(c, T::SET, mask::SET, |inst| {
        match (slice(vr, nvr), slice(values, n)) {
            (Some(vrs), Some(vals)) => T::set(inst, vrs, vals),
            _ => null_arrays(inst, T::SET),
        }
    })
}

/// A get or set of a type family none of the model's variables has (Float32, the
/// other integers, String, Binary, Clock): the empty call succeeds, any value
/// reference is refused naming what it is.
///
/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn no_variables<M: Model>(
    c: Fmi3Instance,
    function: &str,
    allowed: u32,
    family: Family,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    call::<M>(c, function, allowed, |inst| match slice(vr, nvr) {
        Some(vrs) => inst.no_variables(function, vrs, family),
        None => inst.fail(function, "valueReferences is null but nValueReferences > 0"),
    })
}

fmi_export::firewalled_entry_points! {
    call, Fmi3Instance, Fmi3Status, Model;
    #[allow(clippy::too_many_arguments)]
    do_step(
        point: f64,
        step: f64,
        _no_set_fmu_state_prior: bool,
        event_handling_needed: *mut bool,
        terminate_simulation: *mut bool,
        early_return: *mut bool,
        last_successful_time: *mut f64
    ) = "fmi3DoStep", mask::DO_STEP => |inst, f| {
        if event_handling_needed.is_null()
            || terminate_simulation.is_null()
            || early_return.is_null()
            || last_successful_time.is_null()
        {
            return inst.fail(
                f,
                "eventHandlingNeeded, terminateSimulation, earlyReturn and lastSuccessfulTime must not be null",
            );
        }
        let (status, terminate, last) = inst.do_step(point, step);
        *event_handling_needed = false;
        *terminate_simulation = terminate;
        *early_return = false;
        *last_successful_time = last;
        status
    };
}

// FMU state: the calls both versions share (`fmi_export::fmu_state`), on what
// `Instance` saves (its `SavesState`).
fmi_export::fmu_state_entry_points!(
    Fmi3Instance,
    Fmi3Status,
    u8,
    mask::FMU_STATE,
    [
        "fmi3GetFMUState",
        "fmi3SetFMUState",
        "fmi3FreeFMUState",
        "fmi3SerializedFMUStateSize",
        "fmi3SerializeFMUState",
        "fmi3DeserializeFMUState"
    ]
);

pub type LogCallback = Fmi3LogMessageCallback;

// The status values are FMI 3.0's; c_int is the C enum's representation.
const _: () = assert!(std::mem::size_of::<Fmi3Status>() == std::mem::size_of::<c_int>());
