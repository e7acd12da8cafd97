//! The controller configuration the parameters describe: the FMI choices mapped onto
//! the control crate's types, read through the typed handles.

use super::variables::{items, AftcVariables, V};
use fmi_model::{Logger, ModelError, Real, Values, Var};
use ftc::{
    Controller, ControllerConfig, Detection, Law, ReachingLaw, Soed, SoedAcceleration,
    SoedDiscretization, Surface, VelocitySource,
};

/// The [`controller`] the parameters describe, with a warning when the super-twisting
/// gains miss the gain rule (42) (legal, but finite-time convergence is no longer
/// guaranteed).
pub(super) fn checked_controller(values: &Values, log: &Logger) -> Result<Controller, ModelError> {
    let controller = controller(values)?;
    if let ReachingLaw::SuperTwisting { k1, k2 } = controller.config().reaching {
        let eps = values.get(V.epsilon_bar);
        if !ftc::super_twisting_gains_ok(k1, k2, eps) {
            log.log(
                fmi_model::Category::StatusWarning,
                &format!(
                    "K1 = {k1}, K2 = {k2} do not satisfy the gain rule (42) for epsilon_bar = {eps}"
                ),
            );
        }
    }
    Ok(controller)
}

/// The controller configuration the parameters describe (validated).
pub fn configuration(values: &Values) -> Result<ControllerConfig, ModelError> {
    controller(values).map(|c| *c.config())
}

/// The controller the parameters describe: their configuration, validated.
pub fn controller(values: &Values) -> Result<Controller, ModelError> {
    let g = |h: Var<Real>| values.get(h);
    for h in [V.eta, V.epsilon_bar, V.pftc_gain, V.q_resolution] {
        if !(g(h) >= 0.0 && g(h).is_finite()) {
            return Err(ModelError::error(format!(
                "invalid parameter {}: must be finite and >= 0, got {}",
                AftcVariables::name_of(h.any()),
                g(h)
            )));
        }
    }
    let law = match values.item(V.controller)? {
        items::Controller::Ctc => Law::Ctc {
            kp: g(V.Kp),
            kv: g(V.Kv),
        },
        items::Controller::Pftc => Law::Pftc,
        items::Controller::Aftc => Law::Aftc,
    };
    let surface = match values.item(V.surface)? {
        items::Surface::Ntsm => Surface::Ntsm {
            k: g(V.ntsm_k),
            a: g(V.ntsm_a),
        },
        items::Surface::Ftsm => Surface::Ftsm {
            k1: g(V.ftsm_k1),
            a1: g(V.ftsm_a1),
            k2: g(V.ftsm_k2),
            a2: g(V.ftsm_a2),
        },
        items::Surface::Nftsm => Surface::Nftsm {
            sigma1: g(V.sigma1),
            sigma2: g(V.sigma2),
            phi: g(V.phi),
            l: g(V.l),
            p: g(V.p),
        },
    };
    let reaching = match values.item(V.reaching)? {
        items::ReachingLaw::Sign => ReachingLaw::Sign {
            gain: if law == Law::Pftc {
                g(V.pftc_gain)
            } else {
                g(V.eta) + g(V.epsilon_bar)
            },
        },
        items::ReachingLaw::Continuous => ReachingLaw::Continuous {
            k1: g(V.k1),
            k2: g(V.k2),
            nu: g(V.nu),
        },
        items::ReachingLaw::Sigmoid => ReachingLaw::Sigmoid {
            gain: g(V.sigmoid_gain),
            b: g(V.b),
        },
        items::ReachingLaw::SuperTwisting => ReachingLaw::SuperTwisting {
            k1: g(V.K1),
            k2: g(V.K2),
        },
    };
    let velocity = match values.item(V.velocity_source)? {
        items::VelocitySource::Measured => VelocitySource::Measured,
        items::VelocitySource::BackwardDifference => VelocitySource::BackwardDifference,
        items::VelocitySource::Soed => VelocitySource::Soed(Soed {
            lambda1: g(V.lambda1),
            lambda2: g(V.lambda2),
            lambda3: g(V.lambda3),
            discretization: match values.item(V.soed_discretization)? {
                items::SoedDiscretization::Euler => SoedDiscretization::Euler,
                items::SoedDiscretization::Taylor => SoedDiscretization::Taylor,
            },
            acceleration: match values.item(V.soed_acceleration)? {
                items::SoedAcceleration::Z2 => SoedAcceleration::Z2,
                items::SoedAcceleration::V1 => SoedAcceleration::V1,
            },
        }),
    };
    let detection = match values.item(V.detection)? {
        items::Detection::Acceleration => Detection::Acceleration(values.get(V.threshold)),
        items::Detection::Torque => Detection::Torque(values.get(V.torque_threshold)),
        items::Detection::Adaptive => Detection::Adaptive {
            torque: values.get(V.torque_threshold),
            widening: g(V.threshold_widening),
            filter_time: g(V.detection_filter_time),
        },
    };
    let config = ControllerConfig {
        law,
        surface,
        reaching,
        velocity,
        filter_time: g(V.filter_time),
        detection,
        detection_hysteresis: g(V.detection_hysteresis),
        q_resolution: g(V.q_resolution),
    };
    Controller::new(config).map_err(|e| ModelError::error(e.to_string()))
}
