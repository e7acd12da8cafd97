//! The hot path (`Plant::acceleration` and the one-substep `Plant::step`) computes
//! exactly what the model's public pieces give, to the bit, and still refuses every
//! non-finite input: the shortcuts taken for speed (no input checks of the symmetric
//! solve, no substep division for h <= max_step) change no result.

mod common;

use common::Rng;
use puma560::*;

fn random_case(rng: &mut Rng) -> (f64, State, Vec3) {
    let q = Vec3::new(
        rng.uniform(-3.0, 3.0),
        rng.uniform(-3.0, 3.0),
        rng.uniform(-3.0, 3.0),
    );
    let qd = Vec3::new(
        rng.uniform(-4.0, 4.0),
        rng.uniform(-4.0, 4.0),
        rng.uniform(-4.0, 4.0),
    );
    let tau = Vec3::new(
        rng.uniform(-80.0, 80.0),
        rng.uniform(-80.0, 80.0),
        rng.uniform(-80.0, 80.0),
    );
    (rng.uniform(0.0, 30.0), State::new(q, qd), tau)
}

fn plants() -> [Plant; 4] {
    [
        Plant::new(true, FaultScenario::None),
        Plant::new(true, FaultScenario::Paper1),
        Plant::new(false, FaultScenario::Paper2Loss),
        Plant::new(
            true,
            FaultScenario::Custom([
                ActuatorFault::NONE,
                ActuatorFault {
                    kind: FaultKind::Gain,
                    time: 3.0,
                    value: -0.5,
                    rate: 4.0,
                },
                ActuatorFault {
                    kind: FaultKind::Bias,
                    time: 1.0,
                    value: 7.0,
                    rate: f64::INFINITY,
                },
            ]),
        ),
    ]
}

/// `per_plant` random cases from `seed` for each of [`plants`].
fn cases(seed: u64, per_plant: usize) -> Vec<(Plant, f64, State, Vec3)> {
    let mut rng = Rng::new(seed);
    let mut v = Vec::new();
    for p in plants() {
        for _ in 0..per_plant {
            let (t, s, tau) = random_case(&mut rng);
            v.push((p, t, s, tau));
        }
    }
    v
}

/// q̈ as the equations read, from the public pieces and the checked solver.
fn reference_acceleration(p: &Plant, t: f64, s: &State, tau0: &Vec3) -> Option<Vec3> {
    let tau = p.actuator_torque(t, &s.q, &s.qd, tau0);
    let mut rhs = tau - velocity_terms(&s.q, &s.qd) - gravity(&s.q);
    if p.uncertainty {
        rhs -= friction(&s.q, &s.qd) + disturbance(&s.qd);
    }
    solve_spd(&mass_matrix(&s.q), &rhs)
}

#[test]
fn acceleration_is_the_checked_solve_to_the_bit() {
    for (p, t, s, tau) in cases(0x5eed, 2000) {
        let (qdd, _) = p.acceleration(t, &s, &tau).expect("finite state");
        assert_eq!(Some(qdd), reference_acceleration(&p, t, &s, &tau));
    }
}

#[test]
fn one_substep_is_classic_rk4_on_acceleration_to_the_bit() {
    for (p, t, s, tau) in cases(0xbeef, 500) {
        for h in [1e-3, 5e-4] {
            let acc = |tt: f64, st: &State| p.acceleration(tt, st, &tau).expect("finite").0;
            let half = 0.5 * h;
            let k1a = acc(t, &s);
            let s2 = State::new(s.q + half * s.qd, s.qd + half * k1a);
            let k2a = acc(t + half, &s2);
            let s3 = State::new(s.q + half * s2.qd, s.qd + half * k2a);
            let k3a = acc(t + half, &s3);
            let s4 = State::new(s.q + h * s3.qd, s.qd + h * k3a);
            let k4a = acc(t + h, &s4);
            let w = h / 6.0;
            let want = State::new(
                s.q + w * (s.qd + 2.0 * (s2.qd + s3.qd) + s4.qd),
                s.qd + w * (k1a + 2.0 * (k2a + k3a) + k4a),
            );
            // max_step = h (one substep) and 1 ms >= h: the same single substep.
            assert_eq!(p.step(t, &s, &tau, h, h), Ok(want));
            assert_eq!(p.step(t, &s, &tau, h, 1e-3), Ok(want));
        }
    }
}

#[test]
fn every_non_finite_input_is_refused() {
    let p = Plant::new(true, FaultScenario::Paper1);
    let (t, s, tau) = (
        12.0,
        State::new(Vec3::new(0.1, -0.4, 0.8), Vec3::new(0.3, -0.6, 0.2)),
        Vec3::new(10.0, -50.0, 5.0),
    );
    assert!(p.acceleration(t, &s, &tau).is_ok());
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for i in 0..9 {
            let (mut s, mut tau) = (s, tau);
            match i / 3 {
                0 => s.q[i % 3] = bad,
                1 => s.qd[i % 3] = bad,
                _ => tau[i % 3] = bad,
            }
            assert!(
                p.acceleration(t, &s, &tau).is_err(),
                "input {i} = {bad} was accepted"
            );
            assert!(
                p.step(t, &s, &tau, 1e-3, 1e-3).is_err(),
                "step on input {i} = {bad}"
            );
            assert!(reference_acceleration(&p, t, &s, &tau).is_none());
        }
    }
}

/// RK4 checked stage by stage, as the step was written before its checks moved to the
/// end of the step: `Err(time)` at the first stage `acceleration` refuses, or at the
/// end when the new state is not finite.
fn stage_checked_rk4(p: &Plant, t: f64, s: &State, tau: &Vec3, h: f64) -> Result<State, f64> {
    let acc = |tt: f64, st: &State| p.acceleration(tt, st, tau).map(|(a, _)| a).map_err(|_| tt);
    let half = 0.5 * h;
    let k1a = acc(t, s)?;
    let s2 = State::new(s.q + half * s.qd, s.qd + half * k1a);
    let k2a = acc(t + half, &s2)?;
    let s3 = State::new(s.q + half * s2.qd, s.qd + half * k2a);
    let k3a = acc(t + half, &s3)?;
    let s4 = State::new(s.q + h * s3.qd, s.qd + h * k3a);
    let k4a = acc(t + h, &s4)?;
    let w = h / 6.0;
    let next = State::new(
        s.q + w * (s.qd + 2.0 * (s2.qd + s3.qd) + s4.qd),
        s.qd + w * (k1a + 2.0 * (k2a + k3a) + k4a),
    );
    if next.is_finite() {
        Ok(next)
    } else {
        Err(t + h)
    }
}

#[test]
fn checking_once_per_step_refuses_what_every_stage_check_refuses() {
    // States and torques from ordinary to overflowing (velocities whose squares, and
    // torques whose accelerations, leave the doubles at some stage), and non-finite.
    let mut rng = Rng::new(0xd1ce);
    let (mut refused, mut accepted) = (0, 0);
    for p in plants() {
        for k in 0..3000 {
            let (t, mut s, mut tau) = random_case(&mut rng);
            let scale = 10f64.powf(rng.uniform(0.0, 310.0));
            match k % 4 {
                0 => tau *= scale,
                1 => s.qd *= scale.sqrt(),
                2 => s.qd *= scale,
                _ => s.q[k % 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][k % 3],
            }
            let want = stage_checked_rk4(&p, t, &s, &tau, 1e-3);
            match p.step(t, &s, &tau, 1e-3, 1e-3) {
                Ok(got) => {
                    assert_eq!(want, Ok(got), "case {k}: {s:?} {tau:?}");
                    accepted += 1;
                }
                Err(e) => {
                    assert_eq!(want, Err(e.time), "case {k}: {s:?} {tau:?}");
                    refused += 1;
                }
            }
        }
    }
    // Both outcomes are exercised.
    assert!(
        refused > 1000 && accepted > 1000,
        "{refused} refused, {accepted} accepted"
    );
}
