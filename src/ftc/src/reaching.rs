//! Reaching laws (18)/(37), (39), (40), (41) and the super-twisting gain rule (42).

use diagnosis::math::{sig_pow_v, sign, sign_v, Vec3};

/// A reaching law, given as the acceleration `v` with `u_re = −M(q) v`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReachingLaw {
    /// (18)/(37): `v = gain · sign(s)`, `gain = δ + η` (PFTC) or `η + ε̄` (AFTC).
    /// FMU name of the gain: `sign_gain`.
    Sign {
        /// `δ + η` or `η + ε̄`.
        gain: f64,
    },
    /// (39): `v = k1 s + k2 s^[ν]`, `0 < ν < 1`. FMU names `k1`, `k2`, `nu`.
    Continuous {
        /// `k1`.
        k1: f64,
        /// `k2`.
        k2: f64,
        /// `ν`.
        nu: f64,
    },
    /// (40): `v = gain · (e^(b s) − 1)/(e^(b s) + 1) = gain · tanh(b s / 2)`, `b > 0`.
    /// FMU names `sigmoid_gain`, `b`.
    Sigmoid {
        /// `η + ε̄` (the study's `ρ + η = 6`).
        gain: f64,
        /// `b`.
        b: f64,
    },
    /// (41): `v = K1 |s|^½ sign(s) − z`, `ż = −K2 sign(s)`. FMU names `K1`, `K2`.
    SuperTwisting {
        /// `K1`.
        k1: f64,
        /// `K2`.
        k2: f64,
    },
}

impl ReachingLaw {
    /// `v` such that `u_re = −M v`, elementwise. `z` is the super-twisting integral (ignored by
    /// the other laws).
    ///
    /// The sigmoid is evaluated as `gain · tanh(b s / 2)`, which equals
    /// `gain · (e^(bs) − 1)/(e^(bs) + 1)` and does not overflow for large `|b s|`.
    pub fn accel(&self, s: &Vec3, z: &Vec3) -> Vec3 {
        match *self {
            ReachingLaw::Sign { gain } => sign_v(s) * gain,
            ReachingLaw::Continuous { k1, k2, nu } => s * k1 + sig_pow_v(s, nu) * k2,
            ReachingLaw::Sigmoid { gain, b } => s.map(|si| gain * (0.5 * b * si).tanh()),
            ReachingLaw::SuperTwisting { k1, .. } => sig_pow_v(s, 0.5) * k1 - z,
        }
    }

    /// `ż` of the super-twisting integral, `−K2 sign(s)`; zero for the other laws.
    pub fn z_rate(&self, s: &Vec3) -> Vec3 {
        match *self {
            ReachingLaw::SuperTwisting { k2, .. } => s.map(|si| -k2 * sign(si)),
            _ => Vec3::zeros(),
        }
    }
}

/// Super-twisting gain rule (42), after Moreno & Osorio: `K1 > 2ε̄` and
/// `K2 > K1 (5 ε̄ K1 + 4 ε̄²) / (2 K1 − 4 ε̄)`. Returns whether it holds (false for non-finite
/// arguments or `ε̄ < 0`).
///
/// The study's `K1 = 5`, `K2 = 6` satisfy it for `ε̄` up to about 0.385.
pub fn super_twisting_gains_ok(k1: f64, k2: f64, epsilon_bar: f64) -> bool {
    if !(k1.is_finite() && k2.is_finite() && epsilon_bar.is_finite()) || epsilon_bar < 0.0 {
        return false;
    }
    let eb = epsilon_bar;
    k1 > 2.0 * eb && k2 > k1 * (5.0 * eb * k1 + 4.0 * eb * eb) / (2.0 * k1 - 4.0 * eb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sigmoid_is_tanh_and_finite() {
        let law = ReachingLaw::Sigmoid {
            gain: 6.0,
            b: 1000.0,
        };
        let s = Vec3::new(1e-4, -3e-3, 0.0);
        let v = law.accel(&s, &Vec3::zeros());
        for i in 0..3 {
            let x: f64 = 1000.0 * s[i];
            // The defining expression, fine for moderate b s; agreement to a few ulps of 6.
            let direct = 6.0 * (x.exp() - 1.0) / (x.exp() + 1.0);
            assert!((v[i] - direct).abs() < 1e-14, "{i}: {} vs {direct}", v[i]);
            assert_eq!(v[i], 6.0 * (x / 2.0).tanh());
        }
        assert_eq!(v[2], 0.0);
        // b s = ±1e6: the direct formula would be ∞/∞; tanh saturates to ±gain.
        let v = law.accel(&Vec3::new(1e3, -1e3, 1e300), &Vec3::zeros());
        assert_eq!(v, Vec3::new(6.0, -6.0, 6.0));
    }

    #[test]
    fn laws() {
        let s = Vec3::new(4.0, -0.25, 0.0);
        let z = Vec3::new(1.0, 2.0, 3.0);
        assert_eq!(
            ReachingLaw::Sign { gain: 2.0 }.accel(&s, &z),
            Vec3::new(2.0, -2.0, 0.0)
        );
        assert_eq!(
            ReachingLaw::Continuous {
                k1: 7.0,
                k2: 7.0,
                nu: 0.5
            }
            .accel(&s, &z),
            Vec3::new(28.0 + 14.0, -1.75 - 3.5, 0.0)
        );
        let stw = ReachingLaw::SuperTwisting { k1: 5.0, k2: 6.0 };
        assert_eq!(stw.accel(&s, &z), Vec3::new(10.0 - 1.0, -2.5 - 2.0, -3.0));
        assert_eq!(stw.z_rate(&s), Vec3::new(-6.0, 6.0, 0.0));
        assert_eq!(ReachingLaw::Sign { gain: 2.0 }.z_rate(&s), Vec3::zeros());
    }

    #[test]
    fn gain_rule() {
        // ε̄ = 0: any positive gains.
        assert!(super_twisting_gains_ok(0.1, 0.1, 0.0));
        // The study's gains: bound at ε̄ = 0.38 is 5(9.5 + 0.5776)/8.48 = 5.94 < 6,
        // at ε̄ = 0.39 it is 5(9.75 + 0.6084)/8.44 = 6.14 > 6.
        assert!(super_twisting_gains_ok(5.0, 6.0, 0.38));
        assert!(!super_twisting_gains_ok(5.0, 6.0, 0.39));
        // K1 ≤ 2ε̄ fails whatever K2.
        assert!(!super_twisting_gains_ok(1.0, 1e9, 0.5));
        assert!(!super_twisting_gains_ok(5.0, f64::NAN, 0.1));
        assert!(!super_twisting_gains_ok(5.0, 6.0, -0.1));
    }
}
