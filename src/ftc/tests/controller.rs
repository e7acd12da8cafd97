//! The controller in closed loop with toy plants that are exactly the nominal model plus a
//! disturbance torque, sampled at 1 ms with the command held between samples.

use ftc::*;

mod support;
use support::{study_super_twisting, DT, PRINTED_SOED};

const OMEGA: f64 = std::f64::consts::PI / 5.0;

fn toy_m() -> Mat3 {
    Mat3::from_diagonal(&Vec3::new(2.0, 3.0, 4.0))
}

/// M = diag(2, 3, 4), V + G = 0.
fn toy(_q: &Vec3, _qd: &Vec3) -> (Mat3, Vec3) {
    (toy_m(), Vec3::zeros())
}

/// A configuration-dependent, coupled model: SPD inertia, velocity and gravity-like terms.
fn coupled(q: &Vec3, qd: &Vec3) -> (Mat3, Vec3) {
    let c2 = q[1].cos();
    let m = Mat3::new(3.0 + c2, 0.5 * c2, 0.2, 0.5 * c2, 2.5, 0.1, 0.2, 0.1, 1.5);
    let b = Vec3::new(
        -q[1].sin() * qd[0] * qd[1],
        7.8 * c2 + 0.3 * qd[0] * qd[0],
        2.0 * q[2].sin(),
    );
    (m, b)
}

/// The controller for `law` on the section V surface, detecting at 0.3 N.m.
fn controller(law: Law, reaching: ReachingLaw, velocity: VelocitySource, tf: f64) -> Controller {
    Controller::new(ControllerConfig {
        law,
        surface: Surface::SECTION_V,
        reaching,
        velocity,
        filter_time: tf,
        detection: Detection::Torque([0.3; 3]),
        detection_hysteresis: 0.0,
        q_resolution: 0.0,
    })
    .unwrap()
}

/// AFTC with the section V super-twisting law: [`controller`].
fn aftc_stw(velocity: VelocitySource, tf: f64) -> Controller {
    controller(Law::Aftc, study_super_twisting(), velocity, tf)
}

/// One sample of a closed-loop run.
struct Sample {
    t: f64,
    out: ControlOutput,
}

/// Closed loop from `q(0) = q̇(0) = 0` over `[0, t_end]` with the study's reference. The plant is
/// `M q̈ + V + G = τ + fault(t)` with the same `terms` as the controller's model, integrated by
/// RK4 (`substeps` per sample; 1 is exact for the constant-inertia toy) with `τ` and the fault
/// held over each sampling interval.
/// Stops early (returning what it has) if the controller errs or the plant runs away.
fn simulate(
    ctl: &Controller,
    terms: fn(&Vec3, &Vec3) -> (Mat3, Vec3),
    fault: impl Fn(f64) -> Vec3,
    t_end: f64,
    substeps: usize,
) -> (Vec<Sample>, Option<ControlError>) {
    let accel = |q: &Vec3, qd: &Vec3, u: &Vec3| {
        let (m, b) = terms(q, qd);
        m.lu().solve(&(u - b)).unwrap()
    };
    let (mut q, mut qd) = (Vec3::zeros(), Vec3::zeros());
    let mut st = ControllerState::new();
    let n = (t_end / DT).round() as usize;
    let mut out = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let t = k as f64 * DT;
        let r = paper_reference(OMEGA, t);
        let (o, s2) = match ctl.update(&terms, &st, &Measurement { q, qd }, &r, DT) {
            Ok(v) => v,
            Err(e) => return (out, Some(e)),
        };
        st = s2;
        out.push(Sample { t, out: o });
        let u = o.tau + fault(t);
        let h = DT / substeps as f64;
        for _ in 0..substeps {
            let k1 = (qd, accel(&q, &qd, &u));
            let k2 = (
                qd + k1.1 * (h / 2.0),
                accel(&(q + k1.0 * (h / 2.0)), &(qd + k1.1 * (h / 2.0)), &u),
            );
            let k3 = (
                qd + k2.1 * (h / 2.0),
                accel(&(q + k2.0 * (h / 2.0)), &(qd + k2.1 * (h / 2.0)), &u),
            );
            let k4 = (qd + k3.1 * h, accel(&(q + k3.0 * h), &(qd + k3.1 * h), &u));
            q += (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * (h / 6.0);
            qd += (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * (h / 6.0);
        }
        if !(q.amax() < 1e3 && qd.amax() < 1e4) {
            break;
        }
    }
    (out, None)
}

fn max_after(run: &[Sample], t0: f64, f: impl Fn(&ControlOutput) -> f64) -> f64 {
    run.iter()
        .filter(|s| s.t >= t0)
        .map(|s| f(&s.out))
        .fold(0.0, f64::max)
}

const DTAU: Vec3 = Vec3::new(1.0, -2.0, 3.0);

fn constant_disturbance(_t: f64) -> Vec3 {
    DTAU
}

/// The toy plant under the constant disturbance for 12 s (exact with one RK4 substep),
/// run to the end.
fn toy_run(ctl: &Controller) -> Vec<Sample> {
    let (run, err) = simulate(ctl, toy, constant_disturbance, 12.0, 1);
    assert!(err.is_none() && run.len() == 12001, "{err:?}");
    run
}

#[test]
fn aftc_tde_is_exact_with_measured_velocity() {
    // With measured velocity, q̈_k = (q̇_k − q̇_{k−1})/dt is the mean acceleration over the last
    // interval; for a constant M and b = 0 that is exactly a_{k−1} + M⁻¹ dτ, so H = M⁻¹ dτ from
    // the first valid sample on, up to rounding (|q̇| ≈ 1, ulp/dt ≈ 2e-13).
    let ctl = aftc_stw(VelocitySource::Measured, 0.0);
    let run = toy_run(&ctl);
    let d = toy_m().lu().solve(&DTAU).unwrap();
    let r_err = max_after(&run[1..], 0.0, |o| (o.residual - d).amax());
    let f_err = max_after(&run[1..], 0.0, |o| (toy_m() * o.residual - DTAU).amax());
    // The default test's motion residual (fault_estimate) from the third sample on: the
    // second difference of the angles, rounding ulp/dt² ≈ 2e-10 rad/s².
    let m_err = max_after(&run[2..], 0.0, |o| (o.fault_estimate - DTAU).amax());
    let e = max_after(&run, 3.0, |o| o.error.amax());
    println!("AFTC-STW measured: |H̄−d| {r_err:.1e}, |MH̄−dτ| {f_err:.1e}, |motion−dτ| {m_err:.1e}, |e| after 3 s {e:.1e}");
    assert!(r_err < 1e-11, "{r_err}");
    assert!(f_err < 4e-11, "{f_err}");
    assert!(m_err < 1e-7, "{m_err}");
    // Tracking: measured 1.8e-7 (STW's O(dt²) band on s mapped through the NFTSM surface).
    assert!(e < 1e-5, "{e}");
    assert_eq!(run[0].out.residual, Vec3::zeros());
}

#[test]
fn aftc_tde_converges_with_backward_differences() {
    let ctl = aftc_stw(VelocitySource::BackwardDifference, 0.01);
    let run = toy_run(&ctl);
    let d = toy_m().lu().solve(&DTAU).unwrap();
    let r_err = max_after(&run, 2.0, |o| (o.residual - d).amax());
    let f_err = max_after(&run, 2.0, |o| (o.fault_estimate - DTAU).amax());
    let e = max_after(&run, 3.0, |o| o.error.amax());
    println!(
        "AFTC-STW BD, T_f = 10 ms: |H̄−d| {r_err:.1e}, |MH̄−dτ| {f_err:.1e}, |e| after 3 s {e:.1e}"
    );
    // The BD acceleration is centred half a sample back, so H = d + (a_{k−2} − a_{k−1})/2: the
    // step-to-step variation of the STW command leaks into H; the 10 ms filter leaves 1e-3
    // (measured 1.5e-3). Tolerance 5e-3 rad/s², ×4 in torque (M ≤ 4).
    assert!(r_err < 5e-3, "{r_err}");
    assert!(f_err < 2e-2, "{f_err}");
    // Measured 1.7e-5.
    assert!(e < 1e-4, "{e}");
}

#[test]
fn aftc_beats_pftc_under_disturbance() {
    // The paper's claim with the continuous law (39), k1 = k2 = 7, ν = 0.5.
    let cont = ReachingLaw::Continuous {
        k1: 7.0,
        k2: 7.0,
        nu: 0.5,
    };
    let mut e = [0.0; 2];
    for (i, law) in [Law::Pftc, Law::Aftc].into_iter().enumerate() {
        let ctl = controller(law, cont, VelocitySource::Measured, 0.0);
        let run = toy_run(&ctl);
        e[i] = max_after(&run, 6.0, |o| o.error.amax());
    }
    println!(
        "continuous law, |e| over [6, 12] s: PFTC {:.1e}, AFTC {:.1e}",
        e[0], e[1]
    );
    // Measured: PFTC 8.9e-3 (the continuous law balances the disturbance only with s ≠ 0),
    // AFTC 6.7e-10.
    assert!(e[0] > 1e-3);
    assert!(e[1] < 1e-6);
}

#[test]
fn ctc_tracks_without_disturbance_and_offsets_with_one() {
    let ctc = Law::Ctc { kp: 15.0, kv: 10.0 };
    let ctl = controller(ctc, study_super_twisting(), VelocitySource::Measured, 0.0);
    let (run, err) = simulate(&ctl, toy, |_| Vec3::zeros(), 12.0, 1);
    assert!(err.is_none() && run.len() == 12001);
    // ë + 10 ė + 15 e = 0 (poles −1.84, −8.16) from ė(0) = (0, ω, 0): decays like e^(−1.84 t);
    // what remains is the O(dt) effect of holding q̈_ref and the feedback over each sample.
    let e = max_after(&run, 6.0, |o| o.error.amax());
    println!("CTC, no disturbance: |e| over [6, 12] s {e:.1e}");
    assert!(e < 1e-4, "{e}");
    // With the constant disturbance CTC does not compensate: ë + 10 ė + 15 e = M⁻¹dτ, so e
    // settles at M⁻¹dτ/15 = (0.033, −0.044, 0.05) (up to the same O(dt) effect).
    let run = toy_run(&ctl);
    let want = toy_m().lu().solve(&DTAU).unwrap() / 15.0;
    let off = max_after(&run, 6.0, |o| (o.error - want).amax());
    assert!(off < 1e-4, "{off}");
    // Its TDE residual still sees the disturbance (detection is independent of the law).
    assert!((run.last().unwrap().out.fault_estimate - DTAU).amax() < 1e-9);
}

#[test]
fn detection_and_isolation_on_a_coupled_model() {
    // Bias fault of 1 N m on actuator 1 from t = 3 s; torque thresholds 0.3 N m; T_f = 10 ms.
    let fault = |t: f64| {
        if t >= 3.0 {
            Vec3::new(1.0, 0.0, 0.0)
        } else {
            Vec3::zeros()
        }
    };
    let ctl = aftc_stw(VelocitySource::Measured, 0.01);
    let (run, err) = simulate(&ctl, coupled, fault, 6.0, 2);
    assert!(err.is_none() && run.len() == 6001);
    // Healthy: the residual is only the TDE's O(dt) error (the model is exact but evaluated at
    // the start of each interval); no alarm at all.
    let healthy = run
        .iter()
        .filter(|s| s.t < 3.0)
        .map(|s| s.out.fault_estimate.amax())
        .fold(0.0, f64::max);
    println!("coupled model: healthy max |M H̄| {healthy:.1e}");
    // Measured 1.1e-3 N m (incl. the start-up).
    assert!(healthy < 5e-3, "{healthy}");
    assert!(run
        .iter()
        .filter(|s| s.t < 3.0)
        .all(|s| s.out.fault_detected == [false; 3]));
    // Faulty: joint 1 alarms within 20 ms (filter: −T_f ln(0.7) = 3.6 ms plus the one-sample TDE
    // delay) and stays; joints 2 and 3 never alarm (torque residuals isolate: M H̄ ≈ δτ).
    let first = run
        .iter()
        .find(|s| s.t >= 3.0 && s.out.fault_detected[0])
        .map(|s| s.t)
        .unwrap();
    println!("coupled model: fault at 3 s detected at {first:.3} s");
    assert!(first - 3.0 < 0.02, "{first}");
    assert!(run
        .iter()
        .filter(|s| s.t >= first)
        .all(|s| s.out.fault_detected == [true, false, false]));
    let f_err = max_after(&run, 3.1, |o| {
        (o.fault_estimate - Vec3::new(1.0, 0.0, 0.0)).amax()
    });
    assert!(f_err < 0.05, "{f_err}");
    // The acceleration residual H̄ = M⁻¹ δτ has entries on every joint: acceleration
    // thresholds would not isolate this fault.
    let hb = run.last().unwrap().out.residual;
    assert!(hb[1].abs() > 0.01 && hb[2].abs() > 0.01, "{hb:?}");
    // Tracking survives the fault.
    let e = max_after(&run, 2.0, |o| o.error.amax());
    println!("coupled model AFTC-STW: |e| after 2 s {e:.1e}");
    assert!(e < 1e-3, "{e}");
}

#[test]
fn aftc_with_soed_acceleration_diverges_known_limitation() {
    // Known limitation of (29) with a rate-limited acceleration estimate: with filter_time = 0
    // (u_TDE = −M H) the commanded acceleration obeys a_k = a_{k−1} + r_k − q̈̂_k (an integrator
    // with gain 1 per sample); the SOED's q̈̂ = z2 can change by at most λ3·dt per sample, so the
    // loop is unstable — even started on the reference with the estimator initialised exactly
    // and no disturbance. BD (a half-sample lag) and measured velocity are stable (tests above).
    // A filter time T_f lowers the integrator gain to dt/T_f per sample (u_TDE uses H̄).
    for soed in [PRINTED_SOED, Soed::levant(100.0)] {
        let worst = worst_error_from_the_reference(Law::Aftc, soed);
        println!("AFTC with SOED {soed:?}: max |e| within 3 s {worst:.1e}");
        assert!(worst > 1.0, "{soed:?} stayed stable: {worst}");
        // The same start under PFTC (no TDE in the loop) tracks.
        let worst = worst_error_from_the_reference(Law::Pftc, soed);
        assert!(worst < 1e-3, "PFTC with {soed:?}: {worst}");
    }
}

/// The largest |e| over 3 s of `law` with `soed` (filter_time = 0) on the toy plant,
/// started on the reference with the estimator initialised exactly and no
/// disturbance; infinite if the controller errs, and the run stops once |e| > 1.
fn worst_error_from_the_reference(law: Law, soed: Soed) -> f64 {
    let q0 = paper_reference(OMEGA, 0.0);
    let ctl = controller(law, study_super_twisting(), VelocitySource::Soed(soed), 0.0);
    let mut st = ControllerState::new();
    st.estimator = Some(EstimatorState::Soed(SoedState {
        z0: q0.q,
        z1: q0.qd,
        z2: q0.qdd,
    }));
    let (mut q, mut qd) = (q0.q, q0.qd);
    let mut worst = 0.0f64;
    for k in 1..=3000 {
        let r = paper_reference(OMEGA, k as f64 * DT);
        match ctl.update(&toy, &st, &Measurement { q, qd }, &r, DT) {
            Ok((o, s2)) => {
                st = s2;
                worst = worst.max(o.error.amax());
                let a = toy_m().lu().solve(&o.tau).unwrap();
                q += qd * DT + a * (0.5 * DT * DT);
                qd += a * DT;
            }
            Err(_) => worst = f64::INFINITY,
        }
        if worst > 1.0 {
            break;
        }
    }
    worst
}

/// Steps alternating 1 and 3 ms: the SOED's velocity error on a smooth signal stays within
/// twice that of fixed 3 ms steps, because the correction of each sample is re-stepped over
/// the interval that follows it. Measured: mean error 2.6e-3 rad/s at 1 ms, 1.7e-2 at 3 ms,
/// 2.8e-2 alternating; without the re-step 0.13 (the closed loop then tracked 3e-2 rad off).
#[test]
fn soed_velocity_is_unbiased_under_alternating_steps() {
    let soed = Soed::levant(2000.0).with(SoedDiscretization::Taylor, SoedAcceleration::V1);
    let ctl = controller(
        Law::Pftc,
        study_super_twisting(),
        VelocitySource::Soed(soed),
        0.01,
    );
    let x = |t: f64| Vec3::new(t.sin(), 0.5 * (2.0 * t).cos(), 0.3 * t);
    let xd = |t: f64| Vec3::new(t.cos(), -(2.0 * t).sin(), 0.3);
    let mean_error = |steps: &[f64]| {
        let mut st = ControllerState::new();
        let (mut t, mut sum, mut n) = (0.0, 0.0, 0usize);
        for k in 0..4000 {
            let dt = steps[k % steps.len()];
            if k > 0 {
                t += dt;
            }
            let r = Reference {
                q: x(t),
                qd: xd(t),
                qdd: Vec3::zeros(),
            };
            let (o, s) = ctl
                .update(&toy, &st, &Measurement { q: x(t), qd: xd(t) }, &r, dt)
                .unwrap();
            st = s;
            if t > 1.0 {
                sum += (o.velocity - xd(t)).abs().max();
                n += 1;
            }
        }
        sum / n as f64
    };
    let fixed = mean_error(&[1e-3]);
    let fixed3 = mean_error(&[3e-3]);
    let alternating = mean_error(&[1e-3, 3e-3]);
    println!("mean |qd error|: fixed 1 ms {fixed:.3e}, 3 ms {fixed3:.3e}, alternating 1/3 ms {alternating:.3e}");
    assert!(
        alternating < 2.0 * fixed3,
        "{alternating} vs {fixed3} at 3 ms"
    );
}
