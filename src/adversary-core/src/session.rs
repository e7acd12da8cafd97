//! The machinery both versions' drivers share: the instances and FMU states a run
//! made, with the model of each ([`Mirror`]), the choice of which component
//! a call goes to, and the check of every returned status against what the model
//! expects (the state it implies, the logged message it needs, no panic inside, no
//! write into a buffer the FMU was not given).

use super::arguments::Categories;
use super::mirror::{Mirror, StateMachine};
use super::recorder::Recorder;
use super::report::OK;
use super::report::{Expect, Stats, Status, Trace, Violation, CALLS};
use super::Entropy;
use std::ffi::{c_char, c_int, c_void};
use std::fmt::Debug;
use std::ptr::null_mut;
use std::sync::atomic::Ordering;

/// What differs between FMI 2.0 and FMI 3.0 in the machinery of [`Session`] and the
/// FMU-state calls (`fmu_state.rs`), which are the same in both versions.
pub trait Version {
    type Functions;
    /// The version's states (the export layer's enum of them).
    type State: StateMachine;
    /// "fmi2" or "fmi3".
    const PREFIX: &'static str;
    /// The functions the driver calls, by number (for [`Stats`]).
    const NAMES: &'static [&'static str];
    /// The numbers of fmi*GetFMUstate, SetFMUstate, FreeFMUstate,
    /// SerializedFMUstateSize, SerializeFMUstate, DeSerializeFMUstate.
    const FMU_STATE_FUNCTIONS: [usize; 6];

    /// # Safety
    /// The FMI function of that name with these arguments.
    unsafe fn get_fmu_state(f: &Self::Functions, c: *mut c_void, s: *mut *mut c_void) -> Status;
    /// # Safety
    /// As above.
    unsafe fn set_fmu_state(f: &Self::Functions, c: *mut c_void, s: *mut c_void) -> Status;
    /// # Safety
    /// As above.
    unsafe fn free_fmu_state(f: &Self::Functions, c: *mut c_void, s: *mut *mut c_void) -> Status;
    /// # Safety
    /// As above.
    unsafe fn serialized_size(
        f: &Self::Functions,
        c: *mut c_void,
        s: *mut c_void,
        size: *mut usize,
    ) -> Status;
    /// # Safety
    /// As above.
    unsafe fn serialize(
        f: &Self::Functions,
        c: *mut c_void,
        s: *mut c_void,
        bytes: *mut u8,
        size: usize,
    ) -> Status;
    /// # Safety
    /// As above.
    unsafe fn deserialize(
        f: &Self::Functions,
        c: *mut c_void,
        bytes: *const u8,
        size: usize,
        s: *mut *mut c_void,
    ) -> Status;
    /// # Safety
    /// `c` is an instance of this FMU, freed once.
    unsafe fn free_instance(f: &Self::Functions, c: *mut c_void);
    /// The loggingOn values a driver passes (FMI 2.0: any int is a Boolean).
    const LOGGING_ON: &'static [c_int];
    /// The number of fmi*SetDebugLogging.
    const SET_DEBUG_LOGGING: usize;
    /// The number of fmi*FreeInstance.
    const FREE_INSTANCE: usize;
    /// # Safety
    /// `n` category pointers at `categories` unless it is null.
    unsafe fn set_debug_logging(
        f: &Self::Functions,
        c: *mut c_void,
        on: c_int,
        n: usize,
        categories: *const *const c_char,
    ) -> Status;
}

/// A driver of one FMI version: one random call, and freeing what a run made.
pub trait Sequence {
    fn one_call<E: Entropy>(&mut self, e: &mut E) -> Result<(), Violation>;
    /// Frees all states (through a live or a fresh instance) and all instances.
    fn cleanup(&mut self) -> Result<(), Violation>;

    /// Runs one random sequence of about `max_calls` calls (fewer if the entropy
    /// runs out), then frees every instance and state it made.
    fn run_sequence<E: Entropy>(&mut self, e: &mut E, max_calls: usize) -> Result<(), Violation> {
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
}

/// One live instance.
pub struct Live<M> {
    pub c: *mut c_void,
    pub log: Box<Recorder>,
    /// What the instance was given that must outlive it (FMI 2.0's callbacks).
    pub _keep: Option<Box<dyn std::any::Any>>,
    pub has_logger: bool,
    /// Which log categories are on (mirrors fmi*SetDebugLogging).
    pub enabled: [bool; 6],
    pub m: M,
}

impl<M> Live<M> {
    /// The instance `c` an instantiation returned, logging into `log` (with a logger
    /// function if `has_logger`), with what must outlive it; every category on but
    /// the two that fmi*Instantiate's loggingOn switches (the calls, the events).
    pub fn new(
        c: *mut c_void,
        (log, keep): (Box<Recorder>, Option<Box<dyn std::any::Any>>),
        has_logger: bool,
        logging_on: bool,
        m: M,
    ) -> Self {
        let on = logging_on;
        Live {
            c,
            log,
            _keep: keep,
            has_logger,
            enabled: [true, true, true, true, on, on],
            m,
        }
    }
}

/// One FMU state the run made.
pub struct Slot<M> {
    pub ptr: *mut c_void,
    pub m: M,
}

/// Which component a call goes to.
#[derive(Clone, Copy, Debug)]
pub enum Comp {
    Live(usize),
    Null,
    Zero,
}

/// The error and discard messages an instance had logged before a call.
#[derive(Clone, Copy)]
pub struct Before {
    errors: u64,
    discards: u64,
}

/// The instances and states of a run, and the check of every call.
pub struct Session<'f, V: Version> {
    pub f: &'f V::Functions,
    /// A state made by another FMU, and a state of another FMU serialized: both must
    /// be refused.
    pub foreign_state: *mut c_void,
    pub foreign_bytes: &'f [u8],
    pub live: Vec<Live<Mirror<V::State>>>,
    pub states: Vec<Slot<Mirror<V::State>>>,
    /// Serialized states of this FMU, with the model of what they hold.
    pub serialized: Vec<(Vec<u8>, Mirror<V::State>)>,
    /// A zeroed, aligned buffer passed where a component or an FMU state is expected.
    zero: Box<[u64; 512]>,
    pub stats: Stats,
    trace: Trace,
    /// This call follows the calling sequence with valid arguments.
    pub legal: bool,
    /// The instance the driver's `legal_next` chose for this call.
    pub chosen: Option<usize>,
}

impl<'f, V: Version> Session<'f, V> {
    pub fn new(f: &'f V::Functions, foreign_state: *mut c_void, foreign_bytes: &'f [u8]) -> Self {
        Session {
            f,
            foreign_state,
            foreign_bytes,
            live: Vec::new(),
            states: Vec::new(),
            serialized: Vec::new(),
            zero: Box::new([0u64; 512]),
            stats: Stats::new(V::NAMES.len()),
            trace: Trace::default(),
            legal: false,
            chosen: None,
        }
    }

    pub fn zero_ptr(&mut self) -> *mut c_void {
        self.zero.as_mut_ptr() as *mut c_void
    }

    /// Starts a call: `true` when it is to be an instantiation (no live instance, nine
    /// times in ten; 70 % of those legal), otherwise `legal` is drawn (`legal_percent`
    /// of the calls follow the calling sequence) and no function is chosen yet.
    pub fn begin_call(&mut self, e: &mut impl Entropy, legal_percent: u32) -> bool {
        if self.live.is_empty() && !e.chance(10) {
            self.legal = e.chance(70);
            return true;
        }
        self.legal = e.chance(legal_percent);
        self.chosen = None;
        false
    }

    pub fn note(&mut self, text: String) {
        self.trace.note(text);
    }

    pub fn violation(&self, what: impl Into<String>) -> Violation {
        self.trace.violation(what)
    }

    /// The component of a call: the instance `legal_next` chose, a random live one,
    /// or (sometimes, in illegal calls) null or the zeroed buffer.
    pub fn pick_comp(&mut self, e: &mut impl Entropy) -> Comp {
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

    pub fn comp_ptr(&mut self, c: Comp) -> *mut c_void {
        match c {
            Comp::Live(i) => self.live[i].c,
            Comp::Null => null_mut(),
            Comp::Zero => self.zero_ptr(),
        }
    }

    /// The model of the instance, when the call reaches one.
    pub fn mirror(&self, comp: Comp) -> Option<&Mirror<V::State>> {
        match comp {
            Comp::Live(i) => Some(&self.live[i].m),
            _ => None,
        }
    }

    pub fn mirror_mut(&mut self, comp: Comp) -> Option<&mut Mirror<V::State>> {
        match comp {
            Comp::Live(i) => Some(&mut self.live[i].m),
            _ => None,
        }
    }

    /// The call is refused (Error): no instance, or not allowed in its state.
    pub fn refused_unless(&self, comp: Comp, allowed: impl Fn(&Mirror<V::State>) -> bool) -> bool {
        match self.mirror(comp) {
            Some(m) => !allowed(m),
            None => true,
        }
    }

    pub fn before(&self, comp: Comp) -> Before {
        match comp {
            Comp::Live(i) => Before {
                errors: self.live[i].log.errors(),
                discards: self.live[i].log.discards(),
            },
            _ => Before {
                errors: 0,
                discards: 0,
            },
        }
    }

    /// Starts a call of `comp` that the trace notes as `call`: the component pointer
    /// to pass, and the messages the instance had logged before it (for
    /// [`Session::check`]).
    pub fn start(&mut self, comp: Comp, call: String) -> (*mut c_void, Before) {
        let c = self.comp_ptr(comp);
        self.note(call);
        (c, self.before(comp))
    }

    /// Checks a status against the expectation and updates the model of instance
    /// `comp` (Error: the error state; with a message if the category is on).
    pub fn check(
        &mut self,
        function: usize,
        comp: Comp,
        got: Status,
        expect: Expect,
        before: Before,
    ) -> Result<(), Violation> {
        self.stats.count(function, got);
        CALLS.fetch_add(1, Ordering::Relaxed);
        let name = V::NAMES[function];
        if !expect.allows(got) {
            let (state, last) = match comp {
                Comp::Live(i) => (
                    format!("{:?}", self.live[i].m),
                    self.live[i].log.last_message(),
                ),
                _ => ("no instance".into(), String::new()),
            };
            return Err(self.violation(format!(
                "{name} returned {} where {} was expected (model: {state}; last message: {last})",
                got.name(V::PREFIX),
                expect.describe(V::PREFIX)
            )));
        }
        if let Comp::Live(i) = comp {
            let l = &mut self.live[i];
            let last = l.log.last_message();
            if last.contains("internal error (panic)") {
                return Err(self.violation(format!("{name}: the FMU panicked inside: {last}")));
            }
            let errors = l.log.errors() - before.errors;
            let discards = l.log.discards() - before.discards;
            if got == Status::Error {
                l.m.state = V::State::ERROR;
                if l.has_logger && l.enabled[2] && errors == 0 {
                    return Err(self.violation(format!(
                        "{name} returned {} without a message",
                        got.name(V::PREFIX)
                    )));
                }
            }
            if got == Status::Discard && l.has_logger && l.enabled[1] && discards == 0 {
                return Err(self.violation(format!(
                    "{name} returned {} without a message",
                    got.name(V::PREFIX)
                )));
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

    /// Removes instance `i` (freed by the caller) and checks what it logged.
    pub fn forget(&mut self, i: usize) -> Result<(), Violation> {
        let l = self.live.remove(i);
        if l.log.logged_null() {
            return Err(self.violation("the FMU logged a NULL category or message"));
        }
        Ok(())
    }

    /// Frees all states through the first live instance (which the caller made sure
    /// exists when there are states), then all instances.
    pub fn free_everything(&mut self) -> Result<(), Violation> {
        let f = self.f;
        if let Some(c) = self.live.first().map(|l| l.c) {
            for slot in std::mem::take(&mut self.states) {
                let mut p = slot.ptr;
                // SAFETY: a state of this FMU, freed once, through a live instance.
                let st = unsafe { V::free_fmu_state(f, c, &mut p) };
                if st != Status::Ok || !p.is_null() {
                    return Err(self.violation(format!(
                        "cleanup: {}FreeFMUstate returned {} (pointer {p:?})",
                        V::PREFIX,
                        st.name(V::PREFIX)
                    )));
                }
            }
        }
        while !self.live.is_empty() {
            // SAFETY: a live instance of this FMU, freed once.
            unsafe { V::free_instance(f, self.live[0].c) };
            self.forget(0)?;
        }
        self.serialized.clear();
        self.trace.clear();
        Ok(())
    }

    /// fmi*FreeInstance of a live instance, null or the zeroed buffer.
    pub fn call_free_instance(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        let comp = self.pick_comp(e);
        let c = self.comp_ptr(comp);
        self.note(V::NAMES[V::FREE_INSTANCE].to_string());
        // SAFETY: a live instance (forgotten below), null or the zeroed buffer.
        unsafe { V::free_instance(self.f, c) };
        self.check(
            V::FREE_INSTANCE,
            Comp::Null,
            Status::Ok,
            OK,
            self.before(Comp::Null),
        )?;
        if let Comp::Live(i) = comp {
            self.forget(i)?;
        }
        Ok(())
    }

    /// fmi*SetDebugLogging with known, unknown and NULL categories, null arrays and
    /// huge counts; allowed in every state but fatal.
    pub fn call_set_debug_logging(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        let function = V::SET_DEBUG_LOGGING;
        let comp = self.pick_comp(e);
        let on = e.pick(V::LOGGING_ON);
        let cats = Categories::pick(e);
        let (n, ptr) = cats.arguments(e);
        let valid = cats.valid(n, ptr);
        let refused = self.refused_unless(comp, Mirror::alive) || !valid;
        let (c, before) = self.start(
            comp,
            format!("{}(on {on}, n {n}, {:?})", V::NAMES[function], cats.names),
        );
        // SAFETY: `n` category pointers at `ptr` unless it is null or n is huge.
        let got = unsafe { V::set_debug_logging(self.f, c, on, n, ptr) };
        // The categories change after the check: an error is logged under the
        // settings in force when it is raised, which are the old ones.
        self.check(function, comp, got, Expect::error_if(refused, OK), before)?;
        if let (Comp::Live(i), Status::Ok) = (comp, got) {
            cats.apply(&mut self.live[i].enabled, n, on != 0);
        }
        Ok(())
    }
}
