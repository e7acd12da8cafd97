//! The FMU Compliance Checker's rules (see `compliance.rs`) for FMI 2.0 Model Exchange,
//! on the packaged Puma560.fmu (which declares Model Exchange besides Co-Simulation in
//! the same archive and binary) and Aftc.fmu (Co-Simulation only):
//!
//! - the Model Exchange functions are bound where declared, and refused where not;
//! - the checker's Model Exchange calling sequence (instantiate, setup, initialization,
//!   the event iteration, continuous-time steps of explicit Euler with
//!   fmi2CompletedIntegratorStep, time events from nextEventTime, terminate, free)
//!   runs to the stop time of the default experiment with finite outputs, with paper
//!   1's fault onset handled as a time event;
//! - the state machine of FMI 2.0 Model Exchange (section 3.2.3) against an oracle:
//!   random sequences of calls, each answered as the standard's table says (fmi2OK
//!   where allowed, fmi2Error where not), the oracle following the transitions;
//! - the argument checks (array sizes, null pointers, non-finite states) refused with
//!   fmi2Error and a message naming what was wrong.

use fmi2_export::ffi::Fmi2Status;
use fmi2_export::sys::{Fmi2EventInfo, FMI2_MODEL_EXCHANGE};
use fmi2_host::{Fmu, Instance, InstantiateError, ModelExchangeFunctions};
use fmu_build::{AFTC, PUMA560};
use std::ptr::null_mut;

const NX: usize = 6;

fn plant() -> &'static Fmu {
    &fmu_build::packaged_fmus().0
}

/// A Model Exchange instance of the plant.
fn me_instance(fmu: &Fmu) -> Instance<'_> {
    fmu.instantiate_with(
        "me",
        FMI2_MODEL_EXCHANGE,
        &fmu.info.guid.clone(),
        Some(&fmu.resource_uri()),
        false,
    )
    .expect("Model Exchange instance")
}

fn me(fmu: &Fmu) -> &ModelExchangeFunctions {
    fmu.model_exchange
        .as_ref()
        .expect("Puma560 binds the Model Exchange functions")
}

#[test]
fn model_exchange_is_bound_where_declared_and_refused_elsewhere() {
    let (plant, aftc) = fmu_build::packaged_fmus();
    assert!(PUMA560.model_exchange() && !AFTC.model_exchange());
    assert!(plant
        .info
        .xml
        .contains("<ModelExchange modelIdentifier=\"Puma560\""));
    assert!(plant.model_exchange.is_some());
    assert!(!aftc.info.xml.contains("<ModelExchange"));
    assert!(
        aftc.model_exchange.is_none(),
        "Aftc exports no Model Exchange function"
    );
    // Aftc refuses fmuType fmi2ModelExchange with a message.
    let refused = aftc.instantiate_with(
        "me",
        FMI2_MODEL_EXCHANGE,
        &aftc.info.guid.clone(),
        Some(&aftc.resource_uri()),
        false,
    );
    let Err(InstantiateError::Refused { log }) = refused else {
        panic!("Aftc must refuse Model Exchange: {:?}", refused.err())
    };
    assert!(
        log.iter()
            .any(|m| m.contains("fmuType 0 requested; this FMU implements Co-Simulation (1) only")),
        "{log:?}"
    );
    // A Co-Simulation instance of the plant refuses the Model Exchange functions, a
    // Model Exchange instance fmi2DoStep.
    let mut cs = plant.instantiate("cs", false).unwrap();
    cs.setup_experiment(0.0, None).unwrap();
    cs.enter_initialization_mode().unwrap();
    let mut x = [0.0; NX];
    let s = unsafe { (me(plant).fmi2GetContinuousStates)(cs.component, x.as_mut_ptr(), NX) };
    assert_eq!(s, Fmi2Status::Error);
    assert!(cs.log.messages().iter().any(|m| m.contains(
        "fmi2GetContinuousStates: a Model Exchange function, and this instance runs Co-Simulation"
    )));
    let mut m = me_instance(plant);
    m.setup_experiment(0.0, None).unwrap();
    m.enter_initialization_mode().unwrap();
    m.exit_initialization_mode().unwrap();
    let err = m.do_step(0.0, 1e-3).unwrap_err();
    assert!(
        err.log
            .iter()
            .any(|l| l.contains("fmi2DoStep: not allowed in state 'event mode'")),
        "{err}"
    );
}

/// What one event iteration of the checker reads: fmi2NewDiscreteStates until no new
/// discrete states are needed; the next time event, if any.
fn event_iteration(f: &ModelExchangeFunctions, inst: &Instance<'_>) -> Option<f64> {
    let mut info = Fmi2EventInfo::default();
    for _ in 0..100 {
        let s = unsafe { (f.fmi2NewDiscreteStates)(inst.component, &mut info) };
        assert_eq!(s, Fmi2Status::Ok);
        assert_eq!(info.terminate_simulation, 0);
        if info.new_discrete_states_needed == 0 {
            return (info.next_event_time_defined != 0).then_some(info.next_event_time);
        }
    }
    panic!("the event iteration does not converge");
}

#[test]
fn the_checkers_model_exchange_sequence_runs_to_the_stop_time() {
    let fmu = plant();
    let f = me(fmu);
    let mut inst = me_instance(fmu);
    // The default experiment: 0 to 30 s; explicit Euler at its step size, as the checker.
    let (stop, h) = (30.0f64, 1e-3f64);
    inst.setup_experiment(0.0, Some(stop)).unwrap();
    inst.set_by_name("fault_scenario", "paper1").unwrap();
    inst.set_by_name("q0[2]", "0.3").unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut next_event = event_iteration(f, &inst);
    assert_eq!(
        next_event,
        Some(10.0),
        "paper 1's onset announced as a time event"
    );
    assert_eq!(
        unsafe { (f.fmi2EnterContinuousTimeMode)(inst.component) },
        Fmi2Status::Ok
    );
    let (mut x, mut dx, mut nominal) = ([0.0; NX], [0.0; NX], [0.0; NX]);
    let c = inst.component;
    unsafe {
        assert_eq!(
            (f.fmi2GetContinuousStates)(c, x.as_mut_ptr(), NX),
            Fmi2Status::Ok
        );
        assert_eq!(
            (f.fmi2GetNominalsOfContinuousStates)(c, nominal.as_mut_ptr(), NX),
            Fmi2Status::Ok
        );
        assert_eq!(
            (f.fmi2GetEventIndicators)(c, null_mut(), 0),
            Fmi2Status::Ok,
            "no event indicators"
        );
    }
    assert_eq!(x, [0.0, 0.3, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(nominal, [1.0; NX]);
    let (mut t, mut events, mut steps) = (0.0f64, 0, 0);
    let q_vr = fmu.info.vr3("q").unwrap();
    while t < stop - 1e-9 {
        unsafe {
            assert_eq!(
                (f.fmi2GetDerivatives)(c, dx.as_mut_ptr(), NX),
                Fmi2Status::Ok
            );
        }
        // Step to the next time event rather than past it.
        let mut step = h.min(stop - t);
        let at_event = next_event.is_some_and(|te| t + step >= te - 1e-12);
        if let Some(te) = next_event.filter(|_| at_event) {
            step = te - t;
        }
        for (xi, di) in x.iter_mut().zip(&dx) {
            *xi += step * di;
        }
        t = if at_event {
            next_event.unwrap()
        } else {
            t + step
        };
        let (mut enter, mut terminate) = (1, 1);
        unsafe {
            assert_eq!((f.fmi2SetTime)(c, t), Fmi2Status::Ok);
            assert_eq!(
                (f.fmi2SetContinuousStates)(c, x.as_ptr(), NX),
                Fmi2Status::Ok
            );
            assert_eq!(
                (f.fmi2CompletedIntegratorStep)(c, 1, &mut enter, &mut terminate),
                Fmi2Status::Ok
            );
        }
        assert_eq!((enter, terminate), (0, 0), "no step event, no termination");
        if at_event {
            events += 1;
            unsafe { assert_eq!((f.fmi2EnterEventMode)(c), Fmi2Status::Ok) };
            next_event = event_iteration(f, &inst);
            unsafe { assert_eq!((f.fmi2EnterContinuousTimeMode)(c), Fmi2Status::Ok) };
        }
        steps += 1;
    }
    assert_eq!(events, 1, "one time event, at the onset of fault 1");
    assert_eq!(next_event, None);
    assert!(steps >= 30_000);
    let mut q = [0.0; 3];
    inst.get_real(&q_vr, &mut q).unwrap();
    assert!(q.iter().chain(&x).all(|v| v.is_finite()));
    assert_eq!(q, [x[0], x[1], x[2]], "the output q is the state");
    inst.terminate().unwrap();
    inst.get_real(&q_vr, &mut q).unwrap();
}

/// The FMI 2.0 Model Exchange states of the oracle (section 3.2.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum S {
    Instantiated,
    Initialization,
    Event,
    Continuous,
    Terminated,
    Error,
}

/// The calls the driver makes, each with valid arguments.
#[derive(Clone, Copy, Debug)]
enum Call {
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominals,
    GetReal,
    /// The continuous input tau[1].
    SetInput,
    /// The tunable parameter fault[1].time.
    SetTunable,
    /// The enumeration fault[1].kind (tunable).
    SetInteger,
    DoStep,
    Terminate,
    Reset,
    GetFmuState,
    SetFmuState,
}

const CALLS: [Call; 22] = [
    Call::SetupExperiment,
    Call::EnterInitializationMode,
    Call::ExitInitializationMode,
    Call::EnterEventMode,
    Call::NewDiscreteStates,
    Call::EnterContinuousTimeMode,
    Call::CompletedIntegratorStep,
    Call::SetTime,
    Call::SetContinuousStates,
    Call::GetDerivatives,
    Call::GetEventIndicators,
    Call::GetContinuousStates,
    Call::GetNominals,
    Call::GetReal,
    Call::SetInput,
    Call::SetTunable,
    Call::SetInteger,
    Call::DoStep,
    Call::Terminate,
    Call::Reset,
    Call::GetFmuState,
    Call::SetFmuState,
];

/// The standard's table, written from the standard (FMI 2.0.4, 3.2.3), not from the
/// layer: the states each call is allowed in, and where it leads.
fn oracle(call: Call, s: S) -> Option<S> {
    use S::*;
    let allowed: &[S] = match call {
        Call::SetupExperiment | Call::EnterInitializationMode => &[Instantiated],
        Call::ExitInitializationMode => &[Initialization],
        Call::EnterEventMode | Call::SetTime => &[Event, Continuous],
        Call::NewDiscreteStates | Call::EnterContinuousTimeMode => &[Event],
        Call::CompletedIntegratorStep | Call::SetContinuousStates => &[Continuous],
        Call::GetDerivatives => &[Event, Continuous, Terminated, Error],
        Call::GetEventIndicators | Call::GetContinuousStates | Call::GetReal => {
            &[Initialization, Event, Continuous, Terminated, Error]
        }
        Call::GetNominals => &[Instantiated, Event, Continuous, Terminated, Error],
        // An input: before initialization, at events and between them (continuous).
        Call::SetInput => &[Instantiated, Initialization, Event, Continuous],
        // A tunable parameter, an Integer: not in continuous-time mode.
        Call::SetTunable | Call::SetInteger => &[Instantiated, Initialization, Event],
        // A Co-Simulation function: never in a Model Exchange state.
        Call::DoStep => &[],
        Call::Terminate => &[Event, Continuous],
        // Every state (the oracle has no fatal one).
        Call::Reset | Call::GetFmuState | Call::SetFmuState => std::slice::from_ref(&s),
    };
    if !allowed.contains(&s) {
        return None;
    }
    Some(match call {
        Call::EnterInitializationMode => Initialization,
        Call::ExitInitializationMode | Call::EnterEventMode => Event,
        Call::EnterContinuousTimeMode => Continuous,
        Call::Terminate => Terminated,
        Call::Reset => Instantiated,
        _ => s,
    })
}

/// xorshift64*: a reproducible sequence.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 33) as usize % n
    }
}

/// Makes one call on the instance; the status.
fn make(
    call: Call,
    fmu: &Fmu,
    inst: &mut Instance<'_>,
    saved: &mut *mut std::ffi::c_void,
    rng: &mut Rng,
) -> Fmi2Status {
    let f = me(fmu);
    let c = inst.component;
    let info = &fmu.info;
    let status = |r: Result<(), fmi2_host::CallError>| r.err().map_or(Fmi2Status::Ok, |e| e.status);
    let mut x = [0.0; NX];
    // Moderate states, so that the dynamics always answer.
    let states: [f64; NX] = std::array::from_fn(|_| rng.below(200) as f64 / 100.0 - 1.0);
    unsafe {
        match call {
            Call::SetupExperiment => status(inst.setup_experiment(0.0, None)),
            Call::EnterInitializationMode => status(inst.enter_initialization_mode()),
            Call::ExitInitializationMode => status(inst.exit_initialization_mode()),
            Call::EnterEventMode => (f.fmi2EnterEventMode)(c),
            Call::NewDiscreteStates => {
                let mut e = Fmi2EventInfo::default();
                (f.fmi2NewDiscreteStates)(c, &mut e)
            }
            Call::EnterContinuousTimeMode => (f.fmi2EnterContinuousTimeMode)(c),
            Call::CompletedIntegratorStep => {
                let (mut a, mut b) = (0, 0);
                (f.fmi2CompletedIntegratorStep)(c, 1, &mut a, &mut b)
            }
            Call::SetTime => (f.fmi2SetTime)(c, rng.below(1000) as f64 * 1e-3),
            Call::SetContinuousStates => (f.fmi2SetContinuousStates)(c, states.as_ptr(), NX),
            Call::GetDerivatives => (f.fmi2GetDerivatives)(c, x.as_mut_ptr(), NX),
            Call::GetEventIndicators => (f.fmi2GetEventIndicators)(c, x.as_mut_ptr(), 0),
            Call::GetContinuousStates => (f.fmi2GetContinuousStates)(c, x.as_mut_ptr(), NX),
            Call::GetNominals => (f.fmi2GetNominalsOfContinuousStates)(c, x.as_mut_ptr(), NX),
            Call::GetReal => status(inst.get_real(&info.vr3("q").unwrap(), &mut x[..3])),
            Call::SetInput => status(inst.set_real(&[info.vr("tau[1]").unwrap()], &[states[0]])),
            Call::SetTunable => status(inst.set_real(&[info.vr("fault[1].time").unwrap()], &[5.0])),
            Call::SetInteger => {
                status(inst.set_integer(&[info.vr("fault[1].kind").unwrap()], &[1]))
            }
            Call::DoStep => status(inst.do_step(0.0, 1e-3)),
            Call::Terminate => status(inst.terminate()),
            Call::Reset => status(inst.reset()),
            Call::GetFmuState => (inst.f().fmi2GetFMUstate)(c, saved),
            Call::SetFmuState => (inst.f().fmi2SetFMUstate)(c, *saved),
        }
    }
}

#[test]
fn the_model_exchange_state_machine_follows_the_standards_table() {
    let fmu = plant();
    let mut seen = [[0usize; 2]; CALLS.len()];
    for seed in 1..=40u64 {
        let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
        let mut inst = me_instance(fmu);
        let mut state = S::Instantiated;
        let mut saved: *mut std::ffi::c_void = null_mut();
        let mut saved_state: Option<S> = None;
        for step in 0..300 {
            // Seven calls in eight are among those the oracle allows in the current
            // state (a reset only out of the error state), so that the walk reaches every
            // mode instead of falling into the error state at once.
            let allowed: Vec<usize> = (0..CALLS.len())
                .filter(|&k| oracle(CALLS[k], state).is_some())
                .filter(|&k| state == S::Error || !matches!(CALLS[k], Call::Reset))
                .collect();
            let k = if rng.below(8) != 0 && !allowed.is_empty() {
                allowed[rng.below(allowed.len())]
            } else {
                rng.below(CALLS.len())
            };
            let call = CALLS[k];
            // Restoring needs a state taken first.
            if matches!(call, Call::SetFmuState) && saved_state.is_none() {
                continue;
            }
            let expected = oracle(call, state);
            let got = make(call, fmu, &mut inst, &mut saved, &mut rng);
            let want = if expected.is_some() {
                Fmi2Status::Ok
            } else {
                Fmi2Status::Error
            };
            assert_eq!(
                got,
                want,
                "seed {seed}, call {step}: {call:?} in {state:?}: {}",
                inst.log.messages().last().cloned().unwrap_or_default()
            );
            seen[k][expected.is_some() as usize] += 1;
            state = match (call, expected) {
                (_, None) => S::Error,
                (Call::GetFmuState, Some(s)) => {
                    saved_state = Some(s);
                    s
                }
                (Call::SetFmuState, Some(_)) => saved_state.expect("a state was taken"),
                (_, Some(s)) => s,
            };
        }
        if !saved.is_null() {
            unsafe { (inst.f().fmi2FreeFMUstate)(inst.component, &mut saved) };
        }
    }
    // Every call was made where it is allowed and where it is not (but fmi2DoStep,
    // never allowed in Model Exchange, and Reset and the FMU state functions, allowed
    // everywhere but in the fatal state).
    for (k, [refused, allowed]) in seen.iter().enumerate() {
        let call = CALLS[k];
        let everywhere = matches!(call, Call::Reset | Call::GetFmuState | Call::SetFmuState);
        assert!(
            *allowed > 0 || matches!(call, Call::DoStep),
            "{call:?} never allowed: {seen:?}"
        );
        assert!(*refused > 0 || everywhere, "{call:?} never refused");
    }
}

#[test]
fn bad_arguments_are_refused_naming_what_was_wrong() {
    let fmu = plant();
    let f = me(fmu);
    let cases: [(&str, &dyn Fn(*mut std::ffi::c_void) -> Fmi2Status); 7] = [
        (
            "fmi2SetContinuousStates: nx = 5, the model has 6",
            &|c| unsafe { (f.fmi2SetContinuousStates)(c, [0.0; NX].as_ptr(), 5) },
        ),
        ("fmi2GetDerivatives: nx = 7, the model has 6", &|c| unsafe {
            (f.fmi2GetDerivatives)(c, [0.0; 7].as_mut_ptr(), 7)
        }),
        (
            "fmi2GetEventIndicators: ni = 1, the model has 0 event indicators",
            &|c| unsafe { (f.fmi2GetEventIndicators)(c, [0.0; 1].as_mut_ptr(), 1) },
        ),
        (
            "fmi2GetContinuousStates: x is null but nx > 0",
            &|c| unsafe { (f.fmi2GetContinuousStates)(c, null_mut(), NX) },
        ),
        (
            "fmi2SetContinuousStates: continuous state 4 = NaN is not finite",
            &|c| unsafe {
                let mut x = [0.0; NX];
                x[3] = f64::NAN;
                (f.fmi2SetContinuousStates)(c, x.as_ptr(), NX)
            },
        ),
        (
            "fmi2SetTime: time inf is not a finite time at or after startTime 0",
            &|c| unsafe { (f.fmi2SetTime)(c, f64::INFINITY) },
        ),
        (
            "fmi2CompletedIntegratorStep: enterEventMode or terminateSimulation is null",
            &|c| unsafe { (f.fmi2CompletedIntegratorStep)(c, 1, null_mut(), null_mut()) },
        ),
    ];
    for (message, call) in cases {
        let mut inst = me_instance(fmu);
        inst.setup_experiment(0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        unsafe {
            assert_eq!(
                (f.fmi2EnterContinuousTimeMode)(inst.component),
                Fmi2Status::Ok
            )
        };
        assert_eq!(call(inst.component), Fmi2Status::Error, "{message}");
        let log = inst.log.messages();
        assert!(
            log.iter().any(|l| l.contains(message)),
            "{message}: {log:?}"
        );
        // The error state: only what the standard allows there.
        unsafe { assert_eq!((f.fmi2EnterEventMode)(inst.component), Fmi2Status::Error) };
    }
    // A null event info, and an FMU state of the Model Exchange instance given to a
    // Co-Simulation one.
    let mut inst = me_instance(fmu);
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(
        unsafe { (f.fmi2NewDiscreteStates)(inst.component, null_mut()) },
        Fmi2Status::Error
    );
    assert!(inst
        .log
        .messages()
        .iter()
        .any(|l| l.contains("fmi2NewDiscreteStates: fmi2eventInfo is null")));
    let mut inst = me_instance(fmu);
    let state = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&state).unwrap();
    let mut cs = fmu.instantiate("cs", false).unwrap();
    let err = cs.deserialize_fmu_state(&bytes).unwrap_err();
    assert!(
        err.log.iter().any(|l| l.contains(
            "the FMU state was taken from a Model Exchange instance; this instance runs Co-Simulation"
        )),
        "{err}"
    );
    inst.free_fmu_state(state).unwrap();
}
