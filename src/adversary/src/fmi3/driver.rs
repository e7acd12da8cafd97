//! The FMI 3.0 driver: which function comes next, and the calls of the common and
//! Co-Simulation state machine (instantiation, initialization, steps, terminate,
//! reset, the functions the FMUs do not support); Model Exchange is in `me.rs`, the
//! gets and sets in `values.rs`, the FMU-state calls are shared (`../fmu_state.rs`).

use super::{Fmi3, Group3, Mirror3, State3, Target3};
use crate::arguments::{identity, instance_name, CArg, Experiment};
use crate::recorder::{record3, Recorder};
use crate::report::{Expect, Status, Violation, ERROR};
use crate::rules::Step;
use crate::session::{Comp, Live, Session};
use crate::Entropy;
use fmi3_host::{RawFunction as F, RawFunctions};
use std::ptr::{null, null_mut};

/// Drives one FMI 3.0 FMU through random call sequences: every FMI 3.0 function, in
/// legal and illegal orders, with random and hostile arguments, Co-Simulation and
/// Model Exchange instances side by side, every status checked against [`Mirror3`].
pub struct Driver3<'t, 'f> {
    pub(super) t: &'t Target3<'f>,
    pub(super) s: Session<'t, Fmi3>,
    /// The variables by get/set family: Float64 (with time), Int32, Int64
    /// (enumerations), Boolean.
    pub(super) families: super::values::Families,
}

impl<'t, 'f> Driver3<'t, 'f> {
    pub fn new(t: &'t Target3<'f>) -> Self {
        Driver3 {
            families: super::values::Families::new(&t.description),
            s: Session::new(t.functions, t.foreign.state, &t.foreign.bytes),
            t,
        }
    }

    pub(super) fn f(&self) -> &'f RawFunctions {
        self.t.functions
    }

    /// Error for a call without an instance, or one not allowed in its state.
    pub(super) fn refused(&self, comp: Comp, group: Group3) -> bool {
        self.s.refused_unless(comp, |m| group.allows(m.state))
    }

    /// Checks a call that returned `got` and notes it first.
    pub(super) fn checked(
        &mut self,
        function: F,
        comp: Comp,
        got: std::ffi::c_int,
        expect: Expect,
        before: crate::session::Before,
    ) -> Result<Status, Violation> {
        let got = Status::from_fmi3(got);
        self.s.check(function as usize, comp, got, expect, before)?;
        Ok(got)
    }

    /// One random call.
    pub fn one_call(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        // Most calls follow the calling sequence: FMI 3.0 has 75 functions, a third
        // of them refused in every state (modes and capabilities the FMUs do not
        // declare), and each refusal sends the instance to the error state; with
        // fewer illegal calls than in FMI 2.0 the runs still get deep into stepping
        // and Model Exchange.
        if self.s.begin_call(e, 85) {
            return self.call_instantiate(e);
        }
        // An illegal call is any function, or (half the time) the one the sequence
        // would make next, with hostile arguments.
        let function = if self.s.legal || e.chance(50) {
            let next = self.legal_next(e);
            if !self.s.legal {
                self.s.chosen = None;
            }
            next
        } else {
            e.pick(F::ALL)
        };
        self.dispatch(e, function)
    }

    fn dispatch(&mut self, e: &mut impl Entropy, function: F) -> Result<(), Violation> {
        match function {
            F::fmi3GetVersion => self.call_version(),
            F::fmi3SetDebugLogging => self.s.call_set_debug_logging(e),
            F::fmi3InstantiateModelExchange
            | F::fmi3InstantiateCoSimulation
            | F::fmi3InstantiateScheduledExecution => self.call_instantiate_as(e, function),
            F::fmi3FreeInstance => self.s.call_free_instance(e),
            F::fmi3EnterInitializationMode => self.call_enter_initialization_mode(e),
            F::fmi3ExitInitializationMode | F::fmi3Terminate | F::fmi3Reset => {
                self.call_simple(e, function)
            }
            F::fmi3GetFloat64 | F::fmi3GetInt32 | F::fmi3GetInt64 | F::fmi3GetBoolean => {
                self.call_get(e, function)
            }
            F::fmi3SetFloat64 | F::fmi3SetInt32 | F::fmi3SetInt64 | F::fmi3SetBoolean => {
                self.call_set(e, function)
            }
            F::fmi3GetFloat32
            | F::fmi3GetInt8
            | F::fmi3GetUInt8
            | F::fmi3GetInt16
            | F::fmi3GetUInt16
            | F::fmi3GetUInt32
            | F::fmi3GetUInt64
            | F::fmi3GetString
            | F::fmi3GetBinary
            | F::fmi3GetClock
            | F::fmi3SetFloat32
            | F::fmi3SetInt8
            | F::fmi3SetUInt8
            | F::fmi3SetInt16
            | F::fmi3SetUInt16
            | F::fmi3SetUInt32
            | F::fmi3SetUInt64
            | F::fmi3SetString
            | F::fmi3SetBinary
            | F::fmi3SetClock => self.call_no_variables(e, function),
            F::fmi3GetFMUState => self.s.call_get_fmu_state(e),
            F::fmi3SetFMUState => self.s.call_set_fmu_state(e),
            F::fmi3FreeFMUState => self.s.call_free_fmu_state(e),
            F::fmi3SerializedFMUStateSize => self.s.call_serialized_size(e),
            F::fmi3SerializeFMUState => self.s.call_serialize(e),
            F::fmi3DeserializeFMUState => self.s.call_deserialize(e),
            F::fmi3DoStep => self.call_do_step(e),
            F::fmi3EnterEventMode
            | F::fmi3UpdateDiscreteStates
            | F::fmi3EnterContinuousTimeMode
            | F::fmi3CompletedIntegratorStep
            | F::fmi3SetTime
            | F::fmi3SetContinuousStates
            | F::fmi3GetContinuousStateDerivatives
            | F::fmi3GetEventIndicators
            | F::fmi3GetContinuousStates
            | F::fmi3GetNominalsOfContinuousStates
            | F::fmi3GetNumberOfEventIndicators
            | F::fmi3GetNumberOfContinuousStates => self.call_model_exchange(e, function),
            F::fmi3GetNumberOfVariableDependencies
            | F::fmi3GetVariableDependencies
            | F::fmi3GetDirectionalDerivative
            | F::fmi3GetAdjointDerivative
            | F::fmi3EnterConfigurationMode
            | F::fmi3ExitConfigurationMode
            | F::fmi3GetIntervalDecimal
            | F::fmi3GetIntervalFraction
            | F::fmi3GetShiftDecimal
            | F::fmi3GetShiftFraction
            | F::fmi3SetIntervalDecimal
            | F::fmi3SetIntervalFraction
            | F::fmi3SetShiftDecimal
            | F::fmi3SetShiftFraction
            | F::fmi3EvaluateDiscreteStates
            | F::fmi3EnterStepMode
            | F::fmi3GetOutputDerivatives
            | F::fmi3ActivateModelPartition => self.call_unsupported(e, function),
        }
    }

    /// A function that the calling sequence allows next, for a random instance.
    fn legal_next(&mut self, e: &mut impl Entropy) -> F {
        if self.s.live.is_empty() {
            return F::fmi3InstantiateCoSimulation;
        }
        let i = e.below(self.s.live.len());
        self.s.chosen = Some(i);
        let states = !self.s.states.is_empty();
        let bytes = !self.s.serialized.is_empty();
        let fmu_state = |e: &mut dyn FnMut(usize) -> usize| match e(5) {
            0 => F::fmi3GetFMUState,
            1 if states => F::fmi3SerializeFMUState,
            2 if bytes => F::fmi3DeserializeFMUState,
            3 if states => F::fmi3SetFMUState,
            _ => F::fmi3SerializedFMUStateSize,
        };
        let mut below = |n| e.below(n);
        match self.s.live[i].m.state {
            State3::Instantiated => [
                F::fmi3EnterInitializationMode,
                F::fmi3EnterInitializationMode,
                F::fmi3SetFloat64,
                F::fmi3SetInt64,
                F::fmi3SetBoolean,
                F::fmi3GetFloat64,
            ][below(6)],
            State3::InitializationMode => [
                F::fmi3ExitInitializationMode,
                F::fmi3ExitInitializationMode,
                F::fmi3ExitInitializationMode,
                F::fmi3SetFloat64,
                F::fmi3SetInt64,
                F::fmi3GetFloat64,
                F::fmi3GetInt64,
                F::fmi3GetBoolean,
                F::fmi3GetContinuousStates,
            ][below(9)],
            State3::StepMode => match below(20) {
                0..=7 => F::fmi3DoStep,
                8 | 9 => F::fmi3SetFloat64,
                10 => F::fmi3GetFloat64,
                11 => F::fmi3GetBoolean,
                12..=15 => fmu_state(&mut below),
                16 => F::fmi3GetInt64,
                17 => F::fmi3Terminate,
                18 => F::fmi3Reset,
                _ => F::fmi3DoStep,
            },
            State3::EventMode => match below(12) {
                0..=2 => F::fmi3UpdateDiscreteStates,
                3..=5 => F::fmi3EnterContinuousTimeMode,
                6 => F::fmi3SetFloat64,
                7 => F::fmi3GetFloat64,
                8 => F::fmi3SetTime,
                9 | 10 => fmu_state(&mut below),
                _ => F::fmi3Terminate,
            },
            State3::ContinuousTimeMode => match below(16) {
                0 | 1 => F::fmi3SetTime,
                2 | 3 => F::fmi3SetContinuousStates,
                4 | 5 => F::fmi3GetContinuousStateDerivatives,
                6 => F::fmi3GetContinuousStates,
                7 | 8 => F::fmi3CompletedIntegratorStep,
                9 => F::fmi3EnterEventMode,
                10 => F::fmi3SetFloat64,
                11 => F::fmi3GetFloat64,
                12 => F::fmi3GetEventIndicators,
                13 | 14 => fmu_state(&mut below),
                _ => F::fmi3Terminate,
            },
            State3::Terminated | State3::Error | State3::Fatal => match below(6) {
                0 | 1 => F::fmi3Reset,
                2 => F::fmi3FreeInstance,
                3 => F::fmi3GetFloat64,
                4 if states => F::fmi3SetFMUState,
                _ => F::fmi3FreeFMUState,
            },
        }
    }

    fn call_version(&mut self) -> Result<(), Violation> {
        // SAFETY: no arguments.
        let call = |f: &RawFunctions| unsafe { (f.fmi3GetVersion)() };
        self.s
            .call_static_string(F::fmi3GetVersion as usize, call, "3.0")
    }

    fn call_instantiate(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        let function = if self.t.model_exchange() && e.chance(40) {
            F::fmi3InstantiateModelExchange
        } else {
            F::fmi3InstantiateCoSimulation
        };
        self.call_instantiate_as(e, function)
    }

    fn call_instantiate_as(&mut self, e: &mut impl Entropy, function: F) -> Result<(), Violation> {
        if self.s.live.len() >= 2 {
            return self.s.call_free_instance(e);
        }
        let legal = self.s.legal;
        let mut valid = true;
        let pick = |e: &mut dyn FnMut(usize) -> usize, n: usize| if legal { 99 } else { e(n) };
        let mut below = |n: usize| e.below(n);
        let name = instance_name(pick(&mut below, 12), &mut valid);
        let (own, foreign) = (&self.t.token, &self.t.foreign.identity);
        let token = identity(pick(&mut below, 14), own, foreign, &mut valid);
        // A resource path: any UTF-8 path (FMI 3.0 passes a path, not a URI), or null.
        let resource: Option<Vec<u8>> = match pick(&mut below, 10) {
            0 => None,
            1 => {
                valid = false;
                Some(b"/adversary/\xff/resources/".to_vec())
            }
            2 => Some(b"relative/100%% %s/".to_vec()),
            _ => Some(self.t.resource_path.as_bytes().to_vec()),
        };
        let event_mode_used = !legal && below(100) < 10;
        let early_return = below(2) == 1;
        let required = [1u32, 2];
        let (n_required, required_ptr) = match pick(&mut below, 14) {
            0 => (2, required.as_ptr()),
            1 => (1, null()),
            _ => (
                0,
                if below(2) == 0 {
                    null()
                } else {
                    required.as_ptr()
                },
            ),
        };
        let has_logger = legal || below(100) >= 8;
        let logging_on = below(2) == 1;
        let visible = below(5) == 0;
        let log = Box::new(Recorder::default());
        let logger = has_logger.then_some(record3 as unsafe extern "C" fn(_, _, _, _));
        let (c_name, c_token, c_res) = (CArg::new(name), CArg::new(token), CArg::new(resource));
        let f = self.f();
        let env = log.environment();
        // SAFETY: C strings or null, `n_required` references at `required_ptr` unless
        // it is null; the recorder outlives the instance (kept in Live).
        let c = unsafe {
            match function {
                F::fmi3InstantiateCoSimulation => {
                    valid &= !event_mode_used && n_required == 0;
                    (f.fmi3InstantiateCoSimulation)(
                        c_name.ptr(),
                        c_token.ptr(),
                        c_res.ptr(),
                        visible,
                        logging_on,
                        event_mode_used,
                        early_return,
                        required_ptr,
                        n_required,
                        env,
                        logger,
                        null(),
                    )
                }
                F::fmi3InstantiateModelExchange => {
                    valid &= self.t.model_exchange();
                    let (n, t, r) = (c_name.ptr(), c_token.ptr(), c_res.ptr());
                    (f.fmi3InstantiateModelExchange)(n, t, r, visible, logging_on, env, logger)
                }
                _ => {
                    // Scheduled Execution is not declared.
                    valid = false;
                    let (n, t, r) = (c_name.ptr(), c_token.ptr(), c_res.ptr());
                    let none = null();
                    (f.fmi3InstantiateScheduledExecution)(
                        n, t, r, visible, logging_on, env, logger, none, none, none,
                    )
                }
            }
        };
        self.s.note(format!(
            "{}(name {c_name:?}, token {c_token:?}, resource {c_res:?}, eventModeUsed {event_mode_used}, required {n_required}, logger {has_logger}, loggingOn {logging_on})",
            function.name()
        ));
        (self.s).check_instantiation(function as usize, c, valid, has_logger, &log)?;
        if !c.is_null() {
            let m = Mirror3::new(function == F::fmi3InstantiateModelExchange);
            (self.s.live).push(Live::new(c, (log, None), has_logger, logging_on, m));
        }
        Ok(())
    }

    fn call_enter_initialization_mode(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        let function = F::fmi3EnterInitializationMode as usize;
        let allowed = |m: &Mirror3| Group3::EnterInitialization.allows(m.state);
        // SAFETY: scalar arguments.
        let call = |f: &RawFunctions, c, x: &Experiment| unsafe {
            Status::from_fmi3((f.fmi3EnterInitializationMode)(
                c,
                x.tol_defined,
                x.tol,
                x.start,
                x.stop_defined,
                x.stop,
            ))
        };
        let then = |m: &mut Mirror3| m.state = State3::InitializationMode;
        self.s.call_experiment(e, function, allowed, call, then)
    }

    /// fmi3ExitInitializationMode, fmi3Terminate, fmi3Reset.
    fn call_simple(&mut self, e: &mut impl Entropy, function: F) -> Result<(), Violation> {
        let group = match function {
            F::fmi3ExitInitializationMode => Group3::ExitInitialization,
            F::fmi3Terminate => Group3::Terminate,
            _ => Group3::AnyButFatal,
        };
        let allowed = |m: &Mirror3| group.allows(m.state);
        // SAFETY: the instance is the only argument.
        let call = |f: &RawFunctions, c| unsafe {
            Status::from_fmi3(match function {
                F::fmi3ExitInitializationMode => (f.fmi3ExitInitializationMode)(c),
                F::fmi3Terminate => (f.fmi3Terminate)(c),
                _ => (f.fmi3Reset)(c),
            })
        };
        let then = |m: &mut Mirror3| match function {
            F::fmi3ExitInitializationMode if m.me => m.state = State3::EventMode,
            F::fmi3ExitInitializationMode => m.state = State3::StepMode,
            F::fmi3Terminate => m.state = State3::Terminated,
            _ => m.reset(),
        };
        let simple = (allowed, function == F::fmi3ExitInitializationMode);
        self.s.call_simple(e, function as usize, simple, call, then)
    }

    fn call_do_step(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        let comp = self.s.pick_comp(e);
        let time = self.s.mirror(comp).map_or(0.0, |m| m.time);
        let step = Step::pick(e, time, self.s.legal);
        let Step { point, h } = step;
        let null_out = !self.s.legal && e.chance(5);
        // Whether the call gets past the state machine and the pointer checks (and
        // so writes its out-arguments).
        let reaches = !self.refused(comp, Group3::DoStep) && !null_out;
        let expect = match self.s.mirror(comp) {
            Some(m) if reaches && !m.halted => {
                self.t.rules.step(step, m.times(), m.hostile, m.extreme())
            }
            _ => ERROR,
        };
        let (c, before) = self.s.start(
            comp,
            format!(
                "fmi3DoStep(t {point:e}, h {h:e}, null outputs {null_out}) at model time {time:e}"
            ),
        );
        let (mut event, mut terminate, mut early, mut last) = (true, false, true, f64::NAN);
        let out = |p: &mut bool| if null_out { null_mut() } else { p as *mut bool };
        let last_ptr = if null_out {
            null_mut()
        } else {
            &mut last as *mut f64
        };
        // SAFETY: the out-arguments are live locals or null.
        let got = unsafe {
            (self.f().fmi3DoStep)(
                c,
                point,
                h,
                e.chance(50),
                out(&mut event),
                out(&mut terminate),
                out(&mut early),
                last_ptr,
            )
        };
        let halted_before = self.s.mirror(comp).is_some_and(|m| m.halted);
        let got = self.checked(F::fmi3DoStep, comp, got, expect, before)?;
        let Some(m) = self.s.mirror_mut(comp) else {
            return Ok(());
        };
        match got {
            Status::Ok => {
                let (time, out_of_range) = step.taken();
                m.time = time;
                m.hostile |= out_of_range;
            }
            Status::Discard => m.halted = true,
            _ => {}
        }
        if reaches {
            // What the out-arguments must say: no event, no early return, the time
            // reached, and terminateSimulation exactly when the step was discarded
            // (or an earlier one was).
            let (want_terminate, want_last) = (m.halted, m.time);
            if event
                || early
                || terminate != want_terminate
                || last.to_bits() != want_last.to_bits()
            {
                let what = format!(
                    "fmi3DoStep returned {} with eventHandlingNeeded {event}, earlyReturn {early}, terminateSimulation {terminate} (expected {want_terminate}, halted before {halted_before}), lastSuccessfulTime {last:e} (expected {want_last:e})",
                    got.name("fmi3")
                );
                return Err(self.s.violation(what));
            }
        }
        Ok(())
    }

    /// The functions of modes and capabilities the FMUs do not declare: an error,
    /// with a message, whatever the arguments.
    fn call_unsupported(&mut self, e: &mut impl Entropy, function: F) -> Result<(), Violation> {
        let comp = self.s.pick_comp(e);
        let vr = [1u32; 3];
        let orders = [1i32; 3];
        let mut values = [0.0f64; 3];
        let mut counters = [0u64; 3];
        let mut qualifiers = [0i32; 3];
        let mut size = 0usize;
        let n = e.pick(&[0, 1, 3]);
        let (c, before) = self.s.start(comp, format!("{}(n {n})", function.name()));
        let f = self.f();
        let (vp, x, xm) = (vr.as_ptr(), values.as_ptr(), values.as_mut_ptr());
        let (cm, qm) = (counters.as_mut_ptr(), qualifiers.as_mut_ptr());
        // SAFETY: arrays of 3 values, n at most 3.
        let got = unsafe {
            match function {
                F::fmi3GetNumberOfVariableDependencies => {
                    (f.fmi3GetNumberOfVariableDependencies)(c, 1, &mut size)
                }
                F::fmi3GetVariableDependencies => {
                    let mut deps = [0u32; 3];
                    let mut elements = [0usize; 3];
                    let mut others = [0usize; 3];
                    let mut kinds = [0i32; 3];
                    let (d, el, o, k) = (
                        deps.as_mut_ptr(),
                        elements.as_mut_ptr(),
                        others.as_mut_ptr(),
                        kinds.as_mut_ptr(),
                    );
                    (f.fmi3GetVariableDependencies)(c, 1, el, d, o, k, n)
                }
                F::fmi3GetDirectionalDerivative => {
                    (f.fmi3GetDirectionalDerivative)(c, vp, n, vp, n, x, n, xm, n)
                }
                F::fmi3GetAdjointDerivative => {
                    (f.fmi3GetAdjointDerivative)(c, vp, n, vp, n, x, n, xm, n)
                }
                F::fmi3EnterConfigurationMode => (f.fmi3EnterConfigurationMode)(c),
                F::fmi3ExitConfigurationMode => (f.fmi3ExitConfigurationMode)(c),
                F::fmi3GetIntervalDecimal => (f.fmi3GetIntervalDecimal)(c, vp, n, xm, qm),
                F::fmi3GetIntervalFraction => (f.fmi3GetIntervalFraction)(c, vp, n, cm, cm, qm),
                F::fmi3GetShiftDecimal => (f.fmi3GetShiftDecimal)(c, vp, n, xm),
                F::fmi3GetShiftFraction => (f.fmi3GetShiftFraction)(c, vp, n, cm, cm),
                F::fmi3SetIntervalDecimal => (f.fmi3SetIntervalDecimal)(c, vp, n, x),
                F::fmi3SetIntervalFraction => (f.fmi3SetIntervalFraction)(c, vp, n, cm, cm),
                F::fmi3SetShiftDecimal => (f.fmi3SetShiftDecimal)(c, vp, n, x),
                F::fmi3SetShiftFraction => (f.fmi3SetShiftFraction)(c, vp, n, cm, cm),
                F::fmi3EvaluateDiscreteStates => (f.fmi3EvaluateDiscreteStates)(c),
                F::fmi3EnterStepMode => (f.fmi3EnterStepMode)(c),
                F::fmi3GetOutputDerivatives => {
                    (f.fmi3GetOutputDerivatives)(c, vp, n, orders.as_ptr(), xm, n)
                }
                _ => (f.fmi3ActivateModelPartition)(c, 1, 0.0),
            }
        };
        self.checked(function, comp, got, ERROR, before)?;
        Ok(())
    }
}

sequence_of_driver!(Driver3);
