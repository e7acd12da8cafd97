//! Single-update semantics of the controller and its error handling.

use diagnosis::{low_pass, HOLD_FILTERS, PRIOR_GAIN, PRIOR_GAIN_MOTION};
use ftc::*;

mod support;
use support::{meas, valid_config, DT};

fn toy(_q: &Vec3, _qd: &Vec3) -> (Mat3, Vec3) {
    (
        Mat3::from_diagonal(&Vec3::new(2.0, 3.0, 4.0)),
        Vec3::new(0.5, -1.0, 2.0),
    )
}

/// Two consecutive samples of the angles and the velocities, near the reference.
const Q: [Vec3; 2] = [
    Vec3::new(0.2, -0.1, 0.25),
    Vec3::new(0.2005, -0.1002, 0.2499),
];
const QD: [Vec3; 2] = [Vec3::new(0.4, -0.2, 0.0), Vec3::new(0.5, -0.25, -0.1)];

/// The controller's state after its first sample, taken from a fresh state.
fn after_first(ctl: &Controller, m: &Measurement, r: &Reference) -> ControllerState {
    ctl.update(&toy, &ControllerState::new(), m, r, DT)
        .unwrap()
        .1
}

/// The controller for `valid_config()` with another velocity source.
fn with_velocity(velocity: VelocitySource) -> Controller {
    with_filter(velocity, valid_config().filter_time)
}

/// The controller for `valid_config()` with another velocity source and residual filter.
fn with_filter(velocity: VelocitySource, filter_time: f64) -> Controller {
    Controller::new(ControllerConfig {
        velocity,
        filter_time,
        ..valid_config()
    })
    .unwrap()
}

/// The samples `Q`, `QD` from a fresh state: the state after the first, and the
/// second's output and state.
fn two_samples(
    ctl: &Controller,
    r: &Reference,
) -> (ControllerState, ControlOutput, ControllerState) {
    let st0 = after_first(ctl, &meas(Q[0], QD[0]), r);
    let (o, st1) = ctl.update(&toy, &st0, &meas(Q[1], QD[1]), r, DT).unwrap();
    (st0, o, st1)
}

fn reference() -> Reference {
    Reference {
        q: Vec3::new(0.1, -0.2, 0.3),
        qd: Vec3::new(0.5, 0.0, -0.5),
        qdd: Vec3::new(1.0, 2.0, -3.0),
    }
}

#[test]
fn first_sample_semantics() {
    let q = Vec3::new(0.2, -0.1, 0.25);
    let qd = Vec3::new(1.0, 2.0, 3.0);
    let r = reference();
    for v in [
        VelocitySource::Soed(Soed::levant(6.0)),
        VelocitySource::BackwardDifference,
        VelocitySource::Measured,
    ] {
        for law in [Law::Aftc, Law::Pftc, Law::Ctc { kp: 15.0, kv: 10.0 }] {
            let ctl = Controller::new(ControllerConfig {
                law,
                velocity: v,
                ..valid_config()
            })
            .unwrap();
            // dt is ignored at the first sample, even NaN.
            let (o, st) = ctl
                .update(&toy, &ControllerState::new(), &meas(q, qd), &r, f64::NAN)
                .unwrap();
            // The SOED starts from the reference's derivatives (the prior before any
            // motion is seen), the backward differences from rest.
            let (want_v, want_a) = match v {
                VelocitySource::Measured => (qd, Vec3::zeros()),
                VelocitySource::Soed(_) => (r.qd, r.qdd),
                VelocitySource::BackwardDifference => (Vec3::zeros(), Vec3::zeros()),
            };
            assert_eq!(o.velocity, want_v, "{v:?}");
            assert_eq!(o.acceleration, want_a, "{v:?}");
            assert_eq!(o.residual, Vec3::zeros());
            assert_eq!(o.fault_estimate, Vec3::zeros());
            assert_eq!(o.fault_detected, [false; 3]);
            assert_eq!(o.error, q - r.q);
            let ed = want_v - r.qd;
            assert_eq!(o.sliding, ctl.config().surface.value(&(q - r.q), &ed));
            assert!(st.started());
            assert_eq!(st.z, Vec3::zeros());
            assert_eq!(st.s_prev, o.sliding);
            // The command, recomputed from its definition (H = 0, z = 0 at the first sample).
            let (m, b) = toy(&q, &want_v);
            let e = q - r.q;
            let a = match law {
                Law::Ctc { kp, kv } => r.qdd - e * kp - ed * kv,
                _ => {
                    ctl.config()
                        .surface
                        .equivalent_error_accel(&e, &ed)
                        .unwrap()
                        + r.qdd
                        - ctl.config().reaching.accel(&o.sliding, &Vec3::zeros())
                }
            };
            assert!((o.tau - (m * a + b)).amax() < 1e-12, "{law:?} {v:?}");
            // TDE memory: f = −M⁻¹b, M⁻¹u = a − f.
            let mem = st.tde.unwrap();
            let f = -m.lu().solve(&b).unwrap();
            assert!((mem.f - f).amax() < 1e-15);
            assert!((mem.minv_u - m.lu().solve(&o.tau).unwrap()).amax() < 1e-12);
        }
    }
}

#[test]
fn second_sample_estimates_and_tde() {
    let ([q0, q1], [qd0, qd1]) = (Q, QD);
    let r = reference();
    // BD: q̇ = (q1 − q0)/dt; q̈ = (q1 − 2q0 + q0)/dt² (history filled with q0).
    let ctl = with_filter(VelocitySource::BackwardDifference, 0.0);
    let (st0, o, st1) = two_samples(&ctl, &r);
    assert!((o.velocity - (q1 - q0) / DT).amax() < 1e-12);
    assert!((o.acceleration - (q1 - q0) / (DT * DT)).amax() < 1e-9);
    // H = q̈ − f_0 − (M⁻¹u)_0; with T_f = 0, H̄ = H.
    let mem = st0.tde.unwrap();
    assert_eq!(o.residual, o.acceleration - mem.f - mem.minv_u);
    // Super-twisting integral: z1 = −dt K2 sign(s0).
    assert_eq!(st1.z, st0.s_prev.map(|s| -DT * 6.0 * s.signum()));
    // Measured: q̈ = (qd1 − qd0)/dt.
    let (_, o, _) = two_samples(&with_velocity(VelocitySource::Measured), &r);
    assert_eq!(o.velocity, qd1);
    assert!((o.acceleration - (qd1 - qd0) / DT).amax() < 1e-12);
    // SOED: one Euler step of (45) with the newest sample, from the start moved one
    // interval ahead.
    let soed = Soed::levant(6.0);
    let (_, o, _) = two_samples(&with_velocity(VelocitySource::Soed(soed)), &r);
    let start = SoedState {
        z0: q0,
        z1: r.qd,
        z2: r.qdd,
    };
    let want = soed.advance(&start.ahead(DT), &q1, DT);
    assert_eq!(o.velocity, want.z1);
    assert_eq!(o.acceleration, want.z2);
}

#[test]
fn aftc_compensates_the_filtered_residual() {
    // u = M (ë_eq + q̈_ref − H̄ − v) + b with H̄ the low-passed TDE residual.
    let r = reference();
    let ctl = with_filter(VelocitySource::Measured, 0.01);
    let (st0, o, st1) = two_samples(&ctl, &r);
    let (q1, [qd0, qd1]) = (Q[1], QD);
    let mem = st0.tde.unwrap();
    let h = (qd1 - qd0) / DT - mem.f - mem.minv_u;
    let hbar = low_pass(&Vec3::zeros(), &h, DT, 0.01);
    assert!((o.residual - hbar).amax() < 1e-12);
    // The filter really filtered: H̄ = (1 − e^(−0.1)) H ≈ 0.095 H.
    assert!((o.residual - h).amax() > 0.5 * h.amax());
    let (e, ed) = (q1 - r.q, qd1 - r.qd);
    let (m, b) = toy(&q1, &qd1);
    let a = ctl
        .config()
        .surface
        .equivalent_error_accel(&e, &ed)
        .unwrap()
        + r.qdd
        - hbar
        - ctl.config().reaching.accel(&o.sliding, &st1.z);
    assert!((o.tau - (m * a + b)).amax() < 1e-9);
}

/// The torque test reads one residual, chosen once from the configuration: the motion
/// residual (computed, and its filter kept, only then), the quantized TDE's `M H̄`, or
/// `M r` of the TDE; its thresholds widen by that residual's own share of the TDE's bound.
#[test]
fn the_tested_residual_comes_from_the_configuration() {
    let r = reference();
    let adaptive = Detection::Adaptive {
        torque: [1.0; 3],
        widening: 0.3,
        filter_time: 0.05,
    };
    let cases = [
        (Detection::Torque([1.0; 3]), 0.0, TorqueResidual::Motion),
        (
            Detection::Torque([1.0; 3]),
            1e-4,
            TorqueResidual::QuantizedTde,
        ),
        (adaptive, 0.0, TorqueResidual::Tde),
        (adaptive, 1e-4, TorqueResidual::Tde),
        (Detection::Acceleration([1.0; 3]), 0.0, TorqueResidual::Tde),
    ];
    for (detection, q_resolution, want) in cases {
        let config = ControllerConfig {
            detection,
            q_resolution,
            ..valid_config()
        };
        assert_eq!(
            TorqueResidual::of(&detection, q_resolution),
            want,
            "{detection:?}"
        );
        let ctl = Controller::new(config).unwrap();
        // Chosen once, when the controller is configured.
        assert_eq!(ctl.tested_residual(), want, "{detection:?}");
        // Three samples: the motion residual needs two intervals.
        let (_, _, st1) = two_samples(&ctl, &r);
        let (o, st2) = ctl
            .update(&toy, &st1, &meas(Q[1] * 1.001, QD[1]), &r, DT)
            .unwrap();
        let (m, _) = toy(&Q[1], &QD[1]);
        if want == TorqueResidual::Motion {
            assert_ne!(st2.motion_residual, Vec3::zeros());
            assert_eq!(o.fault_estimate, st2.motion_residual);
        } else {
            assert_eq!(st2.motion_residual, Vec3::zeros(), "{detection:?}");
        }
        if want == TorqueResidual::QuantizedTde {
            assert_eq!(o.fault_estimate, m * o.residual);
        }
    }
    // The widening: the motion residual sees PRIOR_GAIN_MOTION / PRIOR_GAIN of the bound.
    let (m, _) = toy(&Q[0], &QD[0]);
    let bound = Vec3::new(1.0, 2.0, 3.0);
    let full = TorqueResidual::Tde.widening(&m, &bound);
    assert_eq!(full, m.abs() * bound);
    assert_eq!(TorqueResidual::QuantizedTde.widening(&m, &bound), full);
    let motion = TorqueResidual::Motion.widening(&m, &bound);
    assert!((motion - full * (PRIOR_GAIN_MOTION / PRIOR_GAIN)).amax() < 1e-15);
}

#[test]
fn update_is_pure() {
    let ctl = Controller::new(valid_config()).unwrap();
    let r = reference();
    let (_, st) = ctl
        .update(
            &toy,
            &ControllerState::new(),
            &meas(Vec3::zeros(), Vec3::zeros()),
            &r,
            DT,
        )
        .unwrap();
    let m1 = meas(Vec3::new(1e-4, 2e-4, -1e-4), Vec3::zeros());
    let m2 = meas(Vec3::new(-3e-4, 0.0, 5e-4), Vec3::zeros());
    let a = ctl.update(&toy, &st, &m1, &r, DT).unwrap();
    // A trial with another measurement from the same state does not disturb the first.
    let _ = ctl.update(&toy, &st, &m2, &r, DT).unwrap();
    let b = ctl.update(&toy, &st, &m1, &r, DT).unwrap();
    assert_eq!(a, b);
}

#[test]
fn errors_instead_of_non_finite_torques() {
    let ctl = with_velocity(VelocitySource::Measured);
    let r = reference();
    let z = Vec3::zeros();
    let fresh = ControllerState::new();
    let (_, st) = ctl.update(&toy, &fresh, &meas(z, z), &r, DT).unwrap();
    let nonfinite = |what| Err(ControlError::NonFinite { what });
    let nan = Vec3::new(0.0, f64::NAN, 0.0);
    assert_eq!(
        ctl.update(&toy, &st, &meas(z, z), &r, 0.0).map(|_| ()),
        nonfinite("dt")
    );
    assert_eq!(
        ctl.update(&toy, &st, &meas(z, z), &r, -DT).map(|_| ()),
        nonfinite("dt")
    );
    assert_eq!(
        ctl.update(&toy, &st, &meas(z, z), &r, f64::INFINITY)
            .map(|_| ()),
        nonfinite("dt")
    );
    assert_eq!(
        ctl.update(&toy, &st, &meas(nan, z), &r, DT).map(|_| ()),
        nonfinite("q")
    );
    assert_eq!(
        ctl.update(&toy, &st, &meas(z, nan), &r, DT).map(|_| ()),
        nonfinite("qd")
    );
    let bad_ref = Reference { qdd: nan, ..r };
    assert_eq!(
        ctl.update(&toy, &st, &meas(z, z), &bad_ref, DT).map(|_| ()),
        nonfinite("reference")
    );
    let nan_model = |_: &Vec3, _: &Vec3| (Mat3::identity(), Vec3::repeat(f64::NAN));
    assert_eq!(
        ctl.update(&nan_model, &st, &meas(z, z), &r, DT).map(|_| ()),
        nonfinite("model")
    );
    let singular = |_: &Vec3, _: &Vec3| (Mat3::zeros(), Vec3::zeros());
    assert!(matches!(
        ctl.update(&singular, &st, &meas(z, z), &r, DT),
        Err(ControlError::NonFinite { .. })
    ));
    // A huge but finite command overflows: error, not an infinite torque.
    let huge = |_: &Vec3, _: &Vec3| (Mat3::identity() * 1e308, Vec3::zeros());
    assert_eq!(
        ctl.update(&huge, &st, &meas(z, Vec3::repeat(1e3)), &r, DT)
            .map(|_| ()),
        nonfinite("tau")
    );
    // Measured velocity is not checked when it is not used.
    let bd = with_velocity(VelocitySource::BackwardDifference);
    assert!(bd.update(&toy, &fresh, &meas(z, nan), &r, DT).is_ok());
}

#[test]
fn ftsm_singularity_is_reported() {
    let ftsm = Surface::Ftsm {
        k1: 2.0,
        a1: 1.0,
        k2: 1.5,
        a2: 0.6,
    };
    let r = reference();
    // e = 0 on joint 2 (index 1) with ė ≠ 0 there.
    let q = Vec3::new(0.15, r.q[1], 0.3);
    let qd = Vec3::new(0.0, 1.0, 0.0);
    for law in [Law::Pftc, Law::Aftc] {
        let ctl = Controller::new(ControllerConfig {
            law,
            surface: ftsm,
            velocity: VelocitySource::Measured,
            ..valid_config()
        })
        .unwrap();
        let res = ctl.update(&toy, &ControllerState::new(), &meas(q, qd), &r, DT);
        assert_eq!(
            res.map(|_| ()),
            Err(ControlError::SurfaceSingular { joint: 1 })
        );
        let msg = ControlError::SurfaceSingular { joint: 1 }.to_string();
        assert!(msg.contains("joint index 1"), "{msg}");
    }
    // CTC does not use the equivalent control: no error, s still reported.
    let ctl = Controller::new(ControllerConfig {
        law: Law::Ctc { kp: 15.0, kv: 10.0 },
        surface: ftsm,
        velocity: VelocitySource::Measured,
        ..valid_config()
    })
    .unwrap();
    let (o, _) = ctl
        .update(&toy, &ControllerState::new(), &meas(q, qd), &r, DT)
        .unwrap();
    assert_eq!(o.sliding, ftsm.value(&(q - r.q), &(qd - r.qd)));
}

#[test]
fn detection_thresholds() {
    // Drive a known residual: constant measured velocity changes give H = q̈ − f − M⁻¹u.
    let r = reference();
    let q = Vec3::zeros();
    for (det, want) in [
        // M H̄ = diag(2,3,4)·H̄; H̄ computed below.
        (Detection::Torque([1.0, 1.0, 1.0]), 0),
        (Detection::Acceleration([1.0, 1.0, 1.0]), 1),
    ] {
        let ctl = Controller::new(ControllerConfig {
            velocity: VelocitySource::Measured,
            filter_time: 0.0,
            detection: det,
            ..valid_config()
        })
        .unwrap();
        let st = after_first(&ctl, &meas(q, q), &r);
        let mem = st.tde.unwrap();
        // Choose qd1 so that H = (0.4, 0.4, 0.4): M H = (0.8, 1.2, 1.6).
        let h = Vec3::repeat(0.4);
        let qd1 = (h + mem.f + mem.minv_u) * DT;
        let (o, _) = ctl.update(&toy, &st, &meas(q, qd1), &r, DT).unwrap();
        assert!((o.residual - h).amax() < 1e-9);
        if want == 0 {
            // The torque test is on the motion residual: drive it to (0.8, 1.2, 1.6).
            let (_, st) = ctl.update(&toy, &st, &meas(q, qd1), &r, DT).unwrap();
            let target = Vec3::new(0.8, 1.2, 1.6);
            let (o, _) = ctl
                .update(&toy, &st, &meas(motion_position(&st, target), qd1), &r, DT)
                .unwrap();
            assert!((o.fault_estimate - target).amax() < 1e-9, "{o:?}");
            assert_eq!(o.fault_detected, [false, true, true]);
        } else {
            assert!((o.fault_estimate - Vec3::new(0.8, 1.2, 1.6)).amax() < 1e-9);
            assert_eq!(o.fault_detected, [false; 3]);
        }
    }
}

/// The position at the next sample (`DT` after the last) that makes the motion residual
/// of [`Detection::Torque`] equal `target` under the toy model (filter_time = 0):
/// `M (q − 2 q1 + q2) / DT² + b − (τ1 + τ2) / 2 = target`.
fn motion_position(st: &ControllerState, target: Vec3) -> Vec3 {
    let (m, b) = toy(&Vec3::zeros(), &Vec3::zeros());
    let applied = (st.tau_prev + st.tau_prev2) * 0.5;
    let a = m.lu().solve(&(target + applied - b)).unwrap();
    st.q_prev * 2.0 - st.q_prev2 + a * (DT * DT)
}

#[test]
fn detection_hysteresis_keeps_a_raised_flag_until_the_residual_falls_below_its_share() {
    // Thresholds 1 N.m, h = 0.25: a flag rises above 1 and drops when the residual,
    // averaged since the raise over HOLD_FILTERS filter times (here 5 samples:
    // filter_time = 0, so one sampling interval each), falls below 0.75: a single
    // sample below 0.75 (0.4 after 0.8) does not drop it, a run of them does.
    let r = reference();
    let q = Vec3::zeros();
    let ctl = Controller::new(ControllerConfig {
        velocity: VelocitySource::Measured,
        filter_time: 0.0,
        detection: Detection::Torque([1.0; 3]),
        detection_hysteresis: 0.25,
        ..valid_config()
    })
    .unwrap();
    let (_, mut st) = ctl
        .update(&toy, &ControllerState::new(), &meas(q, q), &r, DT)
        .unwrap();
    let qd = q;
    // Joint 1's torque residual (M11 = 2) over the samples, and the flag it must give.
    let mut flags = Vec::new();
    let torques = [0.9, 1.1, 0.8, 0.4, 1.0, 0.4, 0.4, 0.4, 0.4, 0.9, 1.01];
    let alpha = -(-1.0 / HOLD_FILTERS).exp_m1();
    let mut held = 0.0;
    let mut expected = Vec::new();
    for (k, &x) in torques.iter().enumerate() {
        let was = k > 0 && expected[k - 1];
        held = if was { held + alpha * (x - held) } else { x };
        expected.push(if was { held > 0.75 } else { x > 1.0 });
    }
    // A second sample, so that the motion residual has two intervals.
    st = ctl.update(&toy, &st, &meas(q, qd), &r, DT).unwrap().1;
    for torque in torques {
        // The motion residual of joint 1 driven to `torque`.
        let q = motion_position(&st, Vec3::new(torque, 0.0, 0.0));
        let (o, next) = ctl.update(&toy, &st, &meas(q, qd), &r, DT).unwrap();
        assert!((o.fault_estimate[0] - torque).abs() < 1e-9, "{o:?}");
        flags.push(o.fault_detected[0]);
        st = next;
    }
    assert_eq!(flags, expected);
    assert_eq!(
        flags,
        [false, true, true, true, true, true, true, false, false, false, true]
    );
    // h = 0 is (30) as written.
    let plain = ControllerConfig {
        detection_hysteresis: 0.0,
        ..*ctl.config()
    };
    assert_eq!(plain.validate(), Ok(()));
    for bad in [-0.1, 1.0, f64::NAN] {
        let e = ControllerConfig {
            detection_hysteresis: bad,
            ..*ctl.config()
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.name, "detection_hysteresis");
    }
}

#[test]
fn predicted_position_extrapolates_each_estimator() {
    // On a ramp q(t) = q0 + v t, every estimator predicts the next sample (the SOED
    // started from a reference moving with the arm, its prior).
    let (q0, v) = (Vec3::new(0.1, -0.2, 0.3), Vec3::new(0.5, -0.25, 1.0));
    let r = Reference {
        q: q0,
        qd: v,
        qdd: Vec3::zeros(),
    };
    let q = |k: f64| q0 + v * (k * DT);
    let last = |k: f64| meas(q(k), v);
    for velocity in [
        VelocitySource::Measured,
        VelocitySource::BackwardDifference,
        VelocitySource::Soed(Soed::levant(2000.0)),
    ] {
        let ctl = Controller::new(ControllerConfig {
            velocity,
            ..valid_config()
        })
        .unwrap();
        let before = ControllerState::new();
        assert_eq!(before.predicted_position(&last(0.0), DT), q(0.0));
        let (_, mut st) = ctl.update(&toy, &before, &last(0.0), &r, DT).unwrap();
        for k in 1..=3 {
            let (_, next) = ctl.update(&toy, &st, &last(k as f64), &r, DT).unwrap();
            st = next;
        }
        let p = st.predicted_position(&last(3.0), DT);
        let err = (p - q(4.0)).amax();
        println!("{velocity:?}: |prediction - q(t + dt)| = {err:.2e}");
        // Exact up to rounding: Measured and BD extrapolate linearly, the SOED started
        // on the ramp stays on it (every correction term is 0).
        let tol = 1e-15;
        assert!(err < tol, "{velocity:?}: {err}");
    }
}

#[test]
fn changing_the_velocity_source_restarts() {
    let r = reference();
    let q = Vec3::new(0.1, 0.2, 0.3);
    let a = Controller::new(valid_config()).unwrap();
    let st = after_first(&a, &meas(q, q), &r);
    let b = with_velocity(VelocitySource::BackwardDifference);
    let fresh = b
        .update(&toy, &ControllerState::new(), &meas(q, q), &r, DT)
        .unwrap();
    // A state from another estimator is treated as a fresh state (dt ignored, even NaN).
    assert_eq!(
        b.update(&toy, &st, &meas(q, q), &r, f64::NAN).unwrap(),
        fresh
    );
}
