//! Where an FMI 3.0 instance's messages go: the importer's `fmi3LogMessageCallback`.

use fmi_export::log::callback_logger;
use fmi_model::logger::{c_text, Category, Logger};
use std::ffi::{c_char, c_int, c_void, CStr};

/// FMI 3.0's `fmi3LogMessageCallback(instanceEnvironment, status, category, message)`:
/// no instance name and no format arguments; the status codes are fmi3Status's.
pub type Fmi3LogMessageCallback = unsafe extern "C" fn(
    environment: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
);

/// Calls the importer's callback; FMI 3.0 messages are plain text (no format string
/// to escape) and carry no instance name.
fn send(
    callback: Fmi3LogMessageCallback,
    environment: *mut c_void,
    _instance_name: &CStr,
    category: Category,
    message: &str,
) {
    let text = c_text(message);
    let cat = c_text(category.name());
    // SAFETY: the callback was given to fmi3Instantiate* by the importer, which
    // guarantees it stays valid for the lifetime of the instance; both strings are
    // NUL-terminated and outlive the call.
    unsafe {
        callback(
            environment,
            category.status_code(),
            cat.as_ptr(),
            text.as_ptr(),
        )
    }
}

/// A logger sending to the importer's FMI 3.0 callback (none: messages are dropped).
pub fn logger(
    callback: Option<Fmi3LogMessageCallback>,
    environment: *mut c_void,
    instance_name: &str,
    logging_on: bool,
) -> Logger {
    callback_logger(callback, environment, send, instance_name, logging_on)
}
