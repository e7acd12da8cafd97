//! The C ABI of FMI 3.0 Co-Simulation. Every entry point checks its pointers, the
//! instance and the calling sequence, and runs behind a panic firewall: no panic
//! crosses into the importer's process.
//!
//! The functions here are generic over the model; [`crate::export_fmi3!`] stamps
//! out the `#[no_mangle]` symbols for one model in its cdylib.

use crate::description::Fmi3Description;
use crate::instance::{
    mask, Family, Instance, Snapshot, SnapshotHeader, Status, INSTANCE_MAGIC, SNAPSHOT_MAGIC,
};
use fmi2_export::boundary::{c_str, checked_instance, firewall, slice, slice_mut, Guarded};
use fmi2_export::logger::{Category, Fmi3LogMessageCallback, Logger};
use fmi2_export::Model;
use std::ffi::{c_char, c_int, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

pub type Fmi3Instance = *mut c_void;
pub type Fmi3ValueReference = u32;
pub type Fmi3String = *const c_char;
/// `fmi3Boolean` is C's `bool`. Arrays of it are read as bytes (any non-zero byte is
/// true, never an invalid Rust `bool`); by-value arguments are C `bool`s.
pub type Fmi3BooleanByte = u8;

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi3Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl From<Status> for Fmi3Status {
    fn from(s: Status) -> Self {
        match s {
            Status::Ok => Fmi3Status::Ok,
            Status::Warning => Fmi3Status::Warning,
            Status::Discard => Fmi3Status::Discard,
            Status::Error => Fmi3Status::Error,
            Status::Fatal => Fmi3Status::Fatal,
        }
    }
}

/// fmi3GetVersion.
pub const VERSION: &CStr = c"3.0";

/// Resolves the instance pointer to our instance, checking it is one.
///
/// # Safety
/// `c` must be null or a pointer returned by our fmi3InstantiateCoSimulation (a
/// freed or foreign pointer is caught by the magic number on a best-effort basis).
unsafe fn instance<'a, M: Model>(c: Fmi3Instance) -> Option<&'a mut Instance<M>> {
    checked_instance(c, INSTANCE_MAGIC, std::any::TypeId::of::<M>())
}

/// The firewall around every instance function: resolves the instance, checks the
/// calling sequence against `allowed`, runs `body`, and turns a panic into an error.
///
/// # Safety
/// As for [`instance`].
pub unsafe fn call<M: Model>(
    c: Fmi3Instance,
    function: &str,
    allowed: u32,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Fmi3Status {
    let Some(inst) = instance::<M>(c) else {
        return Fmi3Status::Error;
    };
    firewall(inst, function, allowed, body).into()
}

/// fmi3InstantiateCoSimulation for model `M`.
///
/// # Safety
/// Pointers as the FMI 3.0 standard defines them (null where a value is required is
/// refused).
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    description: fn() -> &'static Fmi3Description,
    instance_name: Fmi3String,
    token: Fmi3String,
    resource_path: Fmi3String,
    _visible: bool,
    logging_on: bool,
    event_mode_used: bool,
    early_return_allowed: bool,
    required_intermediate: *const Fmi3ValueReference,
    n_required_intermediate: usize,
    environment: *mut c_void,
    log_message: Option<Fmi3LogMessageCallback>,
    intermediate_update: *const c_void,
) -> Fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let name = c_str(instance_name);
        let logger = Logger::new_fmi3(log_message, environment, name.unwrap_or(""), logging_on);
        let refuse = |why: String| {
            logger.error(&format!("fmi3InstantiateCoSimulation: {why}"));
            std::ptr::null_mut()
        };
        let description = description();
        let Some(name) = name else {
            return refuse("instanceName is null or not UTF-8".into());
        };
        if name.is_empty() {
            return refuse("instanceName is empty".into());
        }
        match c_str(token) {
            Some(t) if t == description.instantiation_token => {}
            Some(t) => {
                return refuse(format!(
                    "instantiationToken {t} does not match this FMU's {}",
                    description.instantiation_token
                ))
            }
            None => return refuse("instantiationToken is null or not UTF-8".into()),
        }
        if !resource_path.is_null() && c_str(resource_path).is_none() {
            return refuse("resourcePath is not UTF-8".into());
        }
        if event_mode_used {
            return refuse(
                "eventModeUsed is true, but this FMU declares hasEventMode=\"false\"".into(),
            );
        }
        // Early return is allowed but never used: a step always runs to its end.
        let _ = early_return_allowed;
        let _ = intermediate_update;
        if n_required_intermediate > 0 {
            let vr = slice(required_intermediate, n_required_intermediate)
                .and_then(|s| s.first().copied());
            return refuse(format!(
                "requiredIntermediateVariables ({}) given, but this FMU provides no intermediate update",
                vr.map_or("null".to_string(), |v| format!("value reference {v}, ..."))
            ));
        }
        let inst: Instance<M> = Instance::new(description, logger);
        description.base.add_user();
        Box::into_raw(Box::new(inst)) as Fmi3Instance
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// Model Exchange and Scheduled Execution are not declared: instantiation is refused
/// with a message to the logger.
///
/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn instantiate_not_declared(
    function: &str,
    interface: &str,
    instance_name: Fmi3String,
    environment: *mut c_void,
    log_message: Option<Fmi3LogMessageCallback>,
) -> Fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let logger = Logger::new_fmi3(
            log_message,
            environment,
            c_str(instance_name).unwrap_or(""),
            false,
        );
        logger.error(&format!(
            "{function}: this FMU does not declare {interface}; use fmi3InstantiateCoSimulation"
        ));
    }));
    std::ptr::null_mut()
}

/// # Safety
/// `c` is null or was returned by fmi3InstantiateCoSimulation and not freed.
pub unsafe fn free_instance<M: Model>(c: Fmi3Instance) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if let Some(inst) = instance::<M>(c) {
            inst.logger.log(Category::Calls, "fmi3FreeInstance");
            inst.magic = 0;
            let description = inst.description;
            drop(Box::from_raw(c as *mut Instance<M>));
            description.base.remove_user();
        }
    }));
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi3Instance,
    logging_on: bool,
    n: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    const F: &str = "fmi3SetDebugLogging";
    call::<M>(c, F, mask::SET_DEBUG_LOGGING, |inst| {
        let Some(cats) = slice(categories, n) else {
            return inst.fail(F, "categories is null but nCategories > 0");
        };
        if cats.is_empty() {
            inst.logger_mut().set_all(logging_on);
            return Status::Ok;
        }
        let mut parsed = Vec::with_capacity(cats.len());
        for &p in cats {
            match c_str(p).and_then(Category::from_name) {
                Some(cat) => parsed.push(cat),
                None => {
                    let given = c_str(p).unwrap_or("<null>").to_string();
                    let known: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
                    return inst.fail(
                        F,
                        &format!(
                            "unknown log category '{given}' (known: {})",
                            known.join(", ")
                        ),
                    );
                }
            }
        }
        for cat in parsed {
            inst.logger_mut().set(cat, logging_on);
        }
        Status::Ok
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: Fmi3Instance,
    tolerance_defined: bool,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: bool,
    stop_time: f64,
) -> Fmi3Status {
    call::<M>(
        c,
        "fmi3EnterInitializationMode",
        mask::ENTER_INITIALIZATION_MODE,
        |inst| {
            inst.enter_initialization_mode(
                tolerance_defined.then_some(tolerance),
                start_time,
                stop_time_defined.then_some(stop_time),
            )
        },
    )
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn exit_initialization_mode<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    call::<M>(
        c,
        "fmi3ExitInitializationMode",
        mask::EXIT_INITIALIZATION_MODE,
        |inst| inst.exit_initialization_mode(),
    )
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn terminate<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    call::<M>(c, "fmi3Terminate", mask::TERMINATE, |inst| inst.terminate())
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn reset<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    call::<M>(c, "fmi3Reset", mask::RESET, |inst| inst.reset())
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
    result.unwrap_or(Status::Error).into()
}

macro_rules! checked_slices {
    ($inst:ident, $f:expr, $vr:ident, $nvr:ident, $values:ident, $n:ident, $slice:ident) => {{
        let (Some(vrs), Some(values)) = (slice($vr, $nvr), $slice($values, $n)) else {
            return $inst.fail(
                $f,
                "valueReferences or values is null but nValueReferences or nValues > 0",
            );
        };
        (vrs, values)
    }};
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn get_float64<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut f64,
    n: usize,
) -> Fmi3Status {
    const F: &str = "fmi3GetFloat64";
    call::<M>(c, F, mask::GET, |inst| {
        let (vrs, out) = checked_slices!(inst, F, vr, nvr, values, n, slice_mut);
        inst.get_float64(vrs, out)
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn set_float64<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const f64,
    n: usize,
) -> Fmi3Status {
    const F: &str = "fmi3SetFloat64";
    call::<M>(c, F, mask::SET, |inst| {
        let (vrs, vals) = checked_slices!(inst, F, vr, nvr, values, n, slice);
        inst.set_float64(vrs, vals)
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn get_int32<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut i32,
    n: usize,
) -> Fmi3Status {
    const F: &str = "fmi3GetInt32";
    call::<M>(c, F, mask::GET, |inst| {
        let (vrs, out) = checked_slices!(inst, F, vr, nvr, values, n, slice_mut);
        inst.get_integers(F, Family::Int32, vrs, out)
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn set_int32<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const i32,
    n: usize,
) -> Fmi3Status {
    const F: &str = "fmi3SetInt32";
    call::<M>(c, F, mask::SET, |inst| {
        let (vrs, vals) = checked_slices!(inst, F, vr, nvr, values, n, slice);
        inst.set_integers(F, Family::Int32, vrs, vals)
    })
}

/// Int64: the enumerations (FMI 3.0 reads and writes them as Int64).
///
/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn get_int64<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut i64,
    n: usize,
) -> Fmi3Status {
    const F: &str = "fmi3GetInt64";
    call::<M>(c, F, mask::GET, |inst| {
        let (vrs, out) = checked_slices!(inst, F, vr, nvr, values, n, slice_mut);
        inst.get_integers(F, Family::Int64, vrs, out)
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn set_int64<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const i64,
    n: usize,
) -> Fmi3Status {
    const F: &str = "fmi3SetInt64";
    call::<M>(c, F, mask::SET, |inst| {
        let (vrs, vals) = checked_slices!(inst, F, vr, nvr, values, n, slice);
        inst.set_integers(F, Family::Int64, vrs, vals)
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn get_boolean<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut Fmi3BooleanByte,
    n: usize,
) -> Fmi3Status {
    const F: &str = "fmi3GetBoolean";
    call::<M>(c, F, mask::GET, |inst| {
        let (vrs, out) = checked_slices!(inst, F, vr, nvr, values, n, slice_mut);
        inst.get_boolean(vrs, out)
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn set_boolean<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const Fmi3BooleanByte,
    n: usize,
) -> Fmi3Status {
    const F: &str = "fmi3SetBoolean";
    call::<M>(c, F, mask::SET, |inst| {
        let (vrs, vals) = checked_slices!(inst, F, vr, nvr, values, n, slice);
        inst.set_boolean(vrs, vals)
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

/// # Safety
/// FMI 3.0 pointer rules.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: Fmi3Instance,
    point: f64,
    step: f64,
    _no_set_fmu_state_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    const F: &str = "fmi3DoStep";
    call::<M>(c, F, mask::DO_STEP, |inst| {
        if event_handling_needed.is_null()
            || terminate_simulation.is_null()
            || early_return.is_null()
            || last_successful_time.is_null()
        {
            return inst.fail(
                F,
                "eventHandlingNeeded, terminateSimulation, earlyReturn and lastSuccessfulTime must not be null",
            );
        }
        let (status, terminate, last) = inst.do_step(point, step);
        *event_handling_needed = false;
        *terminate_simulation = terminate;
        *early_return = false;
        *last_successful_time = last;
        status
    })
}

/// What an FMUState pointer points to.
enum StateRef<'a, M: Model> {
    Ours(&'a mut Snapshot<M>),
    Foreign(&'static str),
    NotAState,
}

/// Resolves an FMU state pointer for the FMU with `token`; the header (magic, then
/// token, at the same offsets for every model) is checked first.
unsafe fn state_ref<'a, M: Model>(s: *mut c_void, token: &str) -> StateRef<'a, M> {
    if s.is_null() || !(s as *const Snapshot<M>).is_aligned() {
        return StateRef::NotAState;
    }
    if std::ptr::read(s as *const u64) != SNAPSHOT_MAGIC {
        return StateRef::NotAState;
    }
    let header = &*(s as *const SnapshotHeader);
    if header.token != token {
        return StateRef::Foreign(header.token);
    }
    StateRef::Ours(&mut *(s as *mut Snapshot<M>))
}

unsafe fn snapshot_ref<'a, M: Model>(s: *mut c_void, token: &str) -> Option<&'a mut Snapshot<M>> {
    match state_ref::<M>(s, token) {
        StateRef::Ours(snap) => Some(snap),
        _ => None,
    }
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi3Instance, state: *mut *mut c_void) -> Fmi3Status {
    const F: &str = "fmi3GetFMUState";
    call::<M>(c, F, mask::FMU_STATE, |inst| {
        if state.is_null() {
            return inst.fail(F, "FMUState is null");
        }
        let snap = inst.snapshot();
        match snapshot_ref::<M>(*state, &inst.description.instantiation_token) {
            // A state given back to us is overwritten in place.
            Some(existing) => *existing = snap,
            None => {
                inst.description.base.add_user();
                *state = Box::into_raw(Box::new(snap)) as *mut c_void;
            }
        }
        Status::Ok
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi3Instance, state: *mut c_void) -> Fmi3Status {
    const F: &str = "fmi3SetFMUState";
    call::<M>(c, F, mask::FMU_STATE, |inst| {
        match state_ref::<M>(state, &inst.description.instantiation_token) {
            StateRef::Ours(snap) if !inst.same_interface(snap) => inst.fail(
                F,
                "the FMU state was taken in the other interface (Model Exchange or Co-Simulation) of this FMU",
            ),
            StateRef::Ours(snap) => {
                inst.restore(snap);
                Status::Ok
            }
            StateRef::Foreign(token) => inst.fail(
                F,
                &format!("the FMU state belongs to another FMU (instantiation token {token})"),
            ),
            StateRef::NotAState => {
                inst.fail(F, "FMUState is null or not a state made by fmi3GetFMUState")
            }
        }
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi3Instance, state: *mut *mut c_void) -> Fmi3Status {
    const F: &str = "fmi3FreeFMUState";
    call::<M>(c, F, mask::FMU_STATE, |inst| {
        if state.is_null() {
            return inst.fail(F, "FMUState pointer is null");
        }
        if (*state).is_null() {
            return Status::Ok;
        }
        match snapshot_ref::<M>(*state, &inst.description.instantiation_token) {
            Some(snap) => {
                snap.magic = 0;
                drop(Box::from_raw(*state as *mut Snapshot<M>));
                *state = std::ptr::null_mut();
                inst.description.base.remove_user();
                Status::Ok
            }
            None => inst.fail(
                F,
                "FMUState is not a state made by this FMU's fmi3GetFMUState",
            ),
        }
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi3Instance,
    state: *mut c_void,
    size: *mut usize,
) -> Fmi3Status {
    const F: &str = "fmi3SerializedFMUStateSize";
    call::<M>(c, F, mask::FMU_STATE, |inst| {
        if size.is_null() {
            return inst.fail(F, "size is null");
        }
        match snapshot_ref::<M>(state, &inst.description.instantiation_token) {
            Some(snap) => {
                *size = inst.serialize(snap).len();
                Status::Ok
            }
            None => inst.fail(F, "FMUState is null or not a state made by fmi3GetFMUState"),
        }
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi3Instance,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Fmi3Status {
    const F: &str = "fmi3SerializeFMUState";
    call::<M>(c, F, mask::FMU_STATE, |inst| {
        let Some(snap) = snapshot_ref::<M>(state, &inst.description.instantiation_token) else {
            return inst.fail(F, "FMUState is null or not a state made by fmi3GetFMUState");
        };
        let data = inst.serialize(snap);
        if data.len() != size {
            return inst.fail(
                F,
                &format!(
                    "size {size} given, the serialized state has {} bytes",
                    data.len()
                ),
            );
        }
        let Some(out) = slice_mut(bytes, size) else {
            return inst.fail(F, "serializedState is null");
        };
        out.copy_from_slice(&data);
        Status::Ok
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi3Instance,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Fmi3Status {
    const F: &str = "fmi3DeserializeFMUState";
    call::<M>(c, F, mask::FMU_STATE, |inst| {
        if state.is_null() {
            return inst.fail(F, "FMUState is null");
        }
        let Some(data) = slice(bytes, size) else {
            return inst.fail(F, "serializedState is null");
        };
        match inst.deserialize(data) {
            Ok(snap) => {
                match snapshot_ref::<M>(*state, &inst.description.instantiation_token) {
                    Some(existing) => *existing = snap,
                    None => {
                        inst.description.base.add_user();
                        *state = Box::into_raw(Box::new(snap)) as *mut c_void;
                    }
                }
                Status::Ok
            }
            Err(e) => inst.fail(F, &format!("refused: {e}")),
        }
    })
}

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
            use $crate::instance::{mask, Family};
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
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: Fmi3Instance,
                on: bool,
                n: usize,
                cats: *const Fmi3String,
            ) -> Fmi3Status {
                f::set_debug_logging::<M>(c, on, n, cats)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: Fmi3String,
                token: Fmi3String,
                resources: Fmi3String,
                visible: bool,
                logging_on: bool,
                event_mode_used: bool,
                early_return_allowed: bool,
                required: *const Vr,
                n_required: usize,
                env: *mut c_void,
                log: Log,
                intermediate: *const c_void,
            ) -> Fmi3Instance {
                f::instantiate_co_simulation::<M>(
                    description,
                    name,
                    token,
                    resources,
                    visible,
                    logging_on,
                    event_mode_used,
                    early_return_allowed,
                    required,
                    n_required,
                    env,
                    log,
                    intermediate,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: Fmi3String,
                _token: Fmi3String,
                _resources: Fmi3String,
                _visible: bool,
                _logging_on: bool,
                env: *mut c_void,
                log: Log,
                _clock_update: *const c_void,
                _lock: *const c_void,
                _unlock: *const c_void,
            ) -> Fmi3Instance {
                f::instantiate_not_declared(
                    "fmi3InstantiateScheduledExecution",
                    "Scheduled Execution",
                    name,
                    env,
                    log,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: Fmi3Instance) {
                f::free_instance::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: Fmi3Instance,
                tol_defined: bool,
                tol: f64,
                start: f64,
                stop_defined: bool,
                stop: f64,
            ) -> Fmi3Status {
                f::enter_initialization_mode::<M>(c, tol_defined, tol, start, stop_defined, stop)
            }


            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(c: Fmi3Instance) -> Fmi3Status {
                f::terminate::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(c: Fmi3Instance) -> Fmi3Status {
                f::reset::<M>(c)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                v: *mut f64,
                n: usize,
            ) -> Fmi3Status {
                f::get_float64::<M>(c, vr, nvr, v, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                v: *const f64,
                n: usize,
            ) -> Fmi3Status {
                f::set_float64::<M>(c, vr, nvr, v, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                v: *mut i32,
                n: usize,
            ) -> Fmi3Status {
                f::get_int32::<M>(c, vr, nvr, v, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                v: *const i32,
                n: usize,
            ) -> Fmi3Status {
                f::set_int32::<M>(c, vr, nvr, v, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt64(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                v: *mut i64,
                n: usize,
            ) -> Fmi3Status {
                f::get_int64::<M>(c, vr, nvr, v, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt64(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                v: *const i64,
                n: usize,
            ) -> Fmi3Status {
                f::set_int64::<M>(c, vr, nvr, v, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                v: *mut Fmi3BooleanByte,
                n: usize,
            ) -> Fmi3Status {
                f::get_boolean::<M>(c, vr, nvr, v, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                v: *const Fmi3BooleanByte,
                n: usize,
            ) -> Fmi3Status {
                f::set_boolean::<M>(c, vr, nvr, v, n)
            }

            // The types no variable of the model has: the empty call succeeds, any
            // value reference is refused.
            $crate::__fmi3_no_variables!(
                fmi3GetFloat32, fmi3SetFloat32, Float32;
                fmi3GetInt8, fmi3SetInt8, Int8;
                fmi3GetUInt8, fmi3SetUInt8, UInt8;
                fmi3GetInt16, fmi3SetInt16, Int16;
                fmi3GetUInt16, fmi3SetUInt16, UInt16;
                fmi3GetUInt32, fmi3SetUInt32, UInt32;
                fmi3GetUInt64, fmi3SetUInt64, UInt64;
                fmi3GetString, fmi3SetString, String
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                _sizes: *mut usize,
                _v: *mut *const u8,
                _n: usize,
            ) -> Fmi3Status {
                f::no_variables::<M>(c, "fmi3GetBinary", mask::GET, Family::Binary, vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                _sizes: *const usize,
                _v: *const *const u8,
                _n: usize,
            ) -> Fmi3Status {
                f::no_variables::<M>(c, "fmi3SetBinary", mask::SET, Family::Binary, vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                _v: *mut bool,
            ) -> Fmi3Status {
                f::no_variables::<M>(c, "fmi3GetClock", mask::GET, Family::Clock, vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                _v: *const bool,
            ) -> Fmi3Status {
                f::no_variables::<M>(c, "fmi3SetClock", mask::SET, Family::Clock, vr, nvr)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                c: Fmi3Instance,
                _vr: Vr,
                _n: *mut usize,
            ) -> Fmi3Status {
                f::unsupported::<M>(
                    c,
                    "fmi3GetNumberOfVariableDependencies",
                    "providesPerElementDependencies is false; the ModelStructure declares the dependencies",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                c: Fmi3Instance,
                _dependent: Vr,
                _element_dependent: *mut usize,
                _independents: *mut Vr,
                _element_independents: *mut usize,
                _kinds: *mut i32,
                _n: usize,
            ) -> Fmi3Status {
                f::unsupported::<M>(
                    c,
                    "fmi3GetVariableDependencies",
                    "providesPerElementDependencies is false; the ModelStructure declares the dependencies",
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(
                c: Fmi3Instance,
                s: *mut *mut c_void,
            ) -> Fmi3Status {
                f::get_fmu_state::<M>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(c: Fmi3Instance, s: *mut c_void) -> Fmi3Status {
                f::set_fmu_state::<M>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                c: Fmi3Instance,
                s: *mut *mut c_void,
            ) -> Fmi3Status {
                f::free_fmu_state::<M>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: Fmi3Instance,
                s: *mut c_void,
                size: *mut usize,
            ) -> Fmi3Status {
                f::serialized_fmu_state_size::<M>(c, s, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: Fmi3Instance,
                s: *mut c_void,
                bytes: *mut u8,
                size: usize,
            ) -> Fmi3Status {
                f::serialize_fmu_state::<M>(c, s, bytes, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: Fmi3Instance,
                bytes: *const u8,
                size: usize,
                s: *mut *mut c_void,
            ) -> Fmi3Status {
                f::deserialize_fmu_state::<M>(c, bytes, size, s)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: Fmi3Instance,
                _unknowns: *const Vr,
                _nu: usize,
                _knowns: *const Vr,
                _nk: usize,
                _seed: *const f64,
                _ns: usize,
                _sensitivity: *mut f64,
                _nsens: usize,
            ) -> Fmi3Status {
                f::unsupported::<M>(
                    c,
                    "fmi3GetDirectionalDerivative",
                    "providesDirectionalDerivative is false",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: Fmi3Instance,
                _unknowns: *const Vr,
                _nu: usize,
                _knowns: *const Vr,
                _nk: usize,
                _seed: *const f64,
                _ns: usize,
                _sensitivity: *mut f64,
                _nsens: usize,
            ) -> Fmi3Status {
                f::unsupported::<M>(
                    c,
                    "fmi3GetAdjointDerivative",
                    "providesAdjointDerivatives is false",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: Fmi3Instance) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3EnterConfigurationMode", "the FMU has no structural parameters")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: Fmi3Instance) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3ExitConfigurationMode", "the FMU has no structural parameters")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                c: Fmi3Instance,
                _vr: *const Vr,
                _nvr: usize,
                _intervals: *mut f64,
                _qualifiers: *mut i32,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetIntervalDecimal", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                c: Fmi3Instance,
                _vr: *const Vr,
                _nvr: usize,
                _counters: *mut u64,
                _resolutions: *mut u64,
                _qualifiers: *mut i32,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetIntervalFraction", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                c: Fmi3Instance,
                _vr: *const Vr,
                _nvr: usize,
                _shifts: *mut f64,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetShiftDecimal", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                c: Fmi3Instance,
                _vr: *const Vr,
                _nvr: usize,
                _counters: *mut u64,
                _resolutions: *mut u64,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetShiftFraction", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                c: Fmi3Instance,
                _vr: *const Vr,
                _nvr: usize,
                _intervals: *const f64,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3SetIntervalDecimal", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                c: Fmi3Instance,
                _vr: *const Vr,
                _nvr: usize,
                _counters: *const u64,
                _resolutions: *const u64,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3SetIntervalFraction", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                c: Fmi3Instance,
                _vr: *const Vr,
                _nvr: usize,
                _shifts: *const f64,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3SetShiftDecimal", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                c: Fmi3Instance,
                _vr: *const Vr,
                _nvr: usize,
                _counters: *const u64,
                _resolutions: *const u64,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3SetShiftFraction", "the FMU has no clocks")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: Fmi3Instance) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3EvaluateDiscreteStates", "providesEvaluateDiscreteStates is false")
            }











            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: Fmi3Instance) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3EnterStepMode", "hasEventMode is false: Initialization Mode leads to Step Mode")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                c: Fmi3Instance,
                _vr: *const Vr,
                _nvr: usize,
                _orders: *const i32,
                _v: *mut f64,
                _n: usize,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3GetOutputDerivatives", "maxOutputDerivativeOrder is 0")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: Fmi3Instance,
                t: f64,
                h: f64,
                no_prior: bool,
                event_handling_needed: *mut bool,
                terminate: *mut bool,
                early_return: *mut bool,
                last_successful_time: *mut f64,
            ) -> Fmi3Status {
                f::do_step::<M>(
                    c,
                    t,
                    h,
                    no_prior,
                    event_handling_needed,
                    terminate,
                    early_return,
                    last_successful_time,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                c: Fmi3Instance,
                _clock: Vr,
                _t: f64,
            ) -> Fmi3Status {
                f::unsupported::<M>(c, "fmi3ActivateModelPartition", "Scheduled Execution is not declared")
            }
        }
    };
}

/// The description and the Model Exchange entry points of a Co-Simulation-only model.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_cs_only {
    () => {
        fn build_description() -> $crate::Fmi3Description {
            $crate::Fmi3Description::new(<M as $crate::fmi2_export::Model>::definition())
                .expect("the model definition is checked by the model's tests")
        }
        $crate::fmi2_export::description_cache!($crate::Fmi3Description, build_description);

        #[no_mangle]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(
            name: Fmi3String,
            _token: Fmi3String,
            _resources: Fmi3String,
            _visible: bool,
            _logging_on: bool,
            env: *mut c_void,
            log: Log,
        ) -> Fmi3Instance {
            f::instantiate_not_declared(
                "fmi3InstantiateModelExchange",
                "Model Exchange",
                name,
                env,
                log,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3ExitInitializationMode(c: Fmi3Instance) -> Fmi3Status {
            f::exit_initialization_mode::<M>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EnterEventMode(c: Fmi3Instance) -> Fmi3Status {
            f::unsupported::<M>(c, "fmi3EnterEventMode", "hasEventMode is false")
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
            c: Fmi3Instance,
            _need_update: *mut bool,
            _terminate: *mut bool,
            _nominals_changed: *mut bool,
            _values_changed: *mut bool,
            _next_defined: *mut bool,
            _next: *mut f64,
        ) -> Fmi3Status {
            f::unsupported::<M>(c, "fmi3UpdateDiscreteStates", "the FMU has no Event Mode")
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: Fmi3Instance) -> Fmi3Status {
            f::unsupported::<M>(
                c,
                "fmi3EnterContinuousTimeMode",
                "Model Exchange is not declared",
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
            c: Fmi3Instance,
            _no_prior: bool,
            _enter_event_mode: *mut bool,
            _terminate: *mut bool,
        ) -> Fmi3Status {
            f::unsupported::<M>(
                c,
                "fmi3CompletedIntegratorStep",
                "Model Exchange is not declared",
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetTime(c: Fmi3Instance, _t: f64) -> Fmi3Status {
            f::unsupported::<M>(c, "fmi3SetTime", "Model Exchange is not declared")
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetContinuousStates(
            c: Fmi3Instance,
            _x: *const f64,
            _n: usize,
        ) -> Fmi3Status {
            f::unsupported::<M>(
                c,
                "fmi3SetContinuousStates",
                "Model Exchange is not declared",
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
            c: Fmi3Instance,
            _dx: *mut f64,
            _n: usize,
        ) -> Fmi3Status {
            f::unsupported::<M>(
                c,
                "fmi3GetContinuousStateDerivatives",
                "Model Exchange is not declared",
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetEventIndicators(
            c: Fmi3Instance,
            _z: *mut f64,
            _n: usize,
        ) -> Fmi3Status {
            f::unsupported::<M>(
                c,
                "fmi3GetEventIndicators",
                "Model Exchange is not declared",
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetContinuousStates(
            c: Fmi3Instance,
            _x: *mut f64,
            _n: usize,
        ) -> Fmi3Status {
            f::unsupported::<M>(
                c,
                "fmi3GetContinuousStates",
                "Model Exchange is not declared",
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
            c: Fmi3Instance,
            _x: *mut f64,
            _n: usize,
        ) -> Fmi3Status {
            f::unsupported::<M>(
                c,
                "fmi3GetNominalsOfContinuousStates",
                "Model Exchange is not declared",
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
            c: Fmi3Instance,
            _n: *mut usize,
        ) -> Fmi3Status {
            f::unsupported::<M>(
                c,
                "fmi3GetNumberOfEventIndicators",
                "Model Exchange is not declared",
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
            c: Fmi3Instance,
            _n: *mut usize,
        ) -> Fmi3Status {
            f::unsupported::<M>(
                c,
                "fmi3GetNumberOfContinuousStates",
                "Model Exchange is not declared",
            )
        }
    };
}

/// The description and the Model Exchange entry points of a [`fmi2_export::ContinuousModel`].
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_model_exchange {
    () => {
        use $crate::me;

        /// The description with Model Exchange.
        fn build_description() -> $crate::Fmi3Description {
            $crate::Fmi3Description::with_model_exchange(
                <M as $crate::fmi2_export::Model>::definition(),
                <M as $crate::fmi2_export::ContinuousModel>::continuous_states(),
            )
            .expect("the model definition is checked by the model's tests")
        }
        $crate::fmi2_export::description_cache!($crate::Fmi3Description, build_description);
        #[no_mangle]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(
            name: Fmi3String,
            token: Fmi3String,
            resources: Fmi3String,
            visible: bool,
            logging_on: bool,
            env: *mut c_void,
            log: Log,
        ) -> Fmi3Instance {
            me::instantiate_model_exchange::<M>(
                description,
                name,
                token,
                resources,
                visible,
                logging_on,
                env,
                log,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3ExitInitializationMode(c: Fmi3Instance) -> Fmi3Status {
            me::exit_initialization_mode::<M>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EnterEventMode(c: Fmi3Instance) -> Fmi3Status {
            me::enter_event_mode::<M>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
            c: Fmi3Instance,
            need_update: *mut bool,
            terminate: *mut bool,
            nominals_changed: *mut bool,
            values_changed: *mut bool,
            next_defined: *mut bool,
            next: *mut f64,
        ) -> Fmi3Status {
            me::update_discrete_states::<M>(
                c,
                need_update,
                terminate,
                nominals_changed,
                values_changed,
                next_defined,
                next,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: Fmi3Instance) -> Fmi3Status {
            me::enter_continuous_time_mode::<M>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
            c: Fmi3Instance,
            _no_prior: bool,
            enter_event_mode: *mut bool,
            terminate: *mut bool,
        ) -> Fmi3Status {
            me::completed_integrator_step::<M>(c, enter_event_mode, terminate)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetTime(c: Fmi3Instance, t: f64) -> Fmi3Status {
            me::set_time::<M>(c, t)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetContinuousStates(
            c: Fmi3Instance,
            x: *const f64,
            n: usize,
        ) -> Fmi3Status {
            me::set_continuous_states::<M>(c, x, n)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
            c: Fmi3Instance,
            dx: *mut f64,
            n: usize,
        ) -> Fmi3Status {
            me::get_continuous_state_derivatives::<M>(c, dx, n)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetEventIndicators(
            c: Fmi3Instance,
            z: *mut f64,
            n: usize,
        ) -> Fmi3Status {
            me::get_event_indicators::<M>(c, z, n)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetContinuousStates(
            c: Fmi3Instance,
            x: *mut f64,
            n: usize,
        ) -> Fmi3Status {
            me::get_continuous_states::<M>(c, x, n)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
            c: Fmi3Instance,
            x: *mut f64,
            n: usize,
        ) -> Fmi3Status {
            me::get_nominals_of_continuous_states::<M>(c, x, n)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
            c: Fmi3Instance,
            n: *mut usize,
        ) -> Fmi3Status {
            me::get_number_of_event_indicators::<M>(c, n)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
            c: Fmi3Instance,
            n: *mut usize,
        ) -> Fmi3Status {
            me::get_number_of_continuous_states::<M>(c, n)
        }
    };
}
pub type LogCallback = Fmi3LogMessageCallback;

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_variables {
    ($($get:ident, $set:ident, $family:ident);*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $get(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                _v: *mut c_void,
                _n: usize,
            ) -> Fmi3Status {
                f::no_variables::<M>(c, stringify!($get), mask::GET, Family::$family, vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn $set(
                c: Fmi3Instance,
                vr: *const Vr,
                nvr: usize,
                _v: *const c_void,
                _n: usize,
            ) -> Fmi3Status {
                f::no_variables::<M>(c, stringify!($set), mask::SET, Family::$family, vr, nvr)
            }
        )*
    };
}

// The status values are FMI 3.0's; c_int is the C enum's representation.
const _: () = assert!(std::mem::size_of::<Fmi3Status>() == std::mem::size_of::<c_int>());
