//! Where an FMI 3.0 instance's messages go: the importer's `fmi3LogMessageCallback`.

use fmi_export::log::{CMessage, SendFn, Text};
use std::ffi::{c_char, c_int, c_void};

/// FMI 3.0's `fmi3LogMessageCallback(instanceEnvironment, status, category, message)`:
/// no instance name and no format arguments; the status codes are fmi3Status's.
pub type Fmi3LogMessageCallback = unsafe extern "C" fn(
    environment: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
);

/// Calls the importer's callback; FMI 3.0 messages are plain text ([`Text::Plain`])
/// and carry no instance name.
fn send(callback: Fmi3LogMessageCallback, m: &CMessage<'_>) {
    // SAFETY: the callback was given to fmi3Instantiate* by the importer, which
    // guarantees it stays valid for the lifetime of the instance; both strings are
    // NUL-terminated and outlive the call.
    unsafe {
        callback(
            m.environment,
            m.status,
            m.category.as_ptr(),
            m.text.as_ptr(),
        )
    }
}

/// How the logger of an FMI 3.0 instance reaches the importer
/// (`fmi_export::log::callback_logger`).
pub const SEND: (SendFn<Fmi3LogMessageCallback>, Text) = (send, Text::Plain);
