//! Fault profile (4) and the fault scenarios of the study.

mod common;

use common::Rng;
use puma560::*;

#[test]
fn profile_before_at_after_onset() {
    // Strictly before the onset: exactly 0, whatever the rate.
    for rate in [0.1, 1.0, 1e3, f64::INFINITY] {
        assert_eq!(fault_profile(9.999_999, 10.0, rate), 0.0);
        assert_eq!(fault_profile(-1e9, 10.0, rate), 0.0);
    }
    // At the onset a finite rate starts from 0 (continuous), the ideal step is already 1.
    assert_eq!(fault_profile(10.0, 10.0, 5.0), 0.0);
    assert_eq!(fault_profile(10.0, 10.0, f64::INFINITY), 1.0);
    assert_eq!(fault_profile(10.0 + 1e-12, 10.0, f64::INFINITY), 1.0);
    assert_eq!(fault_profile(1e9, 10.0, f64::INFINITY), 1.0);
    // Incipient values: 1 - exp(-ψ (t - Tf)), to a few ulps.
    for (t, rate) in [
        (11.0, 0.5),
        (12.0, 0.5),
        (10.1, 2.0),
        (40.0, 0.1),
        (10.5, 1e-6),
    ] {
        let expect = 1.0 - (-rate * (t - 10.0_f64)).exp();
        let got = fault_profile(t, 10.0, rate);
        assert!(
            (got - expect).abs() < 1e-15,
            "t {t} rate {rate}: {got} vs {expect}"
        );
    }
    assert!((fault_profile(11.0, 10.0, 1.0) - (1.0 - (-1.0f64).exp())).abs() < 1e-16);
    // Small arguments keep their relative precision (expm1): 1 - e^(-x) ≈ x - x²/2.
    let x = 1e-12;
    assert!((fault_profile(10.0 + 1.0, 10.0, x) - (x - x * x / 2.0)).abs() < 1e-27);
    // A large finite rate approaches the step; monotone non-decreasing in t.
    assert_eq!(fault_profile(10.1, 10.0, 1e6), 1.0);
    let mut prev = 0.0;
    for k in 0..1000 {
        let g = fault_profile(9.0 + k as f64 * 0.01, 10.0, 3.0);
        assert!((0.0..=1.0).contains(&g) && g >= prev);
        prev = g;
    }
}

#[test]
fn paper1_bias_on_actuator_1_from_10s() {
    let f = FaultScenario::Paper1;
    let q = Vec3::new(0.4, -0.3, 1.2);
    let qd = Vec3::new(0.1, 0.2, -0.3);
    let tau0 = Vec3::new(3.0, -7.0, 11.0);
    for t in [0.0, 5.0, 9.999] {
        assert_eq!(f.torque(t, &q, &qd, &tau0), Vec3::zeros(), "t {t}");
    }
    for t in [10.0, 15.0, 20.0, 30.0] {
        assert_eq!(
            f.torque(t, &q, &qd, &tau0),
            Vec3::new(12.0, 0.0, 0.0),
            "t {t}"
        );
    }
}

fn paper2_delta2(q: &Vec3) -> f64 {
    20.0 * q[0] * q[0] + 15.0 * q[1] * q[1] + 25.0 * q[0].cos()
}

#[test]
fn paper2_and_loss_variants() {
    let q = Vec3::new(0.4, -0.3, 1.2);
    let qd = Vec3::new(0.1, 0.2, -0.3);
    let tau0 = Vec3::new(3.0, -7.0, 11.0);
    let d2 = paper2_delta2(&q);
    // 20 * 0.16 + 15 * 0.09 + 25 cos 0.4 = 3.2 + 1.35 + 23.026...
    assert!((d2 - (4.55 + 25.0 * 0.4f64.cos())).abs() < 1e-13);
    for (f, g3) in [
        (FaultScenario::Paper2, 0.75),
        (FaultScenario::Paper2Loss, -0.75),
    ] {
        for t in [0.0, 9.999] {
            assert_eq!(f.torque(t, &q, &qd, &tau0), Vec3::zeros());
        }
        // Between 10 and 20 s only actuator 2.
        for t in [10.0, 15.0, 19.999] {
            assert_eq!(
                f.torque(t, &q, &qd, &tau0),
                Vec3::new(0.0, d2, 0.0),
                "t {t}"
            );
        }
        // From 20 s actuator 3 too: ±0.75 τ0,3.
        for t in [20.0, 25.0] {
            assert_eq!(
                f.torque(t, &q, &qd, &tau0),
                Vec3::new(0.0, d2, g3 * 11.0),
                "t {t}"
            );
        }
        // The actuator-2 part follows the state, the actuator-3 part the command.
        let q2 = Vec3::new(-1.0, 2.0, 0.0);
        let tau2 = Vec3::new(0.0, 0.0, -4.0);
        assert_eq!(
            f.torque(21.0, &q2, &qd, &tau2),
            Vec3::new(0.0, paper2_delta2(&q2), g3 * -4.0)
        );
    }
    // "75 % loss": actuator 3 delivers a quarter of its command with Paper2Loss, 1.75x with
    // Paper2 as printed.
    let plant = Plant::new(false, FaultScenario::Paper2Loss);
    assert_eq!(plant.actuator_torque(25.0, &q, &qd, &tau0)[2], 0.25 * 11.0);
    let plant = Plant::new(false, FaultScenario::Paper2);
    assert_eq!(plant.actuator_torque(25.0, &q, &qd, &tau0)[2], 1.75 * 11.0);
}

#[test]
fn custom_bias_and_gain() {
    let mut rng = Rng::new(0xfa17);
    let faults = [
        ActuatorFault {
            kind: FaultKind::Bias,
            time: 2.0,
            value: -5.0,
            rate: f64::INFINITY,
        },
        ActuatorFault {
            kind: FaultKind::Gain,
            time: 3.0,
            value: -0.75,
            rate: 0.5,
        },
        ActuatorFault {
            kind: FaultKind::None,
            time: 0.0,
            value: 100.0,
            rate: f64::INFINITY,
        },
    ];
    let f = FaultScenario::Custom(faults);
    for _ in 0..1000 {
        let t = rng.uniform(0.0, 10.0);
        let q = rng.config();
        let qd = rng.vec3(-3.0, 3.0);
        let tau0 = rng.vec3(-50.0, 50.0);
        let d = f.torque(t, &q, &qd, &tau0);
        let e0 = if t >= 2.0 { -5.0 } else { 0.0 };
        let e1 = if t >= 3.0 {
            (1.0 - (-0.5 * (t - 3.0)).exp()) * -0.75 * tau0[1]
        } else {
            0.0
        };
        assert_eq!(d[0], e0);
        // expm1 vs 1 - exp differ by rounding only: 1e-15 relative to |τ0|.
        assert!(
            (d[1] - e1).abs() <= 1e-15 * tau0[1].abs() * 4.0,
            "{} vs {e1}",
            d[1]
        );
        assert_eq!(d[2], 0.0, "FaultKind::None ignores its value");
    }
    assert_eq!(
        FaultScenario::Custom([ActuatorFault::NONE; 3]).torque(
            5.0,
            &Vec3::zeros(),
            &Vec3::zeros(),
            &Vec3::new(1.0, 2.0, 3.0)
        ),
        Vec3::zeros()
    );
    // No fault: actuator torque is the command.
    let plant = Plant::new(true, FaultScenario::None);
    let tau0 = Vec3::new(1.0, 2.0, 3.0);
    assert_eq!(
        plant.actuator_torque(50.0, &Vec3::zeros(), &Vec3::zeros(), &tau0),
        tau0
    );
}

#[test]
fn custom_reproduces_paper1() {
    let custom = FaultScenario::Custom([
        ActuatorFault {
            kind: FaultKind::Bias,
            time: 10.0,
            value: 12.0,
            rate: f64::INFINITY,
        },
        ActuatorFault::NONE,
        ActuatorFault::NONE,
    ]);
    let mut rng = Rng::new(3);
    for _ in 0..100 {
        let t = rng.uniform(0.0, 30.0);
        let q = rng.config();
        let qd = rng.vec3(-3.0, 3.0);
        let tau0 = rng.vec3(-50.0, 50.0);
        assert_eq!(
            custom.torque(t, &q, &qd, &tau0),
            FaultScenario::Paper1.torque(t, &q, &qd, &tau0)
        );
    }
}

/// The onsets a variable-step solver stops at: those of the faults that act, per actuator.
#[test]
fn onsets_are_the_fault_times_of_faulty_actuators() {
    assert_eq!(FaultScenario::None.onsets(), [None; 3]);
    assert_eq!(FaultScenario::Paper1.onsets(), [Some(10.0), None, None]);
    for s in [FaultScenario::Paper2, FaultScenario::Paper2Loss] {
        assert_eq!(s.onsets(), [None, Some(10.0), Some(20.0)]);
    }
    let fault = |kind, time| ActuatorFault {
        kind,
        time,
        value: 1.0,
        rate: 5.0,
    };
    let custom = FaultScenario::Custom([
        fault(FaultKind::Bias, 0.5),
        fault(FaultKind::None, 0.7),
        fault(FaultKind::Gain, 1.2),
    ]);
    assert_eq!(custom.onsets(), [Some(0.5), None, Some(1.2)]);
    // Before its onset a fault adds nothing; right after, it does.
    let (q, z) = (Vec3::zeros(), Vec3::zeros());
    let tau0 = Vec3::new(1.0, 1.0, 1.0);
    assert_eq!(custom.torque(0.5 - 1e-12, &q, &z, &tau0), Vec3::zeros());
    assert!(custom.torque(0.6, &q, &z, &tau0)[0] > 0.0);
}
