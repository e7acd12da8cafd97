//! The calls both versions' drivers make the same way, whatever the function table
//! (the version's part is the one C call they are given): the static strings, the
//! functions whose only argument is the instance, the experiment's times (FMI 2.0's
//! fmi2SetupExperiment, FMI 3.0's fmi3EnterInitializationMode), and the check of an
//! instantiation's result.

use super::arguments::Experiment;
use super::legal::LegalCalls;
use super::mirror::Mirror;
use super::recorder::Recorder;
use super::report::{Expect, Status, Violation, ERROR, OK, OK_OR_ERROR};
use super::session::{Before, Comp, Live, Session, Version};
use super::Entropy;
use std::ffi::{c_char, c_void, CStr};

impl<V: Version> Session<'_, V> {
    /// Frees all states (through a live instance, or a fresh Co-Simulation one of
    /// `t` when none is left) and all instances.
    pub fn cleanup<T: LegalCalls<V = V>>(&mut self, t: &T) -> Result<(), Violation> {
        if !self.states.is_empty() && self.live.is_empty() {
            let log = Box::new(Recorder::default());
            let Ok((c, keep)) = t.instantiate(c"cleanup", &log) else {
                let function = T::INSTANTIATE;
                return Err(self.violation(format!("a valid {function} returned NULL")));
            };
            (self.live).push(Live::new(c, (log, keep), true, false, Mirror::new(false)));
        }
        self.free_everything()
    }

    /// A function without arguments that returns the static string `expected`
    /// (fmi2GetTypesPlatform, fmi*GetVersion).
    pub fn call_static_string(
        &mut self,
        function: usize,
        call: impl FnOnce(&V::Functions) -> *const c_char,
        expected: &str,
    ) -> Result<(), Violation> {
        let p = call(self.f);
        // SAFETY: the FMU returns a static C string.
        let s = unsafe { CStr::from_ptr(p) }.to_str().unwrap_or("");
        let name = V::NAMES[function];
        self.note(format!("{name}()"));
        self.check(
            function,
            Comp::Null,
            Status::Ok,
            OK,
            self.before(Comp::Null),
        )?;
        if s != expected {
            return Err(self.violation(format!("{name} returned {s:?}")));
        }
        Ok(())
    }

    /// A function whose only argument is the instance, allowed in the states
    /// `allowed` accepts; `exits_initialization`: the model computes (and may refuse
    /// hostile numbers). `then` updates the model of an instance that returned OK.
    pub fn call_simple(
        &mut self,
        e: &mut impl Entropy,
        function: usize,
        (allowed, exits_initialization): (impl Fn(&Mirror<V::State>) -> bool, bool),
        call: impl FnOnce(&V::Functions, *mut c_void) -> Status,
        then: impl FnOnce(&mut Mirror<V::State>),
    ) -> Result<(), Violation> {
        let comp = self.pick_comp(e);
        let expect = if self.refused_unless(comp, allowed) {
            ERROR
        } else if exits_initialization && self.mirror(comp).is_some_and(|m| m.hostile) {
            Expect::OneOf(OK_OR_ERROR)
        } else {
            OK
        };
        let (c, before) = self.start(comp, V::NAMES[function].to_string());
        let got = call(self.f, c);
        self.check(function, comp, got, expect, before)?;
        if let (Some(m), Status::Ok) = (self.mirror_mut(comp), got) {
            then(m);
        }
        Ok(())
    }

    /// The function that gives an instance its experiment (tolerance, start and
    /// stop time), allowed in the states `allowed` accepts; an instance that
    /// returned OK takes the times (and `then`, its new state).
    pub fn call_experiment(
        &mut self,
        e: &mut impl Entropy,
        function: usize,
        allowed: impl Fn(&Mirror<V::State>) -> bool,
        call: impl FnOnce(&V::Functions, *mut c_void, &Experiment) -> Status,
        then: impl FnOnce(&mut Mirror<V::State>),
    ) -> Result<(), Violation> {
        let comp = self.pick_comp(e);
        let x = Experiment::pick(e, self.legal);
        let refused = self.refused_unless(comp, allowed) || !x.valid();
        let (c, before) = self.start(comp, format!("{}({})", V::NAMES[function], x.describe()));
        let got = call(self.f, c, &x);
        self.check(function, comp, got, Expect::error_if(refused, OK), before)?;
        if let (Some(m), Status::Ok) = (self.mirror_mut(comp), got) {
            m.start_time = x.start;
            m.time = x.start;
            m.stop_time = x.stop_time();
            then(m);
        }
        Ok(())
    }

    /// Checks an instantiation that returned `c` (null: refused) when it should
    /// succeed exactly if `valid`; a refusal must log a message when the instance
    /// was given a logger (`logs`).
    pub fn check_instantiation(
        &mut self,
        function: usize,
        c: *mut c_void,
        valid: bool,
        logs: bool,
        log: &Recorder,
    ) -> Result<(), Violation> {
        let got = if c.is_null() {
            Status::Error
        } else {
            Status::Ok
        };
        let expect = Expect::error_if(!valid, OK);
        self.check(function, Comp::Null, got, expect, self.before(Comp::Null))?;
        if !valid && logs && log.errors() == 0 {
            let name = V::NAMES[function];
            return Err(self.violation(format!("{name} refused without a message")));
        }
        Ok(())
    }

    /// Checks a set of instance `comp` that returned `got` where `expect` was
    /// expected, `tunes` a tunable parameter (which the model checks with the others,
    /// so a valid value may still be refused with Error, which changes nothing and
    /// keeps the state); a set that returned OK makes the instance `hostile` if the
    /// values were.
    pub fn check_set(
        &mut self,
        function: usize,
        comp: Comp,
        got: Status,
        (expect, tunes, hostile): (Status, bool, bool),
        before: Before,
    ) -> Result<(), Violation> {
        let tuning_refusable = tunes && expect == Status::Ok;
        let expect = if tuning_refusable {
            Expect::OneOf(OK_OR_ERROR)
        } else {
            Expect::Exactly(expect)
        };
        let kept = self.mirror(comp).cloned();
        self.check(function, comp, got, expect, before)?;
        if let (Some(m), Some(kept)) = (self.mirror_mut(comp), kept) {
            match got {
                Status::Ok => m.hostile |= hostile,
                Status::Error if tuning_refusable => *m = kept,
                _ => {}
            }
        }
        Ok(())
    }
}
