//! Where an FMI 2.0 instance's messages go: the importer's `fmi2CallbackLogger`.

use fmi2_sys::Fmi2CallbackLogger;
use fmi_export::log::{CMessage, SendFn, Text};

/// Calls the importer's callback: an FMI 2.0 message is a format string
/// ([`Text::Format`]) with the instance name.
fn send(callback: Fmi2CallbackLogger, m: &CMessage<'_>) {
    let (name, category, text) = (m.instance_name, m.category, m.text);
    // SAFETY: the callback was given to fmi2Instantiate by the importer, which
    // guarantees it stays valid for the lifetime of the instance; every string is
    // NUL-terminated and outlives the call.
    unsafe {
        callback(
            m.environment,
            name.as_ptr(),
            m.status,
            category.as_ptr(),
            text.as_ptr(),
        )
    }
}

/// How the logger of an FMI 2.0 instance reaches the importer
/// (`fmi_export::log::callback_logger`).
pub const SEND: (SendFn<Fmi2CallbackLogger>, Text) = (send, Text::Format);
