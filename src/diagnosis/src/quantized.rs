//! The TDE for quantized angles: the residual in integrated form, with no explicit
//! acceleration, and the bound on what the angles' quantum injects into it.
//!
//! Why. With an encoder of quantum `δ` the angles carry a rounding error of up to
//! `δ/2`. Levant's differentiator turns it into an acceleration error of order
//! `C^(2/3) (δ/2)^(1/3)` (several rad/s² with the default gains, C = 2000, for a 16-bit
//! encoder), which the TDE (29) feeds back as `M q̈̂`: tens of N.m of noise in the
//! command, a limit cycle of about 11 quanta and false alarms on every sample. A slower
//! differentiator lowers the noise but delays `q̈̂`, and the TDE loop with a delayed
//! acceleration is unstable (it behaves as `T_f H̄' + H̄(t − d) = Δ`: unstable when the
//! delay `d` nears `π/2 T_f`; measured: the closed loop diverges at C = 100).
//!
//! What instead. The same low-pass filter `F` is applied to both sides of the TDE
//! (`q̈ = a + Δ`, `a` the commanded acceleration of the previous interval):
//!
//! ```text
//! H̄ = s² F(s) q − F(s) a,     F(s) = 1 / (T s + 1)³
//! ```
//!
//! so that `H̄ = F(s) Δ` whatever the loop does: whatever lag `F` has is on both sides
//! and cancels (the disturbance-observer form of time-delay control). `s² F` is strictly
//! proper, so `H̄` is computed from the angles themselves, through three cascaded
//! first-order stages `p1, p2, p3` of `q` (`s² F q = (p1 − 2 p2 + p3) / T²`) and three of
//! `a` (`F a = r3`). Both are discretised exactly over the true sampling interval: `q`
//! linearly interpolated between samples (first-order hold), `a` held (as the plant
//! holds the torque). With `q = 0` this is not used and the controller is unchanged.
//!
//! The bound. The rounding error `ε(t)`, linearly interpolated, is bounded by `δ/2` at
//! every instant; its share of `H̄` is `f'' ∗ ε` with `f` the impulse response of `F`, so
//! `|H̄_noise| ≤ ‖f''‖₁ δ/2 = QUANTUM_GAIN δ / (2 T²)` (a bound, not a fit;
//! [`QUANTUM_GAIN`]). The start: the filters need the signal's past, taken as a
//! parabola through the first sample with a velocity `v0` and the acceleration of the
//! reference. An error `e` of `v0` adds exactly `−e t² e^(−t/T) / (2 T³)` to `H̄` (an error
//! of the acceleration cancels between the two sides); `v0` is the reference's velocity
//! when the first two samples allow it within their quanta, else the chord velocity, and
//! `|e|` is bounded by the farthest velocity the two samples allow. Thresholds widen by
//! `|M|` times the sum of both bounds, row by row (the inertia couples the joints).

use crate::estimator::Soed;
use crate::math::{Mat3, Vec3};

/// `T² ‖f''‖₁` for `F(s) = (T s + 1)^-3`: with `x = t/T`, `T³ f'' = (x² − 4x + 2) e^(−x) / 2`,
/// which changes sign at `2 ∓ √2`; `G(x) = x (2 − x) e^(−x)` is the primitive of twice it,
/// so the integral of its absolute value is `G(2 − √2) − G(2 + √2)`.
pub const QUANTUM_GAIN: f64 = 0.620_025_015;

/// The quantized-angle TDE's filter and quantum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuantizedTde {
    /// `T` of each of the three stages of `F` (s, > 0).
    pub time_constant: f64,
    /// The quantum `δ` of the angles (rad, > 0).
    pub quantum: f64,
}

/// The three first-order stages of `F`, per joint.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Stages(pub [Vec3; 3]);

/// What the quantized-angle TDE carries from one sample to the next.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct QuantizedTdeState {
    /// Whether the filters hold a past (from the second sample on).
    pub started: bool,
    /// The stages of `F` on the angles.
    pub angle: Stages,
    /// The stages of `F` on the commanded acceleration.
    pub command: Stages,
    /// Before the start: the reference's velocity and acceleration at the first sample
    /// (the prior of the past). After: `.0` the bound on the start velocity's error
    /// (rad/s, per joint), `.1` unused.
    pub prior: (Vec3, Vec3),
    /// Time since the filters' start (s).
    pub age: f64,
}

/// One update of the quantized-angle TDE.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuantizedResidual {
    /// The state after this sample.
    pub state: QuantizedTdeState,
    /// `H̄ = s² F q − F a` (rad/s²); 0 at the first sample.
    pub residual: Vec3,
    /// The bound on the part of `H̄` that is not `F Δ` (rad/s², per joint): the quantum's
    /// and the start's.
    pub bound: Vec3,
}

impl Stages {
    /// The stages at rest on the past parabola `x0 + v (t − t0) + a/2 (t − t0)²` seen at
    /// `t0`: stage `k` = `x0 − k v T + k (k + 1)/2 a T²`.
    fn on_parabola(x0: &Vec3, v: &Vec3, a: &Vec3, t: f64) -> Stages {
        Stages(std::array::from_fn(|i| {
            let k = (i + 1) as f64;
            x0 - v * (k * t) + a * (0.5 * k * (k + 1.0) * t * t)
        }))
    }

    /// The stages after an interval `dt` of an input going linearly from `u0` to `u1`:
    /// exact for the three repeated poles (deviations from the ramp's steady lags
    /// `u − k m T` decay as `e^(−ρ) (x_k + ρ x_{k−1} + ρ²/2 x_{k−2})`, `ρ = dt/T`).
    fn step(&self, u0: &Vec3, u1: &Vec3, dt: f64, t: f64) -> Stages {
        let slope_lag = (u1 - u0) * (t / dt);
        let x: [Vec3; 3] = std::array::from_fn(|i| self.0[i] - u0 + slope_lag * (i + 1) as f64);
        let rho = dt / t;
        let e = (-rho).exp();
        let y = [
            x[0] * e,
            (x[1] + x[0] * rho) * e,
            (x[2] + x[1] * rho + x[0] * (0.5 * rho * rho)) * e,
        ];
        Stages(std::array::from_fn(|i| {
            y[i] + u1 - slope_lag * (i + 1) as f64
        }))
    }

    /// `s² F` of the input from the stages: `(p1 − 2 p2 + p3) / T²`.
    fn second_derivative(&self, t: f64) -> Vec3 {
        (self.0[0] - self.0[1] * 2.0 + self.0[2]) / (t * t)
    }
}

impl QuantizedTde {
    /// `‖f''‖₁ δ/2`: the most the quantum can put into `H̄` (rad/s²).
    pub fn quantum_bound(&self) -> f64 {
        QUANTUM_GAIN * self.quantum / (2.0 * self.time_constant * self.time_constant)
    }

    /// The start's share of `H̄` per unit of velocity error, `t after the start`:
    /// `t² e^(−t/T) / (2 T³)` (1/s).
    pub fn start_response(&self, t: f64) -> f64 {
        let x = t / self.time_constant;
        0.5 * x * x * (-x).exp() / self.time_constant
    }

    /// The velocity at the first sample `q_prev` that the first interval allows, and the
    /// bound on its error: the two samples are each known to ±δ/2, so on the prior's
    /// acceleration `pa` the velocity lies within `δ/dt` of the chord's
    /// `(q − q_prev)/dt − pa dt/2`. The prior's velocity `pv` when it lies there, else
    /// the chord's; the bound is the farthest velocity allowed. Why: a start from rest
    /// against a moving reference has the prior 0.63 rad/s off on joint 2, which the
    /// filters (and a differentiator) would otherwise take as the arm's past.
    pub fn start_velocity(
        &self,
        q_prev: &Vec3,
        q: &Vec3,
        pv: &Vec3,
        pa: &Vec3,
        dt: f64,
    ) -> (Vec3, Vec3) {
        let mid = (q - q_prev) / dt - pa * (0.5 * dt);
        let half = self.quantum / dt;
        let v0 = Vec3::from_fn(|i, _| {
            if (pv[i] - mid[i]).abs() <= half {
                pv[i]
            } else {
                mid[i]
            }
        });
        let err = Vec3::from_fn(|i, _| (v0[i] - mid[i]).abs() + half);
        (v0, err)
    }

    /// Levant's differentiator `soed` with its gains tuned to the quantum: scaled
    /// (`λ1 ∝ C^(1/3)`, `λ2 ∝ C^(1/2)`, `λ3 ∝ C`, `C = λ3 / 1.1`) to the bound `C_q` at
    /// which its own acceleration noise, Levant's `C^(2/3) (δ/2)^(1/3)` (μ = 1), equals
    /// what the quantum may put into the residual ([`QuantizedTde::quantum_bound`]):
    /// `C_q = (b / (δ/2)^(1/3))^(3/2)`; never above the given gains. Why: the TDE no
    /// longer differentiates, but the surface and the reaching law use the velocity
    /// estimate, whose noise `C^(1/3) (δ/2)^(2/3)` drives a limit cycle of the tracking
    /// error (paper1 with a 16-bit encoder: 1.1e-3 rad at C = 2000, 4.4e-4 at 400, 1e-4 at
    /// this C, 23 for T = 10 ms); the start from a prior the samples contradict is
    /// handled by [`QuantizedTde::start_velocity`], not by fast gains.
    pub fn tuned(&self, soed: Soed) -> Soed {
        let c = soed.lambda3 / 1.1;
        let cq = (self.quantum_bound() / (0.5 * self.quantum).cbrt()).powf(1.5);
        if cq >= c {
            return soed;
        }
        let k = cq / c;
        Soed {
            lambda1: soed.lambda1 * k.cbrt(),
            lambda2: soed.lambda2 * k.sqrt(),
            lambda3: soed.lambda3 * k,
            ..soed
        }
    }

    /// One sample. `st`: the state of the previous sample, `None` at the controller's
    /// first sample (no interval yet); `q_prev`, `a_prev`: the previous sample's angles and commanded acceleration (the
    /// one applied over the interval `dt` just ended); `prior_v`, `prior_a`: the
    /// reference's velocity and acceleration at this sample.
    pub fn update(
        &self,
        st: Option<&QuantizedTdeState>,
        q_prev: &Vec3,
        q: &Vec3,
        a_prev: &Vec3,
        prior: (Vec3, Vec3),
        dt: f64,
    ) -> QuantizedResidual {
        let t = self.time_constant;
        let noise = Vec3::repeat(self.quantum_bound());
        let Some(st) = st else {
            return QuantizedResidual {
                state: QuantizedTdeState {
                    started: false,
                    prior,
                    ..QuantizedTdeState::default()
                },
                residual: Vec3::zeros(),
                bound: noise,
            };
        };
        let mut st = *st;
        if !st.started {
            // The velocities the first two samples allow, each known to ±δ/2, on the
            // prior's acceleration: the prior's velocity if it is among them, else the
            // middle; the error bound is the farthest of them.
            let (pv, pa) = st.prior;
            let (v0, err) = self.start_velocity(q_prev, q, &pv, &pa, dt);
            st = QuantizedTdeState {
                started: true,
                angle: Stages::on_parabola(q_prev, &v0, &pa, t),
                command: Stages::on_parabola(&pa, &Vec3::zeros(), &Vec3::zeros(), t),
                prior: (err, Vec3::zeros()),
                age: 0.0,
            };
        }
        let angle = st.angle.step(q_prev, q, dt, t);
        let command = st.command.step(a_prev, a_prev, dt, t);
        let age = st.age + dt;
        let residual = angle.second_derivative(t) - command.0[2];
        let bound = noise + st.prior.0 * self.start_response(age);
        QuantizedResidual {
            state: QuantizedTdeState {
                angle,
                command,
                age,
                ..st
            },
            residual,
            bound,
        }
    }
}

/// `|M| b`, row by row: an acceleration bound per joint as a torque bound.
pub fn torque_bound(m: &Mat3, b: &Vec3) -> Vec3 {
    m.abs() * b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantum_gain_is_the_l1_norm_of_the_filters_second_derivative() {
        // T³ f''(x) = (x² − 4x + 2) e^(−x) / 2, integrated numerically over x ∈ [0, 60].
        let n = 600_000;
        let h = 60.0 / n as f64;
        let l1: f64 = (0..n)
            .map(|k| {
                let x = (k as f64 + 0.5) * h;
                (0.5 * (x * x - 4.0 * x + 2.0) * (-x).exp()).abs() * h
            })
            .sum();
        assert!((l1 - QUANTUM_GAIN).abs() < 1e-6, "{l1}");
    }

    #[test]
    fn a_parabola_gives_its_acceleration_and_the_residual_is_zero() {
        // q = a t²/2 + v t sampled at uneven intervals (1 and 3 ms), a commanded: H̄
        // stays 0 up to the ripple of the linear interpolation between the samples (the
        // parabola's curvature seen as kinks at the samples), here 0.15 % of |a|.
        let tde = QuantizedTde {
            time_constant: 0.01,
            quantum: 1e-12,
        };
        let (v, a) = (Vec3::new(0.3, -0.2, 0.0), Vec3::new(1.0, 2.0, -3.0));
        let at = |t: f64| v * t + a * (0.5 * t * t);
        let mut st = tde
            .update(None, &Vec3::zeros(), &at(0.0), &a, (v, a), 0.0)
            .state;
        let mut t = 0.0;
        let mut worst = 0.0f64;
        for k in 0..400 {
            let dt = if k % 2 == 0 { 1e-3 } else { 3e-3 };
            let r = tde.update(Some(&st), &at(t), &at(t + dt), &a, (v, a), dt);
            st = r.state;
            t += dt;
            worst = worst.max(r.residual.amax());
        }
        assert!(worst < 2e-3 * a.amax(), "{worst}");
    }

    #[test]
    fn rounding_stays_within_the_quantum_bound() {
        // A slow sine rounded to a coarse quantum, held acceleration the true one.
        let tde = QuantizedTde {
            time_constant: 0.01,
            quantum: 1e-3,
        };
        let x = |t: f64| Vec3::repeat((2.0 * t).sin());
        let xdd = |t: f64| Vec3::repeat(-4.0 * (2.0 * t).sin());
        let qz = |v: Vec3| v.map(|y| (y / tde.quantum).round() * tde.quantum);
        let dt = 1e-3;
        let mut st = tde
            .update(
                None,
                &Vec3::zeros(),
                &qz(x(0.0)),
                &Vec3::zeros(),
                (Vec3::repeat(2.0), Vec3::zeros()),
                0.0,
            )
            .state;
        let mut worst = 0.0f64;
        for k in 1..5000 {
            let t = k as f64 * dt;
            // The acceleration held over the interval: its middle value.
            let a = xdd(t - 0.5 * dt);
            let r = tde.update(
                Some(&st),
                &qz(x(t - dt)),
                &qz(x(t)),
                &a,
                (Vec3::zeros(), Vec3::zeros()),
                dt,
            );
            st = r.state;
            worst = worst.max(r.residual[0].abs() / r.bound[0]);
        }
        assert!(worst < 1.0, "{worst}");
        assert!(
            worst > 0.1,
            "the bound is far from what rounding does: {worst}"
        );
    }
}
