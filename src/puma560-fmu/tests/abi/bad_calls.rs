//! Calls out of order and bad arguments.

use crate::common::*;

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
    let (mut inst, tau) = torqued(&fmu, "atomic set");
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
    let mut inst = initialized_with(&fmu, "past stop", &[], 0.0, Some(0.01));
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
    // The get or set `name` of one element, the value at `r` (Real) or `n` (Integer,
    // Boolean; String: null).
    let call = |name: &str, i: &Instance<'_>, v: *const u32, r: *mut f64, n: *mut c_int| {
        let (f, c) = (i.f(), i.component);
        // SAFETY: one reference and one value at the pointers unless they are null,
        // which the FMU must refuse before reading or writing.
        unsafe {
            match name {
                "fmi2GetReal" => (f.fmi2GetReal)(c, v, 1, r),
                "fmi2SetReal" => (f.fmi2SetReal)(c, v, 1, r),
                "fmi2GetInteger" => (f.fmi2GetInteger)(c, v, 1, n),
                "fmi2SetInteger" => (f.fmi2SetInteger)(c, v, 1, n),
                "fmi2GetBoolean" => (f.fmi2GetBoolean)(c, v, 1, n),
                "fmi2SetBoolean" => (f.fmi2SetBoolean)(c, v, 1, n),
                "fmi2GetString" => (f.fmi2GetString)(c, v, 1, null_mut()),
                _ => (f.fmi2SetString)(c, v, 1, null()),
            }
        }
    };
    let names = [
        "fmi2GetReal",
        "fmi2SetReal",
        "fmi2GetInteger",
        "fmi2SetInteger",
    ];
    let more = [
        "fmi2GetBoolean",
        "fmi2SetBoolean",
        "fmi2GetString",
        "fmi2SetString",
    ];
    for name in names.into_iter().chain(more) {
        // Null vr.
        let inst = initialized(&fmu, "null vr");
        let st = call(name, &inst, null(), y.as_mut_ptr(), n.as_mut_ptr());
        assert_raw_error(&inst, st, &[name, "null"]);
        // Null values (Real and Integer/Boolean families).
        if !name.contains("String") {
            let inst = initialized(&fmu, "null values");
            let st = call(name, &inst, vr0.as_ptr(), null_mut(), null_mut());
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
