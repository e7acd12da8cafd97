//! The importer's logger, with the log categories of the model description. Where
//! the messages go is the version's business: each layer hands the logger a
//! [`LogSink`] that calls its importer's C callback.

use std::ffi::{CStr, CString};

/// Where a logger's messages go: the importer's callback of one FMI version, with
/// what it needs besides the message (its environment pointer). Only messages of an
/// enabled category reach it.
pub trait LogSink: Send {
    /// Sends `message` of `category` from the instance `instance_name`.
    fn send(&self, instance_name: &CStr, category: Category, message: &str);
}

/// Log categories, declared in `LogCategories` and filtered by `fmi2SetDebugLogging` and
/// `fmi3SetDebugLogging`.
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
    /// The description in the model description, in FMI 2.0's words (the FMI 3.0
    /// layer writes its own status names).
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
    /// The status a message of this category reports, as fmi2Status and fmi3Status
    /// both number them (OK 0, Warning 1, Discard 2, Error 3, Fatal 4).
    pub fn status_code(self) -> i32 {
        match self {
            Category::StatusWarning => 1,
            Category::StatusDiscard => 2,
            Category::StatusError => 3,
            Category::StatusFatal => 4,
            Category::Calls | Category::Events => 0,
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

/// Sends messages of the enabled categories to the importer's logger.
pub struct Logger {
    sink: Option<Box<dyn LogSink>>,
    instance_name: CString,
    enabled: [bool; Category::ALL.len()],
}

impl std::fmt::Debug for Logger {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Logger")
            .field("sink", &self.sink.is_some())
            .field("instance_name", &self.instance_name)
            .field("enabled", &self.enabled)
            .finish()
    }
}

impl Logger {
    /// Status categories are on from the start so that the reason for an error always
    /// reaches the user; the verbose ones follow `logging_on`.
    pub fn new(sink: Option<Box<dyn LogSink>>, instance_name: &str, logging_on: bool) -> Self {
        let mut enabled = [true; Category::ALL.len()];
        enabled[Category::Calls.index()] = logging_on;
        enabled[Category::Events.index()] = logging_on;
        Logger {
            sink,
            instance_name: CString::new(instance_name.replace('\0', "")).unwrap_or_default(),
            enabled,
        }
    }

    /// A logger that drops everything (for models used outside an FMU).
    pub fn silent() -> Self {
        Logger::new(None, "", false)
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
        if let (true, Some(sink)) = (self.is_enabled(category), &self.sink) {
            Self::emit(&**sink, &self.instance_name, category, message);
        }
    }

    #[inline(never)]
    fn emit(sink: &dyn LogSink, instance_name: &CStr, category: Category, message: &str) {
        sink.send(instance_name, category, message);
    }

    pub fn error(&self, message: &str) {
        self.log(Category::StatusError, message);
    }
    pub fn event(&self, message: &str) {
        self.log(Category::Events, message);
    }
}

/// `text` as a C string for a callback, without the NUL characters C cannot carry.
pub fn c_text(text: &str) -> CString {
    CString::new(text.replace('\0', "")).unwrap_or_default()
}
