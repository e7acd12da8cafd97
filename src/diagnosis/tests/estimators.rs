//! Velocity/acceleration estimators: backward differences (43), (44) and Levant's
//! second-order exact differentiator (45), sampled at 1 ms as in the study.

use diagnosis::{
    BackwardDifferenceState, Soed, SoedAcceleration, SoedDiscretization, SoedState, Vec3,
};

/// The sampling interval of the study, 1 ms.
const DT: f64 = 1e-3;
/// The SOED (45) as the paper prints it.
const PRINTED_SOED: Soed = Soed::PRINTED;

// ---------------------------------------------------------------------------------------------
// Backward differences

#[test]
fn backward_difference_velocity_exact_on_linear_signals() {
    let (a, b) = (Vec3::new(0.3, -1.2, 7.0), Vec3::new(2.5, -0.75, 1e-3));
    let q = |t: f64| a + b * t;
    for &(t, dt) in &[(0.0, 1e-3), (3.7, 1e-3), (100.0, 0.02)] {
        let st = BackwardDifferenceState::start(&q(t - 2.0 * dt)).push(&q(t - dt));
        let v = st.velocity(&q(t), dt);
        // Only rounding of q(t) − q(t−dt) (|q| ≤ 270, ulp ≈ 6e-14) amplified by 1/dt:
        // ≲ 1e-13/dt relative to |b|·dt-sized differences.
        assert!(
            (v - b).amax() < 1e-13 / dt * (1.0 + q(t).amax()),
            "t={t}: {v:?}"
        );
        // Linear signal: the second difference is 0 up to the same rounding over dt².
        assert!(st.acceleration(&q(t), dt).amax() < 1e-13 / (dt * dt) * (1.0 + q(t).amax()));
    }
}

#[test]
fn backward_difference_acceleration_exact_on_quadratics() {
    let (a, b, c) = (
        Vec3::new(0.1, -2.0, 0.5),
        Vec3::new(1.0, 0.3, -4.0),
        Vec3::new(-0.7, 2.0, 0.05),
    );
    let q = |t: f64| a + b * t + c * (t * t);
    for &t in &[0.0, 0.5, 5.0] {
        let st = BackwardDifferenceState::start(&q(t - 2.0 * DT)).push(&q(t - DT));
        let acc = st.acceleration(&q(t), DT);
        // The second difference of a quadratic is exactly 2c; rounding: a few ulps of |q| ≤ 30
        // (≈ 1e-14) over dt² = 1e-6 → ≲ 1e-7 (measured far smaller at t = 0).
        assert!((acc - c * 2.0).amax() < 1e-7, "t={t}: {acc:?}");
        // (43) on a quadratic is the derivative at the interval's midpoint: q'(t) − c·dt.
        let v = st.velocity(&q(t), DT);
        let want = b + c * (2.0 * t) - c * DT;
        assert!((v - want).amax() < 1e-10, "t={t}: {v:?} vs {want:?}");
        // Unequal intervals: the three-point formula is exact for quadratics too.
        let (h1, h2) = (1e-3, 2.5e-3);
        let st = BackwardDifferenceState::start(&q(t - h1 - h2)).push(&q(t - h1));
        let acc = st.acceleration_nonuniform(&q(t), h1, h2);
        assert!((acc - c * 2.0).amax() < 1e-7, "t={t}: {acc:?}");
        // …and equals (44) when the intervals are equal (rounding only).
        let st = BackwardDifferenceState::start(&q(t - 2.0 * DT)).push(&q(t - DT));
        assert!(
            (st.acceleration_nonuniform(&q(t), DT, DT) - st.acceleration(&q(t), DT)).amax() < 1e-7
        );
    }
}

#[test]
fn backward_difference_start_means_rest() {
    let q0 = Vec3::new(1.0, -2.0, 3.0);
    let st = BackwardDifferenceState::start(&q0);
    assert_eq!(st.velocity(&q0, DT), Vec3::zeros());
    assert_eq!(st.acceleration(&q0, DT), Vec3::zeros());
    let st2 = st.push(&(q0 * 2.0));
    assert_eq!(st2.q1, q0 * 2.0);
    assert_eq!(st2.q2, q0);
}

// ---------------------------------------------------------------------------------------------
// SOED

/// Test signal with `|x'''| ≤ 5` (`x''' = −cos t − 4 cos 2t`).
fn sig(t: f64) -> (f64, f64, f64) {
    (
        t.sin() + 0.5 * (2.0 * t).sin(),
        t.cos() + (2.0 * t).cos(),
        -t.sin() - 2.0 * (2.0 * t).sin(),
    )
}

/// A test signal: `t ↦ (x, ẋ, ẍ)`.
trait Signal: Fn(f64) -> (f64, f64, f64) {}
impl<F: Fn(f64) -> (f64, f64, f64)> Signal for F {}

/// One sample of [`run_soed`]: `(t, z1 − x', z2 − x'', state)`.
type SoedRow = (f64, f64, f64, SoedState);
/// One sample of [`run_step`]: `(t, q̇ estimate − x', q̈ estimate − x'', z0 − x(t + dt))`.
type StepRow = (f64, f64, f64, f64);

fn quantize(x: f64, step: f64) -> f64 {
    if step > 0.0 {
        (x / step).round() * step
    } else {
        x
    }
}

/// Samples `f` at 1 ms over `(0, t_end]`, the angle quantized to `step` (0: exact), and
/// collects what `each(t, x, f(t))` makes of every sample `x` (all joints alike).
fn sampled<T>(
    step: f64,
    f: impl Signal,
    t_end: f64,
    mut each: impl FnMut(f64, &Vec3, (f64, f64, f64)) -> T,
) -> Vec<T> {
    let n = (t_end / DT).round() as usize;
    (1..=n)
        .map(|k| {
            let t = k as f64 * DT;
            let exact = f(t);
            each(t, &Vec3::repeat(quantize(exact.0, step)), exact)
        })
        .collect()
}

/// Runs the SOED at 1 ms on joint 0 over `(0, t_end]`; returns per sample
/// `(t, z1 − x', z2 − x'', state)`.
fn run_soed(soed: &Soed, step: f64, f: impl Signal, t_end: f64) -> Vec<SoedRow> {
    let mut st = Soed::start(&Vec3::repeat(quantize(f(0.0).0, step)));
    sampled(step, f, t_end, |t, x, (_, xd, xdd)| {
        st = soed.advance(&st, x, DT);
        (t, st.z1[0] - xd, st.z2[0] - xdd, st)
    })
}

/// Max |error| of derivative `i` (1 or 2) over `t ≥ from`.
fn max_err_after(run: &[SoedRow], from: f64, i: usize) -> f64 {
    run.iter()
        .filter(|r| r.0 >= from)
        .map(|r| if i == 1 { r.1.abs() } else { r.2.abs() })
        .fold(0.0, f64::max)
}

/// The time after which |error of derivative i| stays below `tol`.
fn settle_time(run: &[SoedRow], tol: f64, i: usize) -> f64 {
    run.iter()
        .rev()
        .find(|r| (if i == 1 { r.1 } else { r.2 }).abs() >= tol)
        .map_or(0.0, |r| r.0 + DT)
}

/// C = 6 bounds |x'''| ≤ 5 with 20 % margin: λ1 = 5.45, λ2 = 3.67, λ3 = 6.6.
const C: f64 = 6.0;

/// Runs `soed` on [`sig`] for 20 s, prints when each derivative settles, and checks
/// both converged by 2.5 s: from then on |z1 − x'| < 6e-3 and |z2 − x''| < 3e-2.
fn assert_converges_on_sig(soed: &Soed, label: &str) {
    let run = run_soed(soed, 0.0, sig, 20.0);
    let (e1, e2) = (max_err_after(&run, 2.5, 1), max_err_after(&run, 2.5, 2));
    println!(
        "SOED {label} on sin t + 0.5 sin 2t: |z1-x'| < 1e-2 after {:.3} s, |z2-x''| < 3e-2 after {:.3} s; \
         max over [2.5, 20] s: z1 {e1:.2e}, z2 {e2:.2e}",
        settle_time(&run, 1e-2, 1),
        settle_time(&run, 3e-2, 2)
    );
    assert!(e1 < 6e-3, "{label}: z1 error {e1}");
    assert!(e2 < 3e-2, "{label}: z2 error {e2}");
}

#[test]
fn soed_levant_gains_converge_on_smooth_signal() {
    // Started with z1 = z2 = 0 against x'(0) = 2: converged by 2.5 s (measured ≈ 1.8 s).
    // z1: the explicit Euler step with the newest sample makes z1 lead x' by ≈ 1.5 samples
    // (measured: z1(t_k) ≈ x'(t_k + 1.5 dt) to 3e-5), so |z1 − x'| ≈ 1.5 dt max|x''| ≈ 4.1e-3.
    // z2: sign-driven chattering of order λ3·dt = 6.6e-3 times a small factor (Levant's O(C τ));
    // measured 1.7e-2.
    assert_converges_on_sig(&Soed::levant(C), "levant(C=6)");
}

#[test]
fn soed_quantized_input_errors_scale_as_levant_predicts() {
    // Noise-induced deviation |z_i(quantized) − z_i(clean)| after 5 s, for quantization steps
    // 1e-5 and 1e-4 (|noise| ≤ ε = step/2). Levant: ∝ C^(1/3) ε^(2/3) for z1, C^(2/3) ε^(1/3)
    // for z2.
    let soed = Soed::levant(C);
    let clean = run_soed(&soed, 0.0, sig, 20.0);
    let mut dev = [[0.0; 2]; 2];
    for (j, step) in [1e-5, 1e-4].into_iter().enumerate() {
        let noisy = run_soed(&soed, step, sig, 20.0);
        let (mut d1, mut d2) = (0.0f64, 0.0f64);
        for (a, b) in clean.iter().zip(&noisy).filter(|p| p.0 .0 >= 5.0) {
            d1 = d1.max((a.3.z1[0] - b.3.z1[0]).abs());
            d2 = d2.max((a.3.z2[0] - b.3.z2[0]).abs());
        }
        let eps: f64 = step / 2.0;
        let (u1, u2) = (
            C.cbrt() * eps.powf(2.0 / 3.0),
            C.powf(2.0 / 3.0) * eps.cbrt(),
        );
        println!(
            "SOED levant(C=6), quantization {step:e}: z1 deviation {d1:.2e} = {:.2} C^(1/3) eps^(2/3), \
             z2 deviation {d2:.2e} = {:.2} C^(2/3) eps^(1/3); total errors after 5 s: z1 {:.2e}, z2 {:.2e}",
            d1 / u1,
            d2 / u2,
            max_err_after(&noisy, 5.0, 1),
            max_err_after(&noisy, 5.0, 2)
        );
        // Stated tolerances: 5 C^(1/3) ε^(2/3) and 4 C^(2/3) ε^(1/3) (measured factors 2.6-3.3 and
        // 2.2-2.3; Levant's constants are of that order for these gains).
        assert!(d1 < 5.0 * u1, "z1 deviation {d1} vs {}", 5.0 * u1);
        assert!(d2 < 4.0 * u2, "z2 deviation {d2} vs {}", 4.0 * u2);
        // Total error: clean bound of the previous test plus the noise bound.
        assert!(max_err_after(&noisy, 5.0, 1) < 6e-3 + 5.0 * u1);
        assert!(max_err_after(&noisy, 5.0, 2) < 3e-2 + 4.0 * u2);
        dev[j] = [d1, d2];
    }
    // Tenfold noise: theory 10^(2/3) = 4.6 for z1, 10^(1/3) = 2.15 for z2 (measured 3.7, 2.0).
    let (r1, r2) = (dev[1][0] / dev[0][0], dev[1][1] / dev[0][1]);
    assert!((2.5..7.0).contains(&r1), "z1 ratio {r1}");
    assert!((1.5..3.0).contains(&r2), "z2 ratio {r2}");
}

#[test]
fn soed_paper_gains_on_the_faster_signal() {
    // |x'''| ≤ 5: λ = 5 is at the edge of Levant's λ3 = 1.1 C (C = 4.5), yet it converges,
    // within the same tolerances and for the same reasons as Levant's gains (measured
    // 4.1e-3, 1.7e-2).
    assert_converges_on_sig(&PRINTED_SOED, "λ=5");
}

#[test]
fn soed_paper_gains_converge_on_the_slow_reference() {
    // The study's reference q1 = cos(ωt) − 1, ω = π/5: |x'''| = ω³ ≈ 0.25, well inside what
    // λ3 = 5 can follow. Start z1 = z2 = 0 against x''(0) = −ω² = −0.39.
    let w = std::f64::consts::PI / 5.0;
    let f = move |t: f64| {
        let (s, c) = (w * t).sin_cos();
        (c - 1.0, -w * s, -w * w * c)
    };
    for step in [0.0, 1e-5] {
        let run = run_soed(&PRINTED_SOED, step, f, 20.0);
        let (e1, e2) = (max_err_after(&run, 0.5, 1), max_err_after(&run, 0.5, 2));
        println!(
            "SOED λ=5 on the reference, quantization {step:e}: z2 within 5e-2 after {:.3} s; \
             max over [0.5, 20] s: z1 {e1:.2e}, z2 {e2:.2e}",
            settle_time(&run, 5e-2, 2)
        );
        // Measured: clean 6.1e-4 / 1.3e-2; quantized 1.4e-3 / 4.5e-2. Tolerances ×2-3.
        assert!(e1 < 3e-3, "z1 {e1}");
        assert!(e2 < 0.1, "z2 {e2}");
    }
}

#[test]
fn soed_paper_gains_cannot_follow_an_acceleration_step() {
    // x = 2t² from rest: an acceleration step of 4 rad/s² at t = 0.
    let f = |t: f64| (2.0 * t * t, 4.0 * t, 4.0);
    let run = run_soed(&PRINTED_SOED, 0.0, f, 3.0);
    let at50 = run[49].3;
    assert!((run[49].0 - 0.05).abs() < 1e-12);
    // |ż2| ≤ λ3 = 5, so after 50 ms z2 ≤ 0.25 whatever happens: 94 % of the step is missing.
    assert!(at50.z2[0] <= 0.25 + 1e-12, "{}", at50.z2[0]);
    // z1 is 0.053 where ẋ = 0.2.
    assert!(at50.z1[0] < 0.1);
    let t10 = settle_time(&run, 0.4, 2);
    println!(
        "SOED λ=5, acceleration step 4: z2(50 ms) = {:.3}, z1(50 ms) = {:.4} (true 0.2); \
         z2 within 10 % after {t10:.3} s",
        at50.z2[0], at50.z1[0]
    );
    // Reaching 3.6 takes at least 3.6/λ3 = 0.72 s.
    assert!(t10 >= 0.72 - 1e-9);
    // Levant gains for C = 100 (λ3 = 110) follow the same step within 50 ms (measured 43 ms).
    let run = run_soed(&Soed::levant(100.0), 0.0, f, 3.0);
    let t = settle_time(&run, 0.4, 2);
    println!("SOED levant(C=100), acceleration step 4: z2 within 10 % after {t:.3} s");
    assert!(t < 0.05, "{t}");
}

// ---------------------------------------------------------------------------------------------
// SOED as the controller uses it by default: Taylor-stepped, v1 = ż1 as the acceleration.

/// Runs `soed.step` at 1 ms over `(0, t_end]`, started from the exact derivatives at 0
/// (as the controller starts from the reference) moved one sample ahead; returns per
/// sample `(t, q̇ estimate − x', q̈ estimate − x'', z0 − x(t + dt))`.
fn run_step(soed: &Soed, step: f64, f: impl Signal, t_end: f64) -> Vec<StepRow> {
    let (x0, v0, a0) = f(0.0);
    let mut st = SoedState {
        z0: Vec3::repeat(quantize(x0, step)),
        z1: Vec3::repeat(v0),
        z2: Vec3::repeat(a0),
    }
    .ahead(DT);
    sampled(step, &f, t_end, |t, x, (_, xd, xdd)| {
        let (next, v, a) = soed.step(&st, x, DT);
        st = next;
        (t, v[0] - xd, a[0] - xdd, st.z0[0] - f(t + DT).0)
    })
}

fn max_abs(run: &[StepRow], from: f64, pick: impl Fn(&(f64, f64, f64, f64)) -> f64) -> f64 {
    run.iter()
        .filter(|r| r.0 >= from)
        .map(|r| pick(r).abs())
        .fold(0.0, f64::max)
}

/// The study's reference, joint 1: `cos(ωt) − 1`, ω = π/5.
fn reference(t: f64) -> (f64, f64, f64) {
    let w = std::f64::consts::PI / 5.0;
    let (s, c) = (w * t).sin_cos();
    (c - 1.0, -w * s, -w * w * c)
}

/// An 18-bit encoder, the study's quantized case.
const ENCODER: f64 = 2.0 * std::f64::consts::PI / 262144.0;

#[test]
fn soed_taylor_with_v1_converges_on_known_signals() {
    // The controller's default form with gains scaled to the signal (C = 6 bounds
    // |x'''| <= 5): velocity z1 and acceleration v1 = ż1.
    let soed = Soed::levant(C).with(SoedDiscretization::Taylor, SoedAcceleration::V1);
    let signals: [(&str, &dyn Signal); 2] =
        [("sin t + 0.5 sin 2t", &sig), ("reference", &reference)];
    for (name, f) in signals {
        let clean = run_step(&soed, 0.0, f, 20.0);
        let (v, a, p) = (
            max_abs(&clean, 1.0, |r| r.1),
            max_abs(&clean, 1.0, |r| r.2),
            max_abs(&clean, 1.0, |r| r.3),
        );
        let noisy = run_step(&soed, ENCODER, f, 20.0);
        let (vq, aq) = (max_abs(&noisy, 1.0, |r| r.1), max_abs(&noisy, 1.0, |r| r.2));
        println!(
            "SOED taylor/v1, C = 6, {name}, over [1, 20] s: |z1 - x'| {v:.2e}, |v1 - x''| {a:.2e}, \
             |z0 - x(t + dt)| {p:.2e}; 18-bit encoder: {vq:.2e}, {aq:.2e}"
        );
        // Measured 2.8e-3 / 4.1e-4, 1.8e-2 / 1.7e-2, 1.4e-8 / 8.6e-9: the tolerances of the
        // Euler/z2 tests above (6e-3, 3e-2) hold, and z0 predicts the next sample.
        assert!(v < 6e-3, "{v}");
        assert!(a < 3e-2, "{a}");
        assert!(p < 1e-7, "{p}");
        // Quantized: measured 4.2e-3 / 1.6e-3 and 0.32 / 0.26. v1 carries the quantization
        // noise of one integration less than z2 (0.17 / 0.075): it is the noisier
        // estimate, the price of its smaller lag.
        assert!(vq < 1e-2, "{vq}");
        assert!(aq < 0.5, "{aq}");
    }
}

#[test]
fn soed_start_moved_ahead_does_not_kick() {
    // Levant gains for C = 2000 (the controller's default) on the reference, started from
    // its exact derivatives: as given (z0 = x(t0)), the first step sees a position error of
    // one sample's motion; moved one sample ahead, it does not.
    let soed = Soed::levant(2000.0).with(SoedDiscretization::Taylor, SoedAcceleration::V1);
    let t0 = 2.5;
    let (x0, v0, a0) = reference(t0);
    let prior = SoedState {
        z0: Vec3::repeat(x0),
        z1: Vec3::repeat(v0),
        z2: Vec3::repeat(a0),
    };
    let (x1, _, a1) = reference(t0 + DT);
    let kick = |st: &SoedState| (soed.step(st, &Vec3::repeat(x1), DT).2[0] - a1).abs();
    let (as_given, ahead) = (kick(&prior), kick(&prior.ahead(DT)));
    // The steady chattering of v1 at these gains on this signal.
    let steady = max_abs(&run_step(&soed, 0.0, reference, 5.0), 1.0, |r| r.2);
    println!(
        "first-step |v1 - x''|: as given {as_given:.2}, moved ahead {ahead:.2e}; steady {steady:.2} rad/s2"
    );
    // λ2 (λ1 (|ẋ| dt)^(2/3))^(1/2) at the top speed |ẋ| = ω = 0.63 rad/s: 35 rad/s²
    // (measured 35.3, against a steady chattering of 5).
    assert!(as_given > 2.0 * steady, "{as_given} vs {steady}");
    assert!(ahead < 1.0, "{ahead}");
}

#[test]
fn soed_predicts_the_next_sample() {
    // What the controller uses when the measurement of a sample is missing: z0 after a
    // step is x(t + dt). Default gains on the reference (measured 2.8e-6 rad, against
    // 6.3e-4 rad of motion per sample at the reference's top speed).
    let soed = Soed::levant(2000.0).with(SoedDiscretization::Taylor, SoedAcceleration::V1);
    let p = max_abs(&run_step(&soed, 0.0, reference, 20.0), 1.0, |r| r.3);
    println!("SOED C = 2000 on the reference: |z0 - x(t + dt)| <= {p:.2e} rad");
    assert!(p < 1e-5, "{p}");
}
