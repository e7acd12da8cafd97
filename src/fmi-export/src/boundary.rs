//! What the FMI 2.0 and FMI 3.0 C boundaries share: the outcome of a call, the
//! refusals every instance logs (a call out of sequence, a model's failure, an invalid
//! tuning), the panic firewall, and the checks of the pointers a master hands over.
//! Each version keeps its own C types, state machine and entry points.

use fmi_model::logger::{Category, Logger};
use fmi_model::{Failure, ModelError};
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Outcome of a call, with the values fmi2Status and fmi3Status give these five (FMI
/// 3.0's `fmi3Status` is exactly this; FMI 2.0's adds Pending).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// An instance behind a C boundary: its logger and its state machine's state, from
/// which the refusals below are made the same way in both versions.
pub trait Guarded {
    /// How the refusal of a call out of sequence names the rules
    /// ("the FMI 2.0 calling sequence").
    const SEQUENCE: &'static str;
    fn logger(&self) -> &Logger;
    fn logger_mut(&mut self) -> &mut Logger;
    /// The current state as one bit of the state machine's masks.
    fn state_bits(&self) -> u32;
    fn state_name(&self) -> &'static str;
    /// Enters the error state (unless the instance is already fatal).
    fn enter_error(&mut self);

    /// Logs `message` as an error, enters the error state, returns Error.
    #[cold]
    fn fail(&mut self, function: &str, message: &str) -> Status {
        self.logger()
            .log(Category::StatusError, &format!("{function}: {message}"));
        self.enter_error();
        Status::Error
    }

    /// Checks that `function` may be called in the current state (`mask`).
    ///
    /// This and the other checks of every get, set and step are inlined into the
    /// calls, with their refusals (which format messages) out of line and cold: the
    /// path of a valid call is a few comparisons per value.
    #[inline]
    fn allowed(&mut self, function: &str, mask: u32) -> Result<(), Status> {
        if self.state_bits() & mask != 0 {
            self.logger().log(Category::Calls, function);
            Ok(())
        } else {
            Err(self.not_allowed(function))
        }
    }

    #[cold]
    #[inline(never)]
    fn not_allowed(&mut self, function: &str) -> Status {
        let state = self.state_name();
        self.fail(
            function,
            &format!("not allowed in state '{state}' (see {})", Self::SEQUENCE),
        )
    }

    /// A model's refusal: a discard is logged and answered (the instance stays usable),
    /// an error enters the error state.
    fn model_failure(&mut self, function: &str, e: ModelError) -> Status {
        match e.failure {
            Failure::Discard => {
                self.logger().log(
                    Category::StatusDiscard,
                    &format!("{function}: {}", e.message),
                );
                Status::Discard
            }
            Failure::Error => self.fail(function, &e.message),
        }
    }

    /// The refusal of an invalid tuning: an error with a message, but the instance
    /// stays usable with the values it had (the call changed nothing).
    #[cold]
    #[inline(never)]
    fn refuse_tuning(&mut self, function: &str, message: &str) -> Status {
        self.logger().log(
            Category::StatusError,
            &format!("{function}: {message}; the previous values stay in force"),
        );
        Status::Error
    }
}

/// fmi2SetDebugLogging and fmi3SetDebugLogging once the pointers are checked: every
/// category for an empty list, else the named ones (an unknown name refuses the call,
/// which then changes nothing).
///
/// # Safety
/// Every pointer of `categories` is null or a NUL-terminated string.
pub unsafe fn set_debug_logging<I: Guarded>(
    inst: &mut I,
    function: &str,
    on: bool,
    categories: &[*const c_char],
) -> Status {
    if categories.is_empty() {
        inst.logger_mut().set_all(on);
        return Status::Ok;
    }
    let mut parsed = Vec::with_capacity(categories.len());
    for &p in categories {
        match c_str(p).and_then(Category::from_name) {
            Some(cat) => parsed.push(cat),
            None => {
                let given = c_str(p).unwrap_or("<null>").to_string();
                let known: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
                return inst.fail(
                    function,
                    &format!(
                        "unknown log category '{given}' (known: {})",
                        known.join(", ")
                    ),
                );
            }
        }
    }
    for cat in parsed {
        inst.logger_mut().set(cat, on);
    }
    Status::Ok
}

/// The text of a caught panic.
pub fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// The firewall around every instance function: checks the calling sequence against
/// `allowed`, runs `body`, and turns a panic into an error with a message.
pub fn firewall<I: Guarded>(
    inst: &mut I,
    function: &str,
    allowed: u32,
    body: impl FnOnce(&mut I) -> Status,
) -> Status {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if let Err(s) = inst.allowed(function, allowed) {
            return s;
        }
        body(inst)
    }));
    match result {
        Ok(s) => s,
        Err(payload) => {
            let text = panic_text(&*payload);
            let _ = catch_unwind(AssertUnwindSafe(|| {
                inst.fail(function, &format!("internal error (panic): {text}"))
            }));
            Status::Error
        }
    }
}

/// The firewall of an entry point whose pointer `p` must be an instance `I` (magic
/// number and model type as [`checked_instance`] checks them): anything else is an
/// error with nothing to log to.
///
/// # Safety
/// As for [`checked_instance`].
#[inline]
pub unsafe fn guarded_call<I: Guarded>(
    p: *mut std::ffi::c_void,
    magic: u64,
    model_type: std::any::TypeId,
    function: &str,
    allowed: u32,
    body: impl FnOnce(&mut I) -> Status,
) -> Status {
    match checked_instance::<I>(p, magic, model_type) {
        Some(inst) => firewall(inst, function, allowed, body),
        None => Status::Error,
    }
}

/// The instance behind a pointer a master hands over, if it is one of ours for the
/// model type `model_type`: the instance types are `repr(C)` with a magic number and
/// the model's type id first, the same prefix for every model, read before the memory
/// is taken for a `T` (a freed or foreign pointer is caught on a best-effort basis).
///
/// # Safety
/// `p` is null or points to readable memory of at least the prefix's size.
pub unsafe fn checked_instance<'a, T>(
    p: *mut std::ffi::c_void,
    magic: u64,
    model_type: std::any::TypeId,
) -> Option<&'a mut T> {
    if p.is_null() || !(p as *const T).is_aligned() {
        return None;
    }
    #[repr(C)]
    struct Prefix {
        magic: u64,
        model_type: std::any::TypeId,
    }
    let prefix = std::ptr::read(p as *const Prefix);
    if prefix.magic != magic || prefix.model_type != model_type {
        return None;
    }
    Some(&mut *(p as *mut T))
}

/// A slice from a C array, refusing null or misaligned pointers where elements are
/// expected.
///
/// # Safety
/// A non-null `ptr` points to `n` elements.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if holds_array(ptr, n) {
        Some(std::slice::from_raw_parts(ptr, n))
    } else {
        None
    }
}

/// [`slice`] for an array the call writes.
///
/// # Safety
/// A non-null `ptr` points to `n` writable elements no one else uses during the call.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if holds_array(ptr, n) {
        Some(std::slice::from_raw_parts_mut(ptr, n))
    } else {
        None
    }
}

/// Whether `ptr` may be the start of `n > 0` elements: not null, aligned, and `n` of
/// them fit in the address space.
#[inline]
fn holds_array<T>(ptr: *const T, n: usize) -> bool {
    !ptr.is_null() && ptr.is_aligned() && n <= isize::MAX as usize / std::mem::size_of::<T>().max(1)
}

/// A C string as UTF-8 (`None` for null or invalid UTF-8).
///
/// # Safety
/// A non-null `p` points to a NUL-terminated string.
pub unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        CStr::from_ptr(p).to_str().ok()
    }
}

/// Entry points of a version's C ABI that are each one call of a firewall of the
/// calling module (`call::<M>(instance, function, mask, body)` or one of its shape,
/// named first): `$c` the instance pointer, `$status` the version's status, `$model`
/// the trait the model implements; then one line per function: its Rust name and C
/// arguments after the instance, its C name and allowed states, and the body run on the
/// checked instance (`|inst, f|`: `f` the C name, for the messages).
#[doc(hidden)]
#[macro_export]
macro_rules! firewalled_entry_points {
    (
        $firewall:ident, $c:ty, $status:ty, $model:path;
        $(
            $(#[$attr:meta])*
            $name:ident($($arg:ident: $ty:ty),*) = $function:expr, $mask:expr
                => |$inst:ident $(, $f:ident)?| $body:expr;
        )*
    ) => {
        $(
            $(#[$attr])*
            ///
            /// # Safety
            /// The version's pointer rules.
            pub unsafe fn $name<M: $model>(c: $c, $($arg: $ty),*) -> $status {
                $(let $f: &'static str = $function;)?
                $firewall::<M>(c, $function, $mask, |$inst| $body)
            }
        )*
    };
}

/// The Model Exchange calls both versions make alike, in a version's Model Exchange
/// module (with its `call`, `Instance` with its `session` and `continuous()`, `Status`
/// and `mask`): `me_call`, the firewall of the Model Exchange calls (that of `call`,
/// then the check that the instance runs Model Exchange: a Co-Simulation one is
/// refused by name, then the body), and the entry points exit_initialization_mode
/// (either interface), enter_event_mode, enter_continuous_time_mode, set_time and
/// set_continuous_states. `$prefix` the version's prefix of the C names (`"fmi2"`),
/// `$c` the instance pointer, `$status` the version's status.
#[doc(hidden)]
#[macro_export]
macro_rules! model_exchange_entry_points {
    ($prefix:literal, $c:ty, $status:ty) => {
        /// A Model Exchange call: [`call`], the check that the instance runs Model
        /// Exchange, then `body`.
        ///
        /// # Safety
        /// As for [`call`].
        unsafe fn me_call<M: $crate::fmi_model::ContinuousModel>(
            c: $c,
            function: &str,
            allowed: u32,
            body: impl FnOnce(&mut Instance<M>) -> Status,
        ) -> $status {
            call::<M>(c, function, allowed, |inst| {
                match inst.session.model_exchange_only(function) {
                    Ok(()) => body(inst),
                    Err(s) => s,
                }
            })
        }

        $crate::firewalled_entry_points! {
            call, $c, $status, $crate::fmi_model::ContinuousModel;
            /// Leaving initialization mode, for either interface of a model exported
            /// for both.
            exit_initialization_mode()
                = concat!($prefix, "ExitInitializationMode"), mask::EXIT_INITIALIZATION_MODE
                => |inst, f| inst.session.exit_initialization_mode_either(f);
        }

        $crate::firewalled_entry_points! {
            me_call, $c, $status, $crate::fmi_model::ContinuousModel;
            enter_event_mode() = concat!($prefix, "EnterEventMode"), mask::ENTER_EVENT_MODE
                => |inst| inst.session.enter_event_mode();
            enter_continuous_time_mode()
                = concat!($prefix, "EnterContinuousTimeMode"), mask::ENTER_CONTINUOUS_TIME_MODE
                => |inst| inst.session.enter_continuous_time_mode();
            set_time(time: f64) = concat!($prefix, "SetTime"), mask::SET_TIME
                => |inst, f| inst.session.set_time(f, time);
            set_continuous_states(x: *const f64, n: usize)
                = concat!($prefix, "SetContinuousStates"), mask::SET_CONTINUOUS_STATES
                => |inst, f| {
                    let states = inst.continuous();
                    inst.session.set_continuous_states(f, states, $crate::boundary::slice(x, n))
                };
        }
    };
}

/// A version's firewall, in its entry points' module: `instance`, the instance
/// pointer resolved to the version's `Instance` (checked by its magic number and the
/// model's type), and `call::<M>(c, function, mask, body)`, the firewall around every
/// instance function ([`guarded_call`]: the instance resolved, the calling sequence
/// checked against `mask`, `body` run, a panic turned into an error), its status
/// made the version's by `$status_of`; and `free_instance`, the version's
/// `$free_instance` function.
#[doc(hidden)]
#[macro_export]
macro_rules! firewall {
    ($c:ty, $status:ty, $status_of:expr, $magic:expr, $free_instance:literal) => {
        /// Resolves the instance pointer to our instance, checking it is one.
        ///
        /// # Safety
        /// `c` must be null or a pointer returned by this layer's instantiation (a
        /// freed or foreign pointer is caught by the magic number only on a
        /// best-effort basis).
        unsafe fn instance<'a, M: $crate::fmi_model::Model>(c: $c) -> Option<&'a mut Instance<M>> {
            $crate::boundary::checked_instance(c, $magic, std::any::TypeId::of::<M>())
        }

        /// The firewall around every instance function: resolves the instance, checks
        /// the calling sequence against `allowed`, runs `body`, and turns a panic into
        /// an error.
        ///
        /// # Safety
        /// As for [`instance`].
        pub unsafe fn call<M: $crate::fmi_model::Model>(
            c: $c,
            function: &str,
            allowed: u32,
            body: impl FnOnce(&mut Instance<M>) -> Status,
        ) -> $status {
            let model_type = std::any::TypeId::of::<M>();
            let status =
                $crate::boundary::guarded_call(c, $magic, model_type, function, allowed, body);
            $status_of(status)
        }

        /// Frees the instance (and its count as a user of the description).
        ///
        /// # Safety
        /// `c` is null or was returned by this layer's instantiation and not freed.
        pub unsafe fn free_instance<M: $crate::fmi_model::Model>(c: $c) {
            let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                if let Some(inst) = instance::<M>(c) {
                    inst.logger()
                        .log($crate::fmi_model::Category::Calls, $free_instance);
                    inst.magic = 0;
                    let description = inst.description;
                    drop(Box::from_raw(c as *mut Instance<M>));
                    description.base.remove_user();
                }
            }));
        }
    };
}
