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
    use Fmi2Status::{Discard, Ok};
    // No asynchronous step is ever pending: those kinds have no answer.
    assert_eq!(status(&inst, DO_STEP_STATUS), Discard);
    assert_eq!(status(&inst, PENDING_STATUS), Discard);
    assert_eq!(real_status(&inst, LAST_SUCCESSFUL_TIME), (Ok, 0.25));
    assert_eq!(real_status(&inst, TERMINATED).0, Discard);
    assert_eq!(boolean_status(&inst, TERMINATED), (Ok, 0));
    assert_eq!(boolean_status(&inst, LAST_SUCCESSFUL_TIME).0, Discard);
    assert_eq!(integer_status(&inst, DO_STEP_STATUS), Discard);
    assert_eq!(string_status(&inst, PENDING_STATUS), Discard);
    let log = inst.log.messages();
    assert_logged(&log, &["logStatusDiscard", "fmi2GetStatus"]);
    assert_logged(&log, &["logStatusDiscard", "fmi2GetStringStatus"]);
    // Still stepping: Discard of a status query is not a failed step.
    inst.do_step(0.25, H).unwrap();
    // Not before the first step.
    let inst = fmu.instantiate("status early", false).unwrap();
    let (st, _) = real_status(&inst, LAST_SUCCESSFUL_TIME);
    assert_raw_error(&inst, st, &["fmi2GetRealStatus", "instantiated"]);
}

#[test]
fn divergence_discards_the_step_and_terminates() {
    let fmu = load();
    let (mut inst, tau) = torqued(&fmu, "diverge");
    inst.do_step(0.0, 0.1).unwrap();
    inst.do_step(0.1, 0.1).unwrap();
    let before = get3(&mut inst, vr3(&fmu, "q"));
    set3(&mut inst, tau, [1e300, 1e300, 1e300]);
    let e = inst.do_step(0.2, 0.1).expect_err("a diverging step");
    assert_eq!(e.status, Fmi2Status::Discard, "{e}");
    assert_logged(&e.log, &["logStatusDiscard", "fmi2DoStep", "non-finite"]);
    let (st, terminated) = boolean_status(&inst, TERMINATED);
    assert_eq!(st, Fmi2Status::Ok);
    assert_eq!(terminated, 1, "fmi2Terminated after the discard");
    let (st, last) = real_status(&inst, LAST_SUCCESSFUL_TIME);
    assert_eq!(st, Fmi2Status::Ok);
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
