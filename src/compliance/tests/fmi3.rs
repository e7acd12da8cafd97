//! The FMI 3.0 FMUs through their C ABI (dlopen, the master in `fmi3_host`):
//! the closed loop against the FMI 2.0 one, the state machine, the argument checks,
//! discard, FMU states and threads.

use cosim::closed_loop::{run_fmus, Scenario};
use cosim::closed_loop3::run_fmus3;
use fmi3_host::{Fmu3, Instance3, InstantiateError3, DISCARD, ERROR};
use std::sync::OnceLock;

use compliance::support::logged;

/// The packaged FMI 3.0 FMUs (built and packaged with the FMI 2.0 ones), loaded once.
fn fmus3() -> &'static (Fmu3, Fmu3) {
    static FMUS: OnceLock<(Fmu3, Fmu3)> = OnceLock::new();
    FMUS.get_or_init(|| {
        fmu_build::ensure_packaged();
        let load = |spec: &fmu_build::FmuSpec| {
            Fmu3::load(&fmu_build::fmi3::fmu3_path(spec)).unwrap_or_else(|e| panic!("{e}"))
        };
        (
            load(&fmu_build::fmi3::PUMA560),
            load(&fmu_build::fmi3::AFTC),
        )
    })
}

fn plant() -> &'static Fmu3 {
    &fmus3().0
}
fn controller() -> &'static Fmu3 {
    &fmus3().1
}

/// An instance in step mode at t = 0 with the given parameters.
fn stepping<'a>(fmu: &'a Fmu3, parameters: &[(&str, &str)]) -> Instance3<'a> {
    let mut inst = fmu.instantiate("test").expect("instantiates");
    for (n, v) in parameters {
        inst.set_by_name(n, v).expect("parameter accepted");
    }
    inst.enter_initialization_mode(0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

/// Asserts the call failed with fmi3Error and a logged message containing every part.
fn assert_refused<T: std::fmt::Debug>(result: Result<T, fmi3_host::CallError3>, parts: &[&str]) {
    let err = result.expect_err("the call must be refused");
    assert_eq!(err.status, ERROR, "{err}");
    let text = err.log.join("\n");
    for p in parts {
        assert!(text.contains(p), "'{p}' missing from the log:\n{text}");
    }
}

#[test]
fn the_fmi3_closed_loop_gives_the_fmi2_loop_results_to_the_bit() {
    let scenario = Scenario::paper()
        .plant("fault_scenario", "paper1")
        .on_reference();
    let (p2, c2) = fmu_build::packaged_fmus();
    let (p3, c3) = fmus3();
    let fmi2 = run_fmus(p2, c2, &scenario).expect("FMI 2.0 loop");
    let fmi3 = run_fmus3(p3, c3, &scenario).expect("FMI 3.0 loop");
    assert_eq!(fmi2.time.len(), 30_000);
    assert!(fmi2.stopped.is_none() && fmi3.stopped.is_none());
    // Every recorded value (q, qd, tau, error, residual, fault estimate, sliding,
    // detections) equal as f64, not within a tolerance: the same arithmetic.
    assert!(
        fmi2 == fmi3,
        "the FMI 3.0 trace differs from the FMI 2.0 trace"
    );
    // And the loop does what the paper's does: fault 1 flagged on joint 1 only.
    let first = |j: usize| {
        fmi3.detected
            .iter()
            .position(|d| d[j])
            .map(|k| fmi3.time[k])
    };
    let t1 = first(0).expect("fault 1 detected");
    assert!((10.0..10.05).contains(&t1), "detected at {t1}");
    assert_eq!((first(1), first(2)), (None, None));
}

#[test]
fn version_and_instantiation_checks() {
    let p = plant();
    assert_eq!(p.version(), "3.0");
    // What the FMU logged when it returned NULL from `function`.
    let refused = |function: &str, result: Result<(), InstantiateError3>| match result {
        Err(InstantiateError3::Refused { function: f, log }) if f == function => log,
        other => panic!("{function} must return NULL: {other:?}"),
    };
    let co_simulation = "fmi3InstantiateCoSimulation";
    let log = refused(
        co_simulation,
        p.instantiate_with("x", "{not-the-token}", false).map(drop),
    );
    assert!(logged(&log, &["instantiationToken"]), "{log:?}");
    let token = p.info.instantiation_token.clone();
    let log = refused(
        co_simulation,
        p.instantiate_with("", &token, false).map(drop),
    );
    assert!(logged(&log, &["instanceName is empty"]), "{log:?}");
    let log = refused(
        co_simulation,
        p.instantiate_with("x", &token, true).map(drop),
    );
    assert!(logged(&log, &["hasEventMode"]), "{log:?}");
    // The plant declares Model Exchange, the controller does not.
    p.instantiate_model_exchange("x")
        .expect("the plant's Model Exchange");
    let log = refused(
        "fmi3InstantiateModelExchange",
        controller().instantiate_model_exchange("x"),
    );
    assert!(
        logged(&log, &["does not declare Model Exchange"]),
        "{log:?}"
    );
    // The tokens of the two FMUs differ, and neither accepts the other's.
    let other = controller().info.instantiation_token.clone();
    assert_ne!(token, other);
    assert!(p.instantiate_with("x", &other, false).is_err());
}

#[test]
fn the_state_machine_refuses_calls_out_of_sequence() {
    let p = plant();
    let q = p.info.vr("q").unwrap();
    let tau = p.info.vr("tau").unwrap();
    let q0 = p.info.vr("q0").unwrap();

    let mut inst = p.instantiate("a").unwrap();
    let mut y = [0.0; 3];
    assert_refused(
        inst.get_float64(&[q], &mut y),
        &["fmi3GetFloat64", "Instantiated"],
    );
    // An error state accepts only reset (and free): the refusals stick until then.
    assert_refused(inst.exit_initialization_mode(), &["Error"]);
    inst.reset().unwrap();
    assert_refused(
        inst.do_step(0.0, 1e-3).map_err(|(e, _)| e),
        &["fmi3DoStep", "Instantiated"],
    );
    inst.reset().unwrap();
    assert_refused(inst.terminate(), &["fmi3Terminate"]);
    inst.reset().unwrap();
    // Event Mode is not declared for Co-Simulation: refused in every state.
    assert_refused(
        inst.enter_event_mode(),
        &["fmi3EnterEventMode", "Instantiated"],
    );
    inst.reset().unwrap();
    let mut stepping_plant = stepping(p, &[]);
    assert_refused(
        stepping_plant.enter_event_mode(),
        &["fmi3EnterEventMode", "Step Mode"],
    );
    let mut stepping_controller = stepping(controller(), &[]);
    assert_refused(stepping_controller.enter_event_mode(), &["hasEventMode"]);

    // Parameters before initialization, inputs after, never outputs.
    inst.set_float64(&[q0], &[0.1, 0.2, 0.3]).unwrap();
    assert_refused(inst.set_float64(&[q], &[0.0; 3]), &["q", "cannot be set"]);
    inst.reset().unwrap();
    inst.set_float64(&[q0], &[0.1, 0.2, 0.3]).unwrap();
    inst.enter_initialization_mode(0.0, Some(1.0)).unwrap();
    inst.get_float64(&[q], &mut y).unwrap();
    assert_eq!(
        y,
        [0.1, 0.2, 0.3],
        "initialization mode computes the outputs"
    );
    inst.exit_initialization_mode().unwrap();
    assert_refused(
        inst.set_float64(&[q0], &[0.0; 3]),
        &["q0", "cannot be set", "Step Mode"],
    );
    inst.reset().unwrap();
    inst.enter_initialization_mode(0.0, Some(1.0)).unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.set_float64(&[tau], &[1.0, 2.0, 3.0]).unwrap();
    let r = inst.do_step(0.0, 0.5).unwrap();
    assert!(!r.terminate_simulation && !r.early_return && !r.event_handling_needed);
    assert_eq!(r.last_successful_time, 0.5);
    // Time is the independent variable, value reference 0.
    let mut t = [0.0];
    inst.get_float64(&[0], &mut t).unwrap();
    assert_eq!(t, [0.5]);
    // Past the stop time, or from another communication point: refused.
    assert_refused(inst.do_step(0.5, 0.6).map_err(|(e, _)| e), &["stopTime"]);
    inst.reset().unwrap();
    inst.enter_initialization_mode(0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_refused(
        inst.do_step(0.1, 1e-3).map_err(|(e, _)| e),
        &["currentCommunicationPoint 0.1"],
    );
    inst.reset().unwrap();
    inst.enter_initialization_mode(0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_refused(
        inst.do_step(0.0, -1e-3).map_err(|(e, _)| e),
        &["communicationStepSize"],
    );
    inst.reset().unwrap();
    inst.enter_initialization_mode(0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.terminate().unwrap();
    // Terminated: values can be read, no step.
    inst.get_float64(&[q], &mut y).unwrap();
    assert_refused(inst.do_step(0.0, 1e-3).map_err(|(e, _)| e), &["Terminated"]);
}

#[test]
fn arguments_are_checked_including_array_sizes() {
    let p = plant();
    let info = &p.info;
    let (q, qd, tau) = (
        info.vr("q").unwrap(),
        info.vr("qd").unwrap(),
        info.vr("tau").unwrap(),
    );
    let scenario = info.vr("fault_scenario").unwrap();
    let uncertainty = info.vr("uncertainty").unwrap();
    let mut inst = stepping(p, &[]);
    let mut y = [0.0; 7];
    // Arrays count all their elements in nValues.
    inst.get_float64_n(&[q, qd], &mut y, 6).unwrap();
    assert_refused(
        inst.get_float64_n(&[q, qd], &mut y, 7),
        &["nValues = 7", "hold 6 values"],
    );
    let mut inst = stepping(p, &[]);
    assert_refused(
        inst.get_float64_n(&[q], &mut y, 1),
        &["nValues = 1", "hold 3"],
    );
    let mut inst = stepping(p, &[]);
    assert_refused(inst.set_float64_n(&[tau], &[1.0; 7], 2), &["nValues = 2"]);
    let mut inst = stepping(p, &[]);
    assert_refused(inst.get_float64_null(&[q], 3), &["null"]);
    let mut inst = stepping(p, &[]);
    assert_refused(
        inst.get_float64(&[999], &mut y[..1]),
        &["no variable has value reference 999"],
    );
    // The wrong family of functions for the variable's type.
    let mut inst = stepping(p, &[]);
    let mut e = [0i64; 1];
    assert_refused(
        inst.get_int64(&[q], &mut e),
        &["q", "Float64", "not a variable of this function"],
    );
    let mut inst = stepping(p, &[]);
    assert_refused(
        inst.get_float64(&[scenario], &mut y[..1]),
        &["fault_scenario", "Enumeration"],
    );
    let mut inst = stepping(p, &[]);
    let mut i = [0i32; 1];
    assert_refused(inst.get_int32(&[scenario], &mut i), &["fault_scenario"]);
    let mut inst = stepping(p, &[]);
    let mut f = [0f32; 1];
    assert_refused(inst.get_float32(&[q], &mut f), &["q"]);
    let mut inst = stepping(p, &[]);
    inst.get_float32(&[], &mut []).unwrap();
    // Values: finite, in range, items of their enumeration; a refused set changes nothing.
    inst.set_float64(&[tau], &[1.0, 2.0, 3.0]).unwrap();
    assert_refused(
        inst.set_float64(&[tau], &[1.0, f64::NAN, 3.0]),
        &["tau[2] = NaN", "not a finite"],
    );
    let mut inst = p.instantiate("x").unwrap();
    assert_refused(
        inst.set_int64(&[scenario], &[9]),
        &[
            "fault_scenario = 9",
            "not an item of FaultScenario",
            "2=paper1",
        ],
    );
    let mut inst = p.instantiate("x").unwrap();
    let max_step = info.vr("max_step").unwrap();
    assert_refused(
        inst.set_float64(&[max_step], &[-1.0]),
        &["max_step = -1", "outside its declared range"],
    );
    let mut inst = p.instantiate("x").unwrap();
    // Any non-zero byte is a true Boolean; the parameters are read at initialization.
    inst.set_boolean_bytes(&[uncertainty], &[7]).unwrap();
    inst.enter_initialization_mode(0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut b = [false];
    inst.get_boolean(&[uncertainty], &mut b).unwrap();
    assert_eq!(b, [true]);
    assert_refused(inst.do_step_null_outputs(0.0, 1e-3), &["must not be null"]);
    // Invalid parameters are refused when initialization ends, naming the parameter.
    let mut inst = p.instantiate("x").unwrap();
    inst.set_by_name("fault_scenario", "custom").unwrap();
    inst.set_by_name("fault[2].kind", "bias").unwrap();
    inst.set_by_name("fault[2].rate", "0").unwrap();
    inst.enter_initialization_mode(0.0, None).unwrap();
    assert_refused(inst.exit_initialization_mode(), &["fault[2].rate = 0"]);
    // A pointer that is not an instance of this FMU is refused, not dereferenced as one.
    let mut fake = [0u64; 16];
    assert_eq!(p.do_step_on_foreign_pointer(&mut fake), ERROR);
}

#[test]
fn enumeration_arrays_and_booleans_through_the_controller() {
    let c = controller();
    let info = &c.info;
    let detected = info.vr("fault_detected").unwrap();
    let controller_vr = info.vr("controller").unwrap();
    let mut inst = stepping(c, &[("controller", "CTC")]);
    let mut e = [0i64];
    inst.get_int64(&[controller_vr], &mut e).unwrap();
    assert_eq!(e, [info.enumerations["Controller"]["CTC"]]);
    let mut d = [true; 3];
    inst.get_boolean(&[detected], &mut d).unwrap();
    assert_eq!(d, [false; 3]);
    // fault_detected is an output: never set.
    assert_refused(
        inst.set_boolean_bytes(&[detected], &[1, 0, 0]),
        &["fault_detected", "cannot be set"],
    );
}

#[test]
fn a_diverging_step_is_discarded_with_terminate_simulation() {
    let p = plant();
    let tau = p.info.vr("tau").unwrap();
    let q = p.info.vr("q").unwrap();
    let mut inst = stepping(p, &[]);
    inst.do_step(0.0, 1e-3).unwrap();
    inst.set_float64(&[tau], &[1e300; 3]).unwrap();
    let (err, r) = inst.do_step(1e-3, 1e-3).unwrap_err();
    assert_eq!(err.status, DISCARD, "{err}");
    assert!(
        err.log.iter().any(|m| m.contains("logStatusDiscard")),
        "{err}"
    );
    assert!(r.terminate_simulation);
    assert_eq!(r.last_successful_time, 1e-3);
    // The model cannot go on: a further step is refused, the values stay readable.
    let mut y = [0.0; 3];
    inst.get_float64(&[q], &mut y).unwrap();
    assert!(y.iter().all(|x| x.is_finite()));
    let (err, r) = inst.do_step(1e-3, 1e-3).unwrap_err();
    assert_eq!(err.status, ERROR);
    assert!(err.log.join(" ").contains("discarded"), "{err}");
    assert!(r.terminate_simulation);
}

#[test]
fn fmu_states_round_trip_and_are_checked() {
    let p = plant();
    let tau = p.info.vr("tau").unwrap();
    let y_vr = [p.info.vr("q").unwrap(), p.info.vr("qd").unwrap()];
    let run = |inst: &mut Instance3<'_>, from: usize, steps: usize| -> Vec<[f64; 6]> {
        let mut out = Vec::new();
        for k in from..from + steps {
            let t = k as f64 * 1e-3;
            inst.set_float64(&[tau], &[(t * 3.0).sin(), 2.0 * t, -1.0])
                .unwrap();
            inst.do_step(t, 1e-3).unwrap();
            let mut y = [0.0; 6];
            inst.get_float64(&y_vr, &mut y).unwrap();
            out.push(y);
        }
        out
    };
    let mut a = stepping(p, &[("fault_scenario", "paper1"), ("q0[3]", "0.3")]);
    run(&mut a, 0, 500);
    let state = a.get_state().unwrap();
    let bytes = a.serialize(&state).unwrap();
    assert_eq!(&bytes[..8], b"FMI3STAT");
    let first = run(&mut a, 500, 500);
    // Restored in place, the run repeats to the bit.
    a.set_state(&state).unwrap();
    assert_eq!(run(&mut a, 500, 500), first);
    a.free_state(state).unwrap();
    // Serialized, then restored in another instance.
    let mut b = stepping(p, &[]);
    let restored = b.deserialize(&bytes).unwrap();
    b.set_state(&restored).unwrap();
    assert_eq!(run(&mut b, 500, 500), first);
    b.free_state(restored).unwrap();
    // Damaged, truncated or foreign bytes are refused.
    let mut damaged = bytes.clone();
    let at = damaged.len() / 2;
    damaged[at] ^= 0x10;
    let mut c = stepping(p, &[]);
    assert_refused(
        c.deserialize(&damaged).map(|_| ()),
        &["fmi3DeserializeFMUState", "refused"],
    );
    let mut c = stepping(p, &[]);
    assert_refused(
        c.deserialize(&bytes[..bytes.len() - 1]).map(|_| ()),
        &["bytes"],
    );
    let mut ctrl = stepping(controller(), &[]);
    assert_refused(
        ctrl.deserialize(&bytes).map(|_| ()),
        &["instantiation token"],
    );
    let mut ctrl = stepping(controller(), &[]);
    let ctrl_state = ctrl.get_state().unwrap();
    let mut c = stepping(p, &[]);
    // Another FMU's state pointer is recognized as foreign (not read as a plant's).
    assert_refused(c.set_state(&ctrl_state), &["another FMU"]);
    ctrl.free_state(ctrl_state).unwrap();
}

#[test]
fn instances_run_on_eight_threads_with_the_same_results() {
    let p = plant();
    let tau = p.info.vr("tau").unwrap();
    let q = p.info.vr("q").unwrap();
    let run = move || {
        let mut inst = stepping(p, &[("q0[3]", "0.3")]);
        let mut y = [0.0; 3];
        for k in 0..2000 {
            let t = k as f64 * 1e-3;
            inst.set_float64(&[tau], &[1.0, (5.0 * t).cos(), 0.0])
                .unwrap();
            inst.do_step(t, 1e-3).unwrap();
        }
        inst.get_float64(&[q], &mut y).unwrap();
        y
    };
    let alone = run();
    let results: Vec<[f64; 3]> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8).map(|_| s.spawn(run)).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(
        results.iter().all(|r| *r == alone),
        "{results:?} vs {alone:?}"
    );
}

/// The README's table of FMI 3.0 arrays lists exactly the arrays of each FMU.
#[test]
fn readme_lists_the_fmi3_arrays() {
    let readme =
        std::fs::read_to_string(fmu_build::workspace_root().join("README.md")).expect("README.md");
    for (label, spec) in [
        ("| Puma560 |", fmu_build::fmi3::PUMA560),
        ("| Aftc |", fmu_build::fmi3::AFTC),
    ] {
        let row = readme
            .lines()
            .find(|l| l.starts_with(label))
            .unwrap_or_else(|| panic!("README has no row {label}"));
        let arrays_cell = row.split('|').nth(2).expect("an arrays column");
        let mut listed: Vec<&str> = arrays_cell.split('`').skip(1).step_by(2).collect();
        let d = fmu_build::fmi3::description(&spec);
        let mut declared: Vec<&str> = d
            .variables
            .iter()
            .filter(|v| v.dimension.is_some())
            .map(|v| v.name.as_str())
            .collect();
        listed.sort_unstable();
        declared.sort_unstable();
        assert_eq!(listed, declared, "README row {label}");
    }
}

/// modelDescription/fmi3/*.xml are what the code declares (the packager also refuses to
/// package when they drift).
#[test]
fn committed_fmi3_descriptions_are_current() {
    for spec in fmu_build::fmi3::ALL {
        fmu_build::fmi3::check_committed_description(&spec).unwrap_or_else(|e| panic!("{e}"));
    }
}

// The guarantees of the FMI 2.0 layer, through the FMI 3.0 C ABI (the same core):
// final values after terminate, independent output groups, tunable parameters,
// exact communication points and steps that do not advance the time.

const H: f64 = 1e-3;

fn vr3(fmu: &Fmu3, name: &str) -> u32 {
    fmu.info.vr(name).unwrap_or_else(|e| panic!("{e}"))
}

/// Every Float64 output of the plant, as bits.
fn plant_outputs(inst: &mut Instance3<'_>) -> Vec<u64> {
    let vrs: Vec<u32> = ["q", "qd", "qdd", "tau_actual"]
        .iter()
        .map(|n| vr3(plant(), n))
        .collect();
    let mut y = [0.0; 12];
    inst.get_float64(&vrs, &mut y).expect("read the outputs");
    y.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn the_plant_reports_its_final_values_after_fmi3_terminate() {
    let tau = vr3(plant(), "tau");
    let run = |read_before: bool| {
        let mut inst = stepping(plant(), &[]);
        inst.set_float64(&[tau], &[10.0, 5.0, -3.0]).unwrap();
        for k in 0..100 {
            inst.do_step(k as f64 * H, H).unwrap();
        }
        let before = read_before.then(|| plant_outputs(&mut inst));
        inst.terminate().unwrap();
        (before, plant_outputs(&mut inst))
    };
    let (_, unread) = run(false);
    let (before, after) = run(true);
    assert_eq!(
        Some(after.clone()),
        before,
        "a read after terminate repeats the read before"
    );
    assert_eq!(
        unread, after,
        "the final values do not depend on earlier reads"
    );
    let q: Vec<f64> = unread[..3].iter().map(|b| f64::from_bits(*b)).collect();
    // Pushed by 10 N.m for 0.1 s from rest, joint 1 has moved (not the start value 0).
    assert!(q[0] > 1e-4, "q after the run: {q:?}");
}

#[test]
fn q_is_readable_whatever_the_torque_in_fmi3() {
    let (tau, q, qd, qdd) = (
        vr3(plant(), "tau"),
        vr3(plant(), "q"),
        vr3(plant(), "qd"),
        vr3(plant(), "qdd"),
    );
    let mut inst = stepping(plant(), &[("q0[2]", "0.3")]);
    inst.set_float64(&[tau], &[10.0, 5.0, -3.0]).unwrap();
    for k in 0..20 {
        inst.do_step(k as f64 * H, H).unwrap();
    }
    let mut ok = [0.0; 6];
    inst.get_float64(&[q, qd], &mut ok).unwrap();
    inst.set_float64(&[tau], &[f64::MAX; 3]).unwrap();
    let mut now = [0.0; 6];
    inst.get_float64(&[q, qd], &mut now)
        .expect("q and qd do not depend on tau");
    assert_eq!(now, ok);
    inst.log.clear();
    let e = inst
        .get_float64(&[qdd], &mut [0.0; 3])
        .expect_err("the dynamics of DBL_MAX N.m");
    assert_eq!(e.status, DISCARD, "{e}");
    assert!(
        e.log.iter().any(|m| m.contains("fmi3GetFloat64")),
        "a message says why: {:?}",
        e.log
    );
    // The refusal changed nothing: q still reads, and the step with this torque is
    // the one that fails (terminateSimulation).
    inst.get_float64(&[q, qd], &mut now).unwrap();
    assert_eq!(now, ok);
    let (e, result) = inst
        .do_step(20.0 * H, H)
        .expect_err("a step with DBL_MAX N.m");
    assert_eq!(e.status, DISCARD, "{e}");
    assert!(result.terminate_simulation);
}

#[test]
fn a_tunable_parameter_is_set_in_step_mode_and_an_invalid_one_refused() {
    // The plant: a bias on actuator 1 injected mid-run acts from that point on.
    let (tau, tau_actual) = (vr3(plant(), "tau"), vr3(plant(), "tau_actual"));
    let mut p = stepping(
        plant(),
        &[("fault_scenario", "custom"), ("uncertainty", "false")],
    );
    p.set_float64(&[tau], &[1.0, 2.0, 3.0]).unwrap();
    for k in 0..10 {
        p.do_step(k as f64 * H, H).unwrap();
    }
    let mut y = [0.0; 3];
    p.get_float64(&[tau_actual], &mut y).unwrap();
    assert_eq!(y, [1.0, 2.0, 3.0]);
    p.set_by_name("fault.time", "0.0")
        .expect("tunable in Step Mode");
    p.set_by_name("fault.value", "7.0").unwrap();
    p.set_by_name("fault[1].kind", "bias").unwrap();
    p.get_float64(&[tau_actual], &mut y).unwrap();
    assert_eq!(
        y,
        [8.0, 2.0, 3.0],
        "the fault acts from the current point on"
    );
    p.do_step(10.0 * H, H).expect("the run goes on");

    // The controller: a valid retuning is taken, an invalid one refused with its name,
    // the previous value kept and the instance still stepping.
    let mut c = stepping(controller(), &[]);
    let threshold = vr3(controller(), "torque_threshold");
    c.do_step(0.0, H).unwrap();
    c.set_float64(&[threshold], &[9.0, 9.0, 9.0])
        .expect("a threshold is tunable");
    let eta = vr3(controller(), "eta");
    let mut before = [0.0];
    c.get_float64(&[eta], &mut before).unwrap();
    c.log.clear();
    assert_refused(
        c.set_float64(&[eta], &[-1.0]),
        &["eta", "previous values stay in force"],
    );
    let mut after = [0.0];
    c.get_float64(&[eta], &mut after).unwrap();
    assert_eq!(after, before, "the refused value is not kept");
    let mut t = [0.0; 3];
    c.get_float64(&[threshold], &mut t).unwrap();
    assert_eq!(t, [9.0; 3]);
    c.do_step(H, H).expect("the instance is still in Step Mode");
    // A fixed parameter stays refused after initialization.
    let l = vr3(controller(), "l");
    assert_refused(
        c.set_float64(&[l], &[11.0]),
        &["cannot be set", "Step Mode"],
    );
}

#[test]
fn communication_points_are_exact_at_1_7e9() {
    let t0 = 1.7e9;
    for fmu in [plant(), controller()] {
        let mut inst = fmu.instantiate("epoch").unwrap();
        inst.enter_initialization_mode(t0, None).unwrap();
        inst.exit_initialization_mode().unwrap();
        // A master computing t0 + k h (fmpy) is within rounding of the FMU's t += h.
        for k in 0..1000 {
            let point = t0 + k as f64 * H;
            let r = inst.do_step(point, H).unwrap();
            assert_eq!(r.last_successful_time, point + H);
        }
        let now = t0 + 1000.0 * H;
        // Half a second ahead, or 10 µs behind (42 ulps at 1.7e9): refused.
        for point in [now + 0.5, now - 1e-5] {
            let mut inst2 = fmu.instantiate("epoch off").unwrap();
            inst2.enter_initialization_mode(now, None).unwrap();
            inst2.exit_initialization_mode().unwrap();
            let (e, _) = inst2.do_step(point, H).expect_err("not the FMU's time");
            assert_eq!(e.status, ERROR);
            assert!(
                logged(&e.log, &["does not match", "expected"]),
                "{:?}",
                e.log
            );
        }
    }
}

#[test]
fn steps_that_do_not_advance_the_time_are_refused_in_fmi3() {
    for fmu in [plant(), controller()] {
        let mut inst = fmu.instantiate("short").unwrap();
        inst.enter_initialization_mode(1.7e9, None).unwrap();
        inst.exit_initialization_mode().unwrap();
        // 1e-8 s is below half an ulp of 1.7e9 s (0.12 µs).
        let (e, r) = inst.do_step(1.7e9, 1e-8).expect_err("does not advance");
        assert_eq!(e.status, ERROR);
        assert!(!r.terminate_simulation);
        assert!(
            e.log
                .iter()
                .any(|m| m.contains("does not advance the time")),
            "{:?}",
            e.log
        );
    }
    // The controller's smallest step (MIN_STEP, 1 ns): a shorter one is refused, that
    // one is taken.
    let mut c = stepping(controller(), &[]);
    let (e, _) = c
        .do_step(0.0, 1e-12)
        .expect_err("shorter than the controller samples");
    assert!(
        e.log.iter().any(|m| m.contains("smallest step")),
        "{:?}",
        e.log
    );
    let mut c = stepping(controller(), &[]);
    c.do_step(0.0, 1e-9).expect("the smallest step");
    c.do_step(1e-9, H).expect("and on");
}

/// The state carries which output groups are stale (format 2, as FMI 2.0's format 3):
/// a state taken with tau = DBL_MAX set but not computed is restored, serialized or
/// not, with q readable and qdd still refused, and a state taken after a read of qdd
/// gives qdd back as it was read.
#[test]
fn fmu_states_carry_the_stale_output_groups() {
    let p = plant();
    let (tau, q, qdd) = (vr3(p, "tau"), vr3(p, "q"), vr3(p, "qdd"));
    let mut a = stepping(p, &[("q0[2]", "0.3")]);
    a.set_float64(&[tau], &[10.0, 5.0, -3.0]).unwrap();
    for k in 0..5 {
        a.do_step(k as f64 * H, H).unwrap();
    }
    let mut qdd_read = [0.0; 3];
    a.get_float64(&[qdd], &mut qdd_read).unwrap();
    let current = a.get_state().unwrap();
    let current_bytes = a.serialize(&current).unwrap();
    a.set_float64(&[tau], &[f64::MAX; 3]).unwrap();
    let stale = a.get_state().unwrap();
    let stale_bytes = a.serialize(&stale).unwrap();
    assert_eq!(
        u32::from_le_bytes(stale_bytes[8..12].try_into().unwrap()),
        2
    );
    for bytes in [None, Some(&stale_bytes)] {
        let mut b = stepping(p, &[]);
        let s = match bytes {
            Some(bytes) => b.deserialize(bytes).unwrap(),
            None => a.get_state().unwrap(),
        };
        b.set_state(&s).unwrap();
        b.get_float64(&[q], &mut [0.0; 3]).expect("q is current");
        let e = b
            .get_float64(&[qdd], &mut [0.0; 3])
            .expect_err("qdd is stale");
        assert_eq!(e.status, DISCARD, "{e}");
        b.free_state(s).unwrap();
    }
    let mut b = stepping(p, &[]);
    let s = b.deserialize(&current_bytes).unwrap();
    b.set_state(&s).unwrap();
    let mut y = [0.0; 3];
    b.get_float64(&[qdd], &mut y).unwrap();
    assert_eq!(y, qdd_read);
    b.free_state(s).unwrap();
    a.free_state(stale).unwrap();
    a.free_state(current).unwrap();
}
