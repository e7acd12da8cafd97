//! The importer's logger callback, with the log categories of the model description.

use fmi2_sys::{Fmi2CallbackLogger, Fmi2Status};
use std::ffi::{c_char, c_int, c_void, CString};

/// FMI 3.0's `fmi3LogMessageCallback(instanceEnvironment, status, category, message)`:
/// no instance name and no format arguments. A logger may send to it instead of an
/// FMI 2.0 callback, so that the same models (which log through [`Logger`]) run behind
/// an FMI 3.0 layer; the status codes of both versions are the same numbers.
pub type Fmi3LogMessageCallback = unsafe extern "C" fn(
    environment: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
);

/// Where the messages go.
#[derive(Clone, Copy, Debug)]
enum Callback {
    Fmi2(Fmi2CallbackLogger),
    Fmi3(Fmi3LogMessageCallback),
}

/// Log categories, declared in `LogCategories` and filtered by `fmi2SetDebugLogging`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    /// Each FMI call as it arrives (verbose).
    Calls,
    /// Model events worth a line: faults detected, parameter choices.
    Events,
}

// `Category::index` relies on ALL listing the categories in declaration order.
const _: () = {
    let mut i = 0;
    while i < Category::ALL.len() {
        assert!(Category::ALL[i] as usize == i);
        i += 1;
    }
};

impl Category {
    pub const ALL: [Category; 6] = [
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::Calls,
        Category::Events,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::StatusError => "logStatusError",
            Category::StatusFatal => "logStatusFatal",
            Category::Calls => "logCalls",
            Category::Events => "logEvents",
        }
    }
    pub fn description(self) -> &'static str {
        match self {
            Category::StatusWarning => "Messages of calls that return fmi2Warning",
            Category::StatusDiscard => "Messages of calls that return fmi2Discard",
            Category::StatusError => "Messages of calls that return fmi2Error",
            Category::StatusFatal => "Messages of calls that return fmi2Fatal",
            Category::Calls => "Every FMI function call, by name (verbose)",
            Category::Events => "Model events: detected faults, initialization summaries",
        }
    }
    fn status(self) -> Fmi2Status {
        match self {
            Category::StatusWarning => Fmi2Status::Warning,
            Category::StatusDiscard => Fmi2Status::Discard,
            Category::StatusError => Fmi2Status::Error,
            Category::StatusFatal => Fmi2Status::Fatal,
            Category::Calls | Category::Events => Fmi2Status::Ok,
        }
    }
    /// The position in [`Category::ALL`], which lists the categories in declaration order.
    #[inline]
    const fn index(self) -> usize {
        self as usize
    }
    pub fn from_name(name: &str) -> Option<Category> {
        Category::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// Sends messages to the importer's logger with its componentEnvironment.
#[derive(Debug)]
pub struct Logger {
    callback: Option<Callback>,
    environment: *mut c_void,
    instance_name: CString,
    enabled: [bool; Category::ALL.len()],
}

// SAFETY: the environment pointer is only handed back to the importer's callback,
// on whichever thread the importer calls us from; FMI allows an instance to move
// between threads as long as calls to it are not concurrent.
unsafe impl Send for Logger {}

impl Logger {
    /// Status categories are on from the start so that the reason for an error always
    /// reaches the user; the verbose ones follow `logging_on`.
    pub fn new(
        callback: Option<Fmi2CallbackLogger>,
        environment: *mut c_void,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        let mut enabled = [true; Category::ALL.len()];
        enabled[Category::Calls.index()] = logging_on;
        enabled[Category::Events.index()] = logging_on;
        Logger {
            callback: callback.map(Callback::Fmi2),
            environment,
            instance_name: CString::new(instance_name.replace('\0', "")).unwrap_or_default(),
            enabled,
        }
    }

    /// A logger that sends to an FMI 3.0 `fmi3LogMessageCallback`; otherwise as [`Logger::new`].
    pub fn new_fmi3(
        callback: Option<Fmi3LogMessageCallback>,
        environment: *mut c_void,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        let mut logger = Logger::new(None, environment, instance_name, logging_on);
        logger.callback = callback.map(Callback::Fmi3);
        logger
    }

    /// A logger that drops everything (for models used outside an FMU).
    pub fn silent() -> Self {
        Logger::new(None, std::ptr::null_mut(), "", false)
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("")
    }

    pub fn set_all(&mut self, on: bool) {
        self.enabled = [on; Category::ALL.len()];
    }

    pub fn set(&mut self, category: Category, on: bool) {
        self.enabled[category.index()] = on;
    }

    #[inline]
    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled[category.index()]
    }

    /// Logs `message` in `category` if that category is enabled (the test is inlined
    /// into every call, the formatting for the importer is not).
    #[inline]
    pub fn log(&self, category: Category, message: &str) {
        if let (true, Some(callback)) = (self.is_enabled(category), self.callback) {
            self.emit(callback, category, message);
        }
    }

    #[inline(never)]
    fn emit(&self, callback: Callback, category: Category, message: &str) {
        // An FMI 2.0 message is the logger's format string: escape '%' so that loggers
        // which format (C printf) and those which do not (fmpy's) both show the text.
        // FMI 3.0 messages are plain text.
        let text = match callback {
            Callback::Fmi2(_) => message.replace('\0', "").replace('%', "%%"),
            Callback::Fmi3(_) => message.replace('\0', ""),
        };
        let Ok(text) = CString::new(text) else {
            return;
        };
        let Ok(cat) = CString::new(category.name()) else {
            return;
        };
        // SAFETY: the callback was given to fmi2Instantiate (fmi3Instantiate*) by the
        // importer, which guarantees it stays valid for the lifetime of the instance.
        unsafe {
            match callback {
                Callback::Fmi2(f) => f(
                    self.environment,
                    self.instance_name.as_ptr(),
                    category.status() as i32,
                    cat.as_ptr(),
                    text.as_ptr(),
                ),
                Callback::Fmi3(f) => f(
                    self.environment,
                    category.status() as i32,
                    cat.as_ptr(),
                    text.as_ptr(),
                ),
            }
        }
    }

    pub fn error(&self, message: &str) {
        self.log(Category::StatusError, message);
    }
    pub fn event(&self, message: &str) {
        self.log(Category::Events, message);
    }
}
