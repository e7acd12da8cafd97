//! The fault diagnosis and the tracking under the host conditions of the condition
//! matrix (`study::conditions`), through the packaged FMUs' C ABI with the default
//! parameters. `conditions_that_hold` asserts what this version achieves;
//! `every_condition_of_the_matrix` asserts the whole goal and fails today (run it with
//! `-- --ignored`; the README's condition table is its measurement).

use study::closed_loop::Trace;
use study::conditions::{
    fault_free_from_rest, fault_free_on_reference, flagged_samples, paper1, startup_bias,
    Condition, Fault, Isolation, CONDITIONS, CUSTOM_FAULTS, STARTUP_FAULT_TIME,
};

fn run(c: &Condition, s: study::closed_loop::Scenario) -> Trace {
    let (p, f) = fmu_build::packaged_fmus();
    c.run(p, f, &s).unwrap_or_else(|e| panic!("{e}"))
}

fn condition(name: &str) -> Condition {
    *CONDITIONS
        .iter()
        .find(|c| c.name == name)
        .expect("a condition")
}

/// Every failure of `c` against the goal, as text (empty when it holds); of the custom
/// faults, those `custom` selects.
fn failures(
    c: &Condition,
    from_rest: bool,
    custom: impl Fn(&Fault) -> bool,
    startup: bool,
) -> Vec<String> {
    let mut out = Vec::new();
    let mut free = vec![("on the reference", fault_free_on_reference())];
    if from_rest {
        free.push(("from rest", fault_free_from_rest()));
    }
    for (label, s) in free {
        let (n, _) = flagged_samples(&run(c, s));
        if n > 0 {
            out.push(format!(
                "{}: fault-free {label}: {n} samples flagged",
                c.name
            ));
        }
    }
    let w = c.detection_window();
    let t = run(c, paper1());
    let iso = Isolation::of(&t, 0, 10.0);
    if !iso.holds(w) {
        out.push(format!("{}: paper1: {iso:?}", c.name));
    }
    let rmse = t.rmse(0.0);
    if rmse.iter().any(|r| *r > c.rmse_bound()) {
        out.push(format!(
            "{}: paper1 RMSE {rmse:?} > {:e}",
            c.name,
            c.rmse_bound()
        ));
    }
    for fault in CUSTOM_FAULTS.iter().filter(|f| custom(f)) {
        let iso = Isolation::of(&run(c, fault.scenario()), fault.joint, fault.time);
        println!("{}: {}: {iso:?}", c.name, fault.label());
        if !iso.holds(w) {
            out.push(format!("{}: {}: {iso:?}", c.name, fault.label()));
        }
    }
    if startup {
        let iso = Isolation::of(&run(c, startup_bias()), 0, STARTUP_FAULT_TIME);
        if !iso.holds(0.05) {
            out.push(format!(
                "{}: 12 N.m bias at 0.1 s from rest: {iso:?}",
                c.name
            ));
        }
    }
    out
}

/// At 0.5 and 1 ms, with steps alternating 1.0/1.1 ms, under a Jacobi master and with a
/// 16-bit encoder at 1 ms (RMSE <= 5e-4 rad there): no flag
/// in a fault-free run from rest or on the reference, paper1 on joint 1 only within
/// 50 ms and staying up, RMSE <= 1e-3 rad, every custom fault (biases and gain faults)
/// isolated on its joint within 50 ms and staying up, and the 12 N.m bias on joint 1
/// from t = 0.1 s from rest flagged within 50 ms with no flag before it. At 2 ms the
/// same except the 10 N.m bias on joint 3 (the threshold is 10 N.m there) and the
/// doubled gain on joint 2 (the loop chatters by +-12 N.m on joint 2 with it, and its
/// average residual takes about 100 ms to exceed the hold limit). At 5 ms the tracking
/// bound holds (the diagnosis does not).
#[test]
fn conditions_that_hold() {
    let mut all = Vec::new();
    for name in [
        "h = 0.5 ms",
        "h = 1 ms",
        "steps 1.0 / 1.1 ms",
        "Jacobi, h = 1 ms",
        "16-bit encoder, h = 1 ms",
    ] {
        all.extend(failures(&condition(name), true, |_| true, true));
    }
    // Joints are 0-based: the bias on joint 3 and the gain (not the loss) on joint 2.
    let at_2_ms = |f: &Fault| {
        !(f.joint == 2 && f.kind == "bias" || f.joint == 1 && f.kind == "gain" && f.value > 0.0)
    };
    all.extend(failures(&condition("h = 2 ms"), true, at_2_ms, true));
    let c = condition("h = 5 ms");
    let rmse = run(&c, paper1()).rmse(0.0);
    println!("h = 5 ms: paper1 RMSE {rmse:?}");
    if rmse.iter().any(|r| *r > c.rmse_bound()) {
        all.push(format!("h = 5 ms: paper1 RMSE {rmse:?}"));
    }
    assert!(all.is_empty(), "{all:#?}");
}

/// The widening for the differentiator's prior (`ftc::PRIOR_GAIN`, `ftc::PRIOR_DECAY`)
/// comes from the fault-free starts from rest: under the conditions where the start
/// holds, the healthy torque residual uses less than all of the widening beyond
/// `torque_threshold` on every joint (no flag), and on some joint at least half of it
/// (measured: see the output), so that the constants fail this test when they go
/// stale either way.
#[test]
fn prior_widening_comes_from_the_starts_from_rest() {
    let (p, f) = fmu_build::packaged_fmus();
    let fixed = fmu_models::aftc::DEFAULT_TORQUE_THRESHOLD;
    let mut worst = f64::NEG_INFINITY;
    for name in [
        "h = 0.5 ms",
        "h = 1 ms",
        "steps 1.0 / 1.1 ms",
        "Jacobi, h = 1 ms",
    ] {
        let c = condition(name);
        let s = study::closed_loop::Scenario {
            stop_time: 0.3,
            ..fault_free_from_rest()
        };
        let r = study::conditions::widening_use(&c, p, f, &s, fixed).expect("runs");
        println!("{name}: largest share of the prior widening used {r:.3?}");
        for (i, x) in r.iter().enumerate() {
            assert!(*x < 1.0, "{name}: joint {} flagged: {r:?}", i + 1);
            worst = worst.max(*x);
        }
    }
    assert!(
        worst >= 0.5,
        "the healthy start uses at most {worst:.3} of the prior widening: PRIOR_GAIN / PRIOR_DECAY are stale (too wide)"
    );
}

/// The whole goal: every condition, fault-free from rest and on the reference, paper1,
/// the custom faults and the start-up bias. Fails today (see the README).
#[test]
#[ignore = "the goal of the condition matrix is not reached yet; see the README's condition table"]
fn every_condition_of_the_matrix() {
    let mut all = Vec::new();
    for c in &CONDITIONS {
        all.extend(failures(c, true, |_| true, true));
    }
    assert!(all.is_empty(), "{} failures: {all:#?}", all.len());
}

/// The step scaling of the torque thresholds (`ftc::THRESHOLD_STEP`) comes from the
/// fault-free run on the reference at 2 ms: the healthy torque residual stays below
/// the scaled threshold on every joint and comes within a factor 2 of it on some joint
/// (measured: 0.69 on joint 2, the margin of the fixed thresholds at 1 ms), so that the
/// scaling fails this test when it goes stale either way.
#[test]
fn step_scaled_thresholds_come_from_the_fault_free_run_at_2_ms() {
    let (p, f) = fmu_build::packaged_fmus();
    let c = condition("h = 2 ms");
    let r = study::conditions::threshold_ratio(&c, p, f, &fault_free_on_reference()).expect("runs");
    println!("h = 2 ms: largest |fault_estimate| / detection_threshold {r:.3?}");
    assert!(r.iter().all(|x| *x < 1.0), "flagged: {r:?}");
    assert!(
        r.iter().any(|x| *x >= 0.5),
        "the healthy residual peaks below 1/2 of the scaled thresholds: stale (too wide): {r:?}"
    );
}

/// The adaptive test's thresholds come from the fault-free runs on the reference: over
/// the eight conditions, the healthy torque residual stays below its threshold on every
/// joint (no flag), and on every joint some condition comes within a factor 2 of it
/// (measured: largest ratios 0.640, 0.679, 0.669, margins of about 1.5, that of the fixed
/// thresholds), so that the defaults of `torque_threshold`,
/// `threshold_widening`, `ftc::SAMPLING_ACCURACY` and `ftc::NOISE_ACCURACY` fail this
/// test when they go stale either way.
#[test]
fn adaptive_thresholds_come_from_the_fault_free_runs() {
    let (p, f) = fmu_build::packaged_fmus();
    let mut worst = [0.0f64; 3];
    for c in &CONDITIONS {
        let s = fault_free_on_reference().controller("detection", "adaptive");
        let r = study::conditions::threshold_ratio(c, p, f, &s).expect("runs");
        println!(
            "{}: largest |fault_estimate| / detection_threshold {r:.3?}",
            c.name
        );
        for i in 0..3 {
            assert!(r[i] < 1.0, "{}: joint {} flagged: {r:?}", c.name, i + 1);
            worst[i] = worst[i].max(r[i]);
        }
    }
    println!("largest over the conditions: {worst:.3?}");
    for (i, w) in worst.iter().enumerate() {
        assert!(
            *w >= 0.5,
            "joint {}: the healthy residual peaks at {w:.3} of its threshold, less than 1/2: the thresholds are stale (too wide)",
            i + 1
        );
    }
}
