//! Where an FMI 2.0 instance's messages go: the importer's `fmi2CallbackLogger`.

use fmi2_sys::Fmi2CallbackLogger;
use fmi_export::log::callback_logger;
use fmi_model::logger::{c_text, Category, Logger};
use std::ffi::{c_void, CStr};

/// Calls the importer's callback. An FMI 2.0 message is the logger's format string:
/// '%' is escaped so that loggers which format (C printf) and those which do not
/// (fmpy's) both show the text.
fn send(
    callback: Fmi2CallbackLogger,
    environment: *mut c_void,
    instance_name: &CStr,
    category: Category,
    message: &str,
) {
    let text = c_text(&message.replace('%', "%%"));
    let cat = c_text(category.name());
    // SAFETY: the callback was given to fmi2Instantiate by the importer, which
    // guarantees it stays valid for the lifetime of the instance; every string is
    // NUL-terminated and outlives the call.
    unsafe {
        callback(
            environment,
            instance_name.as_ptr(),
            category.status_code(),
            cat.as_ptr(),
            text.as_ptr(),
        )
    }
}

/// A logger sending to the importer's FMI 2.0 callback (none: messages are dropped).
pub fn logger(
    callback: Option<Fmi2CallbackLogger>,
    environment: *mut c_void,
    instance_name: &str,
    logging_on: bool,
) -> Logger {
    callback_logger(callback, environment, send, instance_name, logging_on)
}
