//! No heap allocation on the FMI 3.0 hot path: after initialization, a closed-loop
//! step (fmi3GetFloat64 of the arrays, fmi3SetFloat64, fmi3GetBoolean, fmi3DoStep on
//! both models, a fault detected on the way) allocates nothing, with logging off.
//!
//! Counted with a `#[global_allocator]` for the current thread, on the models driven
//! in this process through `fmi3_export::instance::Instance<M>`, the code the FMI 3.0
//! cdylibs' entry points call (a dlopened binary allocates through its own allocator,
//! which this counter cannot see; see no_alloc.rs for the FMI 2.0 layer).

use conformance::allocations::{allocations_of, assert_closed_loop_allocates_nothing, Counting};
use fmi2_export::{Logger, Model};
use fmi3_export::instance::{Instance, Status};
use fmi3_export::Fmi3Description;
use fmu_models::{AftcFmu, Puma560Fmu};

#[global_allocator]
static GLOBAL: Counting = Counting;

const H: f64 = 1e-3;
/// 2 s of the loop; the fault starts at 0.5 s and is detected within it.
const STEPS: usize = 2000;

fn leaked<M: Model>() -> &'static Fmi3Description {
    Box::leak(Box::new(
        Fmi3Description::new(M::definition()).expect("valid definition"),
    ))
}

fn vr(d: &Fmi3Description, name: &str) -> u32 {
    d.by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

#[test]
fn an_fmi3_step_allocates_nothing() {
    let (pd, cd) = (leaked::<Puma560Fmu>(), leaked::<AftcFmu>());
    let mut plant = Instance::<Puma560Fmu>::new(pd, Logger::silent());
    let mut ctrl = Instance::<AftcFmu>::new(cd, Logger::silent());
    let item = |ty: &str, name: &str| {
        pd.base
            .enumeration(ty)
            .and_then(|e| e.value_of(name))
            .expect("item") as i64
    };
    let setup = [
        plant.set_float64(&[vr(pd, "qd0")], &[0.0, -std::f64::consts::PI / 5.0, 0.0]),
        plant.set_float64(
            &[vr(pd, "fault.value"), vr(pd, "fault.time")],
            &[12.0, 0.0, 0.0, 0.5, 10.0, 10.0],
        ),
        plant.set_integers(
            "fmi3SetInt64",
            fmi3_export::values::Family::Int64,
            &[vr(pd, "fault_scenario"), vr(pd, "fault.kind")],
            &[
                item("FaultScenario", "custom"),
                item("FaultKind", "bias"),
                1,
                1,
            ],
        ),
        plant.enter_initialization_mode(None, 0.0, Some(STEPS as f64 * H)),
        plant.exit_initialization_mode(),
        ctrl.enter_initialization_mode(None, 0.0, Some(STEPS as f64 * H)),
        ctrl.exit_initialization_mode(),
    ];
    assert!(setup.iter().all(|s| *s == Status::Ok), "{setup:?}");
    let plant_out = [vr(pd, "q"), vr(pd, "qd")];
    let plant_tau = [vr(pd, "tau")];
    let ctrl_in = [vr(cd, "q"), vr(cd, "qd")];
    let ctrl_out = ["tau", "error", "residual", "fault_estimate", "sliding"].map(|n| vr(cd, n));
    let detected = [vr(cd, "fault_detected")];
    let (mut y, mut u, mut d) = ([0.0; 6], [0.0; 15], [0u8; 3]);
    let mut flags_up = 0;
    let n = allocations_of(|| {
        for k in 0..STEPS {
            let t = k as f64 * H;
            let ok = [
                plant.get_float64(&plant_out, &mut y),
                ctrl.set_float64(&ctrl_in, &y),
                ctrl.get_float64(&ctrl_out, &mut u),
                ctrl.get_boolean(&detected, &mut d),
                plant.set_float64(&plant_tau, &u[..3]),
                plant.do_step(t, H).0,
                ctrl.do_step(t, H).0,
            ];
            assert!(ok.iter().all(|s| *s == Status::Ok), "step {k}: {ok:?}");
            flags_up += d[0] as usize;
        }
    });
    assert_closed_loop_allocates_nothing(n, STEPS, flags_up);
}
