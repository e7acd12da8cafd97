//! What a detection test decides at one sample: the thresholds, widened by what the
//! controller knows is not the fault, and the flags (30), with the hold of a raised one.

use crate::detection::{Detection, NOISE_ACCURACY, SAMPLING_ACCURACY};
use crate::math::{Mat3, Vec3};
use crate::residual::TorqueResidual;

/// Levant's accuracy of the velocity estimate, for samples `dt` apart and for angles
/// quantized to `quantum`: `μ C dt²` and `μ C^(1/3) (quantum/2)^(2/3)`, with `C` the bound
/// the gains are made for (`λ3 = 1.1 C`); a velocity error `Δv` shows in an acceleration
/// filtered over `filter_time` as about `Δv / filter_time`, and so it is returned
/// (rad/s²). For [`Detection::Adaptive`].
pub fn levant_accuracy(lambda3: f64, dt: f64, quantum: f64, filter_time: f64) -> f64 {
    let c = lambda3 / 1.1;
    (SAMPLING_ACCURACY * c * dt * dt + NOISE_ACCURACY * c.cbrt() * (0.5 * quantum).powf(2.0 / 3.0))
        / filter_time
}

impl Detection {
    /// The threshold each joint's residual is compared with at this sample (N m, or
    /// rad/s² for [`Detection::Acceleration`], which never widens). `tested` is the
    /// residual the test reads and `tde_bound` the bound (rad/s², per joint) the TDE that
    /// runs the control knows on what is not the fault in its residual: the torque tests
    /// widen by that residual's share of it ([`TorqueResidual::widening`]). The adaptive
    /// test also widens by `M_ii (accuracy + widening · held_i)`, `accuracy` Levant's
    /// ([`levant_accuracy`], asked only by this test) and `held` its held command change
    /// `w` (rad/s²); `m` the nominal inertia.
    pub fn thresholds(
        &self,
        tested: TorqueResidual,
        m: &Mat3,
        tde_bound: &Vec3,
        held: &Vec3,
        accuracy: impl FnOnce() -> f64,
    ) -> [f64; 3] {
        match *self {
            Detection::Adaptive {
                torque,
                widening: k,
                ..
            } => {
                let bound = accuracy();
                let known = tested.widening(m, tde_bound);
                std::array::from_fn(|i| torque[i] + m[(i, i)] * (bound + k * held[i]) + known[i])
            }
            // The motion residual is the model's uncertainty whatever the step and
            // whatever the controller commands, as long as the command it pairs with the
            // motion is the one applied. Under a Jacobi master the plant is driven over an
            // interval by the command computed from the predicted position, and the
            // differentiator's prior transient after a start from rest makes that differ
            // from the committed one: widened by the same known bound, scaled to what the
            // motion residual sees of it (see [`crate::PRIOR_GAIN_MOTION`]). With quantized
            // angles the residual is the quantized TDE's, widened by its own bound in full.
            Detection::Torque(th) => {
                let known = tested.widening(m, tde_bound);
                std::array::from_fn(|i| th[i] + known[i])
            }
            Detection::Acceleration(th) => th,
        }
    }
}

/// How a raised flag is held (see [`crate::HOLD_FILTERS`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hold {
    /// `h` of the hysteresis, `0 ≤ h < 1`: a raised flag drops only when its residual
    /// falls below `(1 − h)` times its threshold.
    pub hysteresis: f64,
    /// Whether a raised flag is held on its residual averaged since the raise (over
    /// `time`) rather than on the residual of the sample.
    pub averaged: bool,
    /// The averaging time (s).
    pub time: f64,
}

/// The flags (30) at this sample, from the tested residual `x`, the `threshold`s and the
/// flags of the previous sample `was`, and the residual to carry to the next sample: with
/// an averaged [`Hold`], the residual averaged since a raise (`held` at the previous
/// sample, low-passed over `hold.time` with `x`) for a raised flag and `x` for the others;
/// otherwise `carried`. A new flag needs `|x_i| > threshold_i`; a raised one stays while
/// the (averaged) residual is above `(1 − h) threshold_i`.
pub fn flags(
    x: &Vec3,
    threshold: &[f64; 3],
    was: [bool; 3],
    hold: Hold,
    held: &Vec3,
    carried: &Vec3,
    dt: f64,
) -> ([bool; 3], Vec3) {
    let keep = 1.0 - hold.hysteresis;
    let held_residual = if hold.averaged {
        // The averaging weight, once per update (and only when a flag is up to use it).
        let a = if was.contains(&true) {
            -(-dt / hold.time).exp_m1()
        } else {
            0.0
        };
        Vec3::from_fn(|i, _| {
            if was[i] {
                held[i] + a * (x[i] - held[i])
            } else {
                x[i]
            }
        })
    } else {
        *carried
    };
    let fault_detected = std::array::from_fn(|i| {
        if was[i] && hold.averaged {
            held_residual[i].abs() > keep * threshold[i]
        } else if was[i] {
            x[i].abs() > keep * threshold[i]
        } else {
            x[i].abs() > threshold[i]
        }
    });
    (fault_detected, held_residual)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TH: [f64; 3] = [10.0; 3];

    #[test]
    fn a_flag_rises_above_the_threshold_and_stays_above_the_hysteresis() {
        let plain = Hold {
            hysteresis: 0.2,
            averaged: false,
            time: 0.05,
        };
        let x = Vec3::new(10.5, 9.0, 7.9);
        let carried = Vec3::new(1.0, 2.0, 3.0);
        // Fresh: only joint 1 is above its threshold.
        let (f, r) = flags(&x, &TH, [false; 3], plain, &Vec3::zeros(), &carried, 1e-3);
        assert_eq!(f, [true, false, false]);
        assert_eq!(r, carried);
        // Raised: kept while above 0.8 × 10 = 8 (joint 2 at 9), dropped below (joint 3).
        let (f, _) = flags(&x, &TH, [true; 3], plain, &Vec3::zeros(), &carried, 1e-3);
        assert_eq!(f, [true, true, false]);
    }

    #[test]
    fn an_averaged_hold_tests_the_residual_low_passed_since_the_raise() {
        let hold = Hold {
            hysteresis: 0.2,
            averaged: true,
            time: 0.05,
        };
        let dt = 1e-3;
        // Joint 1 raised and held at 12 N m; this sample's residual dropped to 0 (the
        // chatter of a persisting fault), the average barely moves: the flag stays.
        let held = Vec3::new(12.0, 0.0, 0.0);
        let x = Vec3::new(0.0, 11.0, 0.0);
        let (f, r) = flags(&x, &TH, [true, false, false], hold, &held, &held, dt);
        let a = 1.0 - (-dt / hold.time).exp();
        assert!((r[0] - 12.0 * (1.0 - a)).abs() < 1e-12);
        // Not raised: the residual itself, which raises joint 2.
        assert_eq!((r[1], r[2]), (11.0, 0.0));
        assert_eq!(f, [true, true, false]);
    }

    #[test]
    fn the_torque_tests_widen_by_their_share_and_the_acceleration_test_does_not() {
        let m = Mat3::new(2.0, -0.5, 0.0, -0.5, 3.0, 0.1, 0.0, 0.1, 4.0);
        let bound = Vec3::new(1.0, 2.0, 3.0);
        let none = || panic!("only the adaptive test asks for Levant's accuracy");
        let acc = Detection::Acceleration(TH);
        assert_eq!(
            acc.thresholds(TorqueResidual::Tde, &m, &bound, &bound, none),
            TH
        );
        let torque = Detection::Torque(TH).thresholds(
            TorqueResidual::Motion,
            &m,
            &bound,
            &Vec3::zeros(),
            none,
        );
        let known = TorqueResidual::Motion.widening(&m, &bound);
        assert_eq!(torque, std::array::from_fn(|i| TH[i] + known[i]));
        let adaptive = Detection::Adaptive {
            torque: TH,
            widening: 0.5,
            filter_time: 0.05,
        };
        let w = Vec3::new(0.0, 1.0, 2.0);
        let th = adaptive.thresholds(TorqueResidual::Tde, &m, &bound, &w, || 0.25);
        let known = TorqueResidual::Tde.widening(&m, &bound);
        for i in 0..3 {
            let want = TH[i] + m[(i, i)] * (0.25 + 0.5 * w[i]) + known[i];
            assert_eq!(th[i], want, "joint {i}");
        }
    }

    #[test]
    fn levants_accuracy_grows_with_the_step_and_the_quantum() {
        let (l3, tf) = (2200.0, 0.05);
        let c = l3 / 1.1;
        let ideal = levant_accuracy(l3, 1e-3, 0.0, tf);
        assert!((ideal - SAMPLING_ACCURACY * c * 1e-6 / tf).abs() < 1e-15);
        assert!(levant_accuracy(l3, 2e-3, 0.0, tf) > 3.9 * ideal);
        assert!(levant_accuracy(l3, 1e-3, 1e-4, tf) > ideal);
    }
}
