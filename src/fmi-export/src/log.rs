//! A [`Logger`] whose messages go to an importer's C callback: the callback and its
//! environment pointer, with the version's way of calling it (its C signature, and
//! whether the message is a format string).

use fmi_model::logger::{c_text, Category, LogSink, Logger};
use std::ffi::{c_int, c_void, CStr};

/// A message as the C callbacks of both versions take it (each passes what its
/// signature has).
pub struct CMessage<'a> {
    pub environment: *mut c_void,
    pub instance_name: &'a CStr,
    /// The status code of the message's category (the same in FMI 2.0 and 3.0).
    pub status: c_int,
    pub category: &'a CStr,
    pub text: &'a CStr,
}

/// How a version calls its callback `F` with a message.
pub type SendFn<F> = fn(F, &CMessage<'_>);

/// What the text of a message is to the importer's callback.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Text {
    /// A printf format (FMI 2.0): '%' is escaped so that loggers which format (C
    /// printf) and those which do not (fmpy's) both show the text.
    Format,
    /// Plain text (FMI 3.0).
    Plain,
}

/// The importer's callback of one version, with its environment pointer.
struct CallbackSink<F> {
    callback: F,
    environment: *mut c_void,
    send: SendFn<F>,
    text: Text,
}

// SAFETY: the environment pointer is only handed back to the importer's callback,
// on whichever thread the importer calls us from; FMI allows an instance to move
// between threads as long as calls to it are not concurrent.
unsafe impl<F: Send> Send for CallbackSink<F> {}

impl<F: Copy + Send> LogSink for CallbackSink<F> {
    fn send(&self, instance_name: &CStr, category: Category, message: &str) {
        let text = match self.text {
            Text::Format => c_text(&message.replace('%', "%%")),
            Text::Plain => c_text(message),
        };
        let cat = c_text(category.name());
        let message = CMessage {
            environment: self.environment,
            instance_name,
            status: category.status_code(),
            category: &cat,
            text: &text,
        };
        (self.send)(self.callback, &message);
    }
}

/// A logger sending to `callback` through `send` (no callback: messages are dropped).
pub fn callback_logger<F: Copy + Send + 'static>(
    (callback, environment): (Option<F>, *mut c_void),
    (send, text): (SendFn<F>, Text),
    instance_name: &str,
    logging_on: bool,
) -> Logger {
    let sink = callback.map(|callback| {
        Box::new(CallbackSink {
            callback,
            environment,
            send,
            text,
        }) as Box<dyn LogSink>
    });
    Logger::new(sink, instance_name, logging_on)
}
