//! Configuration validation: the study's settings pass, each bad parameter is named.

use ftc::*;

mod support;
use support::valid_config;

#[test]
fn validation_accepts_the_study_settings() {
    assert_eq!(valid_config().validate(), Ok(()));
    for surface in [
        Surface::Ntsm { k: 1.0, a: 1.5 },
        Surface::Ftsm {
            k1: 1.0,
            a1: 1.0,
            k2: 1.0,
            a2: 0.5,
        },
    ] {
        assert_eq!(
            ControllerConfig {
                surface,
                ..valid_config()
            }
            .validate(),
            Ok(())
        );
    }
    for reaching in [
        ReachingLaw::Sign { gain: 0.0 },
        ReachingLaw::Continuous {
            k1: 7.0,
            k2: 7.0,
            nu: 0.5,
        },
        ReachingLaw::Sigmoid {
            gain: 6.0,
            b: 1000.0,
        },
    ] {
        assert_eq!(
            ControllerConfig {
                reaching,
                ..valid_config()
            }
            .validate(),
            Ok(())
        );
    }
    let ctc = ControllerConfig {
        law: Law::Ctc { kp: 15.0, kv: 10.0 },
        velocity: VelocitySource::Measured,
        filter_time: 0.0,
        detection: Detection::Acceleration([0.5; 3]),
        ..valid_config()
    };
    assert_eq!(ctc.validate(), Ok(()));
}

#[test]
fn validation_names_each_bad_parameter() {
    let nftsm = |sigma1, sigma2, phi, l, p| Surface::Nftsm {
        sigma1,
        sigma2,
        phi,
        l,
        p,
    };
    let ftsm = |k1, a1, k2, a2| Surface::Ftsm { k1, a1, k2, a2 };
    let continuous = |k1, k2, nu| ReachingLaw::Continuous { k1, k2, nu };
    let super_twisting = |k1, k2| ReachingLaw::SuperTwisting { k1, k2 };
    let soed = |lambda1, lambda2, lambda3| {
        VelocitySource::Soed(Soed {
            lambda1,
            lambda2,
            lambda3,
            discretization: SoedDiscretization::Euler,
            acceleration: SoedAcceleration::Z2,
        })
    };
    let g = valid_config();
    let nan = f64::NAN;
    let cases: Vec<(&str, ControllerConfig)> = vec![
        (
            "l",
            ControllerConfig {
                surface: nftsm(0.8, 1.0, 1.5, 8.0, 7.0),
                ..g
            },
        ),
        (
            "l",
            ControllerConfig {
                surface: nftsm(0.8, 1.0, 1.5, 9.5, 7.0),
                ..g
            },
        ),
        (
            "l",
            ControllerConfig {
                surface: nftsm(0.8, 1.0, 1.5, -9.0, 7.0),
                ..g
            },
        ),
        (
            "l",
            ControllerConfig {
                surface: nftsm(0.8, 1.0, 1.5, nan, 7.0),
                ..g
            },
        ),
        (
            "p",
            ControllerConfig {
                surface: nftsm(0.8, 1.0, 1.5, 9.0, 6.0),
                ..g
            },
        ),
        (
            "p",
            ControllerConfig {
                surface: nftsm(0.8, 1.0, 1.5, 9.0, 0.0),
                ..g
            },
        ),
        // l/p outside (1, 2).
        (
            "l",
            ControllerConfig {
                surface: nftsm(0.8, 1.0, 2.5, 7.0, 7.0),
                ..g
            },
        ),
        (
            "l",
            ControllerConfig {
                surface: nftsm(0.8, 1.0, 2.5, 15.0, 7.0),
                ..g
            },
        ),
        (
            "l",
            ControllerConfig {
                surface: nftsm(0.8, 1.0, 2.5, 5.0, 7.0),
                ..g
            },
        ),
        (
            "phi",
            ControllerConfig {
                surface: nftsm(0.8, 1.0, 1.2, 9.0, 7.0),
                ..g
            },
        ),
        (
            "phi",
            ControllerConfig {
                surface: nftsm(0.8, 1.0, nan, 9.0, 7.0),
                ..g
            },
        ),
        (
            "sigma1",
            ControllerConfig {
                surface: nftsm(-0.1, 1.0, 1.5, 9.0, 7.0),
                ..g
            },
        ),
        (
            "sigma2",
            ControllerConfig {
                surface: nftsm(0.8, 0.0, 1.5, 9.0, 7.0),
                ..g
            },
        ),
        (
            "sigma2",
            ControllerConfig {
                surface: nftsm(0.8, f64::INFINITY, 1.5, 9.0, 7.0),
                ..g
            },
        ),
        (
            "ntsm_k",
            ControllerConfig {
                surface: Surface::Ntsm { k: 0.0, a: 1.5 },
                ..g
            },
        ),
        (
            "ntsm_a",
            ControllerConfig {
                surface: Surface::Ntsm { k: 1.0, a: 2.0 },
                ..g
            },
        ),
        (
            "ntsm_a",
            ControllerConfig {
                surface: Surface::Ntsm { k: 1.0, a: 1.0 },
                ..g
            },
        ),
        (
            "ftsm_k1",
            ControllerConfig {
                surface: ftsm(0.0, 1.0, 1.0, 0.5),
                ..g
            },
        ),
        (
            "ftsm_a1",
            ControllerConfig {
                surface: ftsm(1.0, 0.9, 1.0, 0.5),
                ..g
            },
        ),
        (
            "ftsm_k2",
            ControllerConfig {
                surface: ftsm(1.0, 1.0, -1.0, 0.5),
                ..g
            },
        ),
        (
            "ftsm_a2",
            ControllerConfig {
                surface: ftsm(1.0, 1.0, 1.0, 1.0),
                ..g
            },
        ),
        (
            "ftsm_a2",
            ControllerConfig {
                surface: ftsm(1.0, 1.0, 1.0, 0.0),
                ..g
            },
        ),
        (
            "k1",
            ControllerConfig {
                reaching: continuous(-1.0, 7.0, 0.5),
                ..g
            },
        ),
        (
            "k2",
            ControllerConfig {
                reaching: continuous(7.0, nan, 0.5),
                ..g
            },
        ),
        (
            "nu",
            ControllerConfig {
                reaching: continuous(7.0, 7.0, 1.0),
                ..g
            },
        ),
        (
            "nu",
            ControllerConfig {
                reaching: continuous(7.0, 7.0, 0.0),
                ..g
            },
        ),
        (
            "K1",
            ControllerConfig {
                reaching: super_twisting(-1.0, 6.0),
                ..g
            },
        ),
        (
            "K2",
            ControllerConfig {
                reaching: super_twisting(5.0, f64::INFINITY),
                ..g
            },
        ),
        (
            "sign_gain",
            ControllerConfig {
                reaching: ReachingLaw::Sign { gain: -1.0 },
                ..g
            },
        ),
        (
            "sigmoid_gain",
            ControllerConfig {
                reaching: ReachingLaw::Sigmoid {
                    gain: nan,
                    b: 1000.0,
                },
                ..g
            },
        ),
        (
            "b",
            ControllerConfig {
                reaching: ReachingLaw::Sigmoid { gain: 6.0, b: 0.0 },
                ..g
            },
        ),
        (
            "Kp",
            ControllerConfig {
                law: Law::Ctc { kp: -1.0, kv: 10.0 },
                ..g
            },
        ),
        (
            "Kv",
            ControllerConfig {
                law: Law::Ctc { kp: 15.0, kv: nan },
                ..g
            },
        ),
        (
            "lambda1",
            ControllerConfig {
                velocity: soed(0.0, 5.0, 5.0),
                ..g
            },
        ),
        (
            "lambda2",
            ControllerConfig {
                velocity: soed(5.0, -5.0, 5.0),
                ..g
            },
        ),
        (
            "lambda3",
            ControllerConfig {
                velocity: soed(5.0, 5.0, nan),
                ..g
            },
        ),
        (
            "filter_time",
            ControllerConfig {
                filter_time: -1e-3,
                ..g
            },
        ),
        (
            "filter_time",
            ControllerConfig {
                filter_time: nan,
                ..g
            },
        ),
        (
            "threshold",
            ControllerConfig {
                detection: Detection::Acceleration([1.0, 0.0, 1.0]),
                ..g
            },
        ),
        (
            "torque_threshold",
            ControllerConfig {
                detection: Detection::Torque([1.0, 1.0, nan]),
                ..g
            },
        ),
    ];
    for (name, cfg) in cases {
        let err = cfg.validate().expect_err(name);
        assert_eq!(err.name, name, "{cfg:?}: {err}");
        assert!(err.to_string().contains(name));
        assert!(!err.reason.is_empty());
        assert!(Controller::new(cfg).is_err());
    }
}
