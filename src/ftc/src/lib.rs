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
//! - the study's reference trajectory: [`paper_reference`];
//! - the controllers CTC (51), PFTC (16)-(18), AFTC (35)-(37) with TDE (29) and fault
//!   detection (30): [`Controller`], [`ControllerConfig`].
//!
//! The fault diagnosis the controller runs (the estimators, the TDE residual's filters,
//! the motion residual, the quantized-angle TDE, the detection tests) is the crate
//! `diagnosis`; the types of it that a configuration or a state of this crate carries (and
//! `Vec3`, `Mat3`, `sig_pow`, `sign`, the crate's notation) are re-exported here, so
//! that a user of the controller alone needs one dependency.

// Physics-free and FMI-free control laws: nothing here needs unsafe code.
#![forbid(unsafe_code)]

// Leaf first: nominal, error, reference, reaching, surface, config, controller.
mod config;
mod controller;
mod error;
mod nominal;
mod reaching;
mod reference;
mod surface;

pub use config::{ControllerConfig, InvalidParameter, Law, VelocitySource};
pub use controller::{
    ControlOutput, Controller, ControllerState, EstimatorState, Measurement, TdeMemory,
};
pub use error::ControlError;
pub use nominal::NominalModel;
pub use reaching::{super_twisting_gains_ok, ReachingLaw};
pub use reference::{paper_reference, Reference};
pub use surface::Surface;

pub use diagnosis::{
    sig_pow, sign, BackwardDifferenceState, Detection, Mat3, QuantizedTdeState, Soed,
    SoedAcceleration, SoedDiscretization, SoedRates, SoedState, Stages, TorqueResidual, Vec3,
};
