//! The hosts refuse calls whose arguments do not fit the caller's buffers (value
//! references and values that differ in number, nValues beyond the buffer, more
//! Booleans than a call takes, a category with a NUL byte) with an error naming the
//! function and what was wrong, before calling the FMU: never with a panic, and the
//! instance stays usable.

use fmi3_host::Fmu3;

#[test]
fn fmi2_gets_and_sets_refuse_counts_that_differ() {
    let (plant, ctrl) = fmu_build::packaged_fmus();
    let initialized = |fmu: &'static fmi2_host::Fmu| {
        let mut inst = fmu.instantiate("counts", false).expect("instance");
        inst.setup_experiment(0.0, None).expect("setup");
        inst.enter_initialization_mode().expect("initialization");
        inst.exit_initialization_mode().expect("initialized");
        inst
    };
    let mut p = initialized(plant);
    let q = plant.info.vr3("q").expect("q");
    let refused = |e: fmi2_host::CallError, function: &str, says: &str| {
        assert_eq!(e.function, function);
        assert!(e.to_string().contains("returned Error"), "{e}");
        assert!(e.log.iter().any(|m| m.contains(says)), "{e}");
    };
    let says = "3 value references but 2 values (not called)";
    refused(
        p.get_real(&q, &mut [0.0; 2]).unwrap_err(),
        "fmi2GetReal",
        says,
    );
    refused(p.set_real(&q, &[0.0; 2]).unwrap_err(), "fmi2SetReal", says);
    refused(
        p.get_integer(&q, &mut [0; 2]).unwrap_err(),
        "fmi2GetInteger",
        says,
    );
    refused(
        p.set_integer(&q, &[0; 2]).unwrap_err(),
        "fmi2SetInteger",
        says,
    );
    let mut y = [f64::NAN; 3];
    p.get_real(&q, &mut y).expect("a get that fits still works");
    assert!(y.iter().all(|v| v.is_finite()), "{y:?}");

    let mut c = initialized(ctrl);
    let detected = ctrl.info.vr3("fault_detected").expect("fault_detected");
    refused(
        c.get_boolean(&detected, &mut [false; 4]).unwrap_err(),
        "fmi2GetBoolean",
        "3 value references but 4 values (not called)",
    );
    refused(
        c.set_boolean(&detected, &[false; 2]).unwrap_err(),
        "fmi2SetBoolean",
        says,
    );
    let mut d = [true; 3];
    c.get_boolean(&detected, &mut d)
        .expect("a get that fits still works");
    assert_eq!(d, [false; 3], "no fault detected before the first step");
}

#[test]
fn fmi3_gets_and_sets_refuse_what_does_not_fit_the_buffer() {
    let paths = fmu_build::ensure_packaged();
    let find = |stem: &str| {
        paths
            .iter()
            .find(|p| p.parent().is_some_and(|d| d.ends_with("fmi3")) && p.ends_with(stem))
            .unwrap_or_else(|| panic!("{stem} among {paths:?}"))
    };
    let plant = Fmu3::load(find("Puma560.fmu")).expect("Puma560.fmu (FMI 3.0)");
    let ctrl = Fmu3::load(find("Aftc.fmu")).expect("Aftc.fmu (FMI 3.0)");
    let initialized = |fmu| {
        let mut inst = Fmu3::instantiate(fmu, "buffers").expect("instance");
        inst.enter_initialization_mode(0.0, None)
            .expect("initialization");
        inst.exit_initialization_mode().expect("initialized");
        inst
    };
    let mut p = initialized(&plant);
    let q = [plant.info.vr("q").expect("q")];
    let refused = |e: fmi3_host::CallError3, function: &str, says: &str| {
        assert_eq!(e.function, function);
        assert_eq!(e.status, fmi3_host::ERROR, "{e}");
        assert!(e.log.iter().any(|m| m.contains(says)), "{e}");
    };
    let beyond = "nValues 4 beyond the 3 values of the buffer (not called)";
    refused(
        p.get_float64_n(&q, &mut [0.0; 3], 4).unwrap_err(),
        "fmi3GetFloat64",
        beyond,
    );
    refused(
        p.set_float64_n(&q, &[0.0; 3], 4).unwrap_err(),
        "fmi3SetFloat64",
        beyond,
    );
    refused(
        p.set_debug_logging(true, &["log\0All"]).unwrap_err(),
        "fmi3SetDebugLogging",
        "a category holds a NUL byte (not called)",
    );
    let mut y = [f64::NAN; 3];
    p.get_float64(&q, &mut y)
        .expect("a get that fits still works");
    assert!(y.iter().all(|v| v.is_finite()), "{y:?}");

    let mut c = initialized(&ctrl);
    let detected = [ctrl.info.vr("fault_detected").expect("fault_detected")];
    refused(
        c.get_boolean(&detected, &mut [false; 17]).unwrap_err(),
        "fmi3GetBoolean",
        "at most 16 Booleans per call, not 17 (not called)",
    );
    let mut d = [true; 3];
    c.get_boolean(&detected, &mut d)
        .expect("a get that fits still works");
    assert_eq!(d, [false; 3], "no fault detected before the first step");
}
