//! The fixed-step RK4 integrator: substep count, consistency, faults inside a step, divergence.

mod common;

use common::Rng;
use puma560::*;

fn plant() -> Plant {
    Plant::new(true, FaultScenario::None)
}

fn s0() -> State {
    State::new(Vec3::new(0.3, -0.6, 1.1), Vec3::new(1.2, -0.8, 0.5))
}

fn tau0() -> Vec3 {
    Vec3::new(4.0, 60.0, -2.0)
}

/// Max |Δq|, |Δq̇| between two states.
fn dist(a: &State, b: &State) -> f64 {
    (a.q - b.q).amax().max((a.qd - b.qd).amax())
}

#[test]
fn substep_count_rounding() {
    let ms = 1e-3;
    assert_eq!(substep_count(ms, ms), 1);
    assert_eq!(substep_count(0.4 * ms, ms), 1);
    assert_eq!(substep_count(1e-30, ms), 1);
    assert_eq!(substep_count(10.0 * ms, ms), 10);
    // Rounding noise above an integer ratio does not add a substep (relative tolerance 1e-9)...
    assert_eq!(substep_count(10.000_000_000_1 * ms, ms), 10);
    assert_eq!(substep_count(0.01, 0.001), 10); // 0.01 / 0.001 = 10.000000000000002
    assert_eq!(substep_count(0.3, 0.1), 3); // 2.9999999999999996
                                            // ...but a real excess does.
    assert_eq!(substep_count(10.000_01 * ms, ms), 11);
    assert_eq!(substep_count(10.5 * ms, ms), 11);
    assert_eq!(substep_count(1.0, ms), 1000);
}

#[test]
fn one_step_integrates_exactly_h() {
    // h = 10.5 ms is not a multiple of max_step = 1 ms: 11 substeps of 0.9545 ms must cover
    // exactly h. Reference: the same interval with 1000x finer substeps (RK4 error ~1e-12
    // smaller). RK4's error at ~1 ms substeps over 10.5 ms is ~1e-13 here (cf. the energy
    // drift, 3e-10 J over 10 s); 1e-10 is a wide margin, while integrating 11 ms instead of
    // 10.5 ms would be off by ~|q̇| * 0.5 ms ≈ 6e-4.
    let p = plant();
    let h = 10.5e-3;
    let coarse = p.step(2.0, &s0(), &tau0(), h, 1e-3).unwrap();
    let fine = p.step(2.0, &s0(), &tau0(), h, 1e-6).unwrap();
    let err = dist(&coarse, &fine);
    println!("one step of 10.5 ms (11 substeps) vs reference: {err:e}");
    assert!(err < 1e-10, "{err}");
    // Two steps of h/2 (6 substeps each) agree with one step of h to RK4 accuracy.
    let half = p.step(2.0, &s0(), &tau0(), h / 2.0, 1e-3).unwrap();
    let two = p
        .step(2.0 + h / 2.0, &half, &tau0(), h / 2.0, 1e-3)
        .unwrap();
    let err2 = dist(&two, &coarse);
    println!("two steps of h/2 vs one of h: {err2:e}");
    assert!(err2 < 1e-10, "{err2}");
    // A longer horizon, 0.25 s in 7 steps of 35.714 ms, max_step 1 ms.
    let mut s = s0();
    let hh = 0.25 / 7.0;
    for k in 0..7 {
        s = p.step(k as f64 * hh, &s, &tau0(), hh, 1e-3).unwrap();
    }
    let reference = p.step(0.0, &s0(), &tau0(), 0.25, 1e-5).unwrap();
    let err3 = dist(&s, &reference);
    println!("7 steps over 0.25 s vs reference: {err3:e}");
    assert!(err3 < 1e-9, "{err3}");
}

#[test]
fn substeps_equal_repeated_steps() {
    // step(h, h/10) performs the same arithmetic as ten step(h/10) calls; only the stage
    // times t + k dt vs an accumulated t differ, which does not matter without faults.
    let p = plant();
    let h = 0.01;
    let big = p.step(1.0, &s0(), &tau0(), h, h / 10.0).unwrap();
    let mut s = s0();
    for k in 0..10 {
        s = p
            .step(1.0 + k as f64 * h / 10.0, &s, &tau0(), h / 10.0, h / 10.0)
            .unwrap();
    }
    assert!(dist(&big, &s) < 1e-14, "{}", dist(&big, &s));
    // Ratio a hair above 10 from rounding: still 10 substeps, same result to rounding.
    let nearly = p
        .step(1.0, &s0(), &tau0(), 10.000_000_000_1 * h / 10.0, h / 10.0)
        .unwrap();
    assert!(dist(&nearly, &big) < 1e-11, "{}", dist(&nearly, &big));
}

#[test]
fn faults_act_at_stage_times() {
    let s = s0();
    let tau0 = tau0();
    let none = Plant::new(false, FaultScenario::None);
    let paper1 = Plant::new(false, FaultScenario::Paper1);
    // A step ending before 10 s is unaffected; a step straddling 10 s sees the bias inside.
    let a = none.step(9.0, &s, &tau0, 0.5, 1e-3).unwrap();
    let b = paper1.step(9.0, &s, &tau0, 0.5, 1e-3).unwrap();
    assert_eq!(a, b);
    let a = none.step(9.9995, &s, &tau0, 0.001, 0.001).unwrap();
    let b = paper1.step(9.9995, &s, &tau0, 0.001, 0.001).unwrap();
    println!("straddling 1 ms step, Paper1 vs none: {:e}", dist(&a, &b));
    // The bias acts over the last 0.5 ms: Δq̇1 ≈ 12 N m / m11 * 0.5 ms with m11 ≤ 8, ≥ 7.5e-4.
    assert!(dist(&a, &b) > 5e-4, "fault inside the step must act");
    // With the onset on a substep boundary, the bias acts from the boundary exactly as if the
    // command were switched there: compare with a piecewise run using Custom(τ0 + 12) after.
    let h = 0.02;
    let straddle = paper1.step(9.99, &s, &tau0, h, 1e-3).unwrap();
    // First 10 ms: the last RK4 stage lands on t = 10 s where γ = 1, so split the same way.
    let first = paper1.step(9.99, &s, &tau0, 0.01, 1e-3).unwrap();
    let second = none
        .step(
            10.0,
            &first,
            &(tau0 + Vec3::new(12.0, 0.0, 0.0)),
            0.01,
            1e-3,
        )
        .unwrap();
    // The split reproduces the same stages up to the rounding of 9.99 + k * 1 ms.
    assert!(
        dist(&straddle, &second) < 1e-12,
        "{}",
        dist(&straddle, &second)
    );
    // A large but finite rate behaves like the step within RK4 accuracy once the transient
    // (1/ψ = 1 µs) is over: the profile differs from 1 only in the first ~30 µs.
    let incipient = Plant::new(
        false,
        FaultScenario::Custom([
            ActuatorFault {
                kind: FaultKind::Bias,
                time: 10.0,
                value: 12.0,
                rate: 1e6,
            },
            ActuatorFault::NONE,
            ActuatorFault::NONE,
        ]),
    );
    let c = incipient.step(9.99, &s, &tau0, h, 1e-3).unwrap();
    let d = paper1.step(9.99, &s, &tau0, h, 1e-3).unwrap();
    // Stages never fall inside the transient except t = 10 s itself, where γ = 0 vs 1: one
    // stage of weight dt/6 with |M⁻¹ [12, 0, 0]| ≲ 12 / λmin(M) ≈ 11 rad/s² gives ≲ 2e-3.
    println!("rate 1e6 vs step: {:e}", dist(&c, &d));
    assert!(dist(&c, &d) < 2e-3 && dist(&c, &d) > 0.0);
}

#[test]
fn diverged_instead_of_nan() {
    let p = plant();
    // 1e300 N m: q̈ is finite at first (1e300 / M), q̇² overflows in the next stage.
    let huge = Vec3::new(1e300, 0.0, 0.0);
    let err = p.step(3.0, &s0(), &huge, 0.01, 1e-3).unwrap_err();
    assert!((3.0..=3.01).contains(&err.time), "{err:?}");
    let msg = err.to_string();
    assert!(msg.contains("non-finite") && msg.contains('3'), "{msg}");
    let as_error: &dyn std::error::Error = &err;
    assert!(!as_error.to_string().is_empty());
    // Non-finite inputs are refused up front.
    assert!(p
        .step(0.0, &s0(), &Vec3::new(f64::NAN, 0.0, 0.0), 1e-3, 1e-3)
        .is_err());
    let bad = State::new(Vec3::new(f64::NAN, 0.0, 0.0), Vec3::zeros());
    assert!(p.step(0.0, &bad, &tau0(), 1e-3, 1e-3).is_err());
    let bad = State::new(Vec3::zeros(), Vec3::new(0.0, f64::INFINITY, 0.0));
    assert!(p.acceleration(0.0, &bad, &tau0()).is_err());
    // And whatever random huge inputs do, a success is always finite.
    let mut rng = Rng::new(99);
    for _ in 0..200 {
        let scale = 10f64.powf(rng.uniform(0.0, 300.0));
        let tau = rng.vec3(-1.0, 1.0) * scale;
        if let Ok(s) = p.step(0.0, &s0(), &tau, 0.1, 1e-3) {
            assert!(s.is_finite());
        }
    }
}

#[test]
fn time_invariant_without_faults() {
    let p = plant();
    let a = p.step(0.0, &s0(), &tau0(), 0.05, 1e-3).unwrap();
    let b = p.step(123.0, &s0(), &tau0(), 0.05, 1e-3).unwrap();
    assert_eq!(a, b);
}
