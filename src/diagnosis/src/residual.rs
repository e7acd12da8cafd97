//! The residuals the torque tests ([`crate::Detection::Torque`],
//! [`crate::Detection::Adaptive`]) can read, each with the widening of its thresholds by
//! what the controller knows it put into that residual itself: one interface, chosen
//! once when the controller is configured ([`TorqueResidual::of`]), so the test reads
//! whichever it is the same way.

use crate::detection::Detection;
use crate::math::{Mat3, Vec3};
use crate::quantized::torque_bound;

/// How the torque thresholds account for the differentiator's prior. The differentiator
/// starts from the reference's velocity; when the arm is elsewhere (a start from rest:
/// 0.63 rad/s off on joint 2) it works the mismatch `δ` off, its acceleration estimate
/// carries it, and the TDE turns it into command (up to ~400 N.m) and rings with the
/// residual filter for tens of milliseconds: a transient the controller caused and knows
/// the size of. At the first step from the prior, `δ` is measured against the chord
/// velocity of the first interval; the thresholds widen by `|M| b`,
/// `b = PRIOR_GAIN δ / T_f`, decaying with `PRIOR_DECAY T_f` (`T_f` = `filter_time`). No
/// inhibition: a fault that comes after the ringing (a 12 N.m bias on joint 1 at 0.1 s
/// from rest) is flagged as without it, and a start on the reference (δ ≈ 0) widens
/// nothing. Measured on the fault-free runs from rest (`study`'s condition matrix), with
/// the margin of the fixed thresholds.
pub const PRIOR_GAIN: f64 = 2.5;
/// See [`PRIOR_GAIN`].
pub const PRIOR_DECAY: f64 = 4.0;

/// [`PRIOR_GAIN`] for the motion residual ([`TorqueResidual::Motion`]). The motion
/// residual does not see the prior transient itself (it is real motion driven by real
/// commands); it sees it only under a Jacobi master, which drives the plant with the
/// command of the predicted position, and the transient makes that differ from the
/// committed one: a tenth of what the TDE residual carries. Measured on the fault-free
/// start from rest under the plain Jacobi master at 1 ms (`study`'s condition matrix),
/// with the margin of the fixed thresholds.
pub const PRIOR_GAIN_MOTION: f64 = 0.25;

/// The residual a torque test reads (N m, reported as `fault_estimate`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TorqueResidual {
    /// [`crate::motion_residual`] low-passed with `filter_time`: the default test
    /// ([`Detection::Torque`]) with ideal angles. No differentiator is in it, so it sees
    /// the differentiator's start only through a Jacobi master's predicted command:
    /// widened by [`PRIOR_GAIN_MOTION`] / [`PRIOR_GAIN`] of the TDE's bound.
    Motion,
    /// `M H̄`, `H̄` the quantized TDE's residual in integrated form
    /// ([`crate::QuantizedTde`]): [`Detection::Torque`] with `q_resolution` > 0, where the
    /// motion residual's second difference would divide the quantum by h². Widened by
    /// the quantized TDE's own bound, in full.
    QuantizedTde,
    /// `M r`, `r` the TDE residual as the test filters it ([`Detection::Adaptive`]: its
    /// own low-pass; [`Detection::Acceleration`] reports `M H̄`). Widened by the bound of
    /// the TDE that runs the control, in full.
    Tde,
}

impl TorqueResidual {
    /// The residual the test `detection` reads for angles quantized to `q_resolution`
    /// (rad, 0 = ideal).
    pub fn of(detection: &Detection, q_resolution: f64) -> TorqueResidual {
        match detection {
            Detection::Torque(_) if q_resolution > 0.0 => TorqueResidual::QuantizedTde,
            Detection::Torque(_) => TorqueResidual::Motion,
            Detection::Adaptive { .. } | Detection::Acceleration(_) => TorqueResidual::Tde,
        }
    }

    /// The residual at this sample (N m): `motion` computes the filtered motion residual
    /// (called only for [`TorqueResidual::Motion`], the others do not need it); `hbar`
    /// is the TDE's filtered residual `H̄` and `tested` the TDE residual as the test
    /// filters it (rad/s²); `m` the nominal inertia.
    pub fn residual(
        self,
        m: &Mat3,
        hbar: &Vec3,
        tested: &Vec3,
        motion: impl FnOnce() -> Vec3,
    ) -> Vec3 {
        match self {
            TorqueResidual::Motion => motion(),
            TorqueResidual::QuantizedTde => m * hbar,
            TorqueResidual::Tde => m * tested,
        }
    }

    /// How far the thresholds widen (N m, per joint) for `tde_bound` (rad/s², per
    /// joint), the bound the TDE that runs the control knows on what is not the fault in
    /// its residual: the quantized TDE's own bound, or the differentiator's prior
    /// mismatch ([`PRIOR_GAIN`]). As a torque it is `|M| b` row by row (the inertia
    /// couples a joint's error into the others'), times the share this residual sees.
    pub fn widening(self, m: &Mat3, tde_bound: &Vec3) -> Vec3 {
        match self {
            TorqueResidual::Motion => torque_bound(m, tde_bound) * (PRIOR_GAIN_MOTION / PRIOR_GAIN),
            TorqueResidual::QuantizedTde | TorqueResidual::Tde => torque_bound(m, tde_bound),
        }
    }
}
