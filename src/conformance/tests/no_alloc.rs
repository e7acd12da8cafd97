//! No heap allocation on the hot path: after initialization, a closed-loop step
//! (fmi2GetReal, fmi2SetReal, fmi2GetBoolean, fmi2DoStep on both models, a fault
//! detected on the way) allocates nothing, with logging off.
//!
//! Counted with a `#[global_allocator]` that counts the allocations of the current
//! thread. A dlopened FMU binary allocates through its own (system) allocator, which
//! this counter cannot see, so the models are driven in this process, twice:
//! - through the Rust API of the layer, `fmi2_export::instance::Instance<M>`;
//! - through the C ABI: the generic entry points of `fmi2_export::ffi` that
//!   `export_fmi2!` stamps into the FMUs' binaries, called through the function
//!   table of `conformance::inprocess` (the same code as the cdylib, minus dlopen).

use conformance::allocations::{allocations_of, assert_closed_loop_allocates_nothing, Counting};
use conformance::inprocess::{functions, Exported};
use fmi2_export::ffi::{Fmi2CallbackFunctions, Fmi2Status};
use fmi2_export::instance::{Instance, Status};
use fmi2_export::{Description, Logger, Model};
use fmu_models::{AftcFmu, Puma560Fmu};
use std::ffi::{c_char, c_int, c_void, CString};

#[global_allocator]
static GLOBAL: Counting = Counting;

const H: f64 = 1e-3;
/// 2 s of the loop; the fault starts at 0.5 s and is detected within it.
const STEPS: usize = 2000;

/// Value references by name, and the parameters of the run: the arm on the paper
/// reference, a 12 N.m bias on actuator 1 from t = 0.5 s.
struct Interface {
    plant_out: [u32; 6],
    plant_tau: [u32; 3],
    ctrl_in: [u32; 6],
    ctrl_out: [u32; 15],
    detected: [u32; 3],
    plant_reals: Vec<(u32, f64)>,
    plant_integers: Vec<(u32, i32)>,
}

fn vr(d: &Description, name: &str) -> u32 {
    d.by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

fn vrs<const N: usize>(d: &Description, names: &[&str]) -> [u32; N] {
    let all: Vec<u32> = names
        .iter()
        .flat_map(|n| (1..=3).map(move |i| format!("{n}[{i}]")))
        .map(|n| vr(d, &n))
        .collect();
    all.try_into().expect("N = 3 names.len()")
}

fn interface(pd: &Description, cd: &Description) -> Interface {
    let item = |d: &Description, ty: &str, name: &str| {
        d.enumeration(ty)
            .and_then(|e| e.value_of(name))
            .expect("enumeration item")
    };
    Interface {
        plant_out: vrs(pd, &["q", "qd"]),
        plant_tau: vrs(pd, &["tau"]),
        ctrl_in: vrs(cd, &["q", "qd"]),
        ctrl_out: vrs(
            cd,
            &["tau", "error", "residual", "fault_estimate", "sliding"],
        ),
        detected: vrs(cd, &["fault_detected"]),
        plant_reals: vec![
            (vr(pd, "qd0[2]"), -std::f64::consts::PI / 5.0),
            (vr(pd, "fault[1].value"), 12.0),
            (vr(pd, "fault[1].time"), 0.5),
        ],
        plant_integers: vec![
            (
                vr(pd, "fault_scenario"),
                item(pd, "FaultScenario", "custom"),
            ),
            (vr(pd, "fault[1].kind"), item(pd, "FaultKind", "bias")),
        ],
    }
}

fn leaked<M: Model>() -> &'static Description {
    Box::leak(Box::new(
        Description::new(M::definition()).expect("valid definition"),
    ))
}

#[test]
fn a_step_through_the_rust_api_allocates_nothing() {
    let (pd, cd) = (leaked::<Puma560Fmu>(), leaked::<AftcFmu>());
    let io = interface(pd, cd);
    let mut plant = Instance::<Puma560Fmu>::new(pd, Logger::silent());
    let mut ctrl = Instance::<AftcFmu>::new(cd, Logger::silent());
    for (r, x) in &io.plant_reals {
        assert_eq!(plant.set_real(&[*r], &[*x]), Status::Ok);
    }
    for (r, x) in &io.plant_integers {
        assert_eq!(plant.set_integer(&[*r], &[*x]), Status::Ok);
    }
    for s in [
        plant.setup_experiment(None, 0.0, Some(STEPS as f64 * H)),
        plant.enter_initialization_mode(),
        plant.exit_initialization_mode(),
        ctrl.setup_experiment(None, 0.0, Some(STEPS as f64 * H)),
        ctrl.enter_initialization_mode(),
        ctrl.exit_initialization_mode(),
    ] {
        assert_eq!(s, Status::Ok);
    }
    let (mut y, mut u, mut d) = ([0.0; 6], [0.0; 15], [0 as c_int; 3]);
    let mut flags_up = 0;
    let n = allocations_of(|| {
        for k in 0..STEPS {
            let t = k as f64 * H;
            let ok = [
                plant.get_real(&io.plant_out, &mut y),
                ctrl.set_real(&io.ctrl_in, &y),
                ctrl.get_real(&io.ctrl_out, &mut u),
                ctrl.get_boolean(&io.detected, &mut d),
                plant.set_real(&io.plant_tau, &u[..3]),
                plant.do_step(t, H),
                ctrl.do_step(t, H),
            ];
            assert!(ok.iter().all(|s| *s == Status::Ok), "step {k}: {ok:?}");
            flags_up += d[0] as usize;
        }
    });
    assert_closed_loop_allocates_nothing(n, STEPS, flags_up);
}

unsafe extern "C" fn ignore(
    _env: *mut c_void,
    _name: *const c_char,
    _status: c_int,
    _category: *const c_char,
    _message: *const c_char,
) {
}

/// An instance of `M` made by fmi2Instantiate with a logger (logging off), and its functions.
struct Abi {
    f: fmi2_host::Functions,
    c: *mut c_void,
    _callbacks: Box<Fmi2CallbackFunctions>,
}

impl Abi {
    fn new<M: Exported>(name: &str) -> Abi {
        let f = functions::<M>();
        let callbacks = Box::new(Fmi2CallbackFunctions {
            logger: Some(fmi2_host::variadic_logger(ignore)),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        });
        let name = CString::new(name).unwrap();
        let guid = CString::new(M::description().guid.as_str()).unwrap();
        // SAFETY: valid C strings and callbacks that outlive the instance.
        let c = unsafe {
            (f.fmi2Instantiate)(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                std::ptr::null(),
                &*callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate refused");
        Abi {
            f,
            c,
            _callbacks: callbacks,
        }
    }
}

impl Drop for Abi {
    fn drop(&mut self) {
        // SAFETY: the instance came from fmi2Instantiate and is freed once.
        unsafe { (self.f.fmi2FreeInstance)(self.c) }
    }
}

#[test]
fn a_step_through_the_c_abi_allocates_nothing() {
    let (pd, cd) = (Puma560Fmu::description(), AftcFmu::description());
    let io = interface(pd, cd);
    let plant = Abi::new::<Puma560Fmu>("plant");
    let ctrl = Abi::new::<AftcFmu>("controller");
    let ok = |s: Fmi2Status| assert_eq!(s, Fmi2Status::Ok);
    let stop = STEPS as f64 * H;
    // SAFETY: FMI 2.0 calls on live instances with arrays of the stated lengths.
    unsafe {
        for (r, x) in &io.plant_reals {
            ok((plant.f.fmi2SetReal)(plant.c, r, 1, x));
        }
        for (r, x) in &io.plant_integers {
            ok((plant.f.fmi2SetInteger)(plant.c, r, 1, x));
        }
        for a in [&plant, &ctrl] {
            ok((a.f.fmi2SetupExperiment)(a.c, 0, 0.0, 0.0, 1, stop));
            ok((a.f.fmi2EnterInitializationMode)(a.c));
            ok((a.f.fmi2ExitInitializationMode)(a.c));
        }
    }
    let (mut y, mut u, mut d) = ([0.0; 6], [0.0; 15], [0 as c_int; 3]);
    let mut flags_up = 0;
    let n = allocations_of(|| {
        for k in 0..STEPS {
            let t = k as f64 * H;
            // SAFETY: as above.
            let s = unsafe {
                [
                    (plant.f.fmi2GetReal)(plant.c, io.plant_out.as_ptr(), 6, y.as_mut_ptr()),
                    (ctrl.f.fmi2SetReal)(ctrl.c, io.ctrl_in.as_ptr(), 6, y.as_ptr()),
                    (ctrl.f.fmi2GetReal)(ctrl.c, io.ctrl_out.as_ptr(), 15, u.as_mut_ptr()),
                    (ctrl.f.fmi2GetBoolean)(ctrl.c, io.detected.as_ptr(), 3, d.as_mut_ptr()),
                    (plant.f.fmi2SetReal)(plant.c, io.plant_tau.as_ptr(), 3, u.as_ptr()),
                    (plant.f.fmi2DoStep)(plant.c, t, H, 1),
                    (ctrl.f.fmi2DoStep)(ctrl.c, t, H, 1),
                ]
            };
            assert!(s.iter().all(|s| *s == Fmi2Status::Ok), "step {k}: {s:?}");
            flags_up += d[0] as usize;
        }
    });
    assert_closed_loop_allocates_nothing(n, STEPS, flags_up);
}

#[test]
fn the_counter_sees_allocations() {
    let n = allocations_of(|| {
        std::hint::black_box(vec![1u8; 10]);
    });
    assert_eq!(n, 1);
}
