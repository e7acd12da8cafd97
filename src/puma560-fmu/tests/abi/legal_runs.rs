//! Legal runs compared with the physics crate.

use crate::common::*;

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
    let mut inst = initialized_with(&fmu, "paper1", &[("fault_scenario", "paper1")], 0.0, None);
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
    let mut inst = initialized_with(
        &fmu,
        "custom",
        &[
            ("fault_scenario", "custom"),
            ("fault[2].kind", "bias"),
            ("fault[2].time", "0.25"),
            ("fault[2].value", "3"),
        ],
        0.0,
        None,
    );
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
    let (st, last) = real_status(&inst, LAST_SUCCESSFUL_TIME);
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
    let experiment = cosim::reference::Experiment {
        stop: 0.5,
        ..Default::default()
    };
    let rows = experiment.run().unwrap();
    let (tau, q, qd) = (vr3(&fmu, "tau"), vr3(&fmu, "q"), vr3(&fmu, "qd"));
    let mut inst = initialized_with(
        &fmu,
        "reference",
        &[("fault_scenario", "paper1")],
        0.0,
        Some(experiment.stop),
    );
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
