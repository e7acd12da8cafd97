//! The FMI 2.0 driver: which function comes next, and the calls of the state
//! machine (instantiation, set-up, initialization, steps, status queries); the gets
//! and sets are in `values.rs`, the FMU-state calls are shared (`../fmu_state.rs`).

use super::{Fmi2, Group, Mirror, State, Target};
use crate::arguments::{identity, instance_name, CArg, Experiment};
use crate::recorder::Recorder;
use crate::report::{Expect, Status, Violation, ERROR, OK};
use crate::rules::Step;
use crate::session::{Comp, Live, Session};
use crate::values::Family;
use crate::Entropy;
use fmi2_export::{Description, Store, Variable};
use fmi2_host::Functions;
use std::ffi::{c_char, c_int};
use std::ptr::null;

/// The variables of each store (Real, Integer, Boolean).
pub(super) struct VarSets {
    pub by_store: [Vec<Variable>; 3],
    pub families: [Family; 3],
}

pub(super) fn store_index(s: Store) -> usize {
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
        let families =
            [0, 1, 2].map(|i| Family::new(by_store[i].iter().map(|v| v.value_reference).collect()));
        VarSets { by_store, families }
    }
    pub fn find(&self, store: Store, vr: u32) -> Option<&Variable> {
        self.by_store[store_index(store)]
            .iter()
            .find(|v| v.value_reference == vr)
    }
}

/// Drives one FMI 2.0 FMU through random call sequences: all 34 functions, in legal
/// and illegal orders, with random and hostile arguments, every status checked
/// against [`Mirror`].
pub struct Driver<'t, 'f> {
    pub(super) t: &'t Target<'f>,
    pub(super) vars: VarSets,
    pub(super) s: Session<'t, Fmi2>,
}

impl<'t, 'f> Driver<'t, 'f> {
    pub fn new(t: &'t Target<'f>) -> Self {
        Driver {
            vars: VarSets::new(&t.description),
            s: Session::new(t.functions, t.foreign.state, &t.foreign.bytes),
            t,
        }
    }

    pub(super) fn f(&self) -> &'f Functions {
        self.t.functions
    }

    /// Error for a call without an instance, or one not allowed in its state.
    pub(super) fn refused(&self, comp: Comp, group: Group) -> bool {
        self.s.refused_unless(comp, |m| group.allows(m.state))
    }

    /// One random call.
    pub fn one_call(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        // Most calls follow the calling sequence, so that runs get deep into
        // stepping; the others are any function with any arguments.
        if self.s.begin_call(e, 70) {
            return self.call_instantiate(e);
        }
        let function = if self.s.legal {
            self.legal_next(e)
        } else {
            e.below(34)
        };
        match function {
            0 => self.call_types_platform(),
            1 => self.call_version(),
            2 => self.s.call_set_debug_logging(e),
            3 => self.call_instantiate(e),
            4 => self.s.call_free_instance(e),
            5 => self.call_setup_experiment(e),
            6 => self.call_simple(e, 6, Group::InstantiatedOnly),
            7 => self.call_simple(e, 7, Group::ExitInitialization),
            8 => self.call_simple(e, 8, Group::Terminate),
            9 => self.call_simple(e, 9, Group::AnyButFatal),
            10..=13 => self.call_get(e, function),
            14..=17 => self.call_set(e, function),
            18 => self.s.call_get_fmu_state(e),
            19 => self.s.call_set_fmu_state(e),
            20 => self.s.call_free_fmu_state(e),
            21 => self.s.call_serialized_size(e),
            22 => self.s.call_serialize(e),
            23 => self.s.call_deserialize(e),
            24..=26 => self.call_unsupported(e, function),
            27 => self.call_do_step(e),
            28 => self.call_simple(e, 28, Group::CancelStep),
            _ => self.call_status(e, function),
        }
    }

    /// A function that the calling sequence allows next, for a random instance.
    fn legal_next(&mut self, e: &mut impl Entropy) -> usize {
        if self.s.live.is_empty() {
            return 3;
        }
        let i = e.below(self.s.live.len());
        self.s.chosen = Some(i);
        let states = !self.s.states.is_empty();
        let bytes = !self.s.serialized.is_empty();
        match self.s.live[i].m.state {
            State::Instantiated => e.pick(&[5, 6, 6, 14, 15, 16]),
            State::InitializationMode => e.pick(&[7, 7, 7, 14, 15, 10, 11, 12]),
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
                _ => e.pick(&[8, 27, 9]),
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
            // The driver frees its Model Exchange instances at once: none is here.
            State::EventMode | State::ContinuousTimeMode => 4,
        }
    }

    fn call_types_platform(&mut self) -> Result<(), Violation> {
        // SAFETY: no arguments.
        let call = |f: &Functions| unsafe { (f.fmi2GetTypesPlatform)() };
        self.s.call_static_string(0, call, "default")
    }

    fn call_version(&mut self) -> Result<(), Violation> {
        // SAFETY: no arguments.
        let call = |f: &Functions| unsafe { (f.fmi2GetVersion)() };
        self.s.call_static_string(1, call, "2.0")
    }

    fn call_instantiate(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        if self.s.live.len() >= 2 {
            return self.s.call_free_instance(e);
        }
        let mut valid = true;
        let legal = self.s.legal;
        let pick = |e: &mut dyn FnMut() -> usize| if legal { 99 } else { e() };
        let name = instance_name(pick(&mut || e.below(12)), &mut valid);
        let fmu_type = match pick(&mut || e.below(12)) {
            0 => 0,
            1 => 2,
            2 => -1,
            _ => 1,
        };
        // An FMU that declares Model Exchange accepts fmuType 0; such an instance is
        // freed at once (the Model Exchange state machine has its own oracle, in
        // tests/compliance_me.rs), so the sequence stays one of Co-Simulation instances.
        let model_exchange = fmu_type == 0 && self.t.description.model_exchange.is_some();
        valid &= fmu_type == 1 || model_exchange;
        let (own, foreign) = (&self.t.guid, &self.t.foreign.identity);
        let guid = identity(pick(&mut || e.below(14)), own, foreign, &mut valid);
        let resource: Option<Vec<u8>> = match pick(&mut || e.below(14)) {
            0 => None,
            k @ 1..=4 => {
                valid = false;
                Some(
                    [
                        &b"http://example.invalid/resources"[..],
                        b"file://remotehost/resources",
                        b"file:///adversary/a%zz",
                        b"file:///adversary/\xff",
                    ][k - 1]
                        .to_vec(),
                )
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
        let mut callbacks = Box::new(log.callbacks());
        if !has_logger {
            callbacks.logger = None;
        }
        let (c_name, c_guid, c_res) = (CArg::new(name), CArg::new(guid), CArg::new(resource));
        self.s.note(format!(
            "fmi2Instantiate(name {c_name:?}, type {fmu_type}, guid {c_guid:?}, resource {c_res:?}, functions {with_functions}, logger {has_logger}, loggingOn {logging_on})"
        ));
        // SAFETY: C strings or null; the callbacks outlive the instance.
        let c = unsafe {
            (self.f().fmi2Instantiate)(
                c_name.ptr(),
                fmu_type,
                c_guid.ptr(),
                c_res.ptr(),
                if with_functions { &*callbacks } else { null() },
                e.below(2) as c_int,
                logging_on,
            )
        };
        let logs = with_functions && has_logger;
        self.s.check_instantiation(3, c, valid, logs, &log)?;
        if !c.is_null() && model_exchange {
            self.s
                .note("fmi2FreeInstance (the Model Exchange instance)".to_string());
            // SAFETY: the instance just made, freed once; its callbacks are still alive.
            unsafe { (self.f().fmi2FreeInstance)(c) };
            return Ok(());
        }
        if !c.is_null() {
            let (on, keep) = (logging_on != 0, Some(callbacks as Box<dyn std::any::Any>));
            let live = Live::new(c, (log, keep), has_logger, on, Mirror::new(false));
            self.s.live.push(live);
        }
        Ok(())
    }

    fn call_setup_experiment(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        let allowed = |m: &Mirror| Group::InstantiatedOnly.allows(m.state);
        // SAFETY: scalar arguments.
        let call = |f: &Functions, c, x: &Experiment| unsafe {
            let (tol_defined, stop_defined) = (x.tol_defined as c_int, x.stop_defined as c_int);
            Status::from((f.fmi2SetupExperiment)(
                c,
                tol_defined,
                x.tol,
                x.start,
                stop_defined,
                x.stop,
            ))
        };
        self.s.call_experiment(e, 5, allowed, call, |_| {})
    }

    /// fmi2EnterInitializationMode, fmi2ExitInitializationMode, fmi2Terminate,
    /// fmi2Reset, fmi2CancelStep: the component is their only argument.
    fn call_simple(
        &mut self,
        e: &mut impl Entropy,
        function: usize,
        group: Group,
    ) -> Result<(), Violation> {
        let allowed = |m: &Mirror| group.allows(m.state);
        // SAFETY: the component is the only argument.
        let call = |f: &Functions, c| unsafe {
            Status::from(match function {
                6 => (f.fmi2EnterInitializationMode)(c),
                7 => (f.fmi2ExitInitializationMode)(c),
                8 => (f.fmi2Terminate)(c),
                9 => (f.fmi2Reset)(c),
                _ => (f.fmi2CancelStep)(c),
            })
        };
        let then = |m: &mut Mirror| match function {
            6 => m.state = State::InitializationMode,
            7 => m.state = State::StepComplete,
            8 => m.state = State::Terminated,
            9 => m.reset(),
            _ => {}
        };
        let simple = (allowed, function == 7);
        self.s.call_simple(e, function, simple, call, then)
    }

    fn call_do_step(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        let comp = self.s.pick_comp(e);
        let time = self.s.mirror(comp).map_or(0.0, |m| m.time);
        let step = Step::pick(e, time, self.s.legal);
        let Step { point, h } = step;
        let expect = match self.s.mirror(comp) {
            Some(m) if Group::DoStep.allows(m.state) => {
                self.t.rules.step(step, m.times(), m.hostile, m.extreme())
            }
            _ => ERROR,
        };
        let (c, before) = self.s.start(
            comp,
            format!("fmi2DoStep(t {point:e}, h {h:e}) at model time {time:e}"),
        );
        // SAFETY: scalar arguments.
        let got = unsafe { (self.f().fmi2DoStep)(c, point, h, e.below(2) as c_int) };
        let got = Status::from(got);
        self.s.check(27, comp, got, expect, before)?;
        if let Some(m) = self.s.mirror_mut(comp) {
            match got {
                Status::Ok => {
                    let (time, out_of_range) = step.taken();
                    m.time = time;
                    m.hostile |= out_of_range;
                }
                Status::Discard => {
                    m.state = State::StepFailed;
                    m.halted = true;
                }
                _ => {}
            }
        }
        Ok(())
    }

    fn call_status(&mut self, e: &mut impl Entropy, function: usize) -> Result<(), Violation> {
        let comp = self.s.pick_comp(e);
        let kind: c_int = e.pick(&[0, 1, 2, 3, 3, 2, -1, 99]);
        let null_value = !self.s.legal && e.chance(8);
        // The kinds with an answer: fmi2LastSuccessfulTime (Real), fmi2Terminated
        // (Boolean); every other combination has none (fmi2Discard).
        let answers = (function == 30 && kind == 2) || (function == 32 && kind == 3);
        let expect = if self.refused(comp, Group::GetStatus) || null_value {
            ERROR
        } else if answers {
            OK
        } else {
            Expect::Exactly(Status::Discard)
        };
        let name = fmi2_host::FUNCTION_NAMES[function];
        let (c, before) = self.s.start(
            comp,
            format!("{name}(kind {kind}, value null {null_value})"),
        );
        let f = self.f();
        let mut status = fmi2_export::ffi::Fmi2Status::Pending;
        let mut real = f64::NAN;
        let mut int: c_int = -7;
        let mut string: *const c_char = null();
        fn out<T>(p: &mut T, null: bool) -> *mut T {
            if null {
                std::ptr::null_mut()
            } else {
                p
            }
        }
        // SAFETY: the out-argument is a live local or null.
        let got = unsafe {
            match function {
                29 => (f.fmi2GetStatus)(c, kind, out(&mut status, null_value)),
                30 => (f.fmi2GetRealStatus)(c, kind, out(&mut real, null_value)),
                31 => (f.fmi2GetIntegerStatus)(c, kind, out(&mut int, null_value)),
                32 => (f.fmi2GetBooleanStatus)(c, kind, out(&mut int, null_value)),
                _ => (f.fmi2GetStringStatus)(c, kind, out(&mut string, null_value)),
            }
        };
        let got = Status::from(got);
        self.s.check(function, comp, got, expect, before)?;
        if let (Some(m), Status::Ok) = (self.s.mirror(comp), got) {
            if function == 30 && real.to_bits() != m.time.to_bits() {
                return Err(self.s.violation(format!(
                    "fmi2LastSuccessfulTime is {real:e}, the model's time {:e}",
                    m.time
                )));
            }
            if function == 32 && int != m.halted as c_int {
                return Err(self
                    .s
                    .violation(format!("fmi2Terminated is {int}, expected {}", m.halted)));
            }
        }
        Ok(())
    }

    fn call_unsupported(&mut self, e: &mut impl Entropy, function: usize) -> Result<(), Violation> {
        let comp = self.s.pick_comp(e);
        let vr = [0u32; 3];
        let order = [1 as c_int; 3];
        let mut values = [0.0f64; 3];
        let n = e.pick(&[0, 1, 3]);
        let name = fmi2_host::FUNCTION_NAMES[function];
        let (c, before) = self.s.start(comp, format!("{name}(n {n})"));
        let f = self.f();
        // SAFETY: arrays of 3 values, n at most 3.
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
        self.s.check(function, comp, got.into(), ERROR, before)
    }
}

sequence_of_driver!(Driver);
