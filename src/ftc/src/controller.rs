//! The controller: one sampled update of CTC, PFTC or AFTC with TDE-based fault detection.

use crate::config::{ControllerConfig, InvalidParameter, Law, VelocitySource};
use crate::error::ControlError;
use crate::nominal::NominalModel;
use crate::reference::Reference;
use diagnosis::math::{all_finite, Vec3};
use diagnosis::{
    flags, intervals_differ, levant_accuracy, low_pass, motion_residual, tde_low_pass,
    tde_reweight, BackwardDifferenceState, Detection, Hold, QuantizedTde, QuantizedTdeState,
    SoedRates, SoedState, TorqueResidual, HOLD_FILTERS, PRIOR_DECAY, PRIOR_GAIN,
};

/// The position measurement of one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    /// Joint positions `q`.
    pub q: Vec3,
    /// Joint velocities; used only with [`VelocitySource::Measured`].
    pub qd: Vec3,
}

/// What one update computed.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ControlOutput {
    /// The commanded torque `τ` (= `u`).
    pub tau: Vec3,
    /// The filtered TDE residual `H̄` (acceleration, rad/s²), an estimate of `Δ + φ`.
    pub residual: Vec3,
    /// The fault (plus uncertainty) estimate as a torque (N m): the residual the
    /// detection test reads ([`TorqueResidual`], chosen when the controller is
    /// configured). [`Detection::Torque`] (the default) with ideal angles: the motion
    /// residual ([`motion_residual`], low-passed with `filter_time`); with
    /// `q_resolution` > 0: `M(q) H̄`, `H̄` the quantized TDE's residual; under
    /// [`Detection::Adaptive`]: `M(q) r`, `r` the TDE residual low-passed with the
    /// detection's own `filter_time`; under [`Detection::Acceleration`] (which tests
    /// `residual`): `M(q) H̄`.
    pub fault_estimate: Vec3,
    /// Detection (30) per joint.
    pub fault_detected: [bool; 3],
    /// The threshold each joint's residual was compared with (the unit of the test:
    /// N m, or rad/s² for [`Detection::Acceleration`]); a raised flag stays raised while
    /// the residual averaged since the raise ([`HOLD_FILTERS`]) is above
    /// `(1 − detection_hysteresis)` times this.
    pub threshold: Vec3,
    /// Tracking error `e = q − q_ref`.
    pub error: Vec3,
    /// Sliding variable `s`.
    pub sliding: Vec3,
    /// The velocity estimate `q̇` used.
    pub velocity: Vec3,
    /// The acceleration estimate `q̈` used by the TDE.
    pub acceleration: Vec3,
}

/// State of the velocity/acceleration estimator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EstimatorState {
    /// Measured velocity; the previous measured velocity for the acceleration.
    Measured {
        /// `q̇(t − L)`.
        qd_prev: Vec3,
    },
    /// Backward differences.
    BackwardDifference {
        /// The previous two positions.
        history: BackwardDifferenceState,
        /// The interval between those two samples (`t − 2L` to `t − L`); 0 when unknown
        /// (just after the first sample), then the current interval is used.
        dt_prev: f64,
    },
    /// Levant's differentiator.
    Soed(SoedState),
    /// Levant's differentiator at the first sample, before its first step: `z0` is the
    /// sample, `z1`, `z2` the prior (see [`SoedState::ahead`]).
    SoedStart(SoedState),
}

impl EstimatorState {
    fn matches(&self, v: &VelocitySource) -> bool {
        matches!(
            (self, v),
            (EstimatorState::Measured { .. }, VelocitySource::Measured)
                | (
                    EstimatorState::BackwardDifference { .. },
                    VelocitySource::BackwardDifference
                )
                | (
                    EstimatorState::Soed(_) | EstimatorState::SoedStart(_),
                    VelocitySource::Soed(_)
                )
        )
    }
}

/// What the TDE (29) needs from the previous sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TdeMemory {
    /// `f(q, q̇) = −M⁻¹(V + G)` at the previous sample.
    pub f: Vec3,
    /// `M⁻¹ u` of the command issued at the previous sample.
    pub minv_u: Vec3,
    /// The acceleration estimate `q̈` the previous sample's TDE used.
    pub qdd: Vec3,
    /// The interval `qdd` was weighted for in the residual filter (s): the interval it acts
    /// over as far as the previous sample knew (see [`diagnosis::tde_low_pass`]); 0 at a first
    /// sample (no filter update).
    pub qdd_step: f64,
}

/// Everything the controller carries from one sample to the next. Time-independent: the
/// sampling interval comes with each update.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ControllerState {
    /// The estimator state; `None` before the first sample.
    pub estimator: Option<EstimatorState>,
    /// The super-twisting integral `z` (zero for the other reaching laws).
    pub z: Vec3,
    /// The sliding variable of the previous sample.
    pub s_prev: Vec3,
    /// TDE memory of the previous sample; `None` before the first sample.
    pub tde: Option<TdeMemory>,
    /// The filtered residual `H̄` of the previous sample (0 initially).
    pub hbar: Vec3,
    /// The detection flags of the previous sample (for the hysteresis).
    pub fault_detected: [bool; 3],
    /// The sampling interval that ended at the previous sample (s); 0 before the
    /// second sample.
    pub dt_prev: f64,
    /// The rates of the SOED's last step (for [`SoedRates::restep`]). The SOED's state is
    /// a prediction one step of `soed_rates.step` ahead ([`crate::Soed::step`]); a sample
    /// after an interval of another length re-times it first.
    pub soed_rates: SoedRates,
    /// The held command change `w` of [`crate::Detection::Adaptive`] at the previous
    /// sample (rad/s²; kept for every detection).
    pub widening: Vec3,
    /// The position of the previous sample.
    pub q_prev: Vec3,
    /// The residual filtered on the detection's own time constant
    /// ([`crate::Detection::Adaptive`], rad/s²); for the other tests with a hysteresis,
    /// the tested residual (N m for [`crate::Detection::Torque`], rad/s² for
    /// [`crate::Detection::Acceleration`]) a raised flag is held on, averaged over
    /// [`HOLD_FILTERS`] filter times while the flag is up; without a hysteresis `H̄`.
    pub detection_residual: Vec3,
    /// The bound (rad/s², per joint, decaying) on the acceleration error the TDE
    /// inherits from the differentiator's prior ([`PRIOR_GAIN`]); 0 when the prior agreed
    /// with the first samples.
    pub prior_bound: Vec3,
    /// The quantized-angle TDE's filters ([`diagnosis::QuantizedTde`]; default when
    /// `q_resolution` = 0).
    pub quantized: QuantizedTdeState,
    /// The position two samples back, `q_{k−2}` (for [`Detection::Torque`]'s motion
    /// residual).
    pub q_prev2: Vec3,
    /// The command issued at the previous sample, `τ_{k−1}`, applied over the interval
    /// that ends at this one.
    pub tau_prev: Vec3,
    /// The command issued two samples back, `τ_{k−2}`.
    pub tau_prev2: Vec3,
    /// The motion residual of [`Detection::Torque`] low-passed with `filter_time` (N m):
    /// see [`motion_residual`]; 0 when the test does not read it
    /// ([`TorqueResidual::Motion`]).
    pub motion_residual: Vec3,
}

impl ControllerState {
    /// The state before the first sample.
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether a first sample has been processed.
    pub fn started(&self) -> bool {
        self.estimator.is_some()
    }

    /// The controller's prediction of the position at a sample `dt` after the last one,
    /// from its estimator: SOED `z0` (which runs one sample ahead of its input, see
    /// [`crate::SoedState::ahead`]; the start state moved ahead by `dt`); BD the linear
    /// extrapolation of the last two samples; Measured `q + q̇ dt` from the measurement
    /// `last` of the last sample. Before the first sample: `last.q`.
    ///
    /// For a sample without a new measurement: a master that reads the controller's
    /// command before it sets the newest position (Jacobi masters) would otherwise have
    /// it computed from the last sample's position as if the arm had stopped, which the
    /// differentiator reads as a jerk.
    pub fn predicted_position(&self, last: &Measurement, dt: f64) -> Vec3 {
        match self.estimator {
            Some(EstimatorState::Soed(st))
                if self.soed_rates.step > 0.0 && intervals_differ(dt, self.soed_rates.step) =>
            {
                self.soed_rates.restep(&st, self.soed_rates.step, dt).z0
            }
            Some(EstimatorState::Soed(st)) => st.z0,
            Some(EstimatorState::SoedStart(st)) => st.ahead(dt).z0,
            Some(EstimatorState::BackwardDifference { history, dt_prev }) if dt_prev > 0.0 => {
                history.q1 + (history.q1 - history.q2) * (dt / dt_prev)
            }
            Some(EstimatorState::BackwardDifference { history, .. }) => history.q1,
            Some(EstimatorState::Measured { .. }) => last.q + last.qd * dt,
            None => last.q,
        }
    }
}

/// A configured controller. It holds no state: see [`Controller::update`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controller {
    /// The configuration, validated by [`Controller::new`]; `update` does not re-check it.
    config: ControllerConfig,
    /// The residual the configuration's detection test reads, chosen once here (the
    /// configuration does not change without a new `Controller`), so that an update
    /// does not decide it again.
    tested: TorqueResidual,
}

fn check(v: &Vec3, what: &'static str) -> Result<(), ControlError> {
    if all_finite(v) {
        Ok(())
    } else {
        Err(ControlError::NonFinite { what })
    }
}

impl Controller {
    /// A controller with a validated configuration.
    pub fn new(config: ControllerConfig) -> Result<Self, InvalidParameter> {
        config.validate()?;
        Ok(Controller {
            config,
            tested: TorqueResidual::of(&config.detection, config.q_resolution),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// The residual the detection test reads (reported as `fault_estimate`).
    pub fn tested_residual(&self) -> TorqueResidual {
        self.tested
    }

    /// One control update at sample `k` (time `t_k`).
    ///
    /// `dt = t_k − t_{k−1}` is the sampling interval just elapsed (`L` of the paper); it is
    /// ignored at the first sample and must otherwise be positive and finite. The function is
    /// pure: it returns the output and the state to commit; the caller may call it again from
    /// the same `state` with other inputs before committing one result.
    ///
    /// Semantics, in order:
    ///
    /// 1. **Estimator.** At the first sample (`state` not started, or started under another
    ///    velocity source, which is then treated as a fresh start of the whole state):
    ///    SOED `z0 = q, z1 = q̇_ref, z2 = q̈_ref` (the reference as prior, reported as
    ///    `q̇`, `q̈`; [`EstimatorState::SoedStart`]); BD history filled with `q`, so
    ///    `q̇ = q̈ = 0`; Measured `q̇ = meas.qd` and `q̈ = 0`. Afterwards: SOED advances (45)
    ///    with the newest sample `x = q_k` ([`crate::Soed::step`]; the first time
    ///    from the start moved [`crate::SoedState::ahead`] by `dt`) over its prediction of
    ///    the next interval (`dt`; after an interval of another length than the one before,
    ///    that one), re-timed first to the interval that came, and uses `z1` as `q̇`,
    ///    `z2` or `v1` as `q̈` ([`crate::SoedAcceleration`]);
    ///    BD `q̇ = (q_k − q_{k−1})/dt` (43) and `q̈` the second difference (44) (its
    ///    unequal-interval form if the previous interval differed); Measured `q̇ = meas.qd`,
    ///    `q̈ = (qd_k − qd_{k−1})/dt`.
    /// 2. `e = q − q_ref`, `ė = q̇ − q̇_ref`, `s = surface.value(e, ė)`.
    /// 3. `(M, b) = model.terms(q, q̇)` (`b = V + G`), `f = −M⁻¹ b` (LU solve).
    /// 4. **TDE (29).** With the previous sample's memory,
    ///    `H = q̈_k − f_{k−1} − (M⁻¹u)_{k−1}`: the acceleration seen over the last interval
    ///    minus what the nominal model predicted for the command applied over it. At the first
    ///    sample `H = 0`. The filtered residual starts at `H̄ = 0` (the filter state (48) at
    ///    rest) and is then `H̄_k = low_pass(H̄_{k−1}, H_k, dt, filter_time)`; at the first
    ///    sample it stays 0. When the SOED's step differs from `dt` (unequal intervals), each
    ///    input of the filter is weighted by the interval it is held over
    ///    ([`diagnosis::tde_low_pass`], [`diagnosis::tde_reweight`]). With `q_resolution` > 0, `H̄` is instead the residual in
    ///    integrated form of [`diagnosis::QuantizedTde`] (no differentiated acceleration), the
    ///    SOED runs with [`diagnosis::QuantizedTde::tuned`] gains and starts from
    ///    [`diagnosis::QuantizedTde::start_velocity`], and the torque thresholds widen by `|M|`
    ///    times the quantized residual's bound instead of the prior's.
    /// 5. **Super-twisting integral**, explicit Euler with the previous `s`:
    ///    `z_k = z_{k−1} − dt K2 sign(s_{k−1})`, `z = 0` at the first sample.
    /// 6. **Command**, `τ = M a + b` with the commanded acceleration `a`:
    ///    CTC (51) `a = q̈_ref − Kp e − Kv ė`;
    ///    PFTC (16)-(18) `a = ë_eq + q̈_ref − v` (`u_eq` of (17) plus `u_re = −M v`);
    ///    AFTC (35)-(37) `a = ë_eq + q̈_ref − H̄ − v` (`u_TDE = −M H̄`: the *filtered* residual
    ///    of step 4, as Remark 8 filters the TDE against noise and chattering; with
    ///    `filter_time = 0`, `H̄ = H` and this is (36) literally).
    ///    `ë_eq` is [`crate::Surface::equivalent_error_accel`], `v` is
    ///    [`crate::ReachingLaw::accel`]`(s_k, z_k)`. CTC reports `s` but uses neither.
    /// 7. **Detection (30)**: `fault_detected[i] = |x_i| > threshold_i`, `x` the residual
    ///    the configuration's test reads ([`TorqueResidual`], chosen once by
    ///    [`Controller::new`]), reported as `fault_estimate` for the torque tests:
    ///    - [`Detection::Torque`] (the default), ideal angles: `x` the motion residual
    ///      `M(q) a + V + G − (h_{k−1} τ_{k−2} + h_k τ_{k−1}) / (h_{k−1} + h_k)`
    ///      ([`motion_residual`], `a` the second difference of the measured angles over
    ///      the true intervals) low-passed with `filter_time`, against `torque_threshold`
    ///      widened by [`diagnosis::PRIOR_GAIN_MOTION`]` / `[`PRIOR_GAIN`] of the prior's
    ///      bound;
    ///    - [`Detection::Torque`] with `q_resolution` > 0: `x = M H̄`, `H̄` the quantized
    ///      TDE's residual of step 4, thresholds widened by its bound;
    ///    - [`Detection::Adaptive`]: `x = M r`, `r` the TDE residual `H` low-passed with
    ///      the test's own `filter_time`, against the widening thresholds of
    ///      [`Detection::Adaptive`];
    ///    - [`Detection::Acceleration`], the paper's (30): `x = H̄` against `threshold`
    ///      (rad/s²; `fault_estimate` reports `M H̄`).
    ///
    ///    A joint flagged at the previous sample stays flagged while
    ///    `|x̄_i| > (1 − h) threshold_i` (`h = detection_hysteresis`), `x̄` the value of `x`
    ///    that raised the flag low-passed since over [`HOLD_FILTERS`] filter times (the
    ///    adaptive test: its own filtered residual); `h = 0` is (30) as written,
    ///    `|x_i| > threshold_i` at every sample.
    /// 8. The new state stores the estimator, `f_k` and `M⁻¹u_k = a − f_k` (exactly
    ///    `M⁻¹(M a + b)`, no second solve), `s_k`, `z_k`, `H̄_k`.
    ///
    /// Errors: non-finite inputs (`q`, `qd` when measured, the reference, `dt`), a non-finite
    /// or singular model, an FTSM singularity ([`ControlError::SurfaceSingular`]), a
    /// non-finite torque or state.
    pub fn update<N: NominalModel>(
        &self,
        model: &N,
        state: &ControllerState,
        meas: &Measurement,
        reference: &Reference,
        dt: f64,
    ) -> Result<(ControlOutput, ControllerState), ControlError> {
        let cfg = &self.config;
        let prev = match state.estimator {
            Some(est) if est.matches(&cfg.velocity) => Some((est, state)),
            _ => None,
        };
        if prev.is_some() && !(dt.is_finite() && dt > 0.0) {
            return Err(ControlError::NonFinite { what: "dt" });
        }
        let q = meas.q;
        check(&q, "q")?;
        if cfg.velocity == VelocitySource::Measured {
            check(&meas.qd, "qd")?;
        }
        check(&reference.q, "reference")?;
        check(&reference.qd, "reference")?;
        check(&reference.qdd, "reference")?;

        // Quantized angles (diagnosis::QuantizedTde): the differentiator tuned to the quantum
        // and started from a velocity the first samples allow.
        let qtde = (cfg.q_resolution > 0.0).then(|| QuantizedTde {
            time_constant: cfg.filter_time.max(dt),
            quantum: cfg.q_resolution,
        });
        let velocity = match (cfg.velocity, qtde) {
            (VelocitySource::Soed(soed), Some(qt)) => VelocitySource::Soed(qt.tuned(soed)),
            (v, _) => v,
        };

        // 1. Velocity and acceleration estimates.
        let mut soed_rates = SoedRates::default();
        let mut prior_mismatch = Vec3::zeros();
        let (estimator, qd, qdd) = match (velocity, prev.map(|p| p.0)) {
            (VelocitySource::Measured, Some(EstimatorState::Measured { qd_prev })) => (
                EstimatorState::Measured { qd_prev: meas.qd },
                meas.qd,
                (meas.qd - qd_prev) / dt,
            ),
            (VelocitySource::Measured, _) => (
                EstimatorState::Measured { qd_prev: meas.qd },
                meas.qd,
                Vec3::zeros(),
            ),
            (
                VelocitySource::BackwardDifference,
                Some(EstimatorState::BackwardDifference { history, dt_prev }),
            ) => {
                let v = history.velocity(&q, dt);
                let a = if dt_prev > 0.0 && dt_prev != dt {
                    history.acceleration_nonuniform(&q, dt, dt_prev)
                } else {
                    history.acceleration(&q, dt)
                };
                (
                    EstimatorState::BackwardDifference {
                        history: history.push(&q),
                        dt_prev: dt,
                    },
                    v,
                    a,
                )
            }
            (VelocitySource::BackwardDifference, _) => (
                EstimatorState::BackwardDifference {
                    history: BackwardDifferenceState::start(&q),
                    dt_prev: 0.0,
                },
                Vec3::zeros(),
                Vec3::zeros(),
            ),
            (VelocitySource::Soed(soed), Some(EstimatorState::Soed(st))) => {
                // The state predicts the sample one step (its prediction of the interval)
                // ahead; a sample that comes after another interval is compared with the
                // prediction moved along the state's own quadratic. Without that,
                // alternating intervals correlate the correction's step with its sign and
                // bias the velocity estimate (1.0/1.1 ms steps: 6e-3 rad of tracking error).
                // Intervals that differ by the rounding of a master's clock (t_k - t_(k-1)
                // of equal steps) are equal steps.
                let was = state.soed_rates.step;
                let st = if was > 0.0 && intervals_differ(dt, was) {
                    state.soed_rates.restep(&st, was, dt)
                } else {
                    st
                };
                // The step pairs the state with the newest sample and so predicts the next
                // one: the velocity it reports (the command's) is that of the next sample
                // time, t_k + step, and its acceleration v1 is the rate that moves its
                // velocity estimate over the step (see diagnosis::tde_low_pass). The next
                // interval is unknown when the command is computed; the step takes the
                // interval before the last: the last at fixed steps, exact for steps
                // alternating between two lengths, where stepping over the last interval
                // predicts the wrong one at every sample (1/3 ms steps: 2 ms off). A wrong
                // guess costs one sample: the next one re-times the state and re-weights
                // the residual filter to the interval that came. Measured on a known
                // disturbance (tests/unequal_intervals.rs, 1/3 ms steps): the TDE's mean
                // 4.9e-2 rad/s² off before, 7e-3 with this prediction alone, 1.8e-2 to
                // 4e-2 with the filter's weighting alone, 2.7e-3 with both.
                let step = if state.dt_prev > 0.0 && intervals_differ(dt, state.dt_prev) {
                    state.dt_prev
                } else {
                    dt
                };
                let (st, qd, qdd, rates) = soed.step_with_rates(&st, &q, step);
                soed_rates = rates;
                (EstimatorState::Soed(st), qd, qdd)
            }
            (VelocitySource::Soed(soed), Some(EstimatorState::SoedStart(st))) => {
                // How far the prior velocity was from the chord of the first interval:
                // the error the differentiator now has to work off, and the TDE with it.
                prior_mismatch = (st.z1 - (q - state.q_prev) / dt).abs();
                let st = match qtde {
                    Some(qt) => SoedState {
                        z1: qt.start_velocity(&state.q_prev, &q, &st.z1, &st.z2, dt).0,
                        ..st
                    },
                    None => st,
                };
                let (st, qd, qdd, rates) = soed.step_with_rates(&st.ahead(dt), &q, dt);
                soed_rates = rates;
                (EstimatorState::Soed(st), qd, qdd)
            }
            // Before any motion is seen, the best prior for the derivatives is the
            // reference's: a run started on the reference then has no estimator
            // transient, one started elsewhere converges as it would from zero.
            (VelocitySource::Soed(_), _) => {
                let st = SoedState {
                    z0: q,
                    z1: reference.qd,
                    z2: reference.qdd,
                };
                (EstimatorState::SoedStart(st), st.z1, st.z2)
            }
        };
        check(&qd, "velocity estimate")?;
        check(&qdd, "acceleration estimate")?;

        // 2. Errors and sliding variable.
        let e = q - reference.q;
        let ed = qd - reference.qd;
        let s = cfg.surface.value(&e, &ed);

        // 3. Nominal model.
        let (m, b) = model.terms(&q, &qd);
        if !(m.iter().all(|x| x.is_finite()) && all_finite(&b)) {
            return Err(ControlError::NonFinite { what: "model" });
        }
        let minv_b = m.lu().solve(&b).ok_or(ControlError::NonFinite {
            what: "model (singular inertia matrix)",
        })?;
        let f = -minv_b;
        check(&f, "model (singular inertia matrix)")?;

        // 4. TDE residual and its filtered version.
        let h_raw = prev
            .and_then(|p| p.1.tde)
            .map(|mem| qdd - mem.f - mem.minv_u);
        // Quantized angles: the residual in integrated form from the angles themselves
        // (no differentiated acceleration), with its bound (see diagnosis::QuantizedTde).
        let quantized = qtde.map(|qt| {
            let a_prev = state.tde.map_or(reference.qdd, |mem| mem.f + mem.minv_u);
            qt.update(
                prev.map(|_| &state.quantized),
                &state.q_prev,
                &q,
                &a_prev,
                (reference.qd, reference.qdd),
                dt,
            )
        });
        // The interval the acceleration estimate acts over: the SOED's step (its
        // prediction of the next interval), for the other estimators the elapsed one.
        let qdd_step = match estimator {
            EstimatorState::Soed(_) => soed_rates.step,
            _ => dt,
        };
        let hbar = match (quantized, h_raw, state.tde) {
            (Some(qz), _, _) => qz.residual,
            (None, Some(h), Some(mem)) => {
                // Each input of the filter weighted by the interval it is held over (see
                // diagnosis::tde_low_pass); the previous update's acceleration by the
                // interval that came. At fixed steps both are dt: (48) as before.
                let reweight = mem.qdd_step > 0.0 && intervals_differ(dt, mem.qdd_step);
                if reweight || intervals_differ(dt, qdd_step) {
                    let hbar = if reweight {
                        tde_reweight(&state.hbar, &mem.qdd, mem.qdd_step, dt, cfg.filter_time)
                    } else {
                        state.hbar
                    };
                    tde_low_pass(
                        &hbar,
                        &qdd,
                        qdd_step,
                        &(mem.f + mem.minv_u),
                        dt,
                        cfg.filter_time,
                    )
                } else {
                    low_pass(&state.hbar, &h, dt, cfg.filter_time)
                }
            }
            (None, _, _) => Vec3::zeros(),
        };

        // 5. Super-twisting integral.
        let z = match prev {
            Some((_, st)) => st.z + cfg.reaching.z_rate(&st.s_prev) * dt,
            None => Vec3::zeros(),
        };

        // 6. Commanded acceleration a, τ = M a + b.
        let a = match cfg.law {
            Law::Ctc { kp, kv } => reference.qdd - e * kp - ed * kv,
            Law::Pftc => {
                cfg.surface.equivalent_error_accel(&e, &ed)? + reference.qdd
                    - cfg.reaching.accel(&s, &z)
            }
            Law::Aftc => {
                cfg.surface.equivalent_error_accel(&e, &ed)? + reference.qdd
                    - hbar
                    - cfg.reaching.accel(&s, &z)
            }
        };
        let tau = m * a + b;
        check(&tau, "tau")?;

        // 7. Detection (30). The adaptive test filters the residual on its own time
        // constant (the TDE's filter serves the control loop).
        let detection_filter = match cfg.detection {
            Detection::Adaptive { filter_time, .. } => filter_time.max(dt),
            _ => cfg.filter_time.max(dt),
        };
        let detection_residual = match (cfg.detection, h_raw) {
            (Detection::Adaptive { .. }, Some(h)) => {
                low_pass(&state.detection_residual, &h, dt, detection_filter)
            }
            (Detection::Adaptive { .. }, None) => Vec3::zeros(),
            _ => hbar,
        };
        // The residual the test reads, and below the widening of its thresholds, from the
        // one residual the configuration chose (see [`TorqueResidual`]).
        let tested = self.tested;
        // The default test's residual: the torque the measured motion needs minus the
        // commands held over the last two intervals, with the residual filter (48);
        // computed only when the test reads it.
        let motion = || match prev {
            Some((_, st)) if st.dt_prev > 0.0 => {
                let r = motion_residual(
                    &m,
                    &b,
                    &q,
                    &st.q_prev,
                    &st.q_prev2,
                    dt,
                    st.dt_prev,
                    &st.tau_prev,
                    &st.tau_prev2,
                );
                low_pass(&st.motion_residual, &r, dt, cfg.filter_time)
            }
            _ => Vec3::zeros(),
        };
        let fault_estimate = tested.residual(&m, &hbar, &detection_residual, motion);
        let x = match cfg.detection {
            Detection::Acceleration(_) => hbar,
            Detection::Torque(_) | Detection::Adaptive { .. } => fault_estimate,
        };
        // The command change without the TDE term, held with the filter's decay.
        let adaptive = matches!(cfg.detection, Detection::Adaptive { .. });
        let widening = match prev.and_then(|p| p.1.tde).filter(|_| adaptive) {
            Some(mem) => {
                let mut change = (a + hbar - mem.minv_u - mem.f - state.hbar).abs();
                // The differentiator's disagreement with the samples: its velocity,
                // brought back by the lead of the newest-sample step (about 2 dt of
                // acceleration), against the chord velocity of the last interval, beyond
                // what the angles' quantum allows; as an acceleration over the filter's
                // time, the time its residual takes to forget it.
                if let EstimatorState::Soed(_) = estimator {
                    let chord = (q - state.q_prev) / dt;
                    let d = (qd - qdd * (2.0 * dt) - chord).abs();
                    change += d.map(|x| (x - cfg.q_resolution / dt).max(0.0) / detection_filter);
                }
                let w = state.widening * (-dt / detection_filter).exp();
                w.zip_map(&change, f64::max)
            }
            None => Vec3::zeros(),
        };
        // The differentiator's prior error as an acceleration error of the TDE: set at
        // the first step from the prior, then decaying (see [`PRIOR_GAIN`]).
        let prior_time = cfg.filter_time.max(dt);
        let prior_bound = if prev.is_some() {
            state.prior_bound * (-dt / (PRIOR_DECAY * prior_time)).exp()
                + prior_mismatch * (PRIOR_GAIN / prior_time)
        } else {
            Vec3::zeros()
        };
        // The bound the TDE that runs the control knows on what is not the fault in its
        // residual: with quantized angles the quantized TDE's own (it does not use the
        // differentiator's acceleration, and the differentiator starts from a velocity
        // the samples allow), else the differentiator's prior error.
        let tde_bound = quantized.map_or(prior_bound, |qz| qz.bound);
        let threshold = cfg
            .detection
            .thresholds(tested, &m, &tde_bound, &widening, || match cfg.velocity {
                VelocitySource::Soed(soed) => {
                    levant_accuracy(soed.lambda3, dt, cfg.q_resolution, detection_filter)
                }
                _ => 0.0,
            });
        // A raised flag is held on the residual averaged over HOLD_FILTERS filter times
        // (see [`HOLD_FILTERS`]): from the value that raised it, low-passed while it
        // stays up. The adaptive test holds on its own slow residual; with no
        // hysteresis the test is (30) as written, memoryless.
        let hold = Hold {
            hysteresis: cfg.detection_hysteresis,
            averaged: cfg.detection_hysteresis > 0.0 && !adaptive,
            time: HOLD_FILTERS * cfg.filter_time.max(dt),
        };
        let was = prev.map_or([false; 3], |p| p.1.fault_detected);
        let (fault_detected, held_residual) = flags(
            &x,
            &threshold,
            was,
            hold,
            &state.detection_residual,
            &detection_residual,
            dt,
        );

        // 8. State for the next sample.
        let minv_u = a - f;
        check(&minv_u, "state")?;
        check(&hbar, "state")?;
        check(&fault_estimate, "fault estimate")?;
        check(&z, "state")?;
        check(&s, "sliding variable")?;
        let new_state = ControllerState {
            estimator: Some(estimator),
            z,
            s_prev: s,
            tde: Some(TdeMemory {
                f,
                minv_u,
                qdd,
                qdd_step: if prev.is_some() { qdd_step } else { 0.0 },
            }),
            hbar,
            fault_detected,
            dt_prev: if prev.is_some() { dt } else { 0.0 },
            soed_rates,
            widening,
            q_prev: q,
            detection_residual: held_residual,
            prior_bound,
            quantized: quantized.map_or_else(QuantizedTdeState::default, |qz| qz.state),
            // A fresh start has no earlier sample: its own (unused until two intervals).
            q_prev2: prev.map_or(q, |p| p.1.q_prev),
            tau_prev: tau,
            tau_prev2: prev.map_or(tau, |p| p.1.tau_prev),
            motion_residual: if tested == TorqueResidual::Motion {
                fault_estimate
            } else {
                Vec3::zeros()
            },
        };
        Ok((
            ControlOutput {
                tau,
                residual: hbar,
                fault_estimate,
                fault_detected,
                threshold: Vec3::from(threshold),
                error: e,
                sliding: s,
                velocity: qd,
                acceleration: qdd,
            },
            new_state,
        ))
    }
}
