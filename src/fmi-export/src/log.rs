//! A [`Logger`] whose messages go to an importer's C callback: the callback and its
//! environment pointer, with the version's way of calling it (its C signature, and
//! whether the message is a format string).

use fmi_model::logger::{Category, LogSink, Logger};
use std::ffi::{c_void, CStr};

/// How a version calls its callback `F`: with the environment, the instance name, the
/// category and the message.
pub type SendFn<F> = fn(F, *mut c_void, &CStr, Category, &str);

/// The importer's callback of one version, with its environment pointer.
struct CallbackSink<F> {
    callback: F,
    environment: *mut c_void,
    send: SendFn<F>,
}

// SAFETY: the environment pointer is only handed back to the importer's callback,
// on whichever thread the importer calls us from; FMI allows an instance to move
// between threads as long as calls to it are not concurrent.
unsafe impl<F: Send> Send for CallbackSink<F> {}

impl<F: Copy + Send> LogSink for CallbackSink<F> {
    fn send(&self, instance_name: &CStr, category: Category, message: &str) {
        (self.send)(
            self.callback,
            self.environment,
            instance_name,
            category,
            message,
        );
    }
}

/// A logger sending to `callback` through `send` (no callback: messages are dropped).
pub fn callback_logger<F: Copy + Send + 'static>(
    callback: Option<F>,
    environment: *mut c_void,
    send: SendFn<F>,
    instance_name: &str,
    logging_on: bool,
) -> Logger {
    let sink = callback.map(|callback| {
        Box::new(CallbackSink {
            callback,
            environment,
            send,
        }) as Box<dyn LogSink>
    });
    Logger::new(sink, instance_name, logging_on)
}
