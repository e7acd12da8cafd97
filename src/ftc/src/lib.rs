//! Fault-tolerant control of a 3-joint robot manipulator, after Van, Ge & Ren,
//! "Finite Time Fault Tolerant Control for Robot Manipulators Using Time Delay
//! Estimation and Continuous Nonsingular Fast Terminal Sliding Mode Control".
//!
//! Equation numbers in this crate are the paper's. Notation: `x^[c] = |x|^c sign(x)`
//! elementwise ([`sig_pow`]), `e = q − q_ref`, `ė`, `ë` its time derivatives.
//!
//! The crate knows nothing of FMI and nothing of a particular robot: the nominal model
//! the controller uses comes in through [`NominalModel`]. All vectors have three entries
//! (joints 1..3, indexed 0..2 here); everything is done with static `nalgebra` types, so a
//! control update ([`Controller::update`]) does not allocate.
//!
//! Contents:
//! - sliding surfaces (10b), (11), (12) and their equivalent error accelerations (17): [`Surface`];
//! - reaching laws sign (18)/(37), continuous (39), sigmoid (40), super-twisting (41), and the
//!   super-twisting gain rule (42): [`ReachingLaw`], [`super_twisting_gains_ok`];
//! - velocity/acceleration estimators: backward differences (43), (44)
//!   ([`BackwardDifferenceState`]) and Levant's second-order exact differentiator (45) ([`Soed`]);
//! - the TDE residual low-pass filter (48): [`low_pass`];
//! - the study's reference trajectory: [`paper_reference`];
//! - the controllers CTC (51), PFTC (16)-(18), AFTC (35)-(37) with TDE (29) and fault
//!   detection (30): [`Controller`], [`ControllerConfig`]; the default detection test's residual from
//!   the measured motion: [`motion_residual`]; the residual a torque test reads, with its
//!   thresholds' widening: [`TorqueResidual`].

// Physics-free and FMI-free control laws: nothing here needs unsafe code.
#![forbid(unsafe_code)]

// Leaf first: math, motion, error, reference, estimator, quantized, reaching, surface,
// config, residual, controller.
mod config;
mod controller;
mod error;
mod estimator;
mod math;
mod motion;
mod quantized;
mod reaching;
mod reference;
mod residual;
mod surface;

pub use config::{ControllerConfig, Detection, InvalidParameter, Law, VelocitySource};
pub use controller::{
    ControlOutput, Controller, ControllerState, EstimatorState, Measurement, TdeMemory,
    HOLD_FILTERS, NOISE_ACCURACY, SAMPLING_ACCURACY,
};
pub use error::ControlError;
pub use estimator::{
    intervals_differ, low_pass, tde_low_pass, tde_reweight, BackwardDifferenceState, Soed,
    SoedAcceleration, SoedDiscretization, SoedRates, SoedState,
};
pub use math::{sig_pow, sign, Mat3, NominalModel, Vec3};
pub use motion::motion_residual;
pub use quantized::{QuantizedResidual, QuantizedTde, QuantizedTdeState, Stages, QUANTUM_GAIN};
pub use reaching::{super_twisting_gains_ok, ReachingLaw};
pub use reference::{paper_reference, Reference};
pub use residual::{TorqueResidual, PRIOR_DECAY, PRIOR_GAIN, PRIOR_GAIN_MOTION};
pub use surface::Surface;
