//! The fault residual of the default detection test ([`crate::Detection::Torque`]): the
//! actuator torque the measured motion needs, minus the commands that were applied.

use crate::math::{Mat3, Vec3};

/// The motion residual of sample `k`: `M a + b − τ̄` (N m), where
///
/// - `a = 2 [(q_k − q_{k−1}) / h_k − (q_{k−1} − q_{k−2}) / h_{k−1}] / (h_{k−1} + h_k)` is
///   the second difference of the measured angles over the true intervals
///   (`h_k = t_k − t_{k−1}`, `h_prev = h_{k−1}`);
/// - `τ̄ = (h_{k−1} τ_{k−2} + h_k τ_{k−1}) / (h_{k−1} + h_k)` is the same average of the
///   commands that were held over those two intervals (`tau_prev` = `τ_{k−1}`,
///   `tau_prev2` = `τ_{k−2}`);
/// - `M`, `b = V + G` the nominal model at this sample.
///
/// Why this form: for a plant driven by commands held over each interval, the second
/// difference of its angles is exactly the interval-weighted mean of its accelerations
/// over the two intervals (for a constant acceleration `a_j` on interval `j`, the
/// chord velocities differ by `(a_1 h_1 + a_2 h_2) / 2`), so pairing it with the same
/// mean of the commands leaves, up to the change of `M` and `b` over two intervals,
/// the torque the nominal model does not explain: the fault plus the model's
/// uncertainty. No differentiator is involved. The TDE residual `M H` instead pairs
/// the differentiator's acceleration at `t_k` with the command of one interval, so it
/// carries the differentiator's discrete chattering (a few `λ3 h`) and the command's
/// change over the interval; the TDE feeds both back into the command, and the healthy
/// residual grew about 11 times from 1 ms to 5 ms, 2 to 3 times faster than the step. This
/// residual does not grow with the step, with unequal steps or with the controller's
/// own transients (a start from rest).
#[allow(clippy::too_many_arguments)]
pub fn motion_residual(
    m: &Mat3,
    b: &Vec3,
    q: &Vec3,
    q_prev: &Vec3,
    q_prev2: &Vec3,
    h: f64,
    h_prev: f64,
    tau_prev: &Vec3,
    tau_prev2: &Vec3,
) -> Vec3 {
    let span = h + h_prev;
    let a = ((q - q_prev) / h - (q_prev - q_prev2) / h_prev) * (2.0 / span);
    let applied = (tau_prev2 * h_prev + tau_prev * h) / span;
    m * a + b - applied
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a point mass driven by held commands over unequal intervals the residual is
    /// the unknown force exactly, and zero without one.
    #[test]
    fn exact_for_held_commands_over_unequal_intervals() {
        let m = Mat3::identity() * 2.0;
        let b = Vec3::new(1.0, -3.0, 0.5);
        let fault = Vec3::new(0.0, 4.0, -1.0);
        let (h2, h1) = (1e-3, 3e-3);
        let (tau2, tau1) = (Vec3::new(5.0, 1.0, -2.0), Vec3::new(-1.0, 7.0, 3.0));
        // m q̈ + b = τ + fault on each interval, from q0 = 0, v0 = 0.1.
        let acc = |tau: &Vec3, f: &Vec3| (tau + f - b) / 2.0;
        for f in [Vec3::zeros(), fault] {
            let (q0, v0) = (Vec3::zeros(), Vec3::repeat(0.1));
            let a1 = acc(&tau2, &f);
            let q1 = q0 + v0 * h1 + a1 * (0.5 * h1 * h1);
            let v1 = v0 + a1 * h1;
            let a2 = acc(&tau1, &f);
            let q2 = q1 + v1 * h2 + a2 * (0.5 * h2 * h2);
            let r = motion_residual(&m, &b, &q2, &q1, &q0, h2, h1, &tau1, &tau2);
            assert!((r - f).amax() < 1e-9, "{r} vs {f}");
        }
    }
}
