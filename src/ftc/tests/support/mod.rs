//! What the controller's test files share: the sampling interval and the section V
//! settings of the reaching law (the surface's are the crate's [`Surface::SECTION_V`]).
// Each test file compiles its own copy and uses only some of these.
#![allow(dead_code)]

use ftc::*;

/// The sampling interval of the study, 1 ms.
pub const DT: f64 = 1e-3;

/// The super-twisting reaching law with the section V gains K1 = 5, K2 = 6.
pub fn study_super_twisting() -> ReachingLaw {
    ReachingLaw::SuperTwisting { k1: 5.0, k2: 6.0 }
}

/// The SOED (45) as the paper prints it (lambda = 5, Euler step, z2).
pub const PRINTED_SOED: Soed = Soed::PRINTED;

/// A valid configuration: AFTC on the section V surface and reaching law, with the
/// SOED as printed (lambda = 5, Euler step, z2).
pub fn valid_config() -> ControllerConfig {
    ControllerConfig {
        law: Law::Aftc,
        surface: Surface::SECTION_V,
        reaching: study_super_twisting(),
        velocity: VelocitySource::Soed(PRINTED_SOED),
        filter_time: 0.01,
        detection: Detection::Torque([1.0; 3]),
        detection_hysteresis: 0.0,
        q_resolution: 0.0,
    }
}

/// A measurement of angles and velocities.
pub fn meas(q: Vec3, qd: Vec3) -> Measurement {
    Measurement { q, qd }
}
