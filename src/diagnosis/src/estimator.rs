//! Velocity and acceleration from positions: backward differences (43), (44) and Levant's
//! second-order exact differentiator (45); the residual low-pass filter (48).

use crate::math::{sig_pow, sign, Vec3};

/// Levant's second-order exact differentiator (SOED) (45), applied to each joint separately:
///
/// ```text
/// ż0 = v0,  v0 = −λ1 |z0 − x|^(2/3) sign(z0 − x) + z1
/// ż1 = v1,  v1 = −λ2 |z1 − v0|^(1/2) sign(z1 − v0) + z2
/// ż2 = −λ3 sign(z2 − v1)
/// ```
///
/// so that `z0 → x`, `z1 → ẋ`, `z2 → ẍ`, and also `v0 → ẋ`, `v1 = ż1 → ẍ`. Levant's gains
/// for a signal with `|x'''| ≤ C` are `λ1 = 3 C^(1/3)`, `λ2 = 1.5 C^(1/2)`, `λ3 = 1.1 C`
/// ([`Soed::levant`]). The study prints `λ1 = λ2 = λ3 = 5`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Soed {
    /// `λ1` (FMU name `lambda1`).
    pub lambda1: f64,
    /// `λ2` (FMU name `lambda2`).
    pub lambda2: f64,
    /// `λ3` (FMU name `lambda3`).
    pub lambda3: f64,
    /// How one sampling interval is stepped (FMU name `soed_discretization`).
    pub discretization: SoedDiscretization,
    /// Which estimate is reported as the acceleration (FMU name `soed_acceleration`).
    pub acceleration: SoedAcceleration,
}

/// How [`Soed::advance`] steps (45) over one sampling interval `τ`, the input held at the
/// newest sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SoedDiscretization {
    /// Explicit Euler: `z0 += τ v0`, `z1 += τ v1`, `z2 += τ ż2`. (45) as written.
    Euler,
    /// Euler plus the second-order Taylor term of `z0`: `z0 += τ v0 + τ²/2 z2` (Livne and
    /// Levant's proper discretization of the homogeneous differentiator). On a smooth
    /// signal the Euler form leaves `z0` short of the parabola by `τ²/2 ẍ` every step,
    /// which the correction terms must make up. Open-loop the two forms estimate about
    /// equally well (tests); in the study's closed loop with `v1` as the TDE's
    /// acceleration, the Euler form is unstable from rest with a 10 ms residual filter
    /// and the Taylor form is not (fmu-build's closed-loop tests).
    Taylor,
}

/// What the differentiator reports as the acceleration `q̈`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SoedAcceleration {
    /// `z2`, the third state: the literal reading of (45), "z2 → q̈". It is the output of
    /// one more integrator than `v1`, so it lags an acceleration change by more: with it
    /// the TDE in the loop needs a slower residual filter (see the controller).
    Z2,
    /// `v1 = ż1`, the rate of the velocity estimate over the interval just stepped. The
    /// same limit as `z2` (on the sliding set `v1 = z2` exactly in continuous time), one
    /// integration less lag.
    V1,
}

/// State of the [`Soed`]: `z0 ≈ x`, `z1 ≈ ẋ`, `z2 ≈ ẍ`, per joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoedState {
    /// Estimate of the signal.
    pub z0: Vec3,
    /// Estimate of its first derivative.
    pub z1: Vec3,
    /// Estimate of its second derivative.
    pub z2: Vec3,
}

impl SoedState {
    /// The state one interval `dt` ahead on the quadratic its estimates describe:
    /// `z0 + dt z1 + dt²/2 z2`, `z1 + dt z2`, `z2`.
    ///
    /// Why a start needs it: [`Soed::advance`] pairs the state with the *newest* sample,
    /// so on a smooth signal `z0` runs one sample ahead of the sample it was last given
    /// (`z0(t_k) ≈ x(t_k + dt)`). A state made from one sample and a prior (`z0 = x(t_0)`)
    /// is one sample behind that; stepped as it is, its first step sees a position error
    /// of one sample's motion and kicks `z1` and `v1` (by `λ2 (λ1 (|ẋ| dt)^(2/3))^(1/2)`
    /// rad/s², about 35 rad/s² at 0.63 rad/s with C = 2000 and 1 ms).
    pub fn ahead(&self, dt: f64) -> SoedState {
        self.retimed(dt)
    }

    /// The state moved by `delta` (either sign) along its quadratic:
    /// `z0 + δ z1 + δ²/2 z2`, `z1 + δ z2`, `z2`.
    pub fn retimed(&self, delta: f64) -> SoedState {
        SoedState {
            z0: self.z0 + self.z1 * delta + self.z2 * (0.5 * delta * delta),
            z1: self.z1 + self.z2 * delta,
            z2: self.z2,
        }
    }
}

impl Soed {
    /// (45) as the paper prints it: `λ1 = λ2 = λ3 = 5`, an explicit Euler step, `z2` as
    /// the acceleration (too slow at 1 ms for an abrupt fault: the tests show it).
    pub const PRINTED: Soed = Soed {
        lambda1: 5.0,
        lambda2: 5.0,
        lambda3: 5.0,
        discretization: SoedDiscretization::Euler,
        acceleration: SoedAcceleration::Z2,
    };

    /// Levant's gains for signals whose third derivative is bounded by `c`:
    /// `λ1 = 3 c^(1/3)`, `λ2 = 1.5 c^(1/2)`, `λ3 = 1.1 c`; (45) stepped by explicit Euler
    /// and `z2` as the acceleration, as written.
    pub fn levant(c: f64) -> Self {
        Soed {
            lambda1: 3.0 * c.cbrt(),
            lambda2: 1.5 * c.sqrt(),
            lambda3: 1.1 * c,
            discretization: SoedDiscretization::Euler,
            acceleration: SoedAcceleration::Z2,
        }
    }

    /// The same gains with another discretization and acceleration estimate.
    pub fn with(self, discretization: SoedDiscretization, acceleration: SoedAcceleration) -> Self {
        Soed {
            discretization,
            acceleration,
            ..self
        }
    }

    /// The initial state for a first sample `x`: `z0 = x`, `z1 = z2 = 0`.
    pub fn start(x: &Vec3) -> SoedState {
        SoedState {
            z0: *x,
            z1: Vec3::zeros(),
            z2: Vec3::zeros(),
        }
    }

    /// Advances the state over one sampling interval `dt` with one step of (45) as
    /// [`Soed::discretization`] says (explicit Euler, or Euler plus the Taylor term of
    /// `z0`), the input held at the newest sample `x` (= `x(t_k)`). The returned `z1`, `z2`
    /// are the estimates of `ẋ(t_k)`, `ẍ(t_k)`.
    ///
    /// Discrete behaviour (measured in the tests at `dt` = 1 ms): the step with the newest
    /// sample predicts, `z0 ≈ x(t_k + dt)` and `z1 ≈ ẋ(t_k + 1.5 dt)`, so
    /// `|z1 − ẋ(t_k)| ≈ 1.5 dt |ẍ|`; `z2` chatters by a few `λ3 dt`, so over-large gains hurt
    /// (on smooth signals `|z2 − ẍ|` ≈ 0.017, 0.2, 1, 3 rad/s² for Levant's gains with
    /// C = 6, 100, 500, 2000); and `|ż2| ≤ λ3` limits how fast `z2` follows an acceleration step.
    pub fn advance(&self, st: &SoedState, x: &Vec3, dt: f64) -> SoedState {
        self.step(st, x, dt).0
    }

    /// [`Soed::advance`], also returning the velocity and acceleration estimates of the
    /// new sample: `z1`, and `z2` or `v1` as [`Soed::acceleration`] says.
    pub fn step(&self, st: &SoedState, x: &Vec3, dt: f64) -> (SoedState, Vec3, Vec3) {
        let (out, qd, qdd, _) = self.step_with_rates(st, x, dt);
        (out, qd, qdd)
    }

    /// [`Soed::step`], also returning the rates it stepped with, for [`SoedRates::restep`].
    pub fn step_with_rates(
        &self,
        st: &SoedState,
        x: &Vec3,
        dt: f64,
    ) -> (SoedState, Vec3, Vec3, SoedRates) {
        let mut out = *st;
        let mut rate = Vec3::zeros();
        let mut rates = SoedRates::default();
        let taylor = match self.discretization {
            SoedDiscretization::Euler => 0.0,
            SoedDiscretization::Taylor => 0.5 * dt * dt,
        };
        for j in 0..3 {
            let (z0, z1, z2) = (st.z0[j], st.z1[j], st.z2[j]);
            let v0 = -self.lambda1 * sig_pow(z0 - x[j], 2.0 / 3.0) + z1;
            let v1 = -self.lambda2 * sig_pow(z1 - v0, 0.5) + z2;
            let w = -self.lambda3 * sign(z2 - v1);
            out.z0[j] = z0 + dt * v0 + taylor * z2;
            out.z1[j] = z1 + dt * v1;
            out.z2[j] = z2 + dt * w;
            rate[j] = v1;
            rates.v0[j] = v0;
            rates.v1[j] = v1;
            rates.w[j] = w;
        }
        rates.taylor = taylor > 0.0;
        rates.step = dt;
        let acceleration = match self.acceleration {
            SoedAcceleration::Z2 => out.z2,
            SoedAcceleration::V1 => rate,
        };
        (out, out.z1, acceleration, rates)
    }
}

/// The right-hand side of (45) that one [`Soed::step`] used (`ż0 = v0`, `ż1 = v1`,
/// `ż2 = w`, evaluated with its sample), whether it added the Taylor term, and the
/// length of the step (0 when no step was taken).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SoedRates {
    pub v0: Vec3,
    pub v1: Vec3,
    pub w: Vec3,
    pub taylor: bool,
    /// The interval the step was taken over (s): the step predicts the sample this long
    /// after the one it was given.
    pub step: f64,
}

impl SoedRates {
    /// The state `stepped` (the result of a step of length `was` with these rates) as a
    /// step of length `now` would have left it.
    ///
    /// Why: the step pairs the state with the newest sample and so predicts the next
    /// sample one interval ahead, assuming the next interval equals the last. When it
    /// does not (variable communication steps), the correction of the sample was applied
    /// over the wrong length: weighted by the interval before it rather than the one after,
    /// which correlates the weight with the sign of the correction and biases the velocity
    /// (steps alternating 1/3 ms: 5e-3 rad of tracking error). Re-stepped, the scheme is
    /// Livne and Levant's discretization over the true intervals; at fixed steps nothing
    /// changes.
    pub fn restep(&self, stepped: &SoedState, was: f64, now: f64) -> SoedState {
        let d = now - was;
        let z2_before = stepped.z2 - self.w * was;
        let taylor = if self.taylor {
            0.5 * (now * now - was * was)
        } else {
            0.0
        };
        SoedState {
            z0: stepped.z0 + self.v0 * d + z2_before * taylor,
            z1: stepped.z1 + self.v1 * d,
            z2: stepped.z2 + self.w * d,
        }
    }
}

/// Whether two sampling intervals differ by more than the rounding of a master's clock
/// (`t_k − t_(k−1)` of equal steps differ by a few ulps): equal steps are stepped, filtered
/// and paired exactly as at a fixed step.
pub fn intervals_differ(a: f64, b: f64) -> bool {
    (a - b).abs() > 1e-9 * a.abs().max(b.abs())
}

/// The TDE residual (29) low-passed by (48) when the acceleration estimate and the command
/// it is paired with are held over intervals of different lengths.
///
/// Derivation. (48) is `T_f dH̄/dt + H̄ = q̈(t) − a(t)` with `a = f + M⁻¹u` the nominal
/// model's acceleration of the command. Both inputs are piecewise constant, each over its
/// own interval: the command `a_(k−1)` holds over the sampling interval `dt = t_k − t_(k−1)`
/// that ends at the sample; the differentiator's acceleration `q̈_k` (`v1`, the rate of its
/// velocity estimate) is the rate its step moves the velocity estimate with, over the
/// step's own length `qdd_step` (the differentiator's prediction of the next interval,
/// [`SoedRates::step`]). By superposition, each input held over its interval adds
/// `(1 − exp(−interval / T_f))` times itself to the filter, and the filter's state decays
/// over the time that passed:
///
/// ```text
/// H̄_k = exp(−dt/T_f) H̄_(k−1) + (1 − exp(−qdd_step/T_f)) q̈_k − (1 − exp(−dt/T_f)) a_(k−1)
/// ```
///
/// Why it matters: over many samples the filter then integrates `Σ qdd_step q̈_k`, the
/// change of the differentiator's own velocity estimate, which follows the measured motion;
/// weighted by the elapsed intervals instead, the accelerations of the steps before long
/// intervals count for more than they acted, and the differentiator's chatter (which
/// differs between the steps after short and after long intervals) becomes a bias (steps
/// alternating 1/3 ms: the residual 0.03 rad/s² off on joints 1 and 3 of the study's
/// reference). With `qdd_step = dt` it is [`low_pass`] of `q̈_k − a_(k−1)` (the caller uses
/// [`low_pass`] itself there, so that fixed steps keep their rounding); `T_f = 0` passes
/// `q̈_k − a_(k−1)` through.
pub fn tde_low_pass(
    hbar: &Vec3,
    qdd: &Vec3,
    qdd_step: f64,
    model: &Vec3,
    dt: f64,
    time_constant: f64,
) -> Vec3 {
    if time_constant <= 0.0 {
        return qdd - model;
    }
    let gain = |h: f64| -(-h / time_constant).exp_m1();
    hbar * (-dt / time_constant).exp() + qdd * gain(qdd_step) - model * gain(dt)
}

/// [`tde_low_pass`]'s last update re-weighted once the interval its acceleration estimate
/// `qdd` acted over is known: it was weighted for `was` (the predicted interval), it acted
/// over `now`. The same correction as [`SoedRates::restep`] makes for the differentiator.
pub fn tde_reweight(hbar: &Vec3, qdd: &Vec3, was: f64, now: f64, time_constant: f64) -> Vec3 {
    if time_constant <= 0.0 {
        return *hbar;
    }
    let gain = |h: f64| -(-h / time_constant).exp_m1();
    hbar + qdd * (gain(now) - gain(was))
}

/// Memory of the backward differences (43), (44): the two previous samples
/// `q(t − L)` (`q1`) and `q(t − 2L)` (`q2`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BackwardDifferenceState {
    /// `q(t − L)`.
    pub q1: Vec3,
    /// `q(t − 2L)`.
    pub q2: Vec3,
}

impl BackwardDifferenceState {
    /// The memory at a first sample `q`: both previous samples set to `q`, so the next velocity
    /// and acceleration estimates treat the robot as having been at rest at `q`.
    pub fn start(q: &Vec3) -> Self {
        BackwardDifferenceState { q1: *q, q2: *q }
    }

    /// (43): `q̇(t) ≈ (q(t) − q(t − L)) / L`, with `L = dt`.
    pub fn velocity(&self, q: &Vec3, dt: f64) -> Vec3 {
        (q - self.q1) / dt
    }

    /// (44): `q̈(t) ≈ (q(t) − 2 q(t − L) + q(t − 2L)) / L²`, with `L = dt`.
    pub fn acceleration(&self, q: &Vec3, dt: f64) -> Vec3 {
        (q - self.q1 * 2.0 + self.q2) / (dt * dt)
    }

    /// (44) for unequal intervals: `dt = t − t1`, `dt_prev = t1 − t2`:
    /// `q̈ ≈ 2 [ (q − q1)/dt − (q1 − q2)/dt_prev ] / (dt + dt_prev)`, the second derivative of
    /// the parabola through the three samples (exact for quadratics). For `dt_prev = dt` it is
    /// (44) (up to rounding).
    pub fn acceleration_nonuniform(&self, q: &Vec3, dt: f64, dt_prev: f64) -> Vec3 {
        ((q - self.q1) / dt - (self.q1 - self.q2) / dt_prev) * (2.0 / (dt + dt_prev))
    }

    /// The memory after sample `q`: `(q1, q2) ← (q, q1)`.
    pub fn push(&self, q: &Vec3) -> Self {
        BackwardDifferenceState {
            q1: *q,
            q2: self.q1,
        }
    }
}

/// First-order low-pass filter (48), `T_f dH̄/dt + H̄ = H`, discretised exactly for an input
/// held over `dt`: `H̄ ← H̄ + (1 − exp(−dt/T_f)) (H − H̄)`. `T_f = 0` passes `H` through.
pub fn low_pass(hbar: &Vec3, h: &Vec3, dt: f64, time_constant: f64) -> Vec3 {
    if time_constant <= 0.0 {
        return *h;
    }
    // 1 − exp(−x) without cancellation for small x.
    let alpha = -(-dt / time_constant).exp_m1();
    hbar + (h - hbar) * alpha
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn soed_start() {
        let x = Vec3::new(1.0, 2.0, 3.0);
        let st = Soed::start(&x);
        assert_eq!(st.z0, x);
        assert_eq!(st.z1, Vec3::zeros());
        assert_eq!(st.z2, Vec3::zeros());
        // At rest on a constant signal it stays put (every sign argument is 0).
        let s = Soed::levant(6.0);
        assert_eq!(s.advance(&st, &x, 1e-3), st);
    }

    #[test]
    fn low_pass_basics() {
        let hb = Vec3::new(1.0, 0.0, -1.0);
        let h = Vec3::new(2.0, 2.0, 2.0);
        assert_eq!(low_pass(&hb, &h, 1e-3, 0.0), h);
        let y = low_pass(&hb, &h, 1e-3, 1e-2);
        let a = 1.0 - (-0.1f64).exp();
        for i in 0..3 {
            assert!((y[i] - (hb[i] + a * (h[i] - hb[i]))).abs() < 1e-15);
        }
        // Exact discretisation: n steps of dt equal one step of n·dt for a held input.
        let mut y = hb;
        for _ in 0..10 {
            y = low_pass(&y, &h, 1e-3, 2e-2);
        }
        let y1 = low_pass(&hb, &h, 1e-2, 2e-2);
        assert!((y - y1).amax() < 1e-14);
    }
}
