//! Unsupported functions, status kinds, and a divergence that discards the step.

use crate::common::*;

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
