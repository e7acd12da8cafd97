//! Puma560.fmu driven through its C ABI, as an importer sees it: the packaged
//! archive is unzipped, its binary dlopened and every call goes through the
//! exported `fmi2*` symbols ([`fmi2_host`]).
//!
//! What the FMU computes is compared with the physics crate's own
//! `puma560::Plant::step`, which is the same code: the results agree to the bit in
//! practice, and are asserted to agree within 1e-12 (relative to max(1, |x|)) so
//! that a different libm inlining in the test's debug build cannot break them.
//! Results of the same binary (state restore, instances side by side) must be
//! bit-identical.

use fmi2_export::ffi::{Fmi2CallbackFunctions, Fmi2CallbackLogger, Fmi2Status};
use fmi2_host::{CallError, Fmu, Instance, FUNCTION_NAMES};
use puma560::{FaultScenario, Plant, State, Vec3};
use std::collections::BTreeSet;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

const H: f64 = 1e-3;
/// fmi2StatusKind.
const DO_STEP_STATUS: c_int = 0;
const PENDING_STATUS: c_int = 1;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

// ---------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------

/// Builds and packages the FMUs once per test process, then unzips and loads
/// Puma560.fmu into a fresh folder (removed when the `Fmu` is dropped).
fn load() -> Fmu {
    fmu_build::ensure_packaged();
    let path = fmu_build::fmu_path(&fmu_build::PUMA560);
    Fmu::load(&path).unwrap_or_else(|e| panic!("loading {}: {e}", path.display()))
}

fn vr(fmu: &Fmu, name: &str) -> u32 {
    fmu.info.vr(name).unwrap()
}

fn vr3(fmu: &Fmu, name: &str) -> [u32; 3] {
    fmu.info.vr3(name).unwrap()
}

fn get3(inst: &mut Instance<'_>, vrs: [u32; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    inst.get_real(&vrs, &mut out).unwrap();
    out
}

fn set3(inst: &mut Instance<'_>, vrs: [u32; 3], values: [f64; 3]) {
    inst.set_real(&vrs, &values).unwrap();
}

/// Instantiated, experiment set up at t = 0, initialized with the start values.
fn initialized<'a>(fmu: &'a Fmu, name: &str) -> Instance<'a> {
    let mut inst = fmu.instantiate(name, false).unwrap();
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

/// The torque input of the documented reference experiment.
fn tau_of(t: f64) -> [f64; 3] {
    study::reference::Signal::Sine.tau(t)
}

fn v3(x: [f64; 3]) -> Vec3 {
    Vec3::from(x)
}

fn a3(x: &Vec3) -> [f64; 3] {
    [x[0], x[1], x[2]]
}

/// |a - b| <= 1e-12 max(1, |b|) elementwise.
#[track_caller]
fn assert_close(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= 1e-12 * y.abs().max(1.0),
            "{what}[{i}]: FMU {x:e} vs reference {y:e}"
        );
    }
}

#[track_caller]
fn assert_bits(a: &[f64], b: &[f64], what: &str) {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(a), bits(b), "{what}: {a:?} vs {b:?} not bit-identical");
}

/// Asserts a failed call returned fmi2Error and that one logged message mentions
/// every needle.
#[track_caller]
fn assert_error(result: Result<(), CallError>, needles: &[&str]) {
    let e = result.expect_err("the call must fail");
    assert_eq!(e.status, Fmi2Status::Error, "{e}");
    assert_logged(&e.log, needles);
}

#[track_caller]
fn assert_logged(log: &[String], needles: &[&str]) {
    assert!(
        log.iter().any(|m| needles.iter().all(|n| m.contains(n))),
        "no logged message contains all of {needles:?}; log: {log:#?}"
    );
}

/// Asserts a raw status is fmi2Error and that the instance logged a message with
/// every needle; clears the log.
#[track_caller]
fn assert_raw_error(inst: &Instance<'_>, status: Fmi2Status, needles: &[&str]) {
    assert_eq!(status, Fmi2Status::Error, "log: {:?}", inst.log.messages());
    assert_logged(&inst.log.messages(), needles);
    inst.log.clear();
}

// A logger of our own for the raw fmi2Instantiate calls: it records the
// environment pointer it is handed back, so we can check it is ours.
struct Logged {
    environment: usize,
    instance: String,
    status: c_int,
    category: String,
    message: String,
}

static RAW_LOG: Mutex<Vec<Logged>> = Mutex::new(Vec::new());

/// Distinct componentEnvironment pointers, one per test that uses [`raw_logger`]
/// (statics, so that no two tests can ever share an address).
static MARKER_NULL_ARGUMENTS: u64 = 0x1111;
static MARKER_ENVIRONMENT: u64 = 0x2222;

unsafe extern "C" fn raw_logger(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            "<NULL>".to_string()
        } else {
            CStr::from_ptr(p).to_string_lossy().into_owned()
        }
    };
    RAW_LOG.lock().unwrap().push(Logged {
        environment: env as usize,
        instance: text(instance),
        status,
        category: text(category),
        message: text(message),
    });
}

/// Callbacks with [`raw_logger`] and `environment` as componentEnvironment.
fn raw_callbacks(environment: *mut c_void) -> Fmi2CallbackFunctions {
    Fmi2CallbackFunctions {
        // SAFETY: as in the master: a callee with the fixed arguments of the variadic
        // logger type may be called through it on the C ABIs we target.
        logger: Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(
                    *mut c_void,
                    *const c_char,
                    c_int,
                    *const c_char,
                    *const c_char,
                ),
                Fmi2CallbackLogger,
            >(raw_logger)
        }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: environment,
    }
}

/// Messages [`raw_logger`] received with this environment pointer.
fn raw_messages(environment: *mut c_void) -> Vec<String> {
    RAW_LOG
        .lock()
        .unwrap()
        .iter()
        .filter(|l| l.environment == environment as usize)
        .map(|l| format!("{}: {}", l.category, l.message))
        .collect()
}

/// fmi2GetFMUstate into a fresh pointer.
fn get_state(inst: &Instance<'_>) -> *mut c_void {
    let mut s = null_mut();
    let st = unsafe { (inst.f().fmi2GetFMUstate)(inst.component, &mut s) };
    assert_eq!(st, Fmi2Status::Ok, "{:?}", inst.log.messages());
    assert!(!s.is_null());
    s
}

fn free_state(inst: &Instance<'_>, mut s: *mut c_void) {
    let st = unsafe { (inst.f().fmi2FreeFMUstate)(inst.component, &mut s) };
    assert_eq!(st, Fmi2Status::Ok);
    assert!(s.is_null(), "fmi2FreeFMUstate sets the pointer to NULL");
}

fn serialize(inst: &Instance<'_>, s: *mut c_void) -> Vec<u8> {
    let f = inst.f();
    let mut size = 0usize;
    let st = unsafe { (f.fmi2SerializedFMUstateSize)(inst.component, s, &mut size) };
    assert_eq!(st, Fmi2Status::Ok);
    let mut bytes = vec![0u8; size];
    let st = unsafe {
        (f.fmi2SerializeFMUstate)(inst.component, s, bytes.as_mut_ptr() as *mut c_char, size)
    };
    assert_eq!(st, Fmi2Status::Ok, "{:?}", inst.log.messages());
    bytes
}

fn deserialize(inst: &Instance<'_>, bytes: &[u8]) -> (Fmi2Status, *mut c_void) {
    let mut s = null_mut();
    let st = unsafe {
        (inst.f().fmi2DeSerializeFMUstate)(
            inst.component,
            bytes.as_ptr() as *const c_char,
            bytes.len(),
            &mut s,
        )
    };
    (st, s)
}

/// Steps `n` times by H from `t0` with the sine input; returns the time reached
/// and every output after each step.
fn run_sine(inst: &mut Instance<'_>, t0: f64, n: usize) -> (f64, Vec<f64>) {
    let fmu = inst.fmu;
    let (tau, outs) = (vr3(fmu, "tau"), outputs(fmu));
    let mut trace = Vec::new();
    let mut t = t0;
    for k in 0..n {
        let tk = t0 + k as f64 * H;
        set3(inst, tau, tau_of(tk));
        inst.do_step(tk, H).unwrap();
        t = t0 + (k + 1) as f64 * H;
        let mut y = vec![0.0; outs.len()];
        inst.get_real(&outs, &mut y).unwrap();
        trace.extend(y);
    }
    (t, trace)
}

/// Value references of all outputs q, qd, qdd, tau_actual.
fn outputs(fmu: &Fmu) -> Vec<u32> {
    ["q", "qd", "qdd", "tau_actual"]
        .iter()
        .flat_map(|n| vr3(fmu, n))
        .collect()
}

// ---------------------------------------------------------------------------
// Legal runs compared with the physics crate
// ---------------------------------------------------------------------------

#[test]
fn full_legal_run_matches_the_physics_crate() {
    let fmu = load();
    let (tau, q, qd, qdd, tau_actual) = (
        vr3(&fmu, "tau"),
        vr3(&fmu, "q"),
        vr3(&fmu, "qd"),
        vr3(&fmu, "qdd"),
        vr3(&fmu, "tau_actual"),
    );
    let q0 = [0.1, -0.2, 0.3];
    let mut inst = fmu.instantiate("full run", false).unwrap();
    inst.set_by_name("fault_scenario", "paper1").unwrap();
    for (i, x) in q0.iter().enumerate() {
        inst.set_by_name(&format!("q0[{}]", i + 1), &x.to_string())
            .unwrap();
    }
    inst.set_by_name("max_step", "0.001").unwrap();
    inst.setup_experiment(0.0, Some(30.0)).unwrap();
    inst.enter_initialization_mode().unwrap();
    // During initialization the outputs follow the parameters already.
    assert_eq!(get3(&mut inst, q), q0);
    inst.exit_initialization_mode().unwrap();

    let plant = Plant::new(true, FaultScenario::Paper1);
    let mut s = State::new(v3(q0), Vec3::zeros());
    assert_eq!(get3(&mut inst, q), q0);
    assert_eq!(get3(&mut inst, qd), [0.0; 3]);
    let (a0, _) = plant.acceleration(0.0, &s, &Vec3::zeros()).unwrap();
    assert_close(&get3(&mut inst, qdd), &a3(&a0), "qdd at t = 0, tau = 0");

    let mut t = 0.0;
    let mut last_tau = [0.0; 3];
    for k in 0..1000 {
        t = k as f64 * H;
        last_tau = tau_of(t);
        set3(&mut inst, tau, last_tau);
        inst.do_step(t, H).unwrap();
        s = plant.step(t, &s, &v3(last_tau), H, 1e-3).unwrap();
    }
    t += H;
    assert_close(&get3(&mut inst, q), &a3(&s.q), "q after 1000 steps");
    assert_close(&get3(&mut inst, qd), &a3(&s.qd), "qd after 1000 steps");
    let (acc, act) = plant.acceleration(t, &s, &v3(last_tau)).unwrap();
    assert_close(&get3(&mut inst, qdd), &a3(&acc), "qdd after 1000 steps");
    assert_close(&get3(&mut inst, tau_actual), &a3(&act), "tau_actual");
    assert_eq!(
        get3(&mut inst, tau_actual),
        last_tau,
        "no fault before 10 s"
    );

    // Direct feedthrough: a new tau changes qdd and tau_actual without a step.
    let new_tau = [50.0, -20.0, 7.5];
    set3(&mut inst, tau, new_tau);
    let (acc2, act2) = plant.acceleration(t, &s, &v3(new_tau)).unwrap();
    let got = get3(&mut inst, qdd);
    assert_close(&got, &a3(&acc2), "qdd after setting tau, no step");
    assert!(got != a3(&acc), "qdd must respond to tau");
    assert_eq!(get3(&mut inst, tau_actual), a3(&act2));
    assert_eq!(get3(&mut inst, tau_actual), new_tau);
    // ... and the state outputs do not.
    assert_close(&get3(&mut inst, q), &a3(&s.q), "q is not changed by tau");

    inst.terminate().unwrap();
    // Outputs can still be read after fmi2Terminate.
    assert_close(&get3(&mut inst, q), &a3(&s.q), "q after terminate");
    drop(inst); // fmi2FreeInstance
}

#[test]
fn paper1_fault_adds_12_nm_on_joint_1_from_10_s() {
    let fmu = load();
    let (tau, tau_actual, q) = (vr3(&fmu, "tau"), vr3(&fmu, "tau_actual"), vr3(&fmu, "q"));
    let mut inst = fmu.instantiate("paper1", false).unwrap();
    inst.set_by_name("fault_scenario", "paper1").unwrap();
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let plant = Plant::new(true, FaultScenario::Paper1);
    let mut s = State::default();
    let u = [5.0, 60.0, 10.0];
    set3(&mut inst, tau, u);
    // Big communication steps: 500 internal substeps each.
    let h = 0.5;
    for k in 0..21 {
        let t = k as f64 * h;
        let act = get3(&mut inst, tau_actual);
        if t < 10.0 {
            assert_eq!(act, u, "t = {t}: no fault yet");
        } else {
            assert_eq!(act, [u[0] + 12.0, u[1], u[2]], "t = {t}: paper1 fault");
        }
        inst.do_step(t, h).unwrap();
        s = plant.step(t, &s, &v3(u), h, 1e-3).unwrap();
    }
    assert_close(&get3(&mut inst, q), &a3(&s.q), "q at 10.5 s");
    let act = get3(&mut inst, tau_actual);
    assert_eq!(act, [u[0] + 12.0, u[1], u[2]]);
    // Feedthrough with the fault on: tau_actual = tau + 12 for a new tau, no step.
    set3(&mut inst, tau, [-3.0, 1.0, 2.0]);
    assert_eq!(get3(&mut inst, tau_actual), [9.0, 1.0, 2.0]);
}

#[test]
fn custom_bias_fault_on_joint_2() {
    let fmu = load();
    let (tau, tau_actual) = (vr3(&fmu, "tau"), vr3(&fmu, "tau_actual"));
    let mut inst = fmu.instantiate("custom", false).unwrap();
    inst.set_by_name("fault_scenario", "custom").unwrap();
    inst.set_by_name("fault[2].kind", "bias").unwrap();
    inst.set_by_name("fault[2].time", "0.25").unwrap();
    inst.set_by_name("fault[2].value", "3").unwrap();
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    set3(&mut inst, tau, [1.0, 2.0, 3.0]);
    assert_eq!(get3(&mut inst, tau_actual), [1.0, 2.0, 3.0]);
    inst.do_step(0.0, 0.5).unwrap();
    assert_eq!(get3(&mut inst, tau_actual), [1.0, 5.0, 3.0]);
}

#[test]
fn steps_that_are_not_a_multiple_of_max_step() {
    let fmu = load();
    let (tau, q, qd) = (vr3(&fmu, "tau"), vr3(&fmu, "q"), vr3(&fmu, "qd"));
    let plant = Plant::new(true, FaultScenario::None);
    let h = 2.5e-3;
    let mut inst = initialized(&fmu, "h = 2.5 ms");
    let mut s = State::default();
    for k in 0..400 {
        let t = k as f64 * h;
        set3(&mut inst, tau, tau_of(t));
        inst.do_step(t, h).unwrap();
        // ceil(2.5 ms / 1 ms) = 3 equal substeps inside Plant::step.
        s = plant.step(t, &s, &v3(tau_of(t)), h, 1e-3).unwrap();
    }
    let (q_fmu, qd_fmu) = (get3(&mut inst, q), get3(&mut inst, qd));
    assert_close(&q_fmu, &a3(&s.q), "q at 1 s, h = 2.5 ms");
    assert_close(&qd_fmu, &a3(&s.qd), "qd at 1 s, h = 2.5 ms");

    // The substeps are smaller than max_step: a finer run agrees to RK4 accuracy
    // (the input is held per communication step, so use the same holds).
    let mut fine = State::default();
    for k in 0..400 {
        let t = k as f64 * h;
        for j in 0..5 {
            fine = plant
                .step(t + j as f64 * 0.5e-3, &fine, &v3(tau_of(t)), 0.5e-3, 1e-3)
                .unwrap();
        }
    }
    for (i, (x, y)) in q_fmu.iter().zip(fine.q.iter()).enumerate() {
        assert!((x - y).abs() < 1e-8, "q[{i}] {x} vs fine {y}");
    }
}

#[test]
fn variable_step_sizes_and_accumulated_time() {
    let fmu = load();
    let (tau, q, qd) = (vr3(&fmu, "tau"), vr3(&fmu, "q"), vr3(&fmu, "qd"));
    let plant = Plant::new(true, FaultScenario::None);
    let mut inst = initialized(&fmu, "variable steps");
    let mut s = State::default();
    let sizes = [1e-3, 2.5e-3, 1e-4, 7e-3, 3.3e-3, 0.05, 1e-6];
    // A master that accumulates t += h, drifting by ulps: accepted.
    let mut t = 0.0;
    for k in 0..70 {
        let h = sizes[k % sizes.len()];
        set3(&mut inst, tau, tau_of(t));
        inst.do_step(t, h).unwrap();
        s = plant.step(t, &s, &v3(tau_of(t)), h, 1e-3).unwrap();
        t += h;
    }
    assert_close(&get3(&mut inst, q), &a3(&s.q), "q after variable steps");
    assert_close(&get3(&mut inst, qd), &a3(&s.qd), "qd after variable steps");
    let mut last = 0.0;
    let st =
        unsafe { (inst.f().fmi2GetRealStatus)(inst.component, LAST_SUCCESSFUL_TIME, &mut last) };
    assert_eq!(st, Fmi2Status::Ok);
    assert!(
        (last - t).abs() <= 1e-12,
        "last successful time {last} vs {t}"
    );
    // A communication point a few ulps off the FMU's time is accepted too.
    inst.do_step(t + 4.0 * f64::EPSILON * t, 1e-3).unwrap();
}

#[test]
fn reference_experiment_matches_the_fmu() {
    // The first 0.5 s of the documented reference (`reference-plant`), through the ABI.
    let fmu = load();
    let experiment = study::reference::Experiment {
        stop: 0.5,
        ..Default::default()
    };
    let rows = experiment.run().unwrap();
    let (tau, q, qd) = (vr3(&fmu, "tau"), vr3(&fmu, "q"), vr3(&fmu, "qd"));
    let mut inst = fmu.instantiate("reference", false).unwrap();
    inst.set_by_name("fault_scenario", "paper1").unwrap();
    inst.setup_experiment(0.0, Some(experiment.stop)).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    for k in 0..experiment.steps() {
        let (t, next) = (experiment.time(k), experiment.time(k + 1));
        set3(&mut inst, tau, experiment.signal.tau(t));
        inst.do_step(t, next - t).unwrap();
        let row = &rows[k + 1];
        assert_eq!(row.time, next);
        assert_close(&get3(&mut inst, q), &row.q, "q");
        assert_close(&get3(&mut inst, qd), &row.qd, "qd");
    }
}

// ---------------------------------------------------------------------------
// Calls out of order and bad arguments
// ---------------------------------------------------------------------------

#[test]
fn do_step_before_initialization() {
    let fmu = load();
    let mut inst = fmu.instantiate("early step", false).unwrap();
    assert_error(inst.do_step(0.0, H), &["fmi2DoStep", "instantiated"]);
    let mut inst = fmu.instantiate("step in init", false).unwrap();
    inst.enter_initialization_mode().unwrap();
    assert_error(inst.do_step(0.0, H), &["fmi2DoStep", "initialization mode"]);
}

#[test]
fn exit_initialization_before_enter() {
    let fmu = load();
    let mut inst = fmu.instantiate("exit first", false).unwrap();
    assert_error(
        inst.exit_initialization_mode(),
        &["fmi2ExitInitializationMode", "instantiated"],
    );
    let mut inst = initialized(&fmu, "enter twice");
    assert_error(
        inst.enter_initialization_mode(),
        &["fmi2EnterInitializationMode", "step complete"],
    );
}

#[test]
fn setup_experiment_after_initialization() {
    let fmu = load();
    let mut inst = initialized(&fmu, "late setup");
    assert_error(
        inst.setup_experiment(0.0, None),
        &["fmi2SetupExperiment", "step complete"],
    );
    let inst = fmu.instantiate("bad setup", false).unwrap();
    let st = unsafe { (inst.f().fmi2SetupExperiment)(inst.component, 0, 0.0, 1.0, 1, 0.5) };
    assert_raw_error(&inst, st, &["fmi2SetupExperiment", "stopTime"]);
    let inst = fmu.instantiate("bad tolerance", false).unwrap();
    let st = unsafe { (inst.f().fmi2SetupExperiment)(inst.component, 1, -1.0, 0.0, 0, 0.0) };
    assert_raw_error(&inst, st, &["fmi2SetupExperiment", "tolerance"]);
}

#[test]
fn get_real_in_the_instantiated_state() {
    let fmu = load();
    let mut inst = fmu.instantiate("early get", false).unwrap();
    let mut y = [0.0];
    assert_error(
        inst.get_real(&[vr(&fmu, "q[1]")], &mut y),
        &["fmi2GetReal", "instantiated"],
    );
}

#[test]
fn fixed_parameter_after_initialization() {
    let fmu = load();
    let mut inst = initialized(&fmu, "late parameter");
    assert_error(
        inst.set_real(&[vr(&fmu, "q0[1]")], &[0.5]),
        &["fmi2SetReal", "q0[1]", "step complete"],
    );
    let mut inst = initialized(&fmu, "late enumeration");
    assert_error(
        inst.set_integer(&[vr(&fmu, "fault_scenario")], &[2]),
        &["fmi2SetInteger", "fault_scenario"],
    );
    let mut inst = initialized(&fmu, "late boolean");
    assert_error(
        inst.set_boolean(&[vr(&fmu, "uncertainty")], &[false]),
        &["fmi2SetBoolean", "uncertainty"],
    );
    // Fixed parameters may still be set in initialization mode.
    let mut inst = fmu.instantiate("init parameter", false).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_real(&[vr(&fmu, "q0[1]")], &[0.5]).unwrap();
    assert_eq!(get3(&mut inst, vr3(&fmu, "q"))[0], 0.5);
}

#[test]
fn setting_an_output_is_refused() {
    let fmu = load();
    let mut inst = fmu.instantiate("set output", false).unwrap();
    assert_error(
        inst.set_real(&[vr(&fmu, "q[1]")], &[1.0]),
        &["fmi2SetReal", "q[1]"],
    );
    let mut inst = initialized(&fmu, "set output later");
    assert_error(
        inst.set_real(&[vr(&fmu, "qdd[2]")], &[1.0]),
        &["fmi2SetReal", "qdd[2]"],
    );
}

#[test]
fn refused_set_changes_nothing() {
    let fmu = load();
    let tau = vr3(&fmu, "tau");
    let mut inst = initialized(&fmu, "atomic set");
    set3(&mut inst, tau, [1.0, 2.0, 3.0]);
    assert_error(
        inst.set_real(&[tau[0], tau[1], tau[2]], &[9.0, 9.0, f64::NAN]),
        &["tau[3]", "not a finite number"],
    );
    let mut saved = [0.0; 3];
    let st = unsafe { (inst.f().fmi2GetReal)(inst.component, tau.as_ptr(), 3, saved.as_mut_ptr()) };
    assert_eq!(
        st,
        Fmi2Status::Ok,
        "fmi2GetReal is allowed in the error state"
    );
    assert_eq!(saved, [1.0, 2.0, 3.0]);
}

#[test]
fn communication_point_mismatch() {
    let fmu = load();
    let mut inst = initialized(&fmu, "mismatch");
    inst.do_step(0.0, H).unwrap();
    assert_error(
        inst.do_step(0.5, H),
        &["fmi2DoStep", "currentCommunicationPoint", "does not match"],
    );
    let mut inst = initialized(&fmu, "repeat");
    inst.do_step(0.0, H).unwrap();
    assert_error(inst.do_step(0.0, H), &["currentCommunicationPoint"]);
    let mut inst = initialized(&fmu, "nan point");
    assert_error(
        inst.do_step(f64::NAN, H),
        &["currentCommunicationPoint", "not finite"],
    );
}

#[test]
fn bad_step_sizes() {
    let fmu = load();
    for h in [-1e-3, 0.0, f64::NAN, f64::INFINITY] {
        let mut inst = initialized(&fmu, "bad step");
        assert_error(
            inst.do_step(0.0, h),
            &["fmi2DoStep", "communicationStepSize", "positive finite"],
        );
    }
    let mut inst = fmu.instantiate("past stop", false).unwrap();
    inst.setup_experiment(0.0, Some(0.01)).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.do_step(0.0, 0.01).unwrap();
    assert_error(inst.do_step(0.01, 0.01), &["fmi2DoStep", "stopTime"]);
}

#[test]
fn non_finite_input_values() {
    let fmu = load();
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut inst = initialized(&fmu, "nan input");
        assert_error(
            inst.set_real(&[vr(&fmu, "tau[2]")], &[x]),
            &["fmi2SetReal", "tau[2]", "not a finite number"],
        );
    }
    let mut inst = fmu.instantiate("negative range", false).unwrap();
    assert_error(
        inst.set_real(&[vr(&fmu, "max_step")], &[-1.0]),
        &["max_step", "range"],
    );
    let mut inst = fmu.instantiate("zero max_step", false).unwrap();
    inst.set_real(&[vr(&fmu, "max_step")], &[0.0]).unwrap();
    inst.enter_initialization_mode().unwrap();
    assert_error(inst.exit_initialization_mode(), &["max_step"]);
}

#[test]
fn unknown_value_references_and_wrong_types() {
    let fmu = load();
    let mut inst = initialized(&fmu, "unknown vr");
    let mut y = [0.0];
    assert_error(
        inst.get_real(&[999], &mut y),
        &["fmi2GetReal", "value reference 999"],
    );
    let mut inst = initialized(&fmu, "unknown vr set");
    assert_error(inst.set_real(&[32], &[1.0]), &["fmi2SetReal", "32"]);
    // qdd[1] is a Real: as an Integer or Boolean it does not exist.
    let qdd1 = vr(&fmu, "qdd[1]");
    let mut inst = initialized(&fmu, "wrong type int");
    let mut i = [0];
    assert_error(
        inst.get_integer(&[qdd1], &mut i),
        &["fmi2GetInteger", &format!("value reference {qdd1}")],
    );
    let mut inst = initialized(&fmu, "wrong type bool");
    let mut b = [false];
    assert_error(
        inst.get_boolean(&[qdd1], &mut b),
        &["fmi2GetBoolean", &format!("value reference {qdd1}")],
    );
    // No String variables at all.
    let inst = initialized(&fmu, "strings");
    let mut s: [*const c_char; 1] = [null()];
    let st =
        unsafe { (inst.f().fmi2GetString)(inst.component, [0u32].as_ptr(), 1, s.as_mut_ptr()) };
    assert_raw_error(&inst, st, &["fmi2GetString", "String"]);
}

#[test]
fn null_pointers_with_elements_are_refused() {
    let fmu = load();
    let vr0 = [vr(&fmu, "tau[1]")];
    let mut y = [0.0];
    let mut n = [0 as c_int];
    type Call = fn(&Instance<'_>, *const u32, *mut f64, *mut c_int) -> Fmi2Status;
    let calls: [(&str, Call); 8] = [
        ("fmi2GetReal", |i, v, r, _| unsafe {
            (i.f().fmi2GetReal)(i.component, v, 1, r)
        }),
        ("fmi2SetReal", |i, v, r, _| unsafe {
            (i.f().fmi2SetReal)(i.component, v, 1, r)
        }),
        ("fmi2GetInteger", |i, v, _, n| unsafe {
            (i.f().fmi2GetInteger)(i.component, v, 1, n)
        }),
        ("fmi2SetInteger", |i, v, _, n| unsafe {
            (i.f().fmi2SetInteger)(i.component, v, 1, n)
        }),
        ("fmi2GetBoolean", |i, v, _, n| unsafe {
            (i.f().fmi2GetBoolean)(i.component, v, 1, n)
        }),
        ("fmi2SetBoolean", |i, v, _, n| unsafe {
            (i.f().fmi2SetBoolean)(i.component, v, 1, n)
        }),
        ("fmi2GetString", |i, v, _, _| unsafe {
            (i.f().fmi2GetString)(i.component, v, 1, null_mut())
        }),
        ("fmi2SetString", |i, v, _, _| unsafe {
            (i.f().fmi2SetString)(i.component, v, 1, null())
        }),
    ];
    for (name, call) in calls {
        // Null vr.
        let inst = initialized(&fmu, "null vr");
        let st = call(&inst, null(), y.as_mut_ptr(), n.as_mut_ptr());
        assert_raw_error(&inst, st, &[name, "null"]);
        // Null values (Real and Integer/Boolean families).
        if !name.contains("String") {
            let inst = initialized(&fmu, "null values");
            let st = call(&inst, vr0.as_ptr(), null_mut(), null_mut());
            assert_raw_error(&inst, st, &[name, "null"]);
        }
    }
    // Other pointer arguments.
    let inst = initialized(&fmu, "null status");
    let st =
        unsafe { (inst.f().fmi2GetRealStatus)(inst.component, LAST_SUCCESSFUL_TIME, null_mut()) };
    assert_raw_error(&inst, st, &["fmi2GetRealStatus", "null"]);
    let inst = initialized(&fmu, "null state");
    let st = unsafe { (inst.f().fmi2GetFMUstate)(inst.component, null_mut()) };
    assert_raw_error(&inst, st, &["fmi2GetFMUstate", "null"]);
    let inst = initialized(&fmu, "null set state");
    let st = unsafe { (inst.f().fmi2SetFMUstate)(inst.component, null_mut()) };
    assert_raw_error(&inst, st, &["fmi2SetFMUstate", "null"]);
    // A NULL or foreign component is refused without touching it.
    let f = &fmu.functions;
    assert_eq!(
        unsafe { (f.fmi2DoStep)(null_mut(), 0.0, H, 1) },
        Fmi2Status::Error
    );
    let mut junk = [0u64; 64];
    assert_eq!(
        unsafe { (f.fmi2Terminate)(junk.as_mut_ptr() as *mut c_void) },
        Fmi2Status::Error
    );
    unsafe { (f.fmi2FreeInstance)(null_mut()) };
}

#[test]
fn zero_elements_with_null_pointers_are_fine() {
    let fmu = load();
    let inst = initialized(&fmu, "nvr 0");
    let c = inst.component;
    let f = inst.f();
    unsafe {
        assert_eq!((f.fmi2GetReal)(c, null(), 0, null_mut()), Fmi2Status::Ok);
        assert_eq!((f.fmi2SetReal)(c, null(), 0, null()), Fmi2Status::Ok);
        assert_eq!((f.fmi2GetInteger)(c, null(), 0, null_mut()), Fmi2Status::Ok);
        assert_eq!((f.fmi2SetInteger)(c, null(), 0, null()), Fmi2Status::Ok);
        assert_eq!((f.fmi2GetBoolean)(c, null(), 0, null_mut()), Fmi2Status::Ok);
        assert_eq!((f.fmi2SetBoolean)(c, null(), 0, null()), Fmi2Status::Ok);
        assert_eq!((f.fmi2GetString)(c, null(), 0, null_mut()), Fmi2Status::Ok);
        assert_eq!((f.fmi2SetString)(c, null(), 0, null()), Fmi2Status::Ok);
        assert_eq!((f.fmi2SetDebugLogging)(c, 1, 0, null()), Fmi2Status::Ok);
        assert_eq!((f.fmi2DoStep)(c, 0.0, H, 1), Fmi2Status::Ok);
    }
    assert!(
        inst.log
            .messages()
            .iter()
            .all(|m| !m.contains("logStatusError")),
        "{:?}",
        inst.log.messages()
    );
}

#[test]
fn enumeration_values_out_of_range() {
    let fmu = load();
    let scenario = vr(&fmu, "fault_scenario");
    for x in [0, -1, 6, i32::MAX] {
        let mut inst = fmu.instantiate("bad enum", false).unwrap();
        assert_error(
            inst.set_integer(&[scenario], &[x]),
            &[
                "fmi2SetInteger",
                "fault_scenario",
                "not an item of FaultScenario",
            ],
        );
    }
    let mut inst = fmu.instantiate("bad kind", false).unwrap();
    assert_error(
        inst.set_integer(&[vr(&fmu, "fault[3].kind")], &[4]),
        &["fault[3].kind", "FaultKind"],
    );
    // Every declared item is accepted.
    for item in ["none", "paper1", "paper2", "custom", "paper2Loss"] {
        let mut inst = fmu.instantiate("good enum", false).unwrap();
        inst.set_by_name("fault_scenario", item).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        let mut got = [0];
        inst.get_integer(&[scenario], &mut got).unwrap();
        assert_eq!(got[0], fmu.info.enum_value("fault_scenario", item).unwrap());
    }
}

// ---------------------------------------------------------------------------
// fmi2Instantiate
// ---------------------------------------------------------------------------

#[test]
fn instantiate_refusals_are_logged() {
    let fmu = load();
    let guid = fmu.info.guid.clone();
    let uri = fmu.resource_uri();
    let refused = |name: &str, ty: c_int, g: &str, u: Option<&str>| match fmu
        .instantiate_with(name, ty, g, u, false)
    {
        Ok(_) => panic!("instantiate({name}, {ty}, {g}, {u:?}) must return NULL"),
        Err(e) => e,
    };
    let e = refused(
        "guid",
        1,
        "{00000000-0000-0000-0000-000000000000}",
        Some(&uri),
    );
    assert!(e.contains("fmi2Instantiate") && e.contains("GUID"), "{e}");
    // The GUID the binary checks is the one of the packaged modelDescription.xml.
    assert!(e.contains(&guid), "{e}");
    let e = refused("model exchange", 0, &guid, Some(&uri));
    assert!(e.contains("fmuType 0"), "{e}");
    let e = refused("", 1, &guid, Some(&uri));
    assert!(e.contains("instanceName"), "{e}");
    let e = refused("http", 1, &guid, Some("http://example.com/resources"));
    assert!(e.contains("not a file: URI"), "{e}");
    let e = refused("remote", 1, &guid, Some("file://elsewhere/resources"));
    assert!(e.contains("remote host"), "{e}");
    let e = refused("escape", 1, &guid, Some("file:///tmp/a%2"));
    assert!(e.contains("percent escape"), "{e}");

    // Accepted: percent-encoded spaces, the other file URI spellings, and NULL.
    for ok in [
        Some("file:///tmp/a%20b/resources"),
        Some("file:/tmp/a%20b/resources/"),
        Some("file://localhost/tmp/resources"),
        None,
    ] {
        fmu.instantiate_with("accepted", 1, &guid, ok, false)
            .unwrap_or_else(|e| panic!("{ok:?}: {e}"));
    }
}

#[test]
fn instantiate_with_null_arguments() {
    let fmu = load();
    let f = &fmu.functions;
    let guid = CString::new(fmu.info.guid.clone()).unwrap();
    let name = CString::new("raw").unwrap();
    let env = &MARKER_NULL_ARGUMENTS as *const u64 as *mut c_void;
    let callbacks = raw_callbacks(env);
    unsafe {
        // NULL instance name: refused with a logged reason.
        let c = (f.fmi2Instantiate)(null(), 1, guid.as_ptr(), null(), &callbacks, 0, 0);
        assert!(c.is_null());
        assert_logged(&raw_messages(env), &["fmi2Instantiate", "instanceName"]);
        // NULL GUID.
        let c = (f.fmi2Instantiate)(name.as_ptr(), 1, null(), null(), &callbacks, 0, 0);
        assert!(c.is_null());
        assert_logged(&raw_messages(env), &["fmi2Instantiate", "GUID"]);
        // NULL callbacks: NULL, nothing to log to.
        let c = (f.fmi2Instantiate)(name.as_ptr(), 1, guid.as_ptr(), null(), null(), 0, 0);
        assert!(c.is_null());
        // No logger function at all is tolerated.
        let mut silent = raw_callbacks(env);
        silent.logger = None;
        let c = (f.fmi2Instantiate)(name.as_ptr(), 1, guid.as_ptr(), null(), &silent, 0, 1);
        assert!(!c.is_null());
        assert_eq!((f.fmi2DoStep)(c, 0.0, H, 1), Fmi2Status::Error);
        (f.fmi2FreeInstance)(c);
    }
}

#[test]
fn logger_gets_the_component_environment() {
    let fmu = load();
    let f = &fmu.functions;
    let guid = CString::new(fmu.info.guid.clone()).unwrap();
    let name = CString::new("environment check").unwrap();
    let env = &MARKER_ENVIRONMENT as *const u64 as *mut c_void;
    let callbacks = raw_callbacks(env);
    unsafe {
        let c = (f.fmi2Instantiate)(name.as_ptr(), 1, guid.as_ptr(), null(), &callbacks, 0, 1);
        assert!(!c.is_null());
        assert_eq!((f.fmi2EnterInitializationMode)(c), Fmi2Status::Ok);
        assert_eq!((f.fmi2ExitInitializationMode)(c), Fmi2Status::Ok);
        assert_eq!((f.fmi2DoStep)(c, 1.0, H, 1), Fmi2Status::Error);
        (f.fmi2FreeInstance)(c);
    }
    let log = RAW_LOG.lock().unwrap();
    let ours: Vec<&Logged> = log
        .iter()
        .filter(|l| l.environment == env as usize)
        .collect();
    assert!(ours.len() >= 3, "calls, events and the error are logged");
    for l in &ours {
        assert_eq!(l.instance, "environment check");
        assert!(l.category.starts_with("log"), "category {}", l.category);
    }
    let error = ours
        .iter()
        .find(|l| l.category == "logStatusError")
        .expect("the error is logged");
    assert_eq!(error.status, Fmi2Status::Error as c_int);
    assert!(error.message.contains("fmi2DoStep"), "{}", error.message);
    assert!(
        ours.iter()
            .any(|l| l.category == "logEvents" && l.message.contains("initialized")),
        "logging on: the initialization summary is logged"
    );
    // No message from another instance reached our environment.
    assert!(log
        .iter()
        .filter(|l| l.instance == "environment check")
        .all(|l| l.environment == env as usize));
}

#[test]
fn debug_logging_categories() {
    let fmu = load();
    let inst = fmu.instantiate("debug logging", false).unwrap();
    let f = inst.f();
    let unknown = CString::new("logEverything").unwrap();
    let st = unsafe { (f.fmi2SetDebugLogging)(inst.component, 1, 1, [unknown.as_ptr()].as_ptr()) };
    assert_raw_error(&inst, st, &["fmi2SetDebugLogging", "logEverything"]);

    let inst = fmu.instantiate("null categories", false).unwrap();
    let st = unsafe { (inst.f().fmi2SetDebugLogging)(inst.component, 1, 2, null()) };
    assert_raw_error(&inst, st, &["fmi2SetDebugLogging", "null"]);

    let mut inst = fmu.instantiate("log calls", false).unwrap();
    inst.setup_experiment(0.0, None).unwrap();
    assert!(
        inst.log.messages().is_empty(),
        "calls are not logged by default"
    );
    let calls = CString::new("logCalls").unwrap();
    let st =
        unsafe { (inst.f().fmi2SetDebugLogging)(inst.component, 1, 1, [calls.as_ptr()].as_ptr()) };
    assert_eq!(st, Fmi2Status::Ok);
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.do_step(0.0, H).unwrap();
    let log = inst.log.messages();
    for call in [
        "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode",
        "fmi2DoStep",
    ] {
        assert!(
            log.contains(&format!("logCalls: {call}")),
            "{call} in {log:?}"
        );
    }
    assert!(
        !log.iter().any(|m| m.starts_with("logEvents")),
        "only logCalls was enabled: {log:?}"
    );
    // Off again.
    let st =
        unsafe { (inst.f().fmi2SetDebugLogging)(inst.component, 0, 1, [calls.as_ptr()].as_ptr()) };
    assert_eq!(st, Fmi2Status::Ok);
    inst.log.clear();
    inst.do_step(H, H).unwrap();
    assert!(inst.log.messages().is_empty(), "{:?}", inst.log.messages());
    // Errors are logged whatever the verbose categories say.
    assert_error(inst.do_step(0.0, H), &["logStatusError", "fmi2DoStep"]);
}

// ---------------------------------------------------------------------------
// Unsupported functions, status, discard
// ---------------------------------------------------------------------------

#[test]
fn unsupported_functions_return_error_with_a_message() {
    let fmu = load();
    let vrs = [vr(&fmu, "q[1]")];
    let order = [1 as c_int];
    let mut value = [0.0];
    let inst = initialized(&fmu, "directional");
    let st = unsafe {
        (inst.f().fmi2GetDirectionalDerivative)(
            inst.component,
            vrs.as_ptr(),
            1,
            [vr(&fmu, "tau[1]")].as_ptr(),
            1,
            [1.0].as_ptr(),
            value.as_mut_ptr(),
        )
    };
    assert_raw_error(
        &inst,
        st,
        &["fmi2GetDirectionalDerivative", "not supported"],
    );
    let inst = initialized(&fmu, "input derivatives");
    let st = unsafe {
        (inst.f().fmi2SetRealInputDerivatives)(
            inst.component,
            [vr(&fmu, "tau[1]")].as_ptr(),
            1,
            order.as_ptr(),
            [1.0].as_ptr(),
        )
    };
    assert_raw_error(&inst, st, &["fmi2SetRealInputDerivatives", "not supported"]);
    let inst = initialized(&fmu, "output derivatives");
    let st = unsafe {
        (inst.f().fmi2GetRealOutputDerivatives)(
            inst.component,
            vrs.as_ptr(),
            1,
            order.as_ptr(),
            value.as_mut_ptr(),
        )
    };
    assert_raw_error(
        &inst,
        st,
        &["fmi2GetRealOutputDerivatives", "not supported"],
    );
    let inst = initialized(&fmu, "cancel");
    let st = unsafe { (inst.f().fmi2CancelStep)(inst.component) };
    assert_raw_error(&inst, st, &["fmi2CancelStep"]);
    // The platform and version strings.
    unsafe {
        assert_eq!(
            CStr::from_ptr((fmu.functions.fmi2GetVersion)()).to_str(),
            Ok("2.0")
        );
        assert_eq!(
            CStr::from_ptr((fmu.functions.fmi2GetTypesPlatform)()).to_str(),
            Ok("default")
        );
    }
}

#[test]
fn status_kinds() {
    let fmu = load();
    let mut inst = initialized(&fmu, "status");
    inst.do_step(0.0, 0.25).unwrap();
    let (f, c) = (inst.f(), inst.component);
    let mut status = Fmi2Status::Fatal;
    let mut real = -1.0;
    let mut int = -1 as c_int;
    let mut boolean = -1 as c_int;
    let mut string: *const c_char = null();
    unsafe {
        // No asynchronous step is ever pending: those kinds have no answer.
        assert_eq!(
            (f.fmi2GetStatus)(c, DO_STEP_STATUS, &mut status),
            Fmi2Status::Discard
        );
        assert_eq!(
            (f.fmi2GetStatus)(c, PENDING_STATUS, &mut status),
            Fmi2Status::Discard
        );
        assert_eq!(
            (f.fmi2GetRealStatus)(c, LAST_SUCCESSFUL_TIME, &mut real),
            Fmi2Status::Ok
        );
        assert_eq!(real, 0.25);
        assert_eq!(
            (f.fmi2GetRealStatus)(c, TERMINATED, &mut real),
            Fmi2Status::Discard
        );
        assert_eq!(
            (f.fmi2GetBooleanStatus)(c, TERMINATED, &mut boolean),
            Fmi2Status::Ok
        );
        assert_eq!(boolean, 0);
        assert_eq!(
            (f.fmi2GetBooleanStatus)(c, LAST_SUCCESSFUL_TIME, &mut boolean),
            Fmi2Status::Discard
        );
        assert_eq!(
            (f.fmi2GetIntegerStatus)(c, DO_STEP_STATUS, &mut int),
            Fmi2Status::Discard
        );
        assert_eq!(
            (f.fmi2GetStringStatus)(c, PENDING_STATUS, &mut string),
            Fmi2Status::Discard
        );
    }
    let log = inst.log.messages();
    assert_logged(&log, &["logStatusDiscard", "fmi2GetStatus"]);
    assert_logged(&log, &["logStatusDiscard", "fmi2GetStringStatus"]);
    // Still stepping: Discard of a status query is not a failed step.
    inst.do_step(0.25, H).unwrap();
    // Not before the first step.
    let inst = fmu.instantiate("status early", false).unwrap();
    let st =
        unsafe { (inst.f().fmi2GetRealStatus)(inst.component, LAST_SUCCESSFUL_TIME, &mut real) };
    assert_raw_error(&inst, st, &["fmi2GetRealStatus", "instantiated"]);
}

#[test]
fn divergence_discards_the_step_and_terminates() {
    let fmu = load();
    let tau = vr3(&fmu, "tau");
    let mut inst = initialized(&fmu, "diverge");
    set3(&mut inst, tau, [1.0, 2.0, 3.0]);
    inst.do_step(0.0, 0.1).unwrap();
    inst.do_step(0.1, 0.1).unwrap();
    let before = get3(&mut inst, vr3(&fmu, "q"));
    set3(&mut inst, tau, [1e300, 1e300, 1e300]);
    let e = inst.do_step(0.2, 0.1).expect_err("a diverging step");
    assert_eq!(e.status, Fmi2Status::Discard, "{e}");
    assert_logged(&e.log, &["logStatusDiscard", "fmi2DoStep", "non-finite"]);
    let (f, c) = (inst.f(), inst.component);
    let mut terminated = 0 as c_int;
    let mut last = 0.0;
    unsafe {
        assert_eq!(
            (f.fmi2GetBooleanStatus)(c, TERMINATED, &mut terminated),
            Fmi2Status::Ok
        );
        assert_eq!(
            (f.fmi2GetRealStatus)(c, LAST_SUCCESSFUL_TIME, &mut last),
            Fmi2Status::Ok
        );
    }
    assert_eq!(terminated, 1, "fmi2Terminated after the discard");
    assert!((last - 0.2).abs() < 1e-15, "last successful time {last}");
    // The state is that of the last successful step, and no further step is allowed.
    assert_eq!(get3(&mut inst, vr3(&fmu, "q")), before);
    assert_error(inst.do_step(0.2, 0.1), &["fmi2DoStep", "step failed"]);
    let mut inst = initialized(&fmu, "diverge then terminate");
    set3(&mut inst, tau, [1e300, 0.0, 0.0]);
    assert_eq!(
        inst.do_step(0.0, 0.1).unwrap_err().status,
        Fmi2Status::Discard
    );
    inst.terminate().unwrap();
    inst.reset().unwrap();
}

// ---------------------------------------------------------------------------
// Several instances, reset, FMU state
// ---------------------------------------------------------------------------

#[test]
fn instances_side_by_side_are_independent() {
    let fmu = load();
    let tau = vr3(&fmu, "tau");
    let mut a = initialized(&fmu, "a");
    let mut b = initialized(&fmu, "b");
    let mut c = initialized(&fmu, "c");
    let outs = outputs(&fmu);
    let (mut ya, mut yb, mut yc) = (vec![0.0; 12], vec![0.0; 12], vec![0.0; 12]);
    for k in 0..300 {
        let t = k as f64 * H;
        set3(&mut a, tau, tau_of(t));
        set3(&mut c, tau, [0.0; 3]); // c gets another input in between
        set3(&mut b, tau, tau_of(t));
        a.do_step(t, H).unwrap();
        c.do_step(t, H).unwrap();
        b.do_step(t, H).unwrap();
    }
    a.get_real(&outs, &mut ya).unwrap();
    b.get_real(&outs, &mut yb).unwrap();
    c.get_real(&outs, &mut yc).unwrap();
    assert_bits(&ya, &yb, "a and b");
    assert!(ya != yc, "c had another input");
    // Threads: one instance each, in parallel, identical results.
    let traces: Vec<Vec<f64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|i| {
                let fmu = &fmu;
                scope.spawn(move || {
                    let mut inst = initialized(fmu, &format!("thread {i}"));
                    run_sine(&mut inst, 0.0, 300).1
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for t in &traces[1..] {
        assert_bits(t, &traces[0], "threads");
    }
    assert_bits(
        &traces[0][traces[0].len() - 12..],
        &ya,
        "thread vs sequential",
    );
}

#[test]
fn reset_returns_to_start_values() {
    let fmu = load();
    let (q, tau) = (vr3(&fmu, "q"), vr3(&fmu, "tau"));
    let mut fresh = initialized(&fmu, "fresh");
    let (_, fresh_trace) = run_sine(&mut fresh, 0.0, 100);

    let mut inst = fmu.instantiate("reset", false).unwrap();
    inst.set_by_name("q0[2]", "0.7").unwrap();
    inst.set_by_name("fault_scenario", "paper2").unwrap();
    inst.set_by_name("uncertainty", "false").unwrap();
    inst.setup_experiment(5.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    set3(&mut inst, tau, [3.0, 2.0, 1.0]);
    inst.do_step(5.0, 0.1).unwrap();
    inst.reset().unwrap();
    // Instantiated again: no reads, parameters settable, time back at 0.
    let mut y = [0.0];
    assert!(inst.get_real(&[q[0]], &mut y).is_err());
    inst.reset().unwrap();
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    let (mut scenario, mut unc) = ([0], [true]);
    inst.get_integer(&[vr(&fmu, "fault_scenario")], &mut scenario)
        .unwrap();
    inst.get_boolean(&[vr(&fmu, "uncertainty")], &mut unc)
        .unwrap();
    assert_eq!(
        scenario[0],
        fmu.info.enum_value("fault_scenario", "none").unwrap()
    );
    assert!(unc[0], "uncertainty back to true");
    assert_eq!(get3(&mut inst, vr3(&fmu, "q0")), [0.0; 3]);
    assert_eq!(get3(&mut inst, tau), [0.0; 3]);
    inst.exit_initialization_mode().unwrap();
    assert_eq!(get3(&mut inst, q), [0.0; 3]);
    let (_, trace) = run_sine(&mut inst, 0.0, 100);
    assert_bits(&trace, &fresh_trace, "after reset vs fresh instance");
}

#[test]
fn fmu_state_get_set_is_bit_identical() {
    let fmu = load();
    let mut inst = initialized(&fmu, "state");
    let (t, _) = run_sine(&mut inst, 0.0, 200);
    let s = get_state(&inst);
    let (t1, first) = run_sine(&mut inst, t, 200);
    let st = unsafe { (inst.f().fmi2SetFMUstate)(inst.component, s) };
    assert_eq!(st, Fmi2Status::Ok);
    let (t2, second) = run_sine(&mut inst, t, 200);
    assert_eq!(t1, t2);
    assert_bits(&second, &first, "continuation after fmi2SetFMUstate");
    // Overwriting an existing state in place, then restoring it again.
    let mut s2 = s;
    let st = unsafe { (inst.f().fmi2GetFMUstate)(inst.component, &mut s2) };
    assert_eq!(st, Fmi2Status::Ok);
    assert_eq!(s2, s, "a state given back is overwritten in place");
    let (_, third) = run_sine(&mut inst, t2, 50);
    unsafe { (inst.f().fmi2SetFMUstate)(inst.component, s2) };
    let (_, fourth) = run_sine(&mut inst, t2, 50);
    assert_bits(&fourth, &third, "second restore");
    // A state restores the time and the outputs too.
    let mut last = 0.0;
    unsafe { (inst.f().fmi2SetFMUstate)(inst.component, s2) };
    unsafe { (inst.f().fmi2GetRealStatus)(inst.component, LAST_SUCCESSFUL_TIME, &mut last) };
    assert_eq!(last, t2);
    free_state(&inst, s2);
    // Restoring out of a failed step (the point of FMU states).
    let tau = vr3(&fmu, "tau");
    let good = get_state(&inst);
    set3(&mut inst, tau, [1e300; 3]);
    assert_eq!(inst.do_step(t2, H).unwrap_err().status, Fmi2Status::Discard);
    unsafe { (inst.f().fmi2SetFMUstate)(inst.component, good) };
    let (_, after) = run_sine(&mut inst, t2, 50);
    assert_bits(&after, &third, "restored after a discarded step");
    // ... and out of the error state (FMI 2.0, 2.1.3: fmi2SetFMUstate after fmi2Error).
    assert_error(inst.set_real(&[vr(&fmu, "q0[1]")], &[1.0]), &["q0[1]"]);
    assert_error(inst.do_step(t2 + 50.0 * H, H), &["fmi2DoStep", "error"]);
    let st = unsafe { (inst.f().fmi2SetFMUstate)(inst.component, good) };
    assert_eq!(st, Fmi2Status::Ok);
    let (_, recovered) = run_sine(&mut inst, t2, 50);
    assert_bits(&recovered, &third, "restored after fmi2Error");
    free_state(&inst, good);
}

#[test]
fn serialized_state_continues_in_a_fresh_instance() {
    let fmu = load();
    let mut inst = fmu.instantiate("serialize", false).unwrap();
    inst.set_by_name("fault_scenario", "paper1").unwrap();
    inst.set_by_name("q0[1]", "0.3").unwrap();
    inst.set_by_name("max_step", "0.0005").unwrap();
    inst.setup_experiment(9.9, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let (t, _) = run_sine(&mut inst, 9.9, 50);
    let s = get_state(&inst);
    let bytes = serialize(&inst, s);
    free_state(&inst, s);
    let (_, original) = run_sine(&mut inst, t, 200); // crosses the fault at 10 s

    // A fresh instance, of another copy of the binary (as another process would load).
    let other = load();
    for target in [&fmu, &other] {
        let mut fresh = target.instantiate("deserialized", false).unwrap();
        let (st, s) = deserialize(&fresh, &bytes);
        assert_eq!(st, Fmi2Status::Ok, "{:?}", fresh.log.messages());
        let st = unsafe { (fresh.f().fmi2SetFMUstate)(fresh.component, s) };
        assert_eq!(st, Fmi2Status::Ok, "{:?}", fresh.log.messages());
        free_state(&fresh, s);
        let (_, continued) = run_sine(&mut fresh, t, 200);
        assert_bits(
            &continued,
            &original,
            "continuation of a deserialized state",
        );
    }
    // Deserializing into an existing state overwrites it.
    let fresh = fmu.instantiate("deserialize in place", false).unwrap();
    let existing = get_state(&fresh);
    let mut s = existing;
    let st = unsafe {
        (fresh.f().fmi2DeSerializeFMUstate)(
            fresh.component,
            bytes.as_ptr() as *const c_char,
            bytes.len(),
            &mut s,
        )
    };
    assert_eq!(st, Fmi2Status::Ok);
    assert_eq!(s, existing);
    assert_eq!(
        serialize(&fresh, s),
        bytes,
        "serialization is deterministic"
    );
    free_state(&fresh, s);
}

#[test]
fn bad_serialized_states_are_refused() {
    let fmu = load();
    let mut a = initialized(&fmu, "bytes");
    run_sine(&mut a, 0.0, 10);
    let s = get_state(&a);
    let bytes = serialize(&a, s);
    // Wrong size given to fmi2SerializeFMUstate.
    let mut buf = vec![0u8; bytes.len() - 1];
    let st = unsafe {
        (a.f().fmi2SerializeFMUstate)(a.component, s, buf.as_mut_ptr() as *mut c_char, buf.len())
    };
    assert_raw_error(&a, st, &["fmi2SerializeFMUstate", "size"]);

    let guid = fmu.info.guid.as_bytes();
    let at = bytes
        .windows(guid.len())
        .position(|w| w == guid)
        .expect("the GUID is in the state");
    let mut wrong_guid = bytes.clone();
    wrong_guid[at + 1] = if wrong_guid[at + 1] == b'0' {
        b'1'
    } else {
        b'0'
    };
    let mut bad_magic = bytes.clone();
    bad_magic[0] ^= 0x20;
    let mut bad_version = bytes.clone();
    bad_version[8] = 0x7f;
    let mut trailing = bytes.clone();
    trailing.push(0);
    let cases: [(&str, &[u8], &str); 7] = [
        ("truncated", &bytes[..bytes.len() - 1], "refused"),
        ("half", &bytes[..bytes.len() / 2], "refused"),
        ("empty", &[], "magic"),
        ("magic", &bad_magic, "magic"),
        ("version", &bad_version, "version"),
        ("guid", &wrong_guid, "GUID"),
        ("trailing", &trailing, "refused"),
    ];
    for (what, data, needle) in cases {
        let fresh = fmu.instantiate(what, false).unwrap();
        let (st, s) = deserialize(&fresh, data);
        assert!(s.is_null(), "{what}: no state is made");
        assert_raw_error(&fresh, st, &["fmi2DeSerializeFMUstate", needle]);
    }
    free_state(&a, s);
}

#[test]
fn corrupted_values_in_a_state_are_refused() {
    // Two states that differ only in fault_scenario (1 and 2) locate its bytes.
    let fmu = load();
    let state_with = |scenario: &str| {
        let mut inst = fmu.instantiate("corrupt", false).unwrap();
        inst.set_by_name("fault_scenario", scenario).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        let s = get_state(&inst);
        let bytes = serialize(&inst, s);
        free_state(&inst, s);
        bytes
    };
    let (none, paper1) = (state_with("none"), state_with("paper1"));
    assert_eq!(none.len(), paper1.len());
    // The last 8 bytes are the checksum of the others (state format version 2).
    let body = none.len() - 8;
    let diff: Vec<usize> = (0..body).filter(|&i| none[i] != paper1[i]).collect();
    assert_eq!(diff.len(), 1, "only the enumeration's value differs");
    for bad in [0u8, 6, 0xff] {
        let mut corrupt = paper1.clone();
        corrupt[diff[0]] = bad;
        let fresh = fmu.instantiate("corrupt target", false).unwrap();
        let (st, s) = deserialize(&fresh, &corrupt);
        assert!(s.is_null());
        assert_eq!(st, Fmi2Status::Error);
        let log = fresh.log.messages();
        assert_logged(&log, &["fmi2DeSerializeFMUstate", "fault_scenario"]);
        assert!(!log.iter().any(|m| m.contains("panic")), "{log:?}");
    }
    // A Real parameter with a distinctive value locates its 8 bytes.
    let marker = 0.123_456_789_f64;
    let mut inst = fmu.instantiate("corrupt real", false).unwrap();
    inst.set_by_name("max_step", &marker.to_string()).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let s = get_state(&inst);
    let bytes = serialize(&inst, s);
    free_state(&inst, s);
    let at = bytes
        .windows(8)
        .position(|w| w == marker.to_le_bytes())
        .expect("max_step is in the state");
    for bad in [f64::NAN, f64::INFINITY, -1.0] {
        let mut corrupt = bytes.clone();
        corrupt[at..at + 8].copy_from_slice(&bad.to_le_bytes());
        let fresh = fmu.instantiate("corrupt real target", false).unwrap();
        let (st, s) = deserialize(&fresh, &corrupt);
        assert!(s.is_null());
        assert_raw_error(&fresh, st, &["fmi2DeSerializeFMUstate", "max_step"]);
    }
}

// ---------------------------------------------------------------------------
// The binary and the archive
// ---------------------------------------------------------------------------

fn tool_output(tool: &str, args: &[&str]) -> String {
    let out = std::process::Command::new(tool)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {tool} (binutils): {e}"));
    assert!(
        out.status.success(),
        "{tool} {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn binary_dependencies_and_exports() {
    let fmu = load();
    let so = fmu.dir.join("binaries/linux64/Puma560.so");
    let so = so.to_str().unwrap();
    let allowed: BTreeSet<&str> = [
        "libc.so.6",
        "libm.so.6",
        "libgcc_s.so.1",
        "ld-linux-x86-64.so.2",
        "libpthread.so.0",
        "libdl.so.2",
        "librt.so.1",
    ]
    .into();
    let dynamic = tool_output("readelf", &["-d", "-W", so]);
    let needed: Vec<&str> = dynamic
        .lines()
        .filter(|l| l.contains("(NEEDED)"))
        .filter_map(|l| l.split('[').nth(1)?.split(']').next())
        .collect();
    assert!(needed.contains(&"libc.so.6"), "{dynamic}");
    for lib in &needed {
        assert!(allowed.contains(lib), "unexpected dependency {lib}");
    }
    let symbols = tool_output("nm", &["-D", "--defined-only", so]);
    let exported: BTreeSet<&str> = symbols
        .lines()
        .filter_map(|l| {
            let mut fields = l.split_whitespace();
            let (_addr, kind, name) = (fields.next()?, fields.next()?, fields.next()?);
            // Only what a linker can bind: functions and data; not versions.
            (!matches!(kind, "A" | "a")).then_some(name)
        })
        .collect();
    // The plant declares Model Exchange too: its 10 functions besides the 34.
    let expected: BTreeSet<&str> = FUNCTION_NAMES
        .into_iter()
        .chain(fmi2_host::MODEL_EXCHANGE_FUNCTION_NAMES)
        .collect();
    assert_eq!(exported, expected, "exported symbols");
    assert_eq!(FUNCTION_NAMES.len(), 34);
}

#[test]
fn archive_layout_and_model_description() {
    let paths = fmu_build::ensure_packaged();
    let path = fmu_build::fmu_path(&fmu_build::PUMA560);
    assert!(paths.contains(&path));
    let file = std::fs::File::open(&path).unwrap();
    let mut zip = zip::ZipArchive::new(file).unwrap();
    let names: BTreeSet<String> = zip.file_names().map(String::from).collect();
    for required in [
        "modelDescription.xml",
        "binaries/linux64/Puma560.so",
        "documentation/index.html",
    ] {
        assert!(names.contains(required), "{required} missing: {names:?}");
    }
    for n in &names {
        assert!(!n.contains('\\'), "backslash in {n}");
        assert!(!n.starts_with('/'), "absolute entry {n}");
    }
    let xml = {
        use std::io::Read;
        let mut s = String::new();
        zip.by_name("modelDescription.xml")
            .unwrap()
            .read_to_string(&mut s)
            .unwrap();
        s
    };
    // The generation date is the only difference to the description of the code.
    let key = " generationDateAndTime=\"";
    let start = xml.find(key).expect("generationDateAndTime is written") + key.len();
    let end = start + xml[start..].find('"').unwrap();
    let date = &xml[start..end];
    let b = date.as_bytes();
    assert!(
        date.len() == 20
            && b[4] == b'-'
            && b[7] == b'-'
            && b[10] == b'T'
            && b[13] == b':'
            && b[16] == b':'
            && b[19] == b'Z'
            && date
                .chars()
                .enumerate()
                .all(|(i, c)| [4, 7, 10, 13, 16, 19].contains(&i) || c.is_ascii_digit()),
        "generationDateAndTime {date} is not an xs:dateTime"
    );
    let without_date = format!("{}{}", &xml[..start - key.len()], &xml[end + 1..]);
    let description = fmu_build::PUMA560.description();
    assert_eq!(without_date, description.xml);
    // The GUID in the archive, in the code and in the binary agree.
    let fmu = load();
    assert_eq!(fmu.info.guid, description.guid);
    assert!(xml.contains(&format!("guid=\"{}\"", description.guid)));
    fmu.instantiate("guid", false)
        .expect("the binary accepts the XML's GUID");
    let html = {
        use std::io::Read;
        let mut s = String::new();
        zip.by_name("documentation/index.html")
            .unwrap()
            .read_to_string(&mut s)
            .unwrap();
        s
    };
    assert!(
        html.contains("tau_actual"),
        "documentation lists the variables"
    );
}

#[test]
fn committed_model_descriptions_are_current() {
    for spec in fmu_build::ALL {
        fmu_build::check_committed_description(&spec).unwrap_or_else(|e| panic!("{e}"));
    }
}
