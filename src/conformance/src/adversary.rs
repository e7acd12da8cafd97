//! Adversarial FMI 2.0 Co-Simulation call sequences, checked against a model of the
//! calling sequence.
//!
//! A [`Driver`] makes random calls of all 34 functions through a [`Functions`]
//! table (a dlopened FMU's, or [`crate::inprocess`]'s for the fuzz targets), in
//! legal and illegal orders, with random arguments: null pointers, unknown value
//! references, zero and huge counts (huge ones only with null pointers), NaN and
//! infinities, negative and zero steps, steps off the current time, null and
//! foreign FMU states, a zeroed buffer where a component or an FMU state is
//! expected (the magic checks of the layer catch it), damaged serialized states.
//!
//! After every call it checks the returned status against [`Mirror`], a model of
//! what the FMU must do: the FMI 2.0 state machine (which function is allowed in
//! which state, section 4.2.4 of the standard), the argument checks of the export
//! layer, and where the answer depends on the model's numbers (a step that may
//! diverge after hostile parameters) the set of statuses the standard allows, with
//! the state that each implies. A call not allowed in the current state must
//! return fmi2Error and put the instance in the error state; every fmi2Error and
//! fmi2Discard of an instance must come with a logged message (while that log
//! category is on); no output read with fmi2OK may be NaN or infinite.
//!
//! The randomness comes from an [`Entropy`]: [`XorShift`] for the generated tests
//! (fixed seeds), [`ByteSource`] for the fuzzers (the input bytes are the choices).

use fmi2_export::ffi::{Fmi2CallbackFunctions, Fmi2CallbackLogger, Fmi2Status};
use fmi2_export::{Causality, Description, Initial, Store, VarType, Variability, Variable};
use fmi2_host::Functions;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;

// ---------------------------------------------------------------------------
// Randomness
// ---------------------------------------------------------------------------

/// A source of choices.
pub trait Entropy {
    fn next_u64(&mut self) -> u64;
    /// True once a finite source has nothing left (the driver then stops).
    fn exhausted(&self) -> bool {
        false
    }
    /// A number in `0..n` (0 when `n` is 0).
    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next_u64() % n as u64) as usize
        }
    }
    /// True with probability `percent` / 100.
    fn chance(&mut self, percent: u32) -> bool {
        self.below(100) < percent as usize
    }
    /// A number in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

/// xorshift64* (Vigna), seeded through splitmix64 so that small seeds differ well.
#[derive(Clone, Debug)]
pub struct XorShift(u64);

impl XorShift {
    pub fn new(seed: u64) -> Self {
        let mut z = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        XorShift(if z == 0 { 1 } else { z })
    }
}

impl Entropy for XorShift {
    fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
}

/// Choices read from fuzzer input: each choice takes one byte (so that a mutation
/// changes one decision); zeros once the bytes run out.
#[derive(Clone, Debug)]
pub struct ByteSource<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> ByteSource<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        ByteSource { data, pos: 0 }
    }
}

impl Entropy for ByteSource<'_> {
    fn next_u64(&mut self) -> u64 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        // Spread one byte over the word so that `below(n)` sees all of it.
        (b as u64).wrapping_mul(0x0101_0101_0101_0101) ^ (self.pos as u64).rotate_left(40)
    }
    fn exhausted(&self) -> bool {
        self.pos >= self.data.len()
    }
}

// ---------------------------------------------------------------------------
// The model of an instance
// ---------------------------------------------------------------------------

/// The FMI 2.0 Co-Simulation states (section 4.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

/// The functions of the standard's calling-sequence table, by the set of states
/// they are allowed in (FMI 2.0, table of section 4.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// fmi2SetDebugLogging, fmi2Reset, the FMU state functions.
    AnyButFatal,
    /// fmi2SetupExperiment, fmi2EnterInitializationMode.
    InstantiatedOnly,
    ExitInitialization,
    Terminate,
    /// fmi2Get{Real,Integer,Boolean,String}, fmi2GetDirectionalDerivative.
    Get,
    /// fmi2Set{Real,Integer,Boolean,String}, fmi2SetRealInputDerivatives.
    Set,
    GetOutputDerivatives,
    DoStep,
    /// Only while an asynchronous step is pending, which never happens.
    CancelStep,
    /// fmi2Get*Status.
    GetStatus,
}

impl Group {
    pub fn allows(self, s: State) -> bool {
        use State::*;
        match self {
            Group::AnyButFatal => s != Fatal,
            Group::InstantiatedOnly => s == Instantiated,
            Group::ExitInitialization => s == InitializationMode,
            Group::Terminate => matches!(s, StepComplete | StepFailed | StepCanceled),
            Group::Get => !matches!(s, Instantiated | Fatal),
            Group::Set => matches!(s, Instantiated | InitializationMode | StepComplete),
            Group::GetOutputDerivatives => {
                matches!(
                    s,
                    StepComplete | StepFailed | StepCanceled | Terminated | Error
                )
            }
            Group::DoStep => s == StepComplete,
            Group::CancelStep => false,
            Group::GetStatus => matches!(s, StepComplete | StepFailed | StepCanceled | Terminated),
        }
    }
}

/// What the driver knows of one instance (or of the instance an FMU state was
/// taken from).
#[derive(Clone, Debug, PartialEq)]
pub struct Mirror {
    pub state: State,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// fmi2Terminated: set by a discarded step.
    pub terminated: bool,
    /// A parameter was changed or an input was given a large value: the model's
    /// numbers may then refuse (fmi2Error) or diverge (fmi2Discard), so the calls
    /// that compute are allowed those outcomes. Otherwise they must succeed.
    pub hostile: bool,
}

/// Times far from any experiment of the models (a wild start time): the model's
/// numbers may give out there.
fn extreme(m: &Mirror) -> bool {
    m.time.abs() > 1e6 || m.start_time.abs() > 1e6
}

impl Mirror {
    fn new() -> Self {
        Mirror {
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            terminated: false,
            hostile: false,
        }
    }
}

/// The log categories of the layer, in its order, and the status they report.
pub const CATEGORIES: [&str; 6] = [
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logCalls",
    "logEvents",
];

// ---------------------------------------------------------------------------
// The FMU under test
// ---------------------------------------------------------------------------

/// What the driver needs of one FMU.
pub struct Target<'a> {
    pub functions: &'a Functions,
    pub guid: String,
    /// The model's variables (the source of its modelDescription.xml).
    pub description: Description,
    pub resource_uri: String,
    /// A state made by another FMU, and a state of another FMU serialized: both
    /// must be refused.
    pub foreign_state: *mut c_void,
    pub foreign_bytes: Vec<u8>,
    /// The GUID of another FMU (fmi2Instantiate must refuse it).
    pub foreign_guid: String,
    /// Puma560: the largest number of RK4 substeps one step may take, and the
    /// start value of `max_step`; a step that needs more is refused (fmi2Error).
    pub substep_limit: Option<(usize, f64)>,
    /// The model's smallest step (`Model::MIN_STEP`): a shorter one is refused.
    pub min_step: f64,
}

// SAFETY: the only pointer, `foreign_state`, is never dereferenced here: it is only
// handed to the FMU's functions (which must refuse it). Runs from several threads
// each make their own instances.
unsafe impl Send for Target<'_> {}
unsafe impl Sync for Target<'_> {}

struct VarSets {
    /// All variables of each store, and one past the largest value reference.
    by_store: [Vec<Variable>; 3],
    end: [u32; 3],
}

fn store_index(s: Store) -> usize {
    match s {
        Store::Real => 0,
        Store::Integer => 1,
        Store::Boolean => 2,
    }
}

impl VarSets {
    fn new(d: &Description) -> Self {
        let mut by_store: [Vec<Variable>; 3] = Default::default();
        for v in &d.definition.variables {
            by_store[store_index(v.ty.store())].push(v.clone());
        }
        let end = [0, 1, 2].map(|i| {
            by_store[i]
                .iter()
                .map(|v| v.value_reference + 1)
                .max()
                .unwrap_or(0)
        });
        VarSets { by_store, end }
    }
    fn find(&self, store: Store, vr: u32) -> Option<&Variable> {
        self.by_store[store_index(store)]
            .iter()
            .find(|v| v.value_reference == vr)
    }
}

/// What the standard says about setting a variable, from its attributes.
fn settable(v: &Variable, s: State) -> bool {
    match s {
        State::Instantiated | State::InitializationMode => {
            v.variability != Variability::Constant
                && (v.causality == Causality::Input
                    || matches!(v.initial, Some(Initial::Exact | Initial::Approx)))
        }
        State::StepComplete => {
            v.causality == Causality::Input
                || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
        _ => false,
    }
}

fn computed(v: &Variable) -> bool {
    matches!(
        v.causality,
        Causality::Output | Causality::Local | Causality::CalculatedParameter
    )
}

// ---------------------------------------------------------------------------
// The logger: counts what each instance reports
// ---------------------------------------------------------------------------

/// Collects one instance's log messages (per status) through componentEnvironment.
#[derive(Default)]
pub struct Recorder {
    counts: Mutex<[u64; 6]>,
    last: Mutex<String>,
    /// Set when the FMU passed a NULL category or message.
    pub null_text: AtomicBool,
}

impl Recorder {
    /// Callbacks that log into this recorder (which must outlive the instance).
    pub fn callbacks(&self) -> Fmi2CallbackFunctions {
        Fmi2CallbackFunctions {
            logger: Some(recorder_logger()),
            allocate_memory: Some(calloc_cb),
            free_memory: Some(free_cb),
            step_finished: None,
            component_environment: self as *const Recorder as *mut c_void,
        }
    }
    /// The last message logged.
    pub fn last_message(&self) -> String {
        self.last()
    }
    fn count(&self, status: Fmi2Status) -> u64 {
        self.counts.lock().map(|c| c[status as usize]).unwrap_or(0)
    }
    fn last(&self) -> String {
        self.last.lock().map(|l| l.clone()).unwrap_or_default()
    }
}

unsafe extern "C" fn record(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    let r = &*(env as *const Recorder);
    if category.is_null() || message.is_null() {
        r.null_text.store(true, Ordering::Relaxed);
        return;
    }
    if let Ok(mut c) = r.counts.lock() {
        c[(status.clamp(0, 5)) as usize] += 1;
    }
    if let Ok(mut l) = r.last.lock() {
        *l = CStr::from_ptr(message).to_string_lossy().into_owned();
    }
}

fn recorder_logger() -> Fmi2CallbackLogger {
    fmi2_host::variadic_logger(record)
}

use fmi2_host::{calloc_callback as calloc_cb, free_callback as free_cb};

// ---------------------------------------------------------------------------
// The driver
// ---------------------------------------------------------------------------

struct Live {
    c: *mut c_void,
    log: Box<Recorder>,
    _callbacks: Box<Fmi2CallbackFunctions>,
    has_logger: bool,
    /// Which log categories are on (mirrors fmi2SetDebugLogging).
    enabled: [bool; 6],
    m: Mirror,
}

struct Slot {
    ptr: *mut c_void,
    m: Mirror,
}

/// Counters of a run.
#[derive(Clone, Debug)]
pub struct Stats {
    pub calls: u64,
    /// Returned statuses: Ok, Warning, Discard, Error, Fatal, Pending.
    pub statuses: [u64; 6],
    /// Calls per function, in the order of [`fmi2_host::FUNCTION_NAMES`].
    pub per_function: [u64; 34],
    /// Of those, the calls that returned fmi2OK.
    pub ok_per_function: [u64; 34],
}

impl Default for Stats {
    fn default() -> Self {
        Stats {
            calls: 0,
            statuses: [0; 6],
            per_function: [0; 34],
            ok_per_function: [0; 34],
        }
    }
}

impl Stats {
    pub fn add(&mut self, o: &Stats) {
        self.calls += o.calls;
        for i in 0..6 {
            self.statuses[i] += o.statuses[i];
        }
        for i in 0..34 {
            self.per_function[i] += o.per_function[i];
            self.ok_per_function[i] += o.ok_per_function[i];
        }
    }
}

/// The number of calls made by all drivers of this process (for a watchdog).
pub static CALLS: AtomicU64 = AtomicU64::new(0);

/// Drives one FMU through random call sequences.
pub struct Driver<'t, 'f> {
    t: &'t Target<'f>,
    vars: VarSets,
    live: Vec<Live>,
    states: Vec<Slot>,
    /// Serialized states of this FMU, with the model of what they hold.
    serialized: Vec<(Vec<u8>, Mirror)>,
    /// A zeroed, aligned buffer passed where a component or an FMU state is expected.
    zero: Box<[u64; 512]>,
    pub stats: Stats,
    /// The last calls, for the report of a violation.
    trace: Vec<String>,
    /// This call follows the calling sequence with valid arguments.
    legal: bool,
    /// The instance [`Driver::legal_next`] chose for this call.
    chosen: Option<usize>,
}

const HUGE_COUNTS: [usize; 3] = [usize::MAX, isize::MAX as usize, 1 << 40];

/// Real values a master might pass by mistake or malice.
fn wild_real(e: &mut impl Entropy) -> f64 {
    const TABLE: [f64; 16] = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        1e-3,
        1e300,
        -1e300,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        2.0,
        -1e-3,
    ];
    if e.chance(25) {
        e.uniform(-10.0, 10.0)
    } else {
        TABLE[e.below(TABLE.len())]
    }
}

fn fmt_status(s: Fmi2Status) -> &'static str {
    match s {
        Fmi2Status::Ok => "fmi2OK",
        Fmi2Status::Warning => "fmi2Warning",
        Fmi2Status::Discard => "fmi2Discard",
        Fmi2Status::Error => "fmi2Error",
        Fmi2Status::Fatal => "fmi2Fatal",
        Fmi2Status::Pending => "fmi2Pending",
    }
}

/// Which component a call goes to.
#[derive(Clone, Copy)]
enum Comp {
    Live(usize),
    Null,
    Zero,
}

/// What the driver expects of a call.
enum Expect {
    Exactly(Fmi2Status),
    /// The model computes: any of these (fmi2OK among them).
    OneOf(&'static [Fmi2Status]),
}

const COMPUTE: &[Fmi2Status] = &[Fmi2Status::Ok, Fmi2Status::Discard, Fmi2Status::Error];
const OK_OR_ERROR: &[Fmi2Status] = &[Fmi2Status::Ok, Fmi2Status::Error];

impl<'t, 'f> Driver<'t, 'f> {
    pub fn new(t: &'t Target<'f>) -> Self {
        Driver {
            vars: VarSets::new(&t.description),
            t,
            live: Vec::new(),
            states: Vec::new(),
            serialized: Vec::new(),
            zero: Box::new([0u64; 512]),
            stats: Stats::default(),
            trace: Vec::new(),
            legal: false,
            chosen: None,
        }
    }

    fn f(&self) -> &'f Functions {
        self.t.functions
    }

    fn zero_ptr(&mut self) -> *mut c_void {
        self.zero.as_mut_ptr() as *mut c_void
    }

    fn note(&mut self, text: String) {
        if self.trace.len() >= 24 {
            self.trace.remove(0);
        }
        self.trace.push(text);
    }

    fn violation(&self, what: String) -> String {
        format!(
            "{what}\nlast calls (newest last):\n  {}",
            self.trace.join("\n  ")
        )
    }

    fn pick_comp(&mut self, e: &mut impl Entropy) -> Comp {
        if let Some(i) = self.chosen.take() {
            if i < self.live.len() {
                return Comp::Live(i);
            }
        }
        if self.live.is_empty() || !self.legal && e.chance(4) {
            if e.chance(50) {
                Comp::Null
            } else {
                Comp::Zero
            }
        } else {
            Comp::Live(e.below(self.live.len()))
        }
    }

    fn comp_ptr(&mut self, c: Comp) -> *mut c_void {
        match c {
            Comp::Live(i) => self.live[i].c,
            Comp::Null => null_mut(),
            Comp::Zero => self.zero_ptr(),
        }
    }

    /// Runs one random sequence of about `max_calls` calls (fewer if the entropy
    /// runs out), then frees every instance and state it made.
    pub fn run_sequence(&mut self, e: &mut impl Entropy, max_calls: usize) -> Result<(), String> {
        let n = 5 + e.below(max_calls.max(6) - 5);
        let mut result = Ok(());
        for _ in 0..n {
            if e.exhausted() {
                break;
            }
            if let Err(v) = self.one_call(e) {
                result = Err(v);
                break;
            }
        }
        let cleanup = self.cleanup();
        result.and(cleanup)
    }

    /// Frees all states (through a live or a fresh instance) and all instances.
    pub fn cleanup(&mut self) -> Result<(), String> {
        let f = self.f();
        if !self.states.is_empty() {
            if self.live.is_empty() {
                self.instantiate_valid()?;
            }
            // Free through an instance in a state that allows it (any but fatal).
            let c = self.live[0].c;
            for slot in std::mem::take(&mut self.states) {
                let mut p = slot.ptr;
                let st = unsafe { (f.fmi2FreeFMUstate)(c, &mut p) };
                if st != Fmi2Status::Ok || !p.is_null() {
                    return Err(self.violation(format!(
                        "cleanup: fmi2FreeFMUstate returned {} (pointer {:?})",
                        fmt_status(st),
                        p
                    )));
                }
            }
        }
        for l in std::mem::take(&mut self.live) {
            unsafe { (f.fmi2FreeInstance)(l.c) };
            if l.log.null_text.load(Ordering::Relaxed) {
                return Err(self.violation("the FMU logged a NULL category or message".into()));
            }
        }
        self.serialized.clear();
        self.trace.clear();
        Ok(())
    }

    fn instantiate_valid(&mut self) -> Result<(), String> {
        let log = Box::new(Recorder::default());
        let callbacks = Box::new(Fmi2CallbackFunctions {
            logger: Some(recorder_logger()),
            allocate_memory: Some(calloc_cb),
            free_memory: Some(free_cb),
            step_finished: None,
            component_environment: &*log as *const Recorder as *mut c_void,
        });
        let name = c"cleanup";
        let guid = CString::new(self.t.guid.as_str()).expect("no NUL");
        let c = unsafe {
            (self.f().fmi2Instantiate)(name.as_ptr(), 1, guid.as_ptr(), null(), &*callbacks, 0, 0)
        };
        if c.is_null() {
            return Err(self.violation("a valid fmi2Instantiate returned NULL".into()));
        }
        self.live.push(Live {
            c,
            log,
            _callbacks: callbacks,
            has_logger: true,
            enabled: [true, true, true, true, false, false],
            m: Mirror::new(),
        });
        Ok(())
    }

    /// Checks a status against the expectation and updates the model of instance
    /// `comp` (Error: the error state; with a message if the category is on).
    fn check(
        &mut self,
        function: usize,
        comp: Comp,
        got: Fmi2Status,
        expect: Expect,
        errors_before: u64,
        discards_before: u64,
    ) -> Result<(), String> {
        self.stats.calls += 1;
        self.stats.statuses[got as usize] += 1;
        self.stats.per_function[function] += 1;
        self.stats.ok_per_function[function] += (got == Fmi2Status::Ok) as u64;
        CALLS.fetch_add(1, Ordering::Relaxed);
        let name = fmi2_host::FUNCTION_NAMES[function];
        let ok = match expect {
            Expect::Exactly(s) => got == s,
            Expect::OneOf(set) => set.contains(&got),
        };
        if !ok {
            let want = match expect {
                Expect::Exactly(s) => fmt_status(s).to_string(),
                Expect::OneOf(set) => set
                    .iter()
                    .map(|s| fmt_status(*s))
                    .collect::<Vec<_>>()
                    .join(" or "),
            };
            let (state, last) = match comp {
                Comp::Live(i) => (format!("{:?}", self.live[i].m), self.live[i].log.last()),
                _ => ("no instance".into(), String::new()),
            };
            return Err(self.violation(format!(
                "{name} returned {} where {want} was expected (model: {state}; last message: {last})",
                fmt_status(got)
            )));
        }
        if let Comp::Live(i) = comp {
            let l = &mut self.live[i];
            if l.log.last().contains("internal error (panic)") {
                let last = l.log.last();
                return Err(self.violation(format!("{name}: the FMU panicked inside: {last}")));
            }
            let errors = l.log.count(Fmi2Status::Error) - errors_before;
            let discards = l.log.count(Fmi2Status::Discard) - discards_before;
            if got == Fmi2Status::Error {
                l.m.state = State::Error;
                if l.has_logger && l.enabled[2] && errors == 0 {
                    return Err(
                        self.violation(format!("{name} returned fmi2Error without a message"))
                    );
                }
            }
            if got == Fmi2Status::Discard && l.has_logger && l.enabled[1] && discards == 0 {
                return Err(
                    self.violation(format!("{name} returned fmi2Discard without a message"))
                );
            }
            if l.has_logger && !l.enabled[2] && errors > 0 {
                return Err(self.violation(format!(
                    "{name} logged an error with logStatusError switched off"
                )));
            }
        }
        if self.zero.iter().any(|w| *w != 0) {
            return Err(self.violation(format!("{name} wrote into the zeroed buffer it was given")));
        }
        Ok(())
    }

    fn counts(&self, comp: Comp) -> (u64, u64) {
        match comp {
            Comp::Live(i) => (
                self.live[i].log.count(Fmi2Status::Error),
                self.live[i].log.count(Fmi2Status::Discard),
            ),
            _ => (0, 0),
        }
    }

    /// The mirror of the instance, when the call reaches one.
    fn mirror(&self, comp: Comp) -> Option<&Mirror> {
        match comp {
            Comp::Live(i) => Some(&self.live[i].m),
            _ => None,
        }
    }

    /// Error for a call without an instance, or one not allowed in its state.
    fn refused(&self, comp: Comp, group: Group) -> bool {
        match self.mirror(comp) {
            None => true,
            Some(m) => !group.allows(m.state),
        }
    }

    fn hostile(&self, comp: Comp) -> bool {
        self.mirror(comp).is_some_and(|m| m.hostile)
    }

    /// One random call.
    pub fn one_call(&mut self, e: &mut impl Entropy) -> Result<(), String> {
        if self.live.is_empty() && !e.chance(10) {
            self.legal = e.chance(70);
            return self.call_instantiate(e);
        }
        // Half the calls follow the calling sequence, so that runs get deep into
        // stepping; the others are any function with any arguments.
        self.legal = e.chance(70);
        self.chosen = None;
        let function = if self.legal {
            self.legal_next(e)
        } else {
            e.below(34)
        };
        match function {
            0 => self.call_types_platform(),
            1 => self.call_version(),
            2 => self.call_set_debug_logging(e),
            3 => self.call_instantiate(e),
            4 => self.call_free_instance(e),
            5 => self.call_setup_experiment(e),
            6 => self.call_simple(e, 6, Group::InstantiatedOnly),
            7 => self.call_simple(e, 7, Group::ExitInitialization),
            8 => self.call_simple(e, 8, Group::Terminate),
            9 => self.call_simple(e, 9, Group::AnyButFatal),
            10..=13 => self.call_get(e, function),
            14..=17 => self.call_set(e, function),
            18 => self.call_get_fmu_state(e),
            19 => self.call_set_fmu_state(e),
            20 => self.call_free_fmu_state(e),
            21 => self.call_serialized_size(e),
            22 => self.call_serialize(e),
            23 => self.call_deserialize(e),
            24..=26 => self.call_unsupported(e, function),
            27 => self.call_do_step(e),
            28 => self.call_simple(e, 28, Group::CancelStep),
            _ => self.call_status(e, function),
        }
    }

    /// A function that the calling sequence allows next, for a random instance.
    fn legal_next(&mut self, e: &mut impl Entropy) -> usize {
        if self.live.is_empty() {
            return 3;
        }
        let i = e.below(self.live.len());
        self.chosen = Some(i);
        let states = !self.states.is_empty();
        let bytes = !self.serialized.is_empty();
        let pick = |e: &mut dyn Entropy, xs: &[usize]| xs[e.below(xs.len())];
        match self.live[i].m.state {
            State::Instantiated => pick(e, &[5, 6, 6, 14, 15, 16]),
            State::InitializationMode => pick(e, &[7, 7, 7, 14, 15, 10, 11, 12]),
            State::StepComplete => match e.below(20) {
                0..=7 => 27,
                8 | 9 => 14,
                10 => 10,
                11 => 12,
                12 => 18,
                13 if states => 21,
                14 if states => 22,
                15 if bytes => 23,
                16 if states => 19,
                17 => 30,
                18 => 32,
                _ => pick(e, &[8, 27, 9]),
            },
            State::StepFailed | State::StepCanceled => match e.below(6) {
                0 => 32,
                1 => 30,
                2 => 8,
                3 if states => 19,
                4 => 10,
                _ => 9,
            },
            State::Terminated | State::Error | State::Fatal => match e.below(6) {
                0 | 1 => 9,
                2 => 4,
                3 => 10,
                4 if states => 19,
                _ => 20,
            },
        }
    }

    fn call_types_platform(&mut self) -> Result<(), String> {
        let p = unsafe { (self.f().fmi2GetTypesPlatform)() };
        let s = unsafe { CStr::from_ptr(p) }.to_str().unwrap_or("");
        self.note("fmi2GetTypesPlatform()".into());
        self.check(
            0,
            Comp::Null,
            Fmi2Status::Ok,
            Expect::Exactly(Fmi2Status::Ok),
            0,
            0,
        )?;
        if s != "default" {
            return Err(self.violation(format!("fmi2GetTypesPlatform returned {s:?}")));
        }
        Ok(())
    }

    fn call_version(&mut self) -> Result<(), String> {
        let p = unsafe { (self.f().fmi2GetVersion)() };
        let s = unsafe { CStr::from_ptr(p) }.to_str().unwrap_or("");
        self.note("fmi2GetVersion()".into());
        self.check(
            1,
            Comp::Null,
            Fmi2Status::Ok,
            Expect::Exactly(Fmi2Status::Ok),
            0,
            0,
        )?;
        if s != "2.0" {
            return Err(self.violation(format!("fmi2GetVersion returned {s:?}")));
        }
        Ok(())
    }

    fn call_set_debug_logging(&mut self, e: &mut impl Entropy) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let on = [0, 1, 2, -1][e.below(4)];
        // Categories: known names, an unknown one, a NULL entry.
        let names: Vec<Option<CString>> = (0..e.below(4))
            .map(|_| match e.below(10) {
                8 => Some(CString::new("logNothing").expect("no NUL")),
                9 => None,
                k => Some(CString::new(CATEGORIES[k % 6]).expect("no NUL")),
            })
            .collect();
        let ptrs: Vec<*const c_char> = names
            .iter()
            .map(|n| n.as_ref().map_or(null(), |c| c.as_ptr()))
            .collect();
        let (n, cats) = match e.below(10) {
            0 => (HUGE_COUNTS[e.below(3)], null()),
            1 if !ptrs.is_empty() => (ptrs.len(), null()),
            _ => (
                ptrs.len(),
                if ptrs.is_empty() && e.chance(50) {
                    null()
                } else {
                    ptrs.as_ptr()
                },
            ),
        };
        let valid = cats.is_null() && n == 0
            || !cats.is_null()
                && names.iter().all(|c| {
                    c.as_ref()
                        .is_some_and(|c| CATEGORIES.iter().any(|k| k.as_bytes() == c.to_bytes()))
                });
        let expect = if self.refused(comp, Group::AnyButFatal) || !valid {
            Fmi2Status::Error
        } else {
            Fmi2Status::Ok
        };
        let c = self.comp_ptr(comp);
        self.note(format!("fmi2SetDebugLogging(on {on}, n {n}, {:?})", names));
        let (eb, db) = self.counts(comp);
        let got = unsafe { (self.f().fmi2SetDebugLogging)(c, on, n, cats) };
        // The categories change before the check: an error is logged under the
        // settings in force when it is raised, which are the old ones.
        self.check(2, comp, got, Expect::Exactly(expect), eb, db)?;
        if let (Comp::Live(i), Fmi2Status::Ok) = (comp, got) {
            let l = &mut self.live[i];
            if n == 0 {
                l.enabled = [on != 0; 6];
            } else {
                for c in names.iter().flatten() {
                    if let Some(k) = CATEGORIES.iter().position(|k| k.as_bytes() == c.to_bytes()) {
                        l.enabled[k] = on != 0;
                    }
                }
            }
        }
        Ok(())
    }

    fn call_instantiate(&mut self, e: &mut impl Entropy) -> Result<(), String> {
        if self.live.len() >= 2 {
            return self.call_free_instance(e);
        }
        let mut valid = true;
        let legal = self.legal;
        let pick = |e: &mut dyn FnMut() -> usize| if legal { 99 } else { e() };
        let name: Option<Vec<u8>> = match pick(&mut || e.below(12)) {
            0 => {
                valid = false;
                None
            }
            1 => {
                valid = false;
                Some(Vec::new())
            }
            2 => {
                valid = false;
                Some(vec![0xff, 0xfe, b'x'])
            }
            3 => Some(b"100%% %s %n %d".to_vec()),
            _ => Some(b"adversary".to_vec()),
        };
        let fmu_type = match pick(&mut || e.below(12)) {
            0 => 0,
            1 => 2,
            2 => -1,
            _ => 1,
        };
        valid &= fmu_type == 1;
        let guid: Option<String> = match pick(&mut || e.below(14)) {
            0 => None,
            1 => Some(self.t.foreign_guid.clone()),
            2 => Some(format!("{} ", self.t.guid)),
            3 => Some(String::new()),
            _ => Some(self.t.guid.clone()),
        };
        valid &= guid.as_deref() == Some(self.t.guid.as_str());
        let resource: Option<Vec<u8>> = match pick(&mut || e.below(14)) {
            0 => None,
            1 => {
                valid = false;
                Some(b"http://example.invalid/resources".to_vec())
            }
            2 => {
                valid = false;
                Some(b"file://remotehost/resources".to_vec())
            }
            3 => {
                valid = false;
                Some(b"file:///adversary/a%zz".to_vec())
            }
            4 => {
                valid = false;
                Some(b"file:///adversary/\xff".to_vec())
            }
            5 => Some(b"file:///adversary/with%20space/%E2%82%AC".to_vec()),
            6 => Some(b"file:/adversary/resources".to_vec()),
            _ => Some(self.t.resource_uri.as_bytes().to_vec()),
        };
        let with_functions = legal || !e.chance(6);
        valid &= with_functions;
        let has_logger = legal || !e.chance(8);
        let logging_on = [0, 1, 7][e.below(3)];
        let log = Box::new(Recorder::default());
        let callbacks = Box::new(Fmi2CallbackFunctions {
            logger: has_logger.then(recorder_logger),
            allocate_memory: Some(calloc_cb),
            free_memory: Some(free_cb),
            step_finished: None,
            component_environment: &*log as *const Recorder as *mut c_void,
        });
        let c_name = name.map(|n| CString::new(n).expect("no NUL"));
        let c_guid = guid.map(|g| CString::new(g).expect("no NUL"));
        let c_res = resource.map(|r| CString::new(r).expect("no NUL"));
        self.note(format!(
            "fmi2Instantiate(name {:?}, type {fmu_type}, guid {:?}, resource {:?}, functions {with_functions}, logger {has_logger}, loggingOn {logging_on})",
            c_name, c_guid, c_res
        ));
        let c = unsafe {
            (self.f().fmi2Instantiate)(
                c_name.as_ref().map_or(null(), |c| c.as_ptr()),
                fmu_type,
                c_guid.as_ref().map_or(null(), |c| c.as_ptr()),
                c_res.as_ref().map_or(null(), |c| c.as_ptr()),
                if with_functions { &*callbacks } else { null() },
                e.below(2) as c_int,
                logging_on,
            )
        };
        let got = if c.is_null() {
            Fmi2Status::Error
        } else {
            Fmi2Status::Ok
        };
        let expect = if valid {
            Fmi2Status::Ok
        } else {
            Fmi2Status::Error
        };
        self.check(3, Comp::Null, got, Expect::Exactly(expect), 0, 0)?;
        if !valid && with_functions && has_logger && log.count(Fmi2Status::Error) == 0 {
            return Err(self.violation("fmi2Instantiate refused without a message".into()));
        }
        if !c.is_null() {
            let on = logging_on != 0;
            self.live.push(Live {
                c,
                log,
                _callbacks: callbacks,
                has_logger,
                enabled: [true, true, true, true, on, on],
                m: Mirror::new(),
            });
        }
        Ok(())
    }

    fn call_free_instance(&mut self, e: &mut impl Entropy) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let c = self.comp_ptr(comp);
        self.note("fmi2FreeInstance".into());
        unsafe { (self.f().fmi2FreeInstance)(c) };
        self.check(
            4,
            Comp::Null,
            Fmi2Status::Ok,
            Expect::Exactly(Fmi2Status::Ok),
            0,
            0,
        )?;
        if let Comp::Live(i) = comp {
            let l = self.live.remove(i);
            if l.log.null_text.load(Ordering::Relaxed) {
                return Err(self.violation("the FMU logged a NULL category or message".into()));
            }
        }
        Ok(())
    }

    fn call_setup_experiment(&mut self, e: &mut impl Entropy) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let legal = self.legal || e.chance(60);
        let tol_defined = e.below(2) as c_int;
        let tol = if legal { 1e-6 } else { wild_real(e) };
        let start = if legal {
            [0.0, 0.0, 1.5, -2.0, 9.99][e.below(5)]
        } else {
            wild_real(e)
        };
        let stop_defined = e.below(2) as c_int;
        let stop = if self.legal {
            start + 30.0
        } else if legal {
            start + [0.05, 1.0, 0.0, 30.0][e.below(4)]
        } else {
            wild_real(e)
        };
        let args_ok = (tol_defined == 0 || tol.is_finite() && tol > 0.0)
            && start.is_finite()
            && (stop_defined == 0 || stop.is_finite() && stop >= start);
        let expect = if self.refused(comp, Group::InstantiatedOnly) || !args_ok {
            Fmi2Status::Error
        } else {
            Fmi2Status::Ok
        };
        let c = self.comp_ptr(comp);
        self.note(format!(
            "fmi2SetupExperiment(tol {tol_defined}/{tol:e}, start {start:e}, stop {stop_defined}/{stop:e})"
        ));
        let (eb, db) = self.counts(comp);
        let got = unsafe {
            (self.f().fmi2SetupExperiment)(c, tol_defined, tol, start, stop_defined, stop)
        };
        self.check(5, comp, got, Expect::Exactly(expect), eb, db)?;
        if let (Comp::Live(i), Fmi2Status::Ok) = (comp, got) {
            let m = &mut self.live[i].m;
            m.start_time = start;
            m.time = start;
            m.stop_time = (stop_defined != 0).then_some(stop);
        }
        Ok(())
    }

    /// fmi2EnterInitializationMode, fmi2ExitInitializationMode, fmi2Terminate,
    /// fmi2Reset, fmi2CancelStep: the component is their only argument.
    fn call_simple(
        &mut self,
        e: &mut impl Entropy,
        function: usize,
        group: Group,
    ) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let refused = self.refused(comp, group);
        let expect = if refused {
            Expect::Exactly(Fmi2Status::Error)
        } else if function == 7 && self.hostile(comp) {
            Expect::OneOf(OK_OR_ERROR)
        } else {
            Expect::Exactly(Fmi2Status::Ok)
        };
        let c = self.comp_ptr(comp);
        let name = fmi2_host::FUNCTION_NAMES[function];
        self.note(name.to_string());
        let f = self.f();
        let (eb, db) = self.counts(comp);
        let got = unsafe {
            match function {
                6 => (f.fmi2EnterInitializationMode)(c),
                7 => (f.fmi2ExitInitializationMode)(c),
                8 => (f.fmi2Terminate)(c),
                9 => (f.fmi2Reset)(c),
                _ => (f.fmi2CancelStep)(c),
            }
        };
        self.check(function, comp, got, expect, eb, db)?;
        if let (Comp::Live(i), Fmi2Status::Ok) = (comp, got) {
            let m = &mut self.live[i].m;
            match function {
                6 => m.state = State::InitializationMode,
                7 => m.state = State::StepComplete,
                8 => m.state = State::Terminated,
                9 => *m = Mirror::new(),
                _ => {}
            }
        }
        Ok(())
    }

    /// Value references: known ones, and sometimes unknown ones.
    fn pick_vrs(&self, e: &mut impl Entropy, store: Store, n: usize) -> Vec<u32> {
        let vars = &self.vars.by_store[store_index(store)];
        let end = self.vars.end[store_index(store)];
        (0..n)
            .map(|_| {
                if vars.is_empty() || !self.legal && e.chance(4) {
                    [end, end + 7, u32::MAX, 1000][e.below(4)]
                } else {
                    vars[e.below(vars.len())].value_reference
                }
            })
            .collect()
    }

    fn pick_count(&self, e: &mut impl Entropy, store: Store) -> usize {
        match e.below(10) {
            0 => 0,
            1..=4 => 1,
            5 | 6 => 3,
            7 => self.vars.by_store[store_index(store)].len(),
            _ => e.below(9),
        }
    }

    fn call_get(&mut self, e: &mut impl Entropy, function: usize) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let store = match function {
            10 => Store::Real,
            11 => Store::Integer,
            _ => Store::Boolean,
        };
        let legal = self.legal;
        let huge = !legal && e.chance(3);
        let n = if huge {
            HUGE_COUNTS[e.below(3)]
        } else {
            self.pick_count(e, store)
        };
        let vrs = if huge {
            Vec::new()
        } else {
            self.pick_vrs(e, store, n)
        };
        let null_vr = huge || !legal && e.chance(5);
        let null_value = huge || !legal && e.chance(5);
        let mut reals = vec![f64::from_bits(0x7ff4_dead_beef_0000); if huge { 0 } else { n }];
        let mut ints = vec![i32::MIN + 5; if huge { 0 } else { n }];
        let mut strings: Vec<*const c_char> = vec![null(); if huge { 0 } else { n }];
        let vr_ptr = if null_vr { null() } else { vrs.as_ptr() };
        // fmi2GetString: the layer has no String variables.
        let state_refused = self.refused(comp, Group::Get);
        let expect = if state_refused || (n > 0 && (null_vr || null_value && function != 13)) {
            Expect::Exactly(Fmi2Status::Error)
        } else if function == 13 {
            Expect::Exactly(if n == 0 {
                Fmi2Status::Ok
            } else {
                Fmi2Status::Error
            })
        } else {
            let mut unknown = false;
            let mut any_computed = false;
            for vr in &vrs {
                match self.vars.find(store, *vr) {
                    None => {
                        unknown = true;
                        break;
                    }
                    Some(v) => any_computed |= computed(v),
                }
            }
            let m = self.mirror(comp).expect("an instance");
            // Terminated after a good step: a read computes the final values.
            let computes = any_computed
                && (matches!(m.state, State::InitializationMode | State::StepComplete)
                    || m.state == State::Terminated && !m.terminated);
            if unknown {
                Expect::Exactly(Fmi2Status::Error)
            } else if computes && (m.hostile || extreme(m)) {
                Expect::OneOf(COMPUTE)
            } else {
                Expect::Exactly(Fmi2Status::Ok)
            }
        };
        let c = self.comp_ptr(comp);
        let name = fmi2_host::FUNCTION_NAMES[function];
        self.note(format!(
            "{name}(n {n}, vr {:?}{}, value null {null_value})",
            vrs,
            if null_vr { " (null)" } else { "" }
        ));
        let f = self.f();
        let (eb, db) = self.counts(comp);
        let got = unsafe {
            match function {
                10 => (f.fmi2GetReal)(
                    c,
                    vr_ptr,
                    n,
                    if null_value {
                        null_mut()
                    } else {
                        reals.as_mut_ptr()
                    },
                ),
                11 => (f.fmi2GetInteger)(
                    c,
                    vr_ptr,
                    n,
                    if null_value {
                        null_mut()
                    } else {
                        ints.as_mut_ptr()
                    },
                ),
                12 => (f.fmi2GetBoolean)(
                    c,
                    vr_ptr,
                    n,
                    if null_value {
                        null_mut()
                    } else {
                        ints.as_mut_ptr()
                    },
                ),
                _ => (f.fmi2GetString)(
                    c,
                    vr_ptr,
                    n,
                    if null_value {
                        null_mut()
                    } else {
                        strings.as_mut_ptr()
                    },
                ),
            }
        };
        self.check(function, comp, got, expect, eb, db)?;
        // A read that cannot be computed (fmi2Discard) changes nothing: the instance
        // stays in its state, other inputs may be set.
        if let Comp::Live(_) = comp {
            if got == Fmi2Status::Ok && !null_value && n > 0 {
                match function {
                    10 => {
                        if let Some(x) = reals.iter().find(|x| !x.is_finite()) {
                            return Err(self.violation(format!(
                                "fmi2GetReal returned fmi2OK with the value {x}"
                            )));
                        }
                    }
                    11 => {
                        for (vr, x) in vrs.iter().zip(&ints) {
                            let v = self.vars.find(store, *vr).expect("known");
                            if let VarType::Enumeration(t) = v.ty {
                                let ok = self
                                    .t
                                    .description
                                    .enumeration(t)
                                    .is_some_and(|en| en.contains(*x));
                                if !ok {
                                    return Err(self.violation(format!(
                                        "fmi2GetInteger returned {x} for {}",
                                        v.name
                                    )));
                                }
                            }
                        }
                    }
                    12 => {
                        if let Some(x) = ints.iter().find(|x| **x != 0 && **x != 1) {
                            return Err(self.violation(format!("fmi2GetBoolean returned {x}")));
                        }
                    }
                    _ => {}
                }
            }
        }
        Ok(())
    }

    fn call_set(&mut self, e: &mut impl Entropy, function: usize) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let store = match function {
            14 => Store::Real,
            15 => Store::Integer,
            _ => Store::Boolean,
        };
        let legal = self.legal;
        let huge = !legal && e.chance(3);
        let n = if huge {
            HUGE_COUNTS[e.below(3)]
        } else {
            self.pick_count(e, store)
        };
        let mut vrs = if huge {
            Vec::new()
        } else {
            self.pick_vrs(e, store, n)
        };
        // Inputs more often than anything else: the sets that follow the sequence.
        if function == 14 && !huge && (legal || e.chance(50)) {
            let inputs: Vec<u32> = self.vars.by_store[0]
                .iter()
                .filter(|v| v.causality == Causality::Input)
                .map(|v| v.value_reference)
                .collect();
            for vr in vrs.iter_mut() {
                *vr = inputs[e.below(inputs.len())];
            }
        }
        let null_vr = huge || !legal && e.chance(5);
        let null_value = huge || !legal && e.chance(5);
        let mut reals = Vec::with_capacity(vrs.len());
        let mut ints = Vec::with_capacity(vrs.len());
        for vr in &vrs {
            let v = self.vars.find(store, *vr);
            match store {
                Store::Real => reals.push(match v {
                    Some(v) if legal || e.chance(60) => match v.start {
                        Some(fmi2_export::Start::Real(s)) if v.causality != Causality::Input => {
                            if legal || e.chance(50) {
                                s
                            } else {
                                s * e.uniform(0.5, 1.5)
                            }
                        }
                        _ => e.uniform(-20.0, 20.0),
                    },
                    _ => wild_real(e),
                }),
                Store::Integer => ints.push(match v.map(|v| &v.ty) {
                    Some(VarType::Enumeration(t)) if legal || e.chance(70) => {
                        let items = self
                            .t
                            .description
                            .enumeration(t)
                            .map_or(1, |en| en.items.len());
                        1 + e.below(items) as i32
                    }
                    _ => [0, -1, 7, i32::MAX, i32::MIN, 2][e.below(6)],
                }),
                Store::Boolean => ints.push(match v.and_then(|v| v.start) {
                    Some(fmi2_export::Start::Boolean(b)) if legal => b as c_int,
                    _ => [0, 1, 1, 0, 2, -1][e.below(6)],
                }),
            }
        }
        let mut strings: Vec<*const c_char> = vec![c"text".as_ptr(); vrs.len()];
        let vr_ptr = if null_vr { null() } else { vrs.as_ptr() };
        let state = self.mirror(comp).map(|m| m.state);
        let state_refused = self.refused(comp, Group::Set);
        let mut hostile = false;
        let mut tunes = false;
        let expect = if state_refused || (n > 0 && (null_vr || null_value && function != 17)) {
            Fmi2Status::Error
        } else if function == 17 {
            if n == 0 {
                Fmi2Status::Ok
            } else {
                Fmi2Status::Error
            }
        } else {
            let state = state.expect("an instance");
            let mut status = Fmi2Status::Ok;
            for (k, vr) in vrs.iter().enumerate() {
                let Some(v) = self.vars.find(store, *vr) else {
                    status = Fmi2Status::Error;
                    break;
                };
                if !settable(v, state) {
                    status = Fmi2Status::Error;
                    break;
                }
                tunes |= state == State::StepComplete
                    && v.causality == Causality::Parameter
                    && v.variability == Variability::Tunable;
                match &v.ty {
                    VarType::Real { min, max, .. } => {
                        let x = reals[k];
                        if !x.is_finite()
                            || min.is_some_and(|m| x < m)
                            || max.is_some_and(|m| x > m)
                        {
                            status = Fmi2Status::Error;
                            break;
                        }
                        hostile |= x.abs() > 100.0
                            || v.causality != Causality::Input
                                && v.start != Some(fmi2_export::Start::Real(x));
                    }
                    VarType::Enumeration(t) => {
                        let x = ints[k];
                        if !self
                            .t
                            .description
                            .enumeration(t)
                            .is_some_and(|en| en.contains(x))
                        {
                            status = Fmi2Status::Error;
                            break;
                        }
                        hostile |= v.causality != Causality::Input
                            && v.start != Some(fmi2_export::Start::Integer(x));
                    }
                    VarType::Integer => {
                        hostile |= v.causality != Causality::Input
                            && v.start != Some(fmi2_export::Start::Integer(ints[k]));
                    }
                    VarType::Boolean => {
                        hostile |= v.causality != Causality::Input
                            && v.start != Some(fmi2_export::Start::Boolean(ints[k] != 0));
                    }
                }
            }
            status
        };
        let c = self.comp_ptr(comp);
        let name = fmi2_host::FUNCTION_NAMES[function];
        self.note(format!(
            "{name}(n {n}, vr {:?}{}, values {:?}{:?}{})",
            vrs,
            if null_vr { " (null)" } else { "" },
            reals,
            ints,
            if null_value { " (null)" } else { "" }
        ));
        let f = self.f();
        let (eb, db) = self.counts(comp);
        let got = unsafe {
            match function {
                14 => (f.fmi2SetReal)(
                    c,
                    vr_ptr,
                    n,
                    if null_value { null() } else { reals.as_ptr() },
                ),
                15 => (f.fmi2SetInteger)(
                    c,
                    vr_ptr,
                    n,
                    if null_value { null() } else { ints.as_ptr() },
                ),
                16 => (f.fmi2SetBoolean)(
                    c,
                    vr_ptr,
                    n,
                    if null_value { null() } else { ints.as_ptr() },
                ),
                _ => (f.fmi2SetString)(
                    c,
                    vr_ptr,
                    n,
                    if null_value {
                        null()
                    } else {
                        strings.as_mut_ptr()
                    },
                ),
            }
        };
        // Tunable parameters are checked by the model as a combination: a valid
        // value of its own may still be refused (fmi2Error), which changes nothing
        // and leaves the instance in step complete.
        let tuning_refusable = tunes && expect == Fmi2Status::Ok;
        let before = self.mirror(comp).map(|m| m.state);
        let expect = if tuning_refusable {
            Expect::OneOf(OK_OR_ERROR)
        } else {
            Expect::Exactly(expect)
        };
        self.check(function, comp, got, expect, eb, db)?;
        if let Comp::Live(i) = comp {
            match got {
                Fmi2Status::Ok => self.live[i].m.hostile |= hostile,
                Fmi2Status::Error if tuning_refusable => {
                    self.live[i].m.state = before.expect("an instance");
                }
                _ => {}
            }
        }
        Ok(())
    }

    fn call_do_step(&mut self, e: &mut impl Entropy) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let time = self.mirror(comp).map_or(0.0, |m| m.time);
        let legal = self.legal || e.chance(50);
        let h = if legal {
            match e.below(10) {
                0..=5 => 1e-3,
                6 => 1e-2,
                7 => 0.05,
                8 => e.uniform(1e-4, 0.02),
                _ => 2.5e-4,
            }
        } else {
            match e.below(8) {
                0 => 0.0,
                1 => -1e-3,
                2 => f64::NAN,
                3 => f64::INFINITY,
                4 => 1e300,
                5 => 1e-300,
                _ => wild_real(e),
            }
        };
        let point = if legal || e.chance(40) {
            if !self.legal && e.chance(10) && time != 0.0 {
                // Two ulps off: the rounding of a master's own time arithmetic.
                f64::from_bits(time.abs().to_bits() + 2).copysign(time)
            } else {
                time
            }
        } else {
            match e.below(5) {
                0 => time + 1e-3,
                1 => time - 1e-3,
                2 => f64::NAN,
                3 => f64::NEG_INFINITY,
                _ => wild_real(e),
            }
        };
        let expect = match self.mirror(comp) {
            None => Expect::Exactly(Fmi2Status::Error),
            Some(m) if !Group::DoStep.allows(m.state) => Expect::Exactly(Fmi2Status::Error),
            Some(m) => {
                // fmi2_export::time: a few ulps of the time plus the rounding of h; the
                // step must advance the time by at least the model's smallest step.
                let args_ok = point.is_finite()
                    && h.is_finite()
                    && h > 0.0
                    && (point - m.time).abs()
                        <= fmi2_export::time::point_tolerance(m.time, point, m.start_time, h)
                    && point + h != point
                    && point + h - point >= self.t.min_step
                    && !matches!(m.stop_time, Some(stop) if fmi2_export::time::ends_after(point, h, m.start_time, stop));
                let too_many = self
                    .t
                    .substep_limit
                    .is_some_and(|(limit, max_step)| puma560::substep_count(h, max_step) > limit);
                if !args_ok || too_many && !m.hostile {
                    // Puma560 refuses a step of more than its limit of substeps.
                    Expect::Exactly(Fmi2Status::Error)
                } else if m.hostile || !(1e-9..=1.0).contains(&h) || extreme(m) {
                    Expect::OneOf(COMPUTE)
                } else {
                    Expect::Exactly(Fmi2Status::Ok)
                }
            }
        };
        let c = self.comp_ptr(comp);
        self.note(format!(
            "fmi2DoStep(t {point:e}, h {h:e}) at model time {time:e}"
        ));
        let (eb, db) = self.counts(comp);
        let got = unsafe { (self.f().fmi2DoStep)(c, point, h, e.below(2) as c_int) };
        self.check(27, comp, got, expect, eb, db)?;
        if let Comp::Live(i) = comp {
            let m = &mut self.live[i].m;
            match got {
                Fmi2Status::Ok => {
                    m.time = point + h;
                    // After a step far out of the model's range its numbers are
                    // out of range too.
                    m.hostile |= !(1e-9..=1.0).contains(&h);
                }
                Fmi2Status::Discard => {
                    m.state = State::StepFailed;
                    m.terminated = true;
                }
                _ => {}
            }
        }
        Ok(())
    }

    fn call_status(&mut self, e: &mut impl Entropy, function: usize) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let kind: c_int = [0, 1, 2, 3, 3, 2, -1, 99][e.below(8)];
        let null_value = !self.legal && e.chance(8);
        let refused = self.refused(comp, Group::GetStatus);
        // The kinds with an answer: fmi2LastSuccessfulTime (Real), fmi2Terminated
        // (Boolean); every other combination has none (fmi2Discard).
        let answers = (function == 30 && kind == 2) || (function == 32 && kind == 3);
        let expect = if refused || null_value {
            Fmi2Status::Error
        } else if answers {
            Fmi2Status::Ok
        } else {
            Fmi2Status::Discard
        };
        let c = self.comp_ptr(comp);
        let name = fmi2_host::FUNCTION_NAMES[function];
        self.note(format!("{name}(kind {kind}, value null {null_value})"));
        let f = self.f();
        let mut status = Fmi2Status::Pending;
        let mut real = f64::NAN;
        let mut int: c_int = -7;
        let mut string: *const c_char = null();
        let (eb, db) = self.counts(comp);
        let got = unsafe {
            match function {
                29 => (f.fmi2GetStatus)(c, kind, if null_value { null_mut() } else { &mut status }),
                30 => {
                    (f.fmi2GetRealStatus)(c, kind, if null_value { null_mut() } else { &mut real })
                }
                31 => (f.fmi2GetIntegerStatus)(
                    c,
                    kind,
                    if null_value { null_mut() } else { &mut int },
                ),
                32 => (f.fmi2GetBooleanStatus)(
                    c,
                    kind,
                    if null_value { null_mut() } else { &mut int },
                ),
                _ => (f.fmi2GetStringStatus)(
                    c,
                    kind,
                    if null_value { null_mut() } else { &mut string },
                ),
            }
        };
        self.check(function, comp, got, Expect::Exactly(expect), eb, db)?;
        if let (Comp::Live(i), Fmi2Status::Ok) = (comp, got) {
            let m = &self.live[i].m;
            if function == 30 && real.to_bits() != m.time.to_bits() {
                return Err(self.violation(format!(
                    "fmi2LastSuccessfulTime is {real:e}, the model's time {:e}",
                    m.time
                )));
            }
            if function == 32 && int != m.terminated as c_int {
                return Err(self.violation(format!(
                    "fmi2Terminated is {int}, expected {}",
                    m.terminated
                )));
            }
        }
        Ok(())
    }

    fn call_unsupported(&mut self, e: &mut impl Entropy, function: usize) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let vr = [0u32; 3];
        let order = [1 as c_int; 3];
        let mut values = [0.0f64; 3];
        let n = [0, 1, 3][e.below(3)];
        let c = self.comp_ptr(comp);
        let name = fmi2_host::FUNCTION_NAMES[function];
        self.note(format!("{name}(n {n})"));
        let f = self.f();
        let (eb, db) = self.counts(comp);
        let got = unsafe {
            match function {
                24 => (f.fmi2GetDirectionalDerivative)(
                    c,
                    vr.as_ptr(),
                    n,
                    vr.as_ptr(),
                    n,
                    values.as_ptr(),
                    values.as_mut_ptr(),
                ),
                25 => (f.fmi2SetRealInputDerivatives)(
                    c,
                    vr.as_ptr(),
                    n,
                    order.as_ptr(),
                    values.as_ptr(),
                ),
                _ => (f.fmi2GetRealOutputDerivatives)(
                    c,
                    vr.as_ptr(),
                    n,
                    order.as_ptr(),
                    values.as_mut_ptr(),
                ),
            }
        };
        // Declared unsupported in the model description: always an error.
        self.check(
            function,
            comp,
            got,
            Expect::Exactly(Fmi2Status::Error),
            eb,
            db,
        )
    }

    // --- FMU state -----------------------------------------------------------

    /// A state pointer to pass: ours (index), null, the zeroed buffer, a foreign one.
    fn pick_state(&mut self, e: &mut impl Entropy) -> (Option<usize>, *mut c_void) {
        match if self.legal { 9 } else { e.below(10) } {
            0 => (None, null_mut()),
            1 => (None, self.zero_ptr()),
            2 if !self.t.foreign_state.is_null() => (None, self.t.foreign_state),
            _ if !self.states.is_empty() => {
                let k = e.below(self.states.len());
                (Some(k), self.states[k].ptr)
            }
            _ => (None, null_mut()),
        }
    }

    fn call_get_fmu_state(&mut self, e: &mut impl Entropy) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let null_outer = !self.legal && e.chance(5);
        // *FMUstate: null (a new state), one of ours (overwritten in place), the
        // zeroed buffer or a foreign state (not ours: a new state is made).
        let (own, mut p) = if self.states.len() >= 4 && !e.chance(20) {
            let k = e.below(self.states.len());
            (Some(k), self.states[k].ptr)
        } else {
            self.pick_state(e)
        };
        let before = p;
        let refused = self.refused(comp, Group::AnyButFatal);
        let expect = if refused || null_outer {
            Fmi2Status::Error
        } else {
            Fmi2Status::Ok
        };
        let c = self.comp_ptr(comp);
        self.note(format!("fmi2GetFMUstate(*state {p:?}, null {null_outer})"));
        let (eb, db) = self.counts(comp);
        let got =
            unsafe { (self.f().fmi2GetFMUstate)(c, if null_outer { null_mut() } else { &mut p }) };
        self.check(18, comp, got, Expect::Exactly(expect), eb, db)?;
        if let (Comp::Live(i), Fmi2Status::Ok) = (comp, got) {
            let m = self.live[i].m.clone();
            match own {
                Some(k) => {
                    if p != before {
                        return Err(self.violation(
                            "fmi2GetFMUstate did not overwrite the state given back in place"
                                .into(),
                        ));
                    }
                    self.states[k].m = m;
                }
                None => {
                    if p.is_null() || p == before {
                        return Err(
                            self.violation(format!("fmi2GetFMUstate made no new state ({p:?})"))
                        );
                    }
                    self.states.push(Slot { ptr: p, m });
                }
            }
        }
        Ok(())
    }

    fn call_set_fmu_state(&mut self, e: &mut impl Entropy) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let (own, p) = self.pick_state(e);
        let refused = self.refused(comp, Group::AnyButFatal);
        let expect = if refused || own.is_none() {
            Fmi2Status::Error
        } else {
            Fmi2Status::Ok
        };
        let c = self.comp_ptr(comp);
        self.note(format!("fmi2SetFMUstate({p:?}, ours {own:?})"));
        let (eb, db) = self.counts(comp);
        let got = unsafe { (self.f().fmi2SetFMUstate)(c, p) };
        self.check(19, comp, got, Expect::Exactly(expect), eb, db)?;
        if let (Comp::Live(i), Fmi2Status::Ok, Some(k)) = (comp, got, own) {
            self.live[i].m = self.states[k].m.clone();
        }
        Ok(())
    }

    fn call_free_fmu_state(&mut self, e: &mut impl Entropy) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let null_outer = !self.legal && e.chance(5);
        let (own, mut p) = self.pick_state(e);
        let refused = self.refused(comp, Group::AnyButFatal);
        let expect = if refused || null_outer || !p.is_null() && own.is_none() {
            Fmi2Status::Error
        } else {
            Fmi2Status::Ok
        };
        let c = self.comp_ptr(comp);
        self.note(format!(
            "fmi2FreeFMUstate(*state {p:?}, ours {own:?}, null {null_outer})"
        ));
        let (eb, db) = self.counts(comp);
        let got =
            unsafe { (self.f().fmi2FreeFMUstate)(c, if null_outer { null_mut() } else { &mut p }) };
        self.check(20, comp, got, Expect::Exactly(expect), eb, db)?;
        if let (Fmi2Status::Ok, Some(k)) = (got, own) {
            if !p.is_null() {
                return Err(self.violation("fmi2FreeFMUstate left the pointer set".into()));
            }
            self.states.remove(k);
        }
        Ok(())
    }

    fn call_serialized_size(&mut self, e: &mut impl Entropy) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let (own, p) = self.pick_state(e);
        let null_size = !self.legal && e.chance(8);
        let refused = self.refused(comp, Group::AnyButFatal);
        let expect = if refused || null_size || own.is_none() {
            Fmi2Status::Error
        } else {
            Fmi2Status::Ok
        };
        let mut size = 0usize;
        let c = self.comp_ptr(comp);
        self.note(format!(
            "fmi2SerializedFMUstateSize({p:?}, ours {own:?}, null {null_size})"
        ));
        let (eb, db) = self.counts(comp);
        let got = unsafe {
            (self.f().fmi2SerializedFMUstateSize)(
                c,
                p,
                if null_size { null_mut() } else { &mut size },
            )
        };
        self.check(21, comp, got, Expect::Exactly(expect), eb, db)?;
        if got == Fmi2Status::Ok && size < 32 {
            return Err(self.violation(format!("serialized size {size}")));
        }
        Ok(())
    }

    fn call_serialize(&mut self, e: &mut impl Entropy) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let (own, p) = self.pick_state(e);
        // The true size, from an instance that can answer.
        let size = match (own, self.live.first()) {
            (Some(_), Some(l)) => {
                let mut s = 0usize;
                let st = unsafe { (self.f().fmi2SerializedFMUstateSize)(l.c, p, &mut s) };
                if l.m.state != State::Fatal && st != Fmi2Status::Ok {
                    return Err(
                        self.violation("fmi2SerializedFMUstateSize failed on a valid state".into())
                    );
                }
                // That query may have put that instance in the error state: only
                // if it was fatal, which never happens.
                s
            }
            _ => 64,
        };
        let (given, mut buf, null_buf) = match if self.legal { 9 } else { e.below(10) } {
            0 => (size + 1, vec![0u8; size + 1], false),
            1 if size > 0 => (size - 1, vec![0u8; size - 1], false),
            2 => (size, Vec::new(), true),
            3 => (HUGE_COUNTS[e.below(3)], Vec::new(), true),
            _ => (size, vec![0u8; size], false),
        };
        let refused = self.refused(comp, Group::AnyButFatal);
        let expect = if refused || own.is_none() || given != size || null_buf {
            Fmi2Status::Error
        } else {
            Fmi2Status::Ok
        };
        let c = self.comp_ptr(comp);
        self.note(format!(
            "fmi2SerializeFMUstate({p:?}, ours {own:?}, size {given} of {size}, null {null_buf})"
        ));
        let (eb, db) = self.counts(comp);
        let got = unsafe {
            (self.f().fmi2SerializeFMUstate)(
                c,
                p,
                if null_buf {
                    null_mut()
                } else {
                    buf.as_mut_ptr() as *mut c_char
                },
                given,
            )
        };
        self.check(22, comp, got, Expect::Exactly(expect), eb, db)?;
        if let (Fmi2Status::Ok, Some(k)) = (got, own) {
            if self.serialized.len() >= 6 {
                self.serialized.remove(0);
            }
            let m = self.states[k].m.clone();
            self.serialized.push((buf, m));
        }
        Ok(())
    }

    fn call_deserialize(&mut self, e: &mut impl Entropy) -> Result<(), String> {
        let comp = self.pick_comp(e);
        let null_outer = !self.legal && e.chance(5);
        // The target: null (a new state), one of ours (overwritten), the zeroed buffer.
        let (own, mut p) = match e.below(4) {
            0 if !self.states.is_empty() => {
                let k = e.below(self.states.len());
                (Some(k), self.states[k].ptr)
            }
            1 => (None, self.zero_ptr()),
            _ => (None, null_mut()),
        };
        let before = p;
        // The bytes: a state of ours, or damaged, or another FMU's.
        let mut model: Option<Mirror> = None;
        let (bytes, size, null_bytes): (Vec<u8>, usize, bool) =
            if !self.serialized.is_empty() && e.chance(85) {
                let (good, m) = self.serialized[e.below(self.serialized.len())].clone();
                let len = good.len();
                match if self.legal { 11 } else { e.below(12) } {
                    0 => (good[..len - 1].to_vec(), len - 1, false),
                    1 => (good[..e.below(len)].to_vec(), 0, false),
                    2 => {
                        let mut b = good;
                        b.push(e.below(256) as u8);
                        let n = b.len();
                        (b, n, false)
                    }
                    3 | 4 => {
                        // One bit flipped anywhere: the checksum catches what parses.
                        let mut b = good;
                        let at = e.below(len);
                        b[at] ^= 1 << e.below(8);
                        (b, len, false)
                    }
                    5 => (Vec::new(), len, true),
                    6 => (Vec::new(), HUGE_COUNTS[e.below(3)], true),
                    _ => {
                        model = Some(m);
                        (good, len, false)
                    }
                }
            } else if !self.t.foreign_bytes.is_empty() && e.chance(50) {
                let b = self.t.foreign_bytes.clone();
                let n = b.len();
                (b, n, false)
            } else {
                let b: Vec<u8> = (0..e.below(80)).map(|_| e.below(256) as u8).collect();
                let n = b.len();
                (b, n, false)
            };
        // A truncated copy's size: as given (the prefix's own length).
        let size = if size == 0 { bytes.len() } else { size };
        let refused = self.refused(comp, Group::AnyButFatal);
        let expect = if refused || null_outer || null_bytes && size > 0 {
            Expect::Exactly(Fmi2Status::Error)
        } else {
            match &model {
                None => Expect::Exactly(Fmi2Status::Error),
                // A state with hostile parameters past initialization: the
                // parameters are checked again by the model, which may refuse them.
                Some(m)
                    if m.hostile
                        && !matches!(m.state, State::Instantiated | State::InitializationMode) =>
                {
                    Expect::OneOf(OK_OR_ERROR)
                }
                Some(_) => Expect::Exactly(Fmi2Status::Ok),
            }
        };
        let c = self.comp_ptr(comp);
        self.note(format!(
            "fmi2DeSerializeFMUstate({} bytes, size {size}, null {null_bytes}, into {p:?} ours {own:?}, null {null_outer}, intact {})",
            bytes.len(),
            model.is_some()
        ));
        let (eb, db) = self.counts(comp);
        let got = unsafe {
            (self.f().fmi2DeSerializeFMUstate)(
                c,
                if null_bytes {
                    null()
                } else {
                    bytes.as_ptr() as *const c_char
                },
                size,
                if null_outer { null_mut() } else { &mut p },
            )
        };
        self.check(23, comp, got, expect, eb, db)?;
        if got == Fmi2Status::Ok {
            let m = model.expect("only intact states are accepted");
            match own {
                Some(k) => {
                    if p != before {
                        return Err(self.violation(
                            "fmi2DeSerializeFMUstate did not overwrite in place".into(),
                        ));
                    }
                    self.states[k].m = m;
                }
                None => {
                    if p.is_null() || p == before {
                        return Err(self.violation("fmi2DeSerializeFMUstate made no state".into()));
                    }
                    self.states.push(Slot { ptr: p, m });
                }
            }
        } else if p != before {
            return Err(self
                .violation("a refused fmi2DeSerializeFMUstate changed the state pointer".into()));
        }
        Ok(())
    }
}

impl Drop for Driver<'_, '_> {
    fn drop(&mut self) {
        let _ = self.cleanup();
    }
}

// ---------------------------------------------------------------------------
// Reference runs and targets
// ---------------------------------------------------------------------------

impl<'a> Target<'a> {
    /// The target for `functions` of the FMU described by `description` (a
    /// `Description`, or an `fmu_build::FmuSpec`), with nothing foreign yet.
    pub fn new(
        functions: &'a Functions,
        description: impl Into<Description>,
        resource_uri: String,
    ) -> Self {
        let description: Description = description.into();
        let substep_limit = (description.definition.model_identifier == "Puma560")
            .then_some((fmu_models::puma::MAX_SUBSTEPS, 1e-3));
        let min_step = match description.definition.model_identifier {
            "Puma560" => <fmu_models::Puma560Fmu as fmi2_export::Model>::MIN_STEP,
            "Aftc" => <fmu_models::AftcFmu as fmi2_export::Model>::MIN_STEP,
            _ => 0.0,
        };
        Target {
            functions,
            guid: description.guid.clone(),
            description,
            resource_uri,
            foreign_state: null_mut(),
            foreign_bytes: Vec::new(),
            foreign_guid: "{00000000-0000-0000-0000-000000000000}".into(),
            substep_limit,
            min_step,
        }
    }

    /// The input every reference run gives Real input `j` at time `t`.
    pub fn reference_input(j: usize, t: f64) -> f64 {
        (1.0 + j as f64) * (0.7 * t + j as f64).sin()
    }

    /// A short legal run on a new instance: start values, `steps` steps of 1 ms
    /// with [`Target::reference_input`], all computed Reals and Booleans after each
    /// step, as bits. Runs of the same binary must give the same bits.
    pub fn reference_run(&self, steps: usize) -> Result<Vec<u64>, String> {
        self.run(&[], steps)
    }

    /// A legal run on a new instance with the Real parameters `params` (by name)
    /// set before initialization; otherwise as [`Target::reference_run`].
    pub fn run(&self, params: &[(&str, f64)], steps: usize) -> Result<Vec<u64>, String> {
        let f = self.functions;
        let log = Box::new(Recorder::default());
        let callbacks = Box::new(Fmi2CallbackFunctions {
            logger: Some(recorder_logger()),
            allocate_memory: Some(calloc_cb),
            free_memory: Some(free_cb),
            step_finished: None,
            component_environment: &*log as *const Recorder as *mut c_void,
        });
        let guid = CString::new(self.guid.as_str()).map_err(|e| e.to_string())?;
        let c = unsafe {
            (f.fmi2Instantiate)(
                c"reference".as_ptr(),
                1,
                guid.as_ptr(),
                null(),
                &*callbacks,
                0,
                0,
            )
        };
        if c.is_null() {
            return Err("reference run: fmi2Instantiate returned NULL".into());
        }
        let result = (|| unsafe {
            let ok = |s: Fmi2Status, what: &str| {
                if s == Fmi2Status::Ok {
                    Ok(())
                } else {
                    Err(format!("{what} returned {}: {}", fmt_status(s), log.last()))
                }
            };
            for (name, x) in params {
                let v = self
                    .description
                    .by_name(name)
                    .ok_or_else(|| format!("no variable {name}"))?;
                let vr = v.value_reference;
                ok((f.fmi2SetReal)(c, &vr, 1, x), "fmi2SetReal")?;
            }
            ok(
                (f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
                "fmi2SetupExperiment",
            )?;
            ok(
                (f.fmi2EnterInitializationMode)(c),
                "fmi2EnterInitializationMode",
            )?;
            ok(
                (f.fmi2ExitInitializationMode)(c),
                "fmi2ExitInitializationMode",
            )?;
            let out = self.drive(c, 0.0, steps)?;
            ok((f.fmi2Terminate)(c), "fmi2Terminate")?;
            Ok(out)
        })();
        unsafe { (f.fmi2FreeInstance)(c) };
        result
    }

    /// Steps instance `c` (of this FMU, stepping) `steps` times by 1 ms from `t0`
    /// with [`Target::reference_input`]; all computed Reals and Booleans after each
    /// step, as bits.
    ///
    /// # Safety
    /// `c` is an instance of this FMU made by its fmi2Instantiate and not freed.
    pub unsafe fn drive(&self, c: *mut c_void, t0: f64, steps: usize) -> Result<Vec<u64>, String> {
        let f = self.functions;
        let vars = &self.description.definition.variables;
        let select = |pick: &dyn Fn(&Variable) -> bool| -> Vec<u32> {
            vars.iter()
                .filter(|v| pick(v))
                .map(|v| v.value_reference)
                .collect()
        };
        let inputs = select(&|v| v.causality == Causality::Input && v.ty.store() == Store::Real);
        let reals = select(&|v| computed(v) && v.ty.store() == Store::Real);
        let bools = select(&|v| computed(v) && v.ty.store() == Store::Boolean);
        let ok = |s: Fmi2Status, what: &str, t: f64| {
            if s == Fmi2Status::Ok {
                Ok(())
            } else {
                Err(format!("{what} at t = {t} returned {}", fmt_status(s)))
            }
        };
        let h = 1e-3;
        let mut out = Vec::with_capacity(steps * (reals.len() + bools.len()));
        let mut y = vec![0.0; reals.len()];
        let mut b = vec![0 as c_int; bools.len()];
        for k in 0..steps {
            let t = t0 + k as f64 * h;
            let u: Vec<f64> = (0..inputs.len())
                .map(|j| Self::reference_input(j, t))
                .collect();
            unsafe {
                ok(
                    (f.fmi2SetReal)(c, inputs.as_ptr(), inputs.len(), u.as_ptr()),
                    "fmi2SetReal",
                    t,
                )?;
                ok((f.fmi2DoStep)(c, t, h, 1), "fmi2DoStep", t)?;
                ok(
                    (f.fmi2GetReal)(c, reals.as_ptr(), reals.len(), y.as_mut_ptr()),
                    "fmi2GetReal",
                    t,
                )?;
                ok(
                    (f.fmi2GetBoolean)(c, bools.as_ptr(), bools.len(), b.as_mut_ptr()),
                    "fmi2GetBoolean",
                    t,
                )?;
            }
            out.extend(y.iter().map(|x| x.to_bits()));
            out.extend(b.iter().map(|x| *x as u64));
        }
        Ok(out)
    }

    /// A state of this FMU taken after a few steps, and its serialized bytes (to
    /// give another FMU's driver as foreign). The state stays allocated.
    pub fn sample_state(&self) -> Result<(*mut c_void, Vec<u8>), String> {
        let f = self.functions;
        let guid = CString::new(self.guid.as_str()).map_err(|e| e.to_string())?;
        let callbacks = Fmi2CallbackFunctions {
            logger: None,
            allocate_memory: Some(calloc_cb),
            free_memory: Some(free_cb),
            step_finished: None,
            component_environment: null_mut(),
        };
        unsafe {
            let c = (f.fmi2Instantiate)(
                c"sample".as_ptr(),
                1,
                guid.as_ptr(),
                null(),
                &callbacks,
                0,
                0,
            );
            if c.is_null() {
                return Err("fmi2Instantiate returned NULL".into());
            }
            let mut s = null_mut();
            let mut size = 0usize;
            let mut ok = (f.fmi2EnterInitializationMode)(c) == Fmi2Status::Ok
                && (f.fmi2ExitInitializationMode)(c) == Fmi2Status::Ok
                && (f.fmi2DoStep)(c, 0.0, 1e-3, 1) == Fmi2Status::Ok
                && (f.fmi2GetFMUstate)(c, &mut s) == Fmi2Status::Ok
                && (f.fmi2SerializedFMUstateSize)(c, s, &mut size) == Fmi2Status::Ok;
            let mut bytes = vec![0u8; size];
            ok = ok
                && (f.fmi2SerializeFMUstate)(c, s, bytes.as_mut_ptr() as *mut c_char, size)
                    == Fmi2Status::Ok;
            (f.fmi2FreeInstance)(c);
            if ok {
                Ok((s, bytes))
            } else {
                Err("taking a sample state failed".into())
            }
        }
    }
}
