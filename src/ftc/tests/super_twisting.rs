//! The super-twisting reaching law (41) on a perturbed first-order sliding variable
//! `ṡ = −v + d(t)`, `v = K1 |s|^½ sign(s) − z`, `ż = −K2 sign(s)`, discretised as the controller
//! does it (explicit Euler at 1 ms, `z` advanced with the previous `s`).

use ftc::{ReachingLaw, Vec3};

const DT: f64 = 1e-3;

/// Theory (majorant curves, after Levant 1993). With `w = z + d` the system is
/// `ṡ = −K1 √|s| sign s + w`, `ẇ = −K2 sign s + ḋ`, `|ḋ| ≤ D < K2`.
///
/// Take a crossing of `s = 0` upwards with `w = w_i > 0`. While `s > 0`, `ẇ ≤ −(K2 − D)`, so
/// `s` rises for at most `w_i/(K2 − D)` and `s_max ≤ w_i²/(2(K2 − D))`. After the maximum `ṡ`
/// stays negative; `w` falls from `K1 √s_max` to 0 within `K1 √s_max/(K2 − D)`, then
/// `ṡ ≤ −K1 √s` brings `s` to 0 within `2 √s_max / K1`, during which `w` falls by at most
/// `(K2 + D) 2 √s_max / K1`. Hence `|w_{i+1}| ≤ q |w_i|` with
/// `q = √2 (K2 + D) / (K1 √(K2 − D))` (< 1 is Levant-type condition `K1² > 2(K2+D)²/(K2−D)`),
/// and the half-turn lasts at most `c |w_i|`,
/// `c = 1/(K2−D) + K1/((K2−D) √(2(K2−D))) + 2/(K1 √(2(K2−D)))`; the case `s < 0` is symmetric.
/// From `s0 > 0`, `w0 ≤ 0`: `ṡ ≤ −K1 √s`, first crossing within `T0 = 2 √s0 / K1` with
/// `|w_1| ≤ |w0| + (K2 + D) T0`. The total reaching time is at most `T0 + c |w_1| / (1 − q)`.
fn reaching_time_bound(k1: f64, k2: f64, d: f64, s0: f64, w0: f64) -> Option<f64> {
    let q = 2f64.sqrt() * (k2 + d) / (k1 * (k2 - d).sqrt());
    if !(k2 > d && q < 1.0) {
        return None;
    }
    let r = (2.0 * (k2 - d)).sqrt();
    let c = 1.0 / (k2 - d) + k1 / ((k2 - d) * r) + 2.0 / (k1 * r);
    let t0 = 2.0 * s0.sqrt() / k1;
    let w1 = w0.abs() + (k2 + d) * t0;
    Some(t0 + c * w1 / (1.0 - q))
}

fn check(k1: f64, k2: f64) {
    // d(t) = 0.8 sin(1.25 t): bounded by 0.8, Lipschitz with D = 1.
    let d = |t: f64| 0.8 * (1.25 * t).sin();
    let big_d = 1.0;
    let law = ReachingLaw::SuperTwisting { k1, k2 };
    let s0 = 1.0;
    // z0 = 0 and d(0) = 0: w0 = 0.
    let t_bound = reaching_time_bound(k1, k2, big_d, s0, 0.0).expect("gains satisfy the condition");
    // Discrete real sliding: |s| = O(τ²) (Levant). By homogeneity (s ~ [s], K1² and K2, D ~
    // [s]/time²) the band is c (K1² + K2 + D) τ²; c = 2 (measured ≈ 0.3).
    let band = 2.0 * (k1 * k1 + k2 + big_d) * DT * DT;
    let t_end = t_bound + 5.0;
    let n = (t_end / DT) as usize;
    let (mut s, mut z, mut s_prev) = (Vec3::repeat(s0), Vec3::zeros(), Vec3::repeat(s0));
    let mut t_reach = 0.0;
    let mut tail_max = 0.0f64;
    for k in 0..n {
        let t = k as f64 * DT;
        if k > 0 {
            z += law.z_rate(&s_prev) * DT;
        }
        let v = law.accel(&s, &z);
        s_prev = s;
        s += (Vec3::repeat(d(t)) - v) * DT;
        let t1 = t + DT;
        if s[0].abs() >= band {
            t_reach = t1;
        }
        if t1 >= t_bound {
            tail_max = tail_max.max(s.amax());
        }
    }
    println!(
        "STW K1={k1} K2={k2}, D={big_d}: theory bound {t_bound:.2} s, measured |s| < {band:.1e} \
         for good after {t_reach:.3} s; max |s| after the bound {tail_max:.2e} ({:.2} (K1²+K2+D)τ²)",
        tail_max / ((k1 * k1 + k2 + big_d) * DT * DT)
    );
    assert!(t_reach <= t_bound, "reached at {t_reach}, bound {t_bound}");
    assert!(tail_max < band);
    // And it really reached: the band is tiny compared with s0.
    assert!(band < 1e-3 * s0);
}

#[test]
fn super_twisting_reaches_and_stays_with_study_gains() {
    // K1 = 5, K2 = 6 (the study): q = √2·7/(5√5) = 0.885.
    check(5.0, 6.0);
}

#[test]
fn super_twisting_reaches_and_stays_with_larger_k1() {
    // q = 0.553: a tighter theoretical bound.
    check(8.0, 6.0);
}

#[test]
fn theory_bound_refuses_weak_gains() {
    // K2 ≤ D or q ≥ 1: no bound from this argument.
    assert!(reaching_time_bound(5.0, 1.0, 1.0, 1.0, 0.0).is_none());
    assert!(reaching_time_bound(2.0, 6.0, 1.0, 1.0, 0.0).is_none());
}
