//! Fault diagnosis for the fault-tolerant controller of a 3-joint robot manipulator
//! (crate `ftc`), after Van, Ge & Ren, "Finite Time Fault Tolerant Control for Robot
//! Manipulators Using Time Delay Estimation and Continuous Nonsingular Fast Terminal
//! Sliding Mode Control". Equation numbers are the paper's.
//!
//! What the controller uses to estimate what its nominal model misses (the time-delay
//! estimation, TDE) and to tell a fault from it:
//! - velocity/acceleration estimators: backward differences (43), (44)
//!   ([`BackwardDifferenceState`]) and Levant's second-order exact differentiator (45)
//!   ([`Soed`]), also over unequal sampling intervals ([`SoedRates`], [`intervals_differ`]);
//! - the TDE residual's low-pass filter (48): [`low_pass`], and its form weighted by the
//!   interval each input acts over: [`tde_low_pass`], [`tde_reweight`];
//! - the default detection test's residual from the measured motion: [`motion_residual`];
//! - the TDE for quantized angles, in integrated form with its bound: [`QuantizedTde`];
//! - the residual a torque test reads, with its thresholds' widening: [`TorqueResidual`];
//! - the detection tests (30) and their constants: [`Detection`]; their thresholds at a
//!   sample ([`Detection::thresholds`], [`levant_accuracy`]) and flags, with the hold of a
//!   raised one ([`flags`], [`Hold`]).
//!
//! Like `ftc`, it knows nothing of FMI and nothing of a particular robot: the inertia
//! and the nominal torques come in as values. Static `nalgebra` types only (no
//! allocation).

// Physics-free and FMI-free: nothing here needs unsafe code.
#![forbid(unsafe_code)]

// Leaf first: math, estimator, motion, quantized, detection, residual, thresholds.
mod detection;
mod estimator;
pub mod math;
mod motion;
mod quantized;
mod residual;
mod thresholds;

pub use detection::{Detection, HOLD_FILTERS, NOISE_ACCURACY, SAMPLING_ACCURACY};
pub use estimator::{
    intervals_differ, low_pass, tde_low_pass, tde_reweight, BackwardDifferenceState, Soed,
    SoedAcceleration, SoedDiscretization, SoedRates, SoedState,
};
pub use math::{sig_pow, sign, Mat3, Vec3};
pub use motion::motion_residual;
pub use quantized::{QuantizedResidual, QuantizedTde, QuantizedTdeState, Stages, QUANTUM_GAIN};
pub use residual::{TorqueResidual, PRIOR_DECAY, PRIOR_GAIN, PRIOR_GAIN_MOTION};
pub use thresholds::{flags, levant_accuracy, Hold};
