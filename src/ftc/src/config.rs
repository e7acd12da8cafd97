//! Controller configuration and its validation.

use crate::reaching::ReachingLaw;
use crate::surface::Surface;
use diagnosis::{Detection, Soed};
use std::fmt;

/// The control law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Law {
    /// Computed torque (51): `τ = M (q̈_ref − Kp e − Kv ė) + V + G`. FMU names `Kp`, `Kv`.
    Ctc {
        /// `Kp` (scalar times identity).
        kp: f64,
        /// `Kv` (scalar times identity).
        kv: f64,
    },
    /// Passive FTC (16)-(18): `u = u_eq + u_re`.
    Pftc,
    /// Active FTC (35)-(37): `u = u_eq + u_TDE + u_re`, `u_TDE = −M H̄` (the filtered TDE
    /// residual; `H̄ = H` when `filter_time = 0`).
    Aftc,
}

/// Where the controller's velocity (and acceleration) come from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VelocitySource {
    /// `q̇` measured; `q̈` by the backward difference of the measured velocity.
    Measured,
    /// Backward differences (43), (44) of the position.
    BackwardDifference,
    /// Levant's differentiator (45) of the position.
    Soed(Soed),
}

/// Everything that configures a [`crate::Controller`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerConfig {
    /// Control law.
    pub law: Law,
    /// Sliding surface (computed and reported for CTC too, but not used there).
    pub surface: Surface,
    /// Reaching law (PFTC and AFTC).
    pub reaching: ReachingLaw,
    /// Velocity and acceleration source.
    pub velocity: VelocitySource,
    /// `T_f` of the residual filter (48), seconds; 0 = no filtering.
    pub filter_time: f64,
    /// Fault detection thresholds.
    pub detection: Detection,
    /// Hysteresis `h` of the detection, `0 ≤ h < 1`: a raised flag drops only when the
    /// residual falls below `(1 − h)` times its threshold (FMU name
    /// `detection_hysteresis`). `h = 0` is (30) as written. Why: a residual rising through
    /// the threshold carries the estimator's sample-to-sample ripple, and a plain
    /// comparison then flickers at the onset of a fault.
    pub detection_hysteresis: f64,
    /// The quantum of the measured angles (rad, ≥ 0; FMU `q_resolution`), 0 = ideal. When
    /// positive, the TDE residual is computed in integrated form from the angles
    /// themselves and the torque thresholds widen by the quantum's bound
    /// ([`diagnosis::QuantizedTde`]); [`Detection::Adaptive`] also widens by Levant's accuracy
    /// for this quantum.
    pub q_resolution: f64,
}

/// A parameter that fails validation; `name` is the FMU's name of the parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct InvalidParameter {
    /// The FMU parameter name, e.g. `"phi"`.
    pub name: &'static str,
    /// Why it is refused.
    pub reason: String,
}

impl fmt::Display for InvalidParameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid parameter {}: {}", self.name, self.reason)
    }
}

impl std::error::Error for InvalidParameter {}

fn bad(name: &'static str, reason: impl Into<String>) -> InvalidParameter {
    InvalidParameter {
        name,
        reason: reason.into(),
    }
}

fn finite(name: &'static str, v: f64) -> Result<f64, InvalidParameter> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(bad(name, format!("must be finite, got {v}")))
    }
}

fn positive(name: &'static str, v: f64) -> Result<(), InvalidParameter> {
    if finite(name, v)? > 0.0 {
        Ok(())
    } else {
        Err(bad(name, format!("must be > 0, got {v}")))
    }
}

fn non_negative(name: &'static str, v: f64) -> Result<(), InvalidParameter> {
    if finite(name, v)? >= 0.0 {
        Ok(())
    } else {
        Err(bad(name, format!("must be ≥ 0, got {v}")))
    }
}

fn odd_positive_integer(name: &'static str, v: f64) -> Result<(), InvalidParameter> {
    finite(name, v)?;
    if v > 0.0 && v.fract() == 0.0 && v % 2.0 == 1.0 {
        Ok(())
    } else {
        Err(bad(
            name,
            format!("must be an odd positive integer, got {v}"),
        ))
    }
}

impl ControllerConfig {
    /// Checks every parameter of the configuration (also those of parts the law does not use,
    /// e.g. the surface under CTC, since it is still evaluated and reported).
    ///
    /// Rules: everything finite; `l`, `p` odd positive integers; `1 < l/p < 2` (reported as
    /// `l`); `φ > l/p`; `σ1 ≥ 0`, `σ2 > 0`; NTSM `k > 0`, `1 < a < 2`; FTSM `k1, k2 > 0`,
    /// `a1 ≥ 1`, `0 < a2 < 1`; continuous `0 < ν < 1`, `k1, k2 ≥ 0`; sign, sigmoid,
    /// super-twisting and CTC gains `≥ 0`; `b > 0`; `λ1, λ2, λ3 > 0`; `filter_time ≥ 0`;
    /// thresholds `> 0`; `0 ≤ detection_hysteresis < 1`.
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        match self.surface {
            Surface::Nftsm {
                sigma1,
                sigma2,
                phi,
                l,
                p,
            } => {
                odd_positive_integer("l", l)?;
                odd_positive_integer("p", p)?;
                let r = l / p;
                if !(r > 1.0 && r < 2.0) {
                    return Err(bad("l", format!("l/p must lie in (1, 2), got {l}/{p}")));
                }
                finite("phi", phi)?;
                if phi <= r {
                    return Err(bad("phi", format!("must exceed l/p = {r}, got {phi}")));
                }
                non_negative("sigma1", sigma1)?;
                positive("sigma2", sigma2)?;
            }
            Surface::Ntsm { k, a } => {
                positive("ntsm_k", k)?;
                finite("ntsm_a", a)?;
                if !(a > 1.0 && a < 2.0) {
                    return Err(bad("ntsm_a", format!("must lie in (1, 2), got {a}")));
                }
            }
            Surface::Ftsm { k1, a1, k2, a2 } => {
                positive("ftsm_k1", k1)?;
                if finite("ftsm_a1", a1)? < 1.0 {
                    return Err(bad("ftsm_a1", format!("must be ≥ 1, got {a1}")));
                }
                positive("ftsm_k2", k2)?;
                finite("ftsm_a2", a2)?;
                if !(a2 > 0.0 && a2 < 1.0) {
                    return Err(bad("ftsm_a2", format!("must lie in (0, 1), got {a2}")));
                }
            }
        }
        match self.reaching {
            ReachingLaw::Sign { gain } => non_negative("sign_gain", gain)?,
            ReachingLaw::Continuous { k1, k2, nu } => {
                non_negative("k1", k1)?;
                non_negative("k2", k2)?;
                finite("nu", nu)?;
                if !(nu > 0.0 && nu < 1.0) {
                    return Err(bad("nu", format!("must lie in (0, 1), got {nu}")));
                }
            }
            ReachingLaw::Sigmoid { gain, b } => {
                non_negative("sigmoid_gain", gain)?;
                positive("b", b)?;
            }
            ReachingLaw::SuperTwisting { k1, k2 } => {
                non_negative("K1", k1)?;
                non_negative("K2", k2)?;
            }
        }
        if let Law::Ctc { kp, kv } = self.law {
            non_negative("Kp", kp)?;
            non_negative("Kv", kv)?;
        }
        if let VelocitySource::Soed(s) = self.velocity {
            positive("lambda1", s.lambda1)?;
            positive("lambda2", s.lambda2)?;
            positive("lambda3", s.lambda3)?;
        }
        non_negative("filter_time", self.filter_time)?;
        non_negative("q_resolution", self.q_resolution)?;
        let h = finite("detection_hysteresis", self.detection_hysteresis)?;
        if !(0.0..1.0).contains(&h) {
            return Err(bad(
                "detection_hysteresis",
                format!("must lie in [0, 1), got {h}"),
            ));
        }
        if let Detection::Adaptive {
            widening,
            filter_time,
            ..
        } = self.detection
        {
            positive("detection_filter_time", filter_time)?;
            non_negative("threshold_widening", widening)?;
        }
        let (name, thresholds) = match self.detection {
            Detection::Acceleration(th) => ("threshold", th),
            Detection::Torque(th) | Detection::Adaptive { torque: th, .. } => {
                ("torque_threshold", th)
            }
        };
        thresholds.iter().try_for_each(|&t| positive(name, t))
    }
}
