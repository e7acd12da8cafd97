//! The closed loop of both packaged FMUs, driven through their C ABI in the master
//! order of the interface page, against the paper's claims for the default
//! controller (AFTC, NFTSM, super-twisting, SOED) and against the direct Rust loop.

use cosim::closed_loop::{run_direct, run_fmus, run_fmus_jacobi, JacobiMaster, Scenario, Trace};
use fmi2_host::Fmu;

fn fmus() -> &'static (Fmu, Fmu) {
    fmu_build::packaged_fmus()
}

fn run(s: &Scenario) -> Trace {
    let (p, c) = fmus();
    let t = run_fmus(p, c, s).expect("closed loop runs");
    assert!(t.stopped.is_none(), "run stopped: {:?}", t.stopped);
    t
}

fn paper1() -> Scenario {
    Scenario::paper()
        .plant("fault_scenario", "paper1")
        .on_reference()
}

#[test]
fn default_controller_tracks_and_isolates_fault_1() {
    let t = run(&paper1());
    let rmse = t.rmse(0.0);
    println!("RMSE (rad) over 30 s, fault 1, start on the reference: {rmse:?}");
    for (i, r) in rmse.iter().enumerate() {
        assert!(*r < 1e-3, "link {} RMSE {r} >= 1e-3 rad", i + 1);
    }
    let before = t.first_detection(0.0);
    let first = t.first_detection(10.0);
    println!("first detections from t = 0: {before:?}, from t = 10 s: {first:?}");
    let t1 = first[0].expect("fault on actuator 1 detected");
    assert!(
        (10.0..=10.05).contains(&t1),
        "actuator 1 detected at {t1} s, not within 50 ms of 10 s"
    );
    assert_eq!(
        before[0],
        Some(t1),
        "a detection on actuator 1 before the fault"
    );
    assert_eq!(before[1], None, "actuator 2 wrongly flagged");
    assert_eq!(before[2], None, "actuator 3 wrongly flagged");
}

#[test]
fn no_detection_in_a_fault_free_run() {
    let t = run(&Scenario::paper().on_reference());
    assert_eq!(t.first_detection(0.0), [None, None, None]);
    let rmse = t.rmse(0.0);
    assert!(rmse.iter().all(|r| *r < 1e-3), "RMSE {rmse:?}");
}

/// The thresholds: the largest healthy residual of a fault-free run at 1 ms on the
/// reference (the paper's Fig. 2 reading; the motion residual for `torque_threshold`,
/// H̄ for the acceleration thresholds of (30)) times a margin of 1.5, rounded up to a
/// whole unit. This run is the record of how the defaults were chosen; it fails if the
/// model or the controller changes the healthy residual enough to make them stale
/// (`torque_thresholds_come_from_the_fault_free_runs` in tests/conditions.rs checks the
/// torque thresholds over every host condition).
#[test]
fn default_thresholds_come_from_the_healthy_residual() {
    let t = run(&Scenario::paper().on_reference());
    let (torque, accel) = t.max_residuals(0.0, f64::INFINITY);
    println!("healthy residual maxima: torque {torque:?} N.m, acceleration {accel:?} rad/s2");
    let chosen = fmu_models::aftc::DEFAULT_TORQUE_THRESHOLD;
    let chosen_accel = fmu_models::aftc::DEFAULT_THRESHOLD;
    for i in 0..3 {
        let expect = (1.5 * torque[i]).ceil();
        assert_eq!(
            chosen[i],
            expect,
            "torque_threshold[{}]: 1.5 x {} rounded up",
            i + 1,
            torque[i]
        );
        let expect = (1.5 * accel[i]).ceil();
        assert_eq!(
            chosen_accel[i],
            expect,
            "threshold[{}]: 1.5 x {} rounded up",
            i + 1,
            accel[i]
        );
    }
}

/// The arm at rest at q = 0 while the reference starts moving (qd_ref(0) = (0, -omega, 0)),
/// fault 1 at 10 s: from 1 s on, the error stays below 1e-3 rad on every link, the abrupt
/// fault's transient included.
#[test]
fn from_rest_the_error_is_small_after_one_second() {
    let t = run(&Scenario::paper().plant("fault_scenario", "paper1"));
    let e = t.max_error(1.0);
    let after_fault = t.max_error(10.5);
    let rmse = t.rmse(1.0);
    println!("from rest: max |e| over [1, 30] s {e:?} (over [10.5, 30] s {after_fault:?}), RMSE after 1 s {rmse:?}");
    assert!(e.iter().all(|x| *x < 1e-3), "{e:?}");
}

/// Why the defaults are not (45) as written: stepped by explicit Euler with z2 as the
/// acceleration, the TDE loop needs a slow residual filter to be stable, and the slow
/// filter lets the abrupt fault's transient exceed 1e-3 rad. With the default gains and
/// the default 10 ms filter that loop diverges from rest, with a 30 ms filter its error
/// exceeds 1e-3 rad; with the previous defaults (C = 1000, 30 ms) it holds 1e-3 rad until
/// the fault and misses it at the fault.
#[test]
fn soed_as_written_misses_the_fault_transient_bound() {
    let (p, c) = fmus();
    let literal = Scenario::paper()
        .plant("fault_scenario", "paper1")
        .controller("soed_discretization", "euler")
        .controller("soed_acceleration", "z2");
    let fast = run_fmus(p, c, &literal).expect("runs");
    println!("(45) as written, filter 10 ms: stopped {:?}", fast.stopped);
    assert!(
        fast.stopped.is_some() || fast.max_error(1.0).iter().any(|x| *x > 1e-2),
        "{:?}",
        fast.max_error(1.0)
    );
    let slow = literal.clone().controller("filter_time", 0.03);
    let t = run_fmus(p, c, &slow).expect("runs");
    println!(
        "(45) as written, filter 30 ms: stopped {:?}, max |e| over [1, 30] s {:?}",
        t.stopped,
        t.max_error(1.0)
    );
    assert!(t.stopped.is_some() || t.max_error(1.0).iter().any(|x| *x > 1e-3));
    let soed = ftc::Soed::levant(1000.0);
    let previous = slow
        .controller("lambda1", soed.lambda1)
        .controller("lambda2", soed.lambda2)
        .controller("lambda3", soed.lambda3);
    let t = run_fmus(p, c, &previous).expect("runs");
    assert!(t.stopped.is_none(), "{:?}", t.stopped);
    let all = t.max_error(1.0);
    let healthy = t.max_error_in(1.0, 10.0);
    println!("(45) as written, C = 1000, filter 30 ms: max |e| over [1, 10) s {healthy:?}, over [1, 30] s {all:?}");
    assert!(healthy.iter().all(|x| *x < 1e-3), "{healthy:?}");
    assert!(all[0] > 1e-3, "the fault transient is {all:?}");
}

/// A Jacobi master (fmpy's simulate_ssp, Ecos, libcosim) reads the controller's command
/// after the step, before it sets the new measurement. The controller then predicts the
/// position instead of treating the held one as a new sample: without that, the
/// differentiator sees the arm stop for a sample at every step, and at the start that
/// raises a false alarm on actuator 2.
#[test]
fn jacobi_masters_get_commands_from_the_predicted_position() {
    let (p, c) = fmus();
    let master = JacobiMaster::ECOS;
    let s = paper1();
    let predicted = run_fmus_jacobi(p, c, &s, master).expect("runs");
    let held = run_fmus_jacobi(
        p,
        c,
        &s.clone().controller("predict_held_measurement", false),
        master,
    )
    .expect("runs");
    let (healthy, _) = predicted.max_residuals(0.0, 10.0);
    let (healthy_held, _) = held.max_residuals(0.0, 10.0);
    println!(
        "Jacobi: healthy torque residual {healthy:?} (held q: {healthy_held:?}); first detections {:?} (held q: {:?})",
        predicted.first_detection(0.0),
        held.first_detection(0.0)
    );
    let thresholds = fmu_models::aftc::DEFAULT_TORQUE_THRESHOLD;
    assert!((0..3).all(|i| healthy[i] < thresholds[i]), "{healthy:?}");
    let first = predicted.first_detection(0.0);
    assert!(
        first[0].is_some_and(|t| (10.0..10.05).contains(&t)),
        "{first:?}"
    );
    assert_eq!(first[1..], [None, None]);
    assert!(healthy_held[1] > thresholds[1], "{healthy_held:?}");
}

#[test]
fn fmu_loop_equals_the_direct_rust_loop() {
    let s = Scenario {
        stop_time: 12.0,
        ..paper1()
    };
    let a = run(&s);
    let b = run_direct(&s).expect("direct loop");
    assert_eq!(a.time.len(), b.time.len());
    assert_eq!(
        a.q, b.q,
        "the FMU loop must reproduce the Rust loop exactly"
    );
    assert_eq!(a.tau, b.tau);
    assert_eq!(a.detected, b.detected);
}

/// The printed SOED gains (lambda = 5) follow the smooth reference, but not the
/// acceleration step of the fault at 10 s in this loop at 1 ms: the run diverges (ends
/// in a discard) or its error is far above the default's.
#[test]
fn printed_soed_gains_do_not_work_at_one_millisecond() {
    let (p, c) = fmus();
    let s = Scenario {
        stop_time: 12.0,
        ..paper1()
    }
    .controller("lambda1", 5)
    .controller("lambda2", 5)
    .controller("lambda3", 5);
    let t = run_fmus(p, c, &s).expect("runs");
    let failed = t.stopped.is_some() || t.rmse(0.0).iter().any(|r| *r > 1e-2);
    println!(
        "lambda = 5: stopped {:?}, RMSE {:?}",
        t.stopped,
        t.rmse(0.0)
    );
    assert!(failed, "printed gains unexpectedly work: {:?}", t.rmse(0.0));
}

/// FTSM may hit its singularity, and near e = 0 its equivalent control is a velocity
/// feedback of unbounded gain (k2 a2 |e|^(a2 - 1)) that can destabilize the sampled loop:
/// with the SOED gains for C = 1000 it diverges from rest within 2 s. Whichever FMU stops
/// a run must say so with a message, and every torque the controller did return is finite.
#[test]
fn ftsm_never_returns_a_non_finite_torque() {
    let (p, c) = fmus();
    let soed = ftc::Soed::levant(1000.0);
    let slower_soed = |s: Scenario| {
        s.controller("lambda1", soed.lambda1)
            .controller("lambda2", soed.lambda2)
            .controller("lambda3", soed.lambda3)
    };
    let cases = [
        ("defaults, from rest", Scenario::paper(), false),
        (
            "defaults, on the reference",
            Scenario::paper().on_reference(),
            false,
        ),
        ("C = 1000, from rest", slower_soed(Scenario::paper()), true),
    ];
    for (label, start, diverges) in cases {
        let s = Scenario {
            stop_time: 3.0,
            ..start
        }
        .controller("surface", "FTSM");
        let t = run_fmus(p, c, &s).expect("runs");
        assert!(t.tau.iter().flatten().all(|x| x.is_finite()), "{label}");
        println!("FTSM, {label}: stopped {:?}", t.stopped);
        assert_eq!(t.stopped.is_some(), diverges, "{label}");
        if let Some(msg) = &t.stopped {
            assert!(msg.contains("FTSM") || msg.contains("non-finite"), "{msg}");
        }
    }
}

#[test]
fn ntsm_and_nftsm_track_from_rest() {
    for surface in ["NTSM", "NFTSM"] {
        let s = Scenario {
            stop_time: 5.0,
            ..Scenario::paper()
        }
        .controller("surface", surface);
        let t = run(&s);
        assert!(t.tau.iter().flatten().all(|x| x.is_finite()));
        let e = t.max_error(3.0);
        assert!(e.iter().all(|x| *x < 1e-2), "{surface}: {e:?}");
    }
}

/// The defaults are chosen at the study's 1 ms, but a master may step otherwise: at 0.1,
/// 0.5 and 2 ms the loop from rest under fault 1 stays within 1e-3 rad after 1 s
/// (measured 7.0e-4, 7.5e-4, 8.9e-4 on link 1), and still runs at 5 ms (2.6e-3, 4.1e-3).
#[test]
fn other_step_sizes_keep_the_loop_stable() {
    let (p, c) = fmus();
    for (h, bound) in [(1e-4, 1e-3), (5e-4, 1e-3), (2e-3, 1e-3), (5e-3, 1e-2)] {
        let s = Scenario {
            step: h,
            ..Scenario::paper().plant("fault_scenario", "paper1")
        };
        let t = run_fmus(p, c, &s).expect("runs");
        assert!(t.stopped.is_none(), "h = {h}: {:?}", t.stopped);
        let e = t.max_error(1.0);
        println!("h = {h} s: max |e| after 1 s {e:?}");
        assert!(e.iter().all(|x| *x < bound), "h = {h}: {e:?}");
    }
}
