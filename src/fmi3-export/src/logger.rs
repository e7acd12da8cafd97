//! Where an FMI 3.0 instance's messages go: the importer's `fmi3LogMessageCallback`.

use fmi_model::logger::{c_text, Category, LogSink, Logger};
use std::ffi::{c_char, c_int, c_void, CStr};

/// FMI 3.0's `fmi3LogMessageCallback(instanceEnvironment, status, category, message)`:
/// no instance name and no format arguments; the status codes are fmi3Status's.
pub type Fmi3LogMessageCallback = unsafe extern "C" fn(
    environment: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
);

/// The importer's callback with its instanceEnvironment.
struct Fmi3Sink {
    callback: Fmi3LogMessageCallback,
    environment: *mut c_void,
}

// SAFETY: the environment pointer is only handed back to the importer's callback,
// on whichever thread the importer calls us from; FMI allows an instance to move
// between threads as long as calls to it are not concurrent.
unsafe impl Send for Fmi3Sink {}

impl LogSink for Fmi3Sink {
    /// FMI 3.0 messages are plain text (no format string to escape).
    fn send(&self, _instance_name: &CStr, category: Category, message: &str) {
        let text = c_text(message);
        let cat = c_text(category.name());
        // SAFETY: the callback was given to fmi3Instantiate* by the importer, which
        // guarantees it stays valid for the lifetime of the instance; both strings
        // are NUL-terminated and outlive the call.
        unsafe {
            (self.callback)(
                self.environment,
                category.status_code(),
                cat.as_ptr(),
                text.as_ptr(),
            )
        }
    }
}

/// A logger sending to the importer's FMI 3.0 callback (none: messages are dropped).
pub fn logger(
    callback: Option<Fmi3LogMessageCallback>,
    environment: *mut c_void,
    instance_name: &str,
    logging_on: bool,
) -> Logger {
    let sink = callback.map(|callback| {
        Box::new(Fmi3Sink {
            callback,
            environment,
        }) as Box<dyn LogSink>
    });
    Logger::new(sink, instance_name, logging_on)
}
