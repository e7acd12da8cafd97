//! The logger of the driver: counts what each instance reports, per status, through
//! the instance environment (FMI 2.0's componentEnvironment, FMI 3.0's
//! instanceEnvironment).

use fmi2_export::ffi::{Fmi2CallbackFunctions, Fmi2Status};
use fmi2_host::{calloc_callback, free_callback};
use std::ffi::{c_char, c_int, c_void, CStr};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// The log categories of the layers (FMI 2.0 and 3.0 alike), in their order.
pub const CATEGORIES: [&str; 6] = [
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logCalls",
    "logEvents",
];

/// Collects one instance's log messages (per status).
#[derive(Default)]
pub struct Recorder {
    counts: Mutex<[u64; 6]>,
    last: Mutex<String>,
    /// Set when the FMU passed a NULL category or message.
    pub null_text: AtomicBool,
}

impl Recorder {
    /// FMI 2.0 callbacks that log into this recorder (which must outlive the instance).
    pub fn callbacks(&self) -> Fmi2CallbackFunctions {
        Fmi2CallbackFunctions {
            logger: Some(fmi2_host::variadic_logger(record2)),
            allocate_memory: Some(calloc_callback),
            free_memory: Some(free_callback),
            step_finished: None,
            component_environment: self.environment(),
        }
    }
    /// The instance environment that [`record3`] expects.
    pub fn environment(&self) -> *mut c_void {
        self as *const Recorder as *mut c_void
    }
    /// The last message logged.
    pub fn last_message(&self) -> String {
        self.last.lock().map(|l| l.clone()).unwrap_or_default()
    }
    /// Messages logged with `status` (0 OK ... 4 Fatal, as both versions number them).
    pub fn count(&self, status: usize) -> u64 {
        self.counts.lock().map(|c| c[status.min(5)]).unwrap_or(0)
    }
    pub fn errors(&self) -> u64 {
        self.count(Fmi2Status::Error as usize)
    }
    pub fn discards(&self) -> u64 {
        self.count(Fmi2Status::Discard as usize)
    }
    pub fn logged_null(&self) -> bool {
        self.null_text.load(Ordering::Relaxed)
    }

    /// # Safety
    /// `env` is null or a live `Recorder`; the strings are null or NUL-terminated.
    unsafe fn record(
        env: *mut c_void,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
    ) {
        if env.is_null() {
            return;
        }
        let r = &*(env as *const Recorder);
        if category.is_null() || message.is_null() {
            r.null_text.store(true, Ordering::Relaxed);
            return;
        }
        if let Ok(mut c) = r.counts.lock() {
            c[(status.clamp(0, 5)) as usize] += 1;
        }
        if let Ok(mut l) = r.last.lock() {
            *l = CStr::from_ptr(message).to_string_lossy().into_owned();
        }
    }
}

unsafe extern "C" fn record2(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    Recorder::record(env, status, category, message)
}

/// The fmi3LogMessageCallback of the driver: `env` is a [`Recorder`].
///
/// # Safety
/// `env` is null or a live `Recorder`; the strings are null or NUL-terminated.
pub unsafe extern "C" fn record3(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    Recorder::record(env, status, category, message)
}
