//! Where an FMI 2.0 instance's messages go: the importer's `fmi2CallbackLogger`.

use fmi2_sys::Fmi2CallbackLogger;
use fmi_model::logger::{c_text, Category, LogSink, Logger};
use std::ffi::{c_void, CStr};

/// The importer's logger callback with its componentEnvironment.
struct Fmi2Sink {
    callback: Fmi2CallbackLogger,
    environment: *mut c_void,
}

// SAFETY: the environment pointer is only handed back to the importer's callback,
// on whichever thread the importer calls us from; FMI allows an instance to move
// between threads as long as calls to it are not concurrent.
unsafe impl Send for Fmi2Sink {}

impl LogSink for Fmi2Sink {
    fn send(&self, instance_name: &CStr, category: Category, message: &str) {
        // An FMI 2.0 message is the logger's format string: escape '%' so that loggers
        // which format (C printf) and those which do not (fmpy's) both show the text.
        let text = c_text(&message.replace('%', "%%"));
        let cat = c_text(category.name());
        // SAFETY: the callback was given to fmi2Instantiate by the importer, which
        // guarantees it stays valid for the lifetime of the instance; every string is
        // NUL-terminated and outlives the call.
        unsafe {
            (self.callback)(
                self.environment,
                instance_name.as_ptr(),
                category.status_code(),
                cat.as_ptr(),
                text.as_ptr(),
            )
        }
    }
}

/// A logger sending to the importer's FMI 2.0 callback (none: messages are dropped).
pub fn logger(
    callback: Option<Fmi2CallbackLogger>,
    environment: *mut c_void,
    instance_name: &str,
    logging_on: bool,
) -> Logger {
    let sink = callback.map(|callback| {
        Box::new(Fmi2Sink {
            callback,
            environment,
        }) as Box<dyn LogSink>
    });
    Logger::new(sink, instance_name, logging_on)
}
