//! Energy behaviour of the integrated plant.
//!
//! With τ0 = 0, no uncertainty and no fault, E = ½ q̇ᵀMq̇ + P is conserved exactly iff
//! V = C(q, q̇) q̇ with Ṁ - 2C skew (which holds for the Christoffel form); so bounded,
//! ~h⁴-scaling drift checks the model's passivity structure and the RK4 implementation together.

mod common;

use puma560::*;

fn initial_states() -> [State; 3] {
    [
        State::new(Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.5, -2.0, 3.0)),
        State::new(Vec3::new(0.5, -1.0, 2.0), Vec3::new(-1.0, 0.5, -0.8)),
        State::new(Vec3::new(-2.0, 2.5, -1.5), Vec3::new(2.5, 1.0, 0.0)),
    ]
}

/// Max |E(t) - E(0)| over a 10 s free motion sampled every `h`.
fn max_energy_drift(plant: &Plant, s0: &State, h: f64) -> f64 {
    let e0 = total_energy(&s0.q, &s0.qd);
    let n = (10.0 / h).round() as usize;
    let mut s = *s0;
    let mut worst = 0.0_f64;
    for k in 0..n {
        s = plant
            .step(k as f64 * h, &s, &Vec3::zeros(), h, h)
            .expect("free motion stays finite");
        worst = worst.max((total_energy(&s.q, &s.qd) - e0).abs());
    }
    worst
}

#[test]
fn energy_conserved_without_inputs() {
    let plant = Plant::new(false, FaultScenario::None);
    for (i, s0) in initial_states().iter().enumerate() {
        let e0 = total_energy(&s0.q, &s0.qd);
        let drift: Vec<f64> = [1e-3, 2e-3, 4e-3, 8e-3]
            .iter()
            .map(|&h| max_energy_drift(&plant, s0, h))
            .collect();
        println!(
            "state {i}: E0 = {e0:.4} J, max |E - E0| over 10 s at h = 1, 2, 4, 8 ms: {drift:?}"
        );
        // RK4's global error is C h⁴. Measured at h = 1 ms: 2.8e-10, 2.0e-10, 1.0e-11 J for
        // E0 = 28.4, 38.6, -2.9 J. Assert 1e-8 J: the h⁴ trend below extrapolated with a
        // ~30x margin, and far above the round-off floor (random walk over 1e4 steps,
        // ~100 eps * 40 J ≈ 1e-12 J).
        assert!(drift[0] < 1e-8, "state {i}: drift {drift:?}");
        // ~h⁴ scaling: doubling h must multiply the drift by about 2⁴ = 16 (measured 15.5..18.2).
        // The window [10, 26) accepts pre-asymptotic spread but rejects orders 3 (ratio 8)
        // and 5 (ratio 32).
        for w in drift.windows(2) {
            let ratio = w[1] / w[0];
            assert!((10.0..26.0).contains(&ratio), "state {i}: ratio {ratio}");
        }
    }
}

/// Integrate `plant` with its own RK4 on the augmented state (q, q̇, W), where
/// Ẇ = q̇ᵀ(τ - F - τd) is the power of the non-conservative generalized forces; then
/// E(t) - E(0) = W(t) exactly. Returns (E(T) - E(0), W(T), final state).
fn energy_and_work(
    plant: &Plant,
    s0: &State,
    tau0: &Vec3,
    t_end: f64,
    h: f64,
) -> (f64, f64, State) {
    let f = |t: f64, s: &State| {
        let (qdd, tau) = plant.acceleration(t, s, tau0).unwrap();
        let mut gen = tau;
        if plant.uncertainty {
            gen -= friction(&s.q, &s.qd) + disturbance(&s.qd);
        }
        (s.qd, qdd, s.qd.dot(&gen))
    };
    let n = (t_end / h).round() as usize;
    let mut s = *s0;
    let mut w = 0.0;
    for k in 0..n {
        let t = k as f64 * h;
        let (v1, a1, p1) = f(t, &s);
        let s2 = State::new(s.q + 0.5 * h * v1, s.qd + 0.5 * h * a1);
        let (v2, a2, p2) = f(t + 0.5 * h, &s2);
        let s3 = State::new(s.q + 0.5 * h * v2, s.qd + 0.5 * h * a2);
        let (v3, a3, p3) = f(t + 0.5 * h, &s3);
        let s4 = State::new(s.q + h * v3, s.qd + h * a3);
        let (v4, a4, p4) = f(t + h, &s4);
        s = State::new(
            s.q + h / 6.0 * (v1 + 2.0 * (v2 + v3) + v4),
            s.qd + h / 6.0 * (a1 + 2.0 * (a2 + a3) + a4),
        );
        w += h / 6.0 * (p1 + 2.0 * (p2 + p3) + p4);
    }
    let de = total_energy(&s.q, &s.qd) - total_energy(&s0.q, &s0.qd);
    (de, w, s)
}

#[test]
fn power_balance_with_uncertainty_and_torque() {
    // dE/dt = q̇ᵀ(τ - F - τd) is the theorem that holds with uncertainty (not dE/dt ≤ 0, see
    // below). It checks that F and τd enter the dynamics with the sign of eq. (1).
    let tau0 = Vec3::new(5.0, -20.0, 3.0);
    let h = 1e-3;
    for s0 in initial_states() {
        for plant in [
            Plant::new(true, FaultScenario::None),
            Plant::new(false, FaultScenario::None),
        ] {
            let (de, w, s_end) = energy_and_work(&plant, &s0, &tau0, 2.0, h);
            // Same RK4 as Plant::step, so trajectories agree to round-off.
            let mut s = s0;
            for k in 0..2000 {
                s = plant.step(k as f64 * h, &s, &tau0, h, h).unwrap();
            }
            assert!((s.q - s_end.q).amax() < 1e-9 && (s.qd - s_end.qd).amax() < 1e-9);
            // Both sides carry RK4 error ~h⁴ (drift above: ≲1e-9 J at 1 ms); joint 3 grows
            // (anti-damping), so allow 1e-7 relative to |W| + 1 J.
            println!(
                "uncertainty {}: ΔE = {de:.6} J, W = {w:.6} J",
                plant.uncertainty
            );
            assert!((de - w).abs() < 1e-7 * (1.0 + w.abs()), "ΔE {de} vs W {w}");
        }
    }
}

#[test]
fn uncertainty_is_not_dissipative_as_printed() {
    // Energy need NOT decrease with the uncertainty on: F3 = -1.8 q̇3 - 2 sin q3 is negative
    // damping on joint 3 (q̇3 F3 + q̇3 τd3 ≤ -1.65 q̇3² at q3 = 0), and the sin(k q) terms are
    // conservative, not dissipative. So assert the opposite of "friction dissipates" where
    // eq. (49) as printed says so: motion of joint 3 alone gains energy.
    let plant = Plant::new(true, FaultScenario::None);
    let s0 = State::new(Vec3::zeros(), Vec3::new(0.0, 0.0, 1.0));
    let power = -s0.qd.dot(&(friction(&s0.q, &s0.qd) + disturbance(&s0.qd)));
    assert!((power - (1.8 - 0.15 * 1f64.sin())).abs() < 1e-15);
    let (de, w, _) = energy_and_work(&plant, &s0, &Vec3::zeros(), 0.5, 1e-3);
    println!("joint 3 alone, 0.5 s: ΔE = {de:.6} J (W = {w:.6} J)");
    assert!(de > 0.5, "energy gained {de}");
    // Joints 1 and 2 alone (q̇ of them, q at the sine zeros) do lose energy initially.
    let s1 = State::new(Vec3::zeros(), Vec3::new(1.0, -1.0, 0.0));
    let p1 = -s1.qd.dot(&(friction(&s1.q, &s1.qd) + disturbance(&s1.qd)));
    assert!(p1 < 0.0);
}
