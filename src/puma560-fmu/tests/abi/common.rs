//! What the tests share: loading Puma560.fmu, reading and writing by name, the
//! comparisons, a logger of their own for raw fmi2Instantiate calls, and raw
//! FMU-state calls.

// Each test module uses a part of the helpers.
#![allow(dead_code, unused_imports)]

/// The FMU-state functions on raw pointers, shared with the conformance suite.
pub use compliance::raw_state::{deserialize, deserialize_into, free_state, get_state, serialize};
pub use fmi2_export::ffi::{Fmi2CallbackFunctions, Fmi2CallbackLogger, Fmi2Status};
pub use fmi2_host::{CallError, Fmu, Instance, InstantiateError, FUNCTION_NAMES};
pub use puma560::{FaultScenario, Plant, State, Vec3};
pub use std::collections::BTreeSet;
pub use std::ffi::{c_char, c_int, c_void, CStr, CString};
pub use std::ptr::{null, null_mut};
pub use std::sync::Mutex;

pub const H: f64 = 1e-3;
/// fmi2StatusKind.
pub const DO_STEP_STATUS: c_int = 0;
pub const PENDING_STATUS: c_int = 1;
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
pub const TERMINATED: c_int = 3;

/// Builds and packages the FMUs once per test process, then unzips and loads
/// Puma560.fmu into a fresh folder (removed when the `Fmu` is dropped).
pub fn load() -> Fmu {
    fmu_build::ensure_packaged();
    let path = fmu_build::fmu_path(&fmu_build::PUMA560);
    Fmu::load(&path).unwrap_or_else(|e| panic!("loading {}: {e}", path.display()))
}

pub fn vr(fmu: &Fmu, name: &str) -> u32 {
    fmu.info.vr(name).unwrap()
}

pub fn vr3(fmu: &Fmu, name: &str) -> [u32; 3] {
    fmu.info.vr3(name).unwrap()
}

pub fn get3(inst: &mut Instance<'_>, vrs: [u32; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    inst.get_real(&vrs, &mut out).unwrap();
    out
}

pub fn set3(inst: &mut Instance<'_>, vrs: [u32; 3], values: [f64; 3]) {
    inst.set_real(&vrs, &values).unwrap();
}

/// Instantiated, experiment set up at t = 0, initialized with the start values.
pub fn initialized<'a>(fmu: &'a Fmu, name: &str) -> Instance<'a> {
    initialized_with(fmu, name, &[], 0.0, None)
}

/// [`initialized`], with the torques tau = (1, 2, 3) N m applied: the instance and
/// tau's value references.
pub fn torqued<'a>(fmu: &'a Fmu, name: &str) -> (Instance<'a>, [u32; 3]) {
    let tau = vr3(fmu, "tau");
    let mut inst = initialized(fmu, name);
    set3(&mut inst, tau, [1.0, 2.0, 3.0]);
    (inst, tau)
}

/// Instantiated with the `(name, value)` parameters set, the experiment set up from
/// `start` (to `stop`), initialized.
pub fn initialized_with<'a>(
    fmu: &'a Fmu,
    name: &str,
    parameters: &[(&str, &str)],
    start: f64,
    stop: Option<f64>,
) -> Instance<'a> {
    let mut inst = fmu.instantiate(name, false).unwrap();
    for (parameter, value) in parameters {
        inst.set_by_name(parameter, value).unwrap();
    }
    inst.setup_experiment(start, stop).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

/// The torque input of the documented reference experiment.
pub fn tau_of(t: f64) -> [f64; 3] {
    cosim::reference::Signal::Sine.tau(t)
}

pub fn v3(x: [f64; 3]) -> Vec3 {
    Vec3::from(x)
}

pub fn a3(x: &Vec3) -> [f64; 3] {
    [x[0], x[1], x[2]]
}

/// |a - b| <= 1e-12 max(1, |b|) elementwise.
#[track_caller]
pub fn assert_close(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= 1e-12 * y.abs().max(1.0),
            "{what}[{i}]: FMU {x:e} vs reference {y:e}"
        );
    }
}

#[track_caller]
pub fn assert_bits(a: &[f64], b: &[f64], what: &str) {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(a), bits(b), "{what}: {a:?} vs {b:?} not bit-identical");
}

/// Asserts a failed call returned fmi2Error and that one logged message mentions
/// every needle.
#[track_caller]
pub fn assert_error(result: Result<(), CallError>, needles: &[&str]) {
    let e = result.expect_err("the call must fail");
    assert_eq!(e.status, Fmi2Status::Error, "{e}");
    assert_logged(&e.log, needles);
}

#[track_caller]
pub fn assert_logged(log: &[String], needles: &[&str]) {
    assert!(
        log.iter().any(|m| needles.iter().all(|n| m.contains(n))),
        "no logged message contains all of {needles:?}; log: {log:#?}"
    );
}

/// Asserts a raw status is fmi2Error and that the instance logged a message with
/// every needle; clears the log.
#[track_caller]
pub fn assert_raw_error(inst: &Instance<'_>, status: Fmi2Status, needles: &[&str]) {
    assert_eq!(status, Fmi2Status::Error, "log: {:?}", inst.log.messages());
    assert_logged(&inst.log.messages(), needles);
    inst.log.clear();
}

// A logger of our own for the raw fmi2Instantiate calls: it records the
// environment pointer it is handed back, so we can check it is ours.
pub struct Logged {
    pub environment: usize,
    pub instance: String,
    pub status: c_int,
    pub category: String,
    pub message: String,
}

pub static RAW_LOG: Mutex<Vec<Logged>> = Mutex::new(Vec::new());

/// Distinct componentEnvironment pointers, one per test that uses [`raw_logger`]
/// (statics, so that no two tests can ever share an address).
pub static MARKER_NULL_ARGUMENTS: u64 = 0x1111;
pub static MARKER_ENVIRONMENT: u64 = 0x2222;

pub unsafe extern "C" fn raw_logger(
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
pub fn raw_callbacks(environment: *mut c_void) -> Fmi2CallbackFunctions {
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
pub fn raw_messages(environment: *mut c_void) -> Vec<String> {
    RAW_LOG
        .lock()
        .unwrap()
        .iter()
        .filter(|l| l.environment == environment as usize)
        .map(|l| format!("{}: {}", l.category, l.message))
        .collect()
}

/// One of the five status getters for `kind`, its value starting as `initial`:
/// the status and the value.
fn status_of<T>(
    inst: &Instance<'_>,
    getter: unsafe extern "C" fn(*mut c_void, c_int, *mut T) -> Fmi2Status,
    kind: c_int,
    initial: T,
) -> (Fmi2Status, T) {
    let mut value = initial;
    let st = unsafe { getter(inst.component, kind, &mut value) };
    (st, value)
}

/// fmi2GetStatus of `kind` (no kind has an answer).
pub fn status(inst: &Instance<'_>, kind: c_int) -> Fmi2Status {
    status_of(inst, inst.f().fmi2GetStatus, kind, Fmi2Status::Fatal).0
}

/// fmi2GetRealStatus of `kind`: the status and the value.
pub fn real_status(inst: &Instance<'_>, kind: c_int) -> (Fmi2Status, f64) {
    status_of(inst, inst.f().fmi2GetRealStatus, kind, -1.0)
}

/// fmi2GetIntegerStatus of `kind`.
pub fn integer_status(inst: &Instance<'_>, kind: c_int) -> Fmi2Status {
    status_of(inst, inst.f().fmi2GetIntegerStatus, kind, -1).0
}

/// fmi2GetBooleanStatus of `kind`: the status and the value.
pub fn boolean_status(inst: &Instance<'_>, kind: c_int) -> (Fmi2Status, c_int) {
    status_of(inst, inst.f().fmi2GetBooleanStatus, kind, -1)
}

/// fmi2GetStringStatus of `kind`.
pub fn string_status(inst: &Instance<'_>, kind: c_int) -> Fmi2Status {
    status_of(inst, inst.f().fmi2GetStringStatus, kind, null()).0
}

/// Steps `n` times by H from `t0` with the sine input; returns the time reached
/// and every output after each step.
pub fn run_sine(inst: &mut Instance<'_>, t0: f64, n: usize) -> (f64, Vec<f64>) {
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
pub fn outputs(fmu: &Fmu) -> Vec<u32> {
    ["q", "qd", "qdd", "tau_actual"]
        .iter()
        .flat_map(|n| vr3(fmu, n))
        .collect()
}
