//! The fault diagnosis and the tracking under the host conditions of the condition
//! matrix (the `conditions` crate), through the packaged FMUs' C ABI with the default
//! parameters. `every_condition_of_the_matrix` asserts the whole goal (the README's
//! condition table is its measurement).

use conditions::{
    fault_free_from_rest, fault_free_on_reference, flagged_samples, paper1, startup_bias,
    Condition, Isolation, CONDITIONS, CUSTOM_FAULTS, STARTUP_FAULT_TIME,
};
use cosim::closed_loop::{Scenario, Trace};

mod common;
use common::largest_below_one;

fn run(c: &Condition, s: Scenario) -> Trace {
    let (p, f) = fmu_build::packaged_fmus();
    c.run(p, f, &s).unwrap_or_else(|e| panic!("{e}"))
}

fn condition(name: &str) -> Condition {
    *CONDITIONS
        .iter()
        .find(|c| c.name == name)
        .expect("a condition")
}

/// Every failure of `c` against the goal, as text (empty when it holds).
fn failures(c: &Condition) -> Vec<String> {
    let mut out = Vec::new();
    let free = [
        ("on the reference", fault_free_on_reference()),
        ("from rest", fault_free_from_rest()),
    ];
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
    println!("{}: paper1 {iso:?}, RMSE {rmse:?}", c.name);
    if rmse.iter().any(|r| *r > c.rmse_bound()) {
        out.push(format!(
            "{}: paper1 RMSE {rmse:?} > {:e}",
            c.name,
            c.rmse_bound()
        ));
    }
    for fault in &CUSTOM_FAULTS {
        let iso = Isolation::of(&run(c, fault.scenario()), fault.joint, fault.time);
        println!("{}: {}: {iso:?}", c.name, fault.label());
        if !iso.holds(w) {
            out.push(format!("{}: {}: {iso:?}", c.name, fault.label()));
        }
    }
    let iso = Isolation::of(&run(c, startup_bias()), 0, STARTUP_FAULT_TIME);
    if !iso.holds(0.05) {
        out.push(format!(
            "{}: 12 N.m bias at 0.1 s from rest: {iso:?}",
            c.name
        ));
    }
    out
}

/// The conditions whose diagnosis holds with ideal angles (the 16-bit encoder's
/// thresholds and widening are tested in conditions_encoder.rs).
const DIAGNOSIS_HOLDS: [&str; 7] = [
    "h = 0.5 ms",
    "h = 1 ms",
    "h = 2 ms",
    "h = 5 ms",
    "steps 1.0 / 1.1 ms",
    "steps 1 / 3 ms",
    "Jacobi, h = 1 ms",
];

/// The largest of `ratio` over the joints and the conditions of [`DIAGNOSIS_HOLDS`],
/// none of them reaching 1 (printed as `what`, per condition).
fn largest_where_the_diagnosis_holds(what: &str, ratio: impl Fn(&Condition) -> [f64; 3]) -> f64 {
    let mut worst = f64::NEG_INFINITY;
    for name in DIAGNOSIS_HOLDS {
        let r = ratio(&condition(name));
        println!("{name}: {what} {r:.3?}");
        worst = worst.max(largest_below_one(name, r));
    }
    worst
}

/// The widening for the differentiator's prior of the default test
/// (`diagnosis::PRIOR_GAIN_MOTION`, `diagnosis::PRIOR_DECAY`) comes from the fault-free starts from
/// rest (only the Jacobi master's uses it: measured 0.57 on joint 2): under the conditions where the start
/// holds, the healthy torque residual uses less than all of the widening beyond
/// `torque_threshold` on every joint (no flag), and on some joint at least half of it
/// (measured: see the output), so that the constants fail this test when they go
/// stale either way.
#[test]
fn prior_widening_comes_from_the_starts_from_rest() {
    let (p, f) = fmu_build::packaged_fmus();
    let fixed = fmu_models::aftc::DEFAULT_TORQUE_THRESHOLD;
    let s = Scenario {
        stop_time: 0.3,
        ..fault_free_from_rest()
    };
    let worst =
        largest_where_the_diagnosis_holds("largest share of the prior widening used", |c| {
            conditions::widening_use(c, p, f, &s, fixed).expect("runs")
        });
    assert!(
        worst >= 0.5,
        "the healthy start uses at most {worst:.3} of the prior widening: PRIOR_GAIN_MOTION / PRIOR_DECAY are stale (too wide)"
    );
}

/// The whole goal: at 0.5, 1, 2 and 5 ms, with steps alternating 1.0/1.1 ms and 1/3 ms,
/// under a Jacobi master and with a 16-bit encoder at 1 ms: no flag in a fault-free run
/// from rest or on the reference, paper1 on joint 1 only within 50 ms (100 ms at 5 ms) and
/// staying up, every custom fault (biases and gain faults) isolated on its joint within the
/// same delay and staying up, the 12 N.m bias on joint 1 from t = 0.1 s from rest flagged
/// within 50 ms with no flag before it, and paper1's tracking RMSE within its bound
/// (1e-3 rad, 5e-3 at 5 ms, 5e-4 with the encoder).
#[test]
fn every_condition_of_the_matrix() {
    let mut all = Vec::new();
    for c in &CONDITIONS {
        all.extend(failures(c));
    }
    assert!(all.is_empty(), "{} failures: {all:#?}", all.len());
}

/// The default torque thresholds (`torque_threshold`, the motion residual's) come from
/// the fault-free runs on the reference: under every condition where the diagnosis
/// holds, the healthy residual stays below the threshold on every joint (no flag), and
/// on some joint within a factor 2 of it (measured: see the output, about 0.6 on joint
/// 3 at every step), so that the defaults fail this test when they go stale either way.
#[test]
fn torque_thresholds_come_from_the_fault_free_runs() {
    let (p, f) = fmu_build::packaged_fmus();
    let s = fault_free_on_reference();
    let worst =
        largest_where_the_diagnosis_holds("largest |fault_estimate| / detection_threshold", |c| {
            conditions::threshold_ratio(c, p, f, &s).expect("runs")
        });
    assert!(
        worst >= 0.5,
        "the healthy residual peaks at {worst:.3} of the thresholds, below 1/2: stale (too wide)"
    );
}

/// The adaptive test's thresholds come from the fault-free runs on the reference: over
/// the eight conditions, the healthy torque residual stays below its threshold on every
/// joint (no flag), and on every joint some condition comes within a factor 2 of it
/// (measured: largest ratios 0.640, 0.679, 0.669, margins of about 1.5, that of the fixed
/// thresholds), so that the defaults of `torque_threshold`,
/// `threshold_widening`, `diagnosis::SAMPLING_ACCURACY` and `diagnosis::NOISE_ACCURACY` fail this
/// test when they go stale either way.
#[test]
fn adaptive_thresholds_come_from_the_fault_free_runs() {
    let (p, f) = fmu_build::packaged_fmus();
    let mut worst = [0.0f64; 3];
    for c in &CONDITIONS {
        let s = fault_free_on_reference().controller("detection", "adaptive");
        let r = conditions::threshold_ratio(c, p, f, &s).expect("runs");
        println!(
            "{}: largest |fault_estimate| / detection_threshold {r:.3?}",
            c.name
        );
        largest_below_one(c.name, r);
        for i in 0..3 {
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
