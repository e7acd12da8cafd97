//! What a run reports: the statuses the FMI functions return (one type for both
//! versions), what the driver expects of a call, the counters of a run, the last
//! calls, and the typed errors ([`Violation`], [`RunError`]).

use std::sync::atomic::AtomicU64;

/// A status as FMI 2.0 (`fmi2Status`) and FMI 3.0 (`fmi3Status`) return it; FMI 3.0
/// has no Pending, and any value outside the enumeration is reported as `Invalid`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
    Invalid,
}

impl Status {
    pub const ALL: [Status; 7] = [
        Status::Ok,
        Status::Warning,
        Status::Discard,
        Status::Error,
        Status::Fatal,
        Status::Pending,
        Status::Invalid,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    /// An fmi3Status returned as a C int.
    pub fn from_fmi3(s: std::ffi::c_int) -> Status {
        match s {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            _ => Status::Invalid,
        }
    }

    /// The status as the standard `prefix` ("fmi2", "fmi3") names it.
    pub fn name(self, prefix: &str) -> String {
        let tail = match self {
            Status::Ok => "OK",
            Status::Warning => "Warning",
            Status::Discard => "Discard",
            Status::Error => "Error",
            Status::Fatal => "Fatal",
            Status::Pending => "Pending",
            Status::Invalid => return "a value outside the status enumeration".into(),
        };
        format!("{prefix}{tail}")
    }
}

impl From<fmi2_export::ffi::Fmi2Status> for Status {
    fn from(s: fmi2_export::ffi::Fmi2Status) -> Self {
        use fmi2_export::ffi::Fmi2Status as S;
        match s {
            S::Ok => Status::Ok,
            S::Warning => Status::Warning,
            S::Discard => Status::Discard,
            S::Error => Status::Error,
            S::Fatal => Status::Fatal,
            S::Pending => Status::Pending,
        }
    }
}

/// What the driver expects of a call.
#[derive(Clone, Copy, Debug)]
pub enum Expect {
    Exactly(Status),
    /// The model computes: any of these (OK among them).
    OneOf(&'static [Status]),
}

impl Expect {
    pub fn allows(self, got: Status) -> bool {
        match self {
            Expect::Exactly(s) => got == s,
            Expect::OneOf(set) => set.contains(&got),
        }
    }
    pub fn describe(self, prefix: &str) -> String {
        match self {
            Expect::Exactly(s) => s.name(prefix),
            Expect::OneOf(set) => set
                .iter()
                .map(|s| s.name(prefix))
                .collect::<Vec<_>>()
                .join(" or "),
        }
    }
    /// Exactly Error when `refused`, else `otherwise`.
    pub fn error_if(refused: bool, otherwise: Expect) -> Expect {
        if refused {
            Expect::Exactly(Status::Error)
        } else {
            otherwise
        }
    }
}

/// A call that computes with the model's numbers: it may also diverge or refuse.
pub const COMPUTE: &[Status] = &[Status::Ok, Status::Discard, Status::Error];
pub const OK_OR_ERROR: &[Status] = &[Status::Ok, Status::Error];
pub const OK: Expect = Expect::Exactly(Status::Ok);
pub const ERROR: Expect = Expect::Exactly(Status::Error);

/// Counters of a run.
#[derive(Clone, Debug, Default)]
pub struct Stats {
    pub calls: u64,
    /// Returned statuses, by [`Status::index`]: Ok, Warning, Discard, Error, Fatal,
    /// Pending, Invalid.
    pub statuses: [u64; 7],
    /// Calls per function, in the order of the version's list of functions.
    pub per_function: Vec<u64>,
    /// Of those, the calls that returned OK.
    pub ok_per_function: Vec<u64>,
}

impl Stats {
    pub fn new(functions: usize) -> Self {
        Stats {
            per_function: vec![0; functions],
            ok_per_function: vec![0; functions],
            ..Stats::default()
        }
    }
    pub fn add(&mut self, o: &Stats) {
        self.calls += o.calls;
        for (a, b) in self.statuses.iter_mut().zip(o.statuses) {
            *a += b;
        }
        let n = o.per_function.len().max(self.per_function.len());
        self.per_function.resize(n, 0);
        self.ok_per_function.resize(n, 0);
        for (i, (calls, ok)) in o.per_function.iter().zip(&o.ok_per_function).enumerate() {
            self.per_function[i] += calls;
            self.ok_per_function[i] += ok;
        }
    }
    pub fn count(&mut self, function: usize, got: Status) {
        self.calls += 1;
        self.statuses[got.index()] += 1;
        self.per_function[function] += 1;
        self.ok_per_function[function] += (got == Status::Ok) as u64;
    }
    /// The names of the functions of `names` never called.
    pub fn never_called<'n>(&self, names: &[&'n str]) -> Vec<&'n str> {
        names
            .iter()
            .zip(&self.per_function)
            .filter(|(_, n)| **n == 0)
            .map(|(name, _)| *name)
            .collect()
    }
    /// A line per function of `names` (of the version `prefix`): its calls, and how
    /// many returned OK.
    pub fn per_function_table(&self, names: &[&str], prefix: &str) -> String {
        let width = names.iter().map(|n| n.len()).max().unwrap_or(0) + 2;
        let counts = self.per_function.iter().zip(&self.ok_per_function);
        (names.iter().zip(counts))
            .map(|(name, (n, ok))| format!("  {name:width$} {n:6} calls, {ok:6} {prefix}OK\n"))
            .collect()
    }
}

/// The number of calls made by all drivers of this process (for a watchdog).
pub static CALLS: AtomicU64 = AtomicU64::new(0);

/// A status, output or pointer the FMI standard does not allow, with the calls that
/// led to it.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{what}\nlast calls (newest last):\n  {}", .trace.join("\n  "))]
pub struct Violation {
    pub what: String,
    pub trace: Vec<String>,
}

/// The last calls of a driver, for the report of a violation.
#[derive(Default)]
pub struct Trace(Vec<String>);

impl Trace {
    pub fn note(&mut self, text: String) {
        if self.0.len() >= 24 {
            self.0.remove(0);
        }
        self.0.push(text);
    }
    pub fn violation(&self, what: impl Into<String>) -> Violation {
        Violation {
            what: what.into(),
            trace: self.0.clone(),
        }
    }
    pub fn clear(&mut self) {
        self.0.clear();
    }
}

/// Why a legal run of a [`super::Target`] or [`super::fmi3::Target3`] failed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum RunError {
    #[error("{function} returned NULL")]
    Instantiate { function: &'static str },
    #[error("{function}{at} returned {status}: {message}")]
    Call {
        function: &'static str,
        /// " at t = ..." where the time matters.
        at: String,
        status: String,
        message: String,
    },
    #[error("no variable {0}")]
    NoVariable(String),
    #[error("{0} contains a NUL byte")]
    Nul(String),
}

/// OK, or the [`RunError`] of `function` (at time `t`, where given) with the last
/// message `log` recorded.
pub fn run_ok(
    s: Status,
    prefix: &str,
    function: &'static str,
    t: Option<f64>,
    log: &super::recorder::Recorder,
) -> Result<(), RunError> {
    if s == Status::Ok {
        return Ok(());
    }
    Err(RunError::Call {
        function,
        at: t.map(|t| format!(" at t = {t}")).unwrap_or_default(),
        status: s.name(prefix),
        message: log.last_message(),
    })
}
