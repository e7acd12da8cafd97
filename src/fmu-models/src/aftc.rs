//! Aftc.fmu: the NFTSM controller family with TDE fault diagnosis, and the CTC and
//! PFTC baselines, one control update per communication step.

use crate::{element_names, per_joint, real_parameter, set_vec3, units, vec3};
use fmi2_export::state::{Reader, Writer};
use fmi2_export::{
    EnumerationType, Logger, Model, ModelDefinition, ModelError, Start, Values, Variable,
};
use ftc::{
    paper_reference, BackwardDifferenceState, ControlError, ControlOutput, Controller,
    ControllerConfig, ControllerState, Detection, EstimatorState, Law, Measurement, ReachingLaw,
    Reference, Soed, SoedAcceleration, SoedDiscretization, SoedState, Surface, TdeMemory, Vec3,
    VelocitySource,
};

/// Value references.
pub mod vr {
    use crate::joints;
    // Reals: inputs.
    pub const Q: [u32; 3] = joints(0);
    pub const QD: [u32; 3] = joints(3);
    pub const Q_REF: [u32; 3] = joints(6);
    pub const QD_REF: [u32; 3] = joints(9);
    pub const QDD_REF: [u32; 3] = joints(12);
    // Reals: outputs.
    pub const TAU: [u32; 3] = joints(15);
    pub const RESIDUAL: [u32; 3] = joints(18);
    pub const FAULT_ESTIMATE: [u32; 3] = joints(21);
    pub const ERROR: [u32; 3] = joints(24);
    pub const SLIDING: [u32; 3] = joints(27);
    // Reals: parameters.
    pub const OMEGA: u32 = 30;
    pub const THRESHOLD: [u32; 3] = joints(31);
    pub const TORQUE_THRESHOLD: [u32; 3] = joints(34);
    /// The scalar gains, in the order of [`super::GAINS`].
    pub const FIRST_GAIN: u32 = 37;
    /// Reals: outputs after the gains.
    pub const DETECTION_THRESHOLD: [u32; 3] = joints(80);
    // Integers (enumerations).
    pub const CONTROLLER: u32 = 0;
    pub const SURFACE: u32 = 1;
    pub const REACHING: u32 = 2;
    pub const VELOCITY_SOURCE: u32 = 3;
    pub const REFERENCE: u32 = 4;
    pub const DETECTION: u32 = 5;
    pub const SOED_DISCRETIZATION: u32 = 6;
    pub const SOED_ACCELERATION: u32 = 7;
    // Booleans: outputs.
    pub const FAULT_DETECTED: [u32; 3] = joints(0);
    // Booleans: parameters.
    pub const PREDICT_HELD_MEASUREMENT: u32 = 3;
}

/// A scalar gain parameter: FMI name, default, unit, description.
pub struct Gain {
    pub name: &'static str,
    pub default: f64,
    pub unit: Option<&'static str>,
    pub description: &'static str,
}

const fn gain(name: &'static str, default: f64, description: &'static str) -> Gain {
    Gain {
        name,
        default,
        unit: None,
        description,
    }
}

/// Defaults of the SOED gains: Levant's λ1 = 3 C^(1/3), λ2 = 1.5 C^(1/2), λ3 = 1.1 C for
/// a bound C on |q'''|, chosen so that an abrupt fault's acceleration step is followed
/// within a few milliseconds (the printed λ = 5 is too slow at 1 ms, see the tests).
pub const SOED_C: f64 = 2000.0;

/// The scalar gains with their defaults (section V of the paper, or the documented
/// choices where it gives none). Their value references follow `vr::FIRST_GAIN`.
pub const GAINS: [Gain; 31] = [
    gain("l", 9.0, "NFTSM exponent numerator l (odd, 1 < l/p < 2); section V: 9"),
    gain("p", 7.0, "NFTSM exponent denominator p (odd); section V: 7"),
    gain("phi", 1.5, "NFTSM exponent phi (> l/p); section V: 1.5"),
    gain("sigma1", 0.8, "NFTSM gain sigma1 (times identity); section V: 0.8"),
    gain("sigma2", 1.0, "NFTSM gain sigma2 (times identity); section V: 1"),
    gain("ntsm_k", 1.0, "NTSM gain k of (10b); not in the paper: 1, so that NTSM is NFTSM without its sigma1 term"),
    gain("ntsm_a", 9.0 / 7.0, "NTSM exponent a of (10b), 1 < a < 2; not in the paper: l/p = 9/7"),
    gain("ftsm_k1", 1.0, "FTSM gain k1 of (11); not in the paper: 1"),
    gain("ftsm_a1", 1.0, "FTSM exponent a1 of (11), >= 1; not in the paper: 1"),
    gain("ftsm_k2", 1.0, "FTSM gain k2 of (11); not in the paper: 1"),
    gain("ftsm_a2", 7.0 / 9.0, "FTSM exponent a2 of (11), 0 < a2 < 1; not in the paper: p/l = 7/9"),
    gain("k1", 7.0, "continuous reaching law (39) gain k1; section V: 7"),
    gain("k2", 7.0, "continuous reaching law (39) gain k2; section V: 7"),
    gain("nu", 0.5, "continuous reaching law (39) exponent nu, 0 < nu < 1; not in the paper: 0.5"),
    gain("K1", 5.0, "super-twisting gain K1 of (41); section V: 5"),
    gain("K2", 6.0, "super-twisting gain K2 of (41); section V: 6"),
    gain("eta", 0.1, "eta of the AFTC sign law gain eta + epsilon_bar (37); not in the paper: 0.1"),
    gain("epsilon_bar", 0.3, "bound epsilon_bar of the TDE error; not in the paper: 0.3, so that K1 = 5, K2 = 6 satisfy the gain rule (42)"),
    gain("pftc_gain", 6.0, "PFTC sign law gain delta + eta of (18), a bound of the uncertainty plus fault; not in the paper: 6"),
    gain("sigmoid_gain", 6.0, "sigmoid reaching law (40) gain; section V: rho + eta = 6"),
    gain("b", 1000.0, "sigmoid reaching law (40) slope b; section V: 1000"),
    gain("Kp", 15.0, "CTC position gain Kp (times identity); section V: 15"),
    gain("Kv", 10.0, "CTC velocity gain Kv (times identity); section V: 10"),
    gain("lambda1", 37.8, "SOED (45) gain lambda1; printed 5, default 3 C^(1/3) with C = 2000 rad/s3 (see documentation)"),
    gain("lambda2", 67.08, "SOED (45) gain lambda2; printed 5, default 1.5 C^(1/2) with C = 2000 rad/s3"),
    gain("lambda3", 2200.0, "SOED (45) gain lambda3; printed 5, default 1.1 C with C = 2000 rad/s3"),
    Gain {
        name: "filter_time",
        default: 0.01,
        unit: Some("s"),
        description: "time constant T_f of the residual low-pass filter (48), also the TDE's compensation; not in the paper: 10 ms (see documentation)",
    },
    gain("detection_hysteresis", 0.2, "a raised fault_detected[i] drops only when its residual, averaged over 5 filter times since it was raised, falls below (1 - detection_hysteresis) x its threshold, 0 <= h < 1; 0 is (30) as written (no memory); not in the paper: 0.2, so that the flag neither flickers while a fault's residual rises through the threshold nor drops with the loop's sample-to-sample chatter at long steps"),
    Gain {
        name: "q_resolution",
        default: 0.0,
        unit: Some("rad"),
        description: "quantum of the measured angles q (an encoder's 2 pi / counts), 0 = ideal angles, >= 0; set it equal to the plant's encoder_resolution; used by detection = adaptive (the differentiator's accuracy bound and its disagreement with the samples)",
    },
    gain("threshold_widening", DEFAULT_THRESHOLD_WIDENING, "detection = adaptive: gain on the held change of the command without its TDE term plus the differentiator's disagreement with the chord velocity (see documentation); not in the paper"),
    Gain {
        name: "detection_filter_time",
        default: DEFAULT_DETECTION_FILTER_TIME,
        unit: Some("s"),
        description: "detection = adaptive: time constant of the detection's own low-pass of the TDE residual (filter_time serves the control); at least one sampling interval; not in the paper (see documentation)",
    },
];

/// Default of `detection_filter_time` (used only with `detection = adaptive`).
pub const DEFAULT_DETECTION_FILTER_TIME: f64 = 0.05;

/// Default of `threshold_widening` (used only with `detection = adaptive`).
pub const DEFAULT_THRESHOLD_WIDENING: f64 = 0.3;

/// The gains a master may retune during a run (variability tunable, effective from
/// the current communication point). The surface exponents (l, p, phi, ntsm_a,
/// ftsm_a1, ftsm_a2) stay fixed: they choose the shape of the surface (with l and p
/// odd, 1 < l/p < 2 and phi > l/p checked together), and the sliding variable's
/// memory (the super-twisting integral, the previous s) would belong to another
/// surface after a change. `nu` is the reaching law's exponent but only shapes how
/// strongly |s| is pushed, so it is tuned like a gain.
pub const TUNABLE_GAINS: [&str; 22] = [
    "sigma1",
    "sigma2",
    "ntsm_k",
    "ftsm_k1",
    "ftsm_k2",
    "k1",
    "k2",
    "nu",
    "K1",
    "K2",
    "eta",
    "epsilon_bar",
    "pftc_gain",
    "sigmoid_gain",
    "b",
    "Kp",
    "Kv",
    "lambda1",
    "lambda2",
    "lambda3",
    "filter_time",
    "detection_hysteresis",
];

/// The parameters that only the detection reads (not the torque, the residual or the
/// sliding variable).
const DETECTION_PARAMETERS: [&str; 5] = [
    "detection",
    "detection_hysteresis",
    "q_resolution",
    "threshold_widening",
    "detection_filter_time",
];

/// Default detection thresholds; chosen from the healthy residual of a fault-free
/// closed-loop run (the paper's Fig. 2) with a margin; the test `thresholds` records it.
pub const DEFAULT_TORQUE_THRESHOLD: [f64; 3] = [5.0, 8.0, 5.0];
pub const DEFAULT_THRESHOLD: [f64; 3] = [2.0, 2.0, 5.0];

pub const CONTROLLERS: [(&str, &str); 3] = [
    ("CTC", "computed-torque control (51), the baseline"),
    ("PFTC", "passive fault tolerant control (16)-(18): equivalent control plus reaching law"),
    ("AFTC", "active fault tolerant control (35)-(37): with time delay estimation of uncertainty and faults"),
];
pub const SURFACES: [(&str, &str); 3] = [
    ("NTSM", "nonsingular terminal sliding mode (10b)"),
    (
        "FTSM",
        "fast terminal sliding mode (11); singular when e = 0 with de/dt != 0",
    ),
    ("NFTSM", "nonsingular fast terminal sliding mode (12)"),
];
pub const REACHING_LAWS: [(&str, &str); 4] = [
    ("sign", "discontinuous sign law (18)/(37)"),
    ("continuous", "continuous law (39)"),
    ("sigmoid", "sigmoid law (40)"),
    ("superTwisting", "super-twisting law (41)"),
];
pub const VELOCITY_SOURCES: [(&str, &str); 3] = [
    (
        "measured",
        "velocity input qd; acceleration by its backward difference",
    ),
    ("backwardDifference", "backward differences (43), (44) of q"),
    (
        "SOED",
        "second-order exact (Levant) differentiator (45) of q",
    ),
];
pub const SOED_DISCRETIZATIONS: [(&str, &str); 2] = [
    ("euler", "explicit Euler step of (45), as written"),
    (
        "taylor",
        "Euler plus the second-order term dt^2/2 z2 in z0 (Livne and Levant); default",
    ),
];
pub const SOED_ACCELERATIONS: [(&str, &str); 2] = [
    ("z2", "z2 of (45), as written"),
    (
        "v1",
        "v1 = dz1/dt of (45): the same limit, one integration less lag; default",
    ),
];
pub const REFERENCES: [(&str, &str); 2] = [
    ("paper", "the section V trajectory with frequency omega"),
    ("external", "the q_ref, qd_ref, qdd_ref inputs"),
];
pub const DETECTIONS: [(&str, &str); 3] = [
    (
        "torque",
        "compare |fault_estimate[i]| = |M(q) H[i]| with torque_threshold[i] (times h / 1 ms at steps h above 1 ms), widened after the start by the differentiator's prior mismatch (see documentation)",
    ),
    (
        "acceleration",
        "the paper's (30): compare |residual[i]| with threshold[i]",
    ),
    (
        "adaptive",
        "compare |fault_estimate[i]| (the residual filtered over detection_filter_time) with torque_threshold[i] widened by Levant's accuracy bounds for the step and q_resolution, by the held command change and after the start by the differentiator's prior mismatch (see documentation)",
    ),
];

fn item(items: &[(&'static str, &'static str)], value: i32) -> &'static str {
    items[(value - 1) as usize].0
}

fn value_of(items: &[(&'static str, &'static str)], name: &str) -> i32 {
    1 + items
        .iter()
        .position(|(n, _)| *n == name)
        .expect("item names are constants of this file") as i32
}

fn enumeration_types() -> Vec<EnumerationType> {
    let t = |name, description, items: &[(&'static str, &'static str)]| EnumerationType {
        name,
        description,
        items: items.to_vec(),
    };
    vec![
        t("Controller", "control law", &CONTROLLERS),
        t("Surface", "sliding surface", &SURFACES),
        t("ReachingLaw", "reaching law", &REACHING_LAWS),
        t(
            "VelocitySource",
            "source of velocity and acceleration",
            &VELOCITY_SOURCES,
        ),
        t(
            "SoedDiscretization",
            "how the SOED (45) is stepped over a sampling interval",
            &SOED_DISCRETIZATIONS,
        ),
        t(
            "SoedAcceleration",
            "which SOED estimate is the acceleration the TDE uses",
            &SOED_ACCELERATIONS,
        ),
        t("Reference", "reference trajectory", &REFERENCES),
        t("Detection", "fault detection test", &DETECTIONS),
    ]
}

fn variables() -> Vec<Variable> {
    let mut v = Vec::new();
    let input = |name: &str, vr, unit: &'static str, what: &'static str| {
        per_joint(name, vr, move |n, r, i| {
            Variable::real(n, r)
                .input(Start::Real(0.0))
                .unit(unit)
                .describe(format!("{what} of joint {i}"))
        })
    };
    v.extend(input("q", vr::Q, "rad", "measured angle"));
    v.extend(input(
        "qd",
        vr::QD,
        "rad/s",
        "measured velocity (used only when velocity_source = measured)",
    ));
    v.extend(input(
        "q_ref",
        vr::Q_REF,
        "rad",
        "reference angle (used only when reference = external)",
    ));
    v.extend(input(
        "qd_ref",
        vr::QD_REF,
        "rad/s",
        "reference velocity (used only when reference = external)",
    ));
    v.extend(input(
        "qdd_ref",
        vr::QDD_REF,
        "rad/s2",
        "reference acceleration (used only when reference = external)",
    ));

    // Which inputs each output depends on directly (structurally, for every setting).
    let measurements: Vec<String> = [element_names("q"), element_names("qd")].concat();
    let all_inputs: Vec<String> = [
        measurements.clone(),
        element_names("q_ref"),
        element_names("qd_ref"),
        element_names("qdd_ref"),
    ]
    .concat();
    // The error and the sliding variable of joint i are computed from joint i only
    // (diagonal gains, per-joint differentiators), the residual too (with the TDE
    // memory of the last sample); the command and the torque-space residual mix the
    // joints through M(q). Every diagnosis output also depends on all angles: a read
    // while q holds the last sample's value reports that sample's diagnosis
    // (`predict_held_measurement`), any change of q a new one.
    let angles = element_names("q");
    let joint = |names: &[&str], i: usize| -> Vec<String> {
        let mut d = angles.clone();
        d.extend(
            names
                .iter()
                .map(|n| format!("{n}[{i}]"))
                .filter(|n| !n.starts_with("q[")),
        );
        d
    };
    let residual_inputs = |i: usize| joint(&["qd"], i);
    let tracking = |i: usize| joint(&["qd", "q_ref", "qd_ref"], i);
    let error_inputs = |i: usize| joint(&["q_ref"], i);
    let output = |name: &str,
                  vr,
                  unit: Option<&'static str>,
                  deps: &dyn Fn(usize) -> Vec<String>,
                  what: &'static str| {
        per_joint(name, vr, |n, r, i| {
            let x = Variable::real(n, r)
                .output(deps(i))
                .describe(format!("{what} of joint {i}"));
            match unit {
                Some(u) => x.unit(u),
                None => x,
            }
        })
    };
    v.extend(output(
        "tau",
        vr::TAU,
        Some("N.m"),
        &|_| all_inputs.clone(),
        "torque command for the coming step, computed from the current inputs",
    ));
    v.extend(output(
        "residual",
        vr::RESIDUAL,
        Some("rad/s2"),
        &residual_inputs,
        "filtered TDE residual H (estimate of uncertainty plus fault, as an acceleration)",
    ));
    v.extend(output(
        "fault_estimate",
        vr::FAULT_ESTIMATE,
        Some("N.m"),
        &|_| measurements.clone(),
        "M(q) H: the residual as a torque, estimated actuator fault plus uncertainty",
    ));
    v.extend(per_joint(
        "fault_detected",
        vr::FAULT_DETECTED,
        |n, r, i| {
            Variable::boolean(n, r)
                .output(measurements.clone())
                .describe(format!(
                    "actuator {i} is faulty: its residual is beyond its threshold (see detection)"
                ))
        },
    ));
    v.extend(output(
        "detection_threshold",
        vr::DETECTION_THRESHOLD,
        None,
        // Widened by |M(q)| (all angles) and, for the adaptive test, by joint i's
        // command change (its velocity and reference).
        &|i| joint(&["qd", "q_ref", "qd_ref", "qdd_ref"], i),
        "the threshold |fault_estimate| (|residual| for detection = acceleration) is compared with at this sample, in the test's unit (N.m or rad/s2); a raised flag stays while the residual averaged since it was raised is above (1 - detection_hysteresis) x this",
    ));
    v.extend(output(
        "error",
        vr::ERROR,
        Some("rad"),
        &error_inputs,
        "tracking error e = q - q_ref",
    ));
    v.extend(output(
        "sliding",
        vr::SLIDING,
        None,
        &tracking,
        "sliding variable s",
    ));

    let enumeration = |name: &'static str, vr, ty: &'static str, start: i32, what: &'static str| {
        Variable::enumeration(name, vr, ty)
            .parameter(Start::Integer(start))
            .describe(what)
    };
    v.push(enumeration(
        "controller",
        vr::CONTROLLER,
        "Controller",
        value_of(&CONTROLLERS, "AFTC"),
        "control law: CTC, PFTC or AFTC",
    ));
    v.push(enumeration(
        "surface",
        vr::SURFACE,
        "Surface",
        value_of(&SURFACES, "NFTSM"),
        "sliding surface: NTSM, FTSM or NFTSM",
    ));
    v.push(enumeration(
        "reaching",
        vr::REACHING,
        "ReachingLaw",
        value_of(&REACHING_LAWS, "superTwisting"),
        "reaching law: sign, continuous, sigmoid or superTwisting",
    ));
    v.push(enumeration(
        "velocity_source",
        vr::VELOCITY_SOURCE,
        "VelocitySource",
        value_of(&VELOCITY_SOURCES, "SOED"),
        "velocity and acceleration: measured, backwardDifference or SOED",
    ));
    v.push(enumeration(
        "soed_discretization",
        vr::SOED_DISCRETIZATION,
        "SoedDiscretization",
        value_of(&SOED_DISCRETIZATIONS, "taylor"),
        "SOED step: euler ((45) as written) or taylor (default; see documentation)",
    ));
    v.push(enumeration(
        "soed_acceleration",
        vr::SOED_ACCELERATION,
        "SoedAcceleration",
        value_of(&SOED_ACCELERATIONS, "v1"),
        "SOED acceleration estimate used by the TDE: z2 ((45) as written) or v1 (default; see documentation)",
    ));
    v.push(
        Variable::boolean("predict_held_measurement", vr::PREDICT_HELD_MEASUREMENT)
            .parameter(Start::Boolean(true))
            .describe("outputs read at a new communication point while q still holds the last sample's value (a Jacobi master reads before it sets) are computed from the controller's prediction of q; the step always uses q as set"),
    );
    v.push(enumeration(
        "reference",
        vr::REFERENCE,
        "Reference",
        value_of(&REFERENCES, "paper"),
        "reference trajectory: paper or external",
    ));
    v.push(enumeration(
        "detection",
        vr::DETECTION,
        "Detection",
        value_of(&DETECTIONS, "torque"),
        "fault detection test: torque (default, fixed thresholds), adaptive (widened where the command changes fast) or acceleration (the paper's (30))",
    ));
    v.push(
        real_parameter("omega", vr::OMEGA, std::f64::consts::PI / 5.0, Some("rad/s"),
            "frequency of the paper trajectory; pi/5 reads the printed t/5pi as (t/5) pi, 1/(5 pi) is the other reading"),
    );
    v.extend(per_joint("threshold", vr::THRESHOLD, |n, r, i| {
        real_parameter(n, r, DEFAULT_THRESHOLD[i - 1], Some("rad/s2"),
            format!("threshold H_th on |residual[{i}]| (detection = acceleration); from a fault-free run with a margin"))
        .tunable()
    }));
    v.extend(per_joint("torque_threshold", vr::TORQUE_THRESHOLD, |n, r, i| {
        real_parameter(n, r, DEFAULT_TORQUE_THRESHOLD[i - 1], Some("N.m"),
            format!("threshold on |fault_estimate[{i}]| (detection = torque) at steps up to 1 ms, times h / 1 ms at longer steps h; from a fault-free run with a margin"))
        .tunable()
    }));
    for (k, g) in GAINS.iter().enumerate() {
        let p = real_parameter(
            g.name,
            vr::FIRST_GAIN + k as u32,
            g.default,
            g.unit,
            g.description,
        );
        v.push(if TUNABLE_GAINS.contains(&g.name) {
            p.tunable()
        } else {
            p
        });
    }
    with_parameter_dependencies(v)
}

/// Adds to each output the parameters it depends on directly (the inputs are
/// declared with the output). One control update computes every output, from the
/// whole configuration; which parameters matter depends on the structural choices
/// (the gains of a law not selected move nothing), so each output names every
/// parameter that can move it for some choice: the detection parameters only the
/// flags, the error only the reference (and whether a held measurement is
/// predicted, which decides the sample it reports).
fn with_parameter_dependencies(mut v: Vec<Variable>) -> Vec<Variable> {
    let parameters: Vec<String> = v
        .iter()
        .filter(|x| x.causality == fmi2_export::Causality::Parameter)
        .map(|x| x.name.clone())
        .collect();
    let detection_only = |name: &str| {
        DETECTION_PARAMETERS.contains(&name)
            || name.starts_with("threshold[")
            || name.starts_with("torque_threshold[")
    };
    for x in v
        .iter_mut()
        .filter(|x| x.causality == fmi2_export::Causality::Output)
    {
        // The flags and the thresholds they are compared with depend on the detection's
        // parameters; the torque, residual and sliding variable do not.
        let flags =
            x.name.starts_with("fault_detected[") || x.name.starts_with("detection_threshold[");
        let error = x.name.starts_with("error[");
        let deps = x.dependencies.get_or_insert_with(Vec::new);
        for p in &parameters {
            let moves = if error {
                matches!(
                    p.as_str(),
                    "reference" | "omega" | "predict_held_measurement"
                )
            } else {
                flags || !detection_only(p)
            };
            if moves {
                deps.push(p.clone());
            }
        }
    }
    v
}

/// The value of the gain named `name`.
fn gain_value(values: &Values, name: &str) -> f64 {
    let k = GAINS
        .iter()
        .position(|g| g.name == name)
        .expect("gain names are constants of this file");
    values.real(vr::FIRST_GAIN + k as u32)
}

/// [`configuration`], with a warning when the super-twisting gains miss the gain rule
/// (42) (legal, but finite-time convergence is no longer guaranteed).
fn checked_configuration(values: &Values, log: &Logger) -> Result<ControllerConfig, ModelError> {
    let config = configuration(values)?;
    if let ReachingLaw::SuperTwisting { k1, k2 } = config.reaching {
        let eps = gain_value(values, "epsilon_bar");
        if !ftc::super_twisting_gains_ok(k1, k2, eps) {
            log.log(
                fmi2_export::Category::StatusWarning,
                &format!(
                    "K1 = {k1}, K2 = {k2} do not satisfy the gain rule (42) for epsilon_bar = {eps}"
                ),
            );
        }
    }
    Ok(config)
}

/// The controller configuration the parameters describe.
pub fn configuration(values: &Values) -> Result<ControllerConfig, ModelError> {
    let g = |name| gain_value(values, name);
    for name in ["eta", "epsilon_bar", "pftc_gain", "q_resolution"] {
        if !(g(name) >= 0.0 && g(name).is_finite()) {
            return Err(ModelError::error(format!(
                "invalid parameter {name}: must be finite and >= 0, got {}",
                g(name)
            )));
        }
    }
    let law = match item(&CONTROLLERS, values.integer(vr::CONTROLLER)) {
        "CTC" => Law::Ctc {
            kp: g("Kp"),
            kv: g("Kv"),
        },
        "PFTC" => Law::Pftc,
        _ => Law::Aftc,
    };
    let surface = match item(&SURFACES, values.integer(vr::SURFACE)) {
        "NTSM" => Surface::Ntsm {
            k: g("ntsm_k"),
            a: g("ntsm_a"),
        },
        "FTSM" => Surface::Ftsm {
            k1: g("ftsm_k1"),
            a1: g("ftsm_a1"),
            k2: g("ftsm_k2"),
            a2: g("ftsm_a2"),
        },
        _ => Surface::Nftsm {
            sigma1: g("sigma1"),
            sigma2: g("sigma2"),
            phi: g("phi"),
            l: g("l"),
            p: g("p"),
        },
    };
    let reaching = match item(&REACHING_LAWS, values.integer(vr::REACHING)) {
        "sign" => ReachingLaw::Sign {
            gain: if law == Law::Pftc {
                g("pftc_gain")
            } else {
                g("eta") + g("epsilon_bar")
            },
        },
        "continuous" => ReachingLaw::Continuous {
            k1: g("k1"),
            k2: g("k2"),
            nu: g("nu"),
        },
        "sigmoid" => ReachingLaw::Sigmoid {
            gain: g("sigmoid_gain"),
            b: g("b"),
        },
        _ => ReachingLaw::SuperTwisting {
            k1: g("K1"),
            k2: g("K2"),
        },
    };
    let velocity = match item(&VELOCITY_SOURCES, values.integer(vr::VELOCITY_SOURCE)) {
        "measured" => VelocitySource::Measured,
        "backwardDifference" => VelocitySource::BackwardDifference,
        _ => VelocitySource::Soed(Soed {
            lambda1: g("lambda1"),
            lambda2: g("lambda2"),
            lambda3: g("lambda3"),
            discretization: match item(
                &SOED_DISCRETIZATIONS,
                values.integer(vr::SOED_DISCRETIZATION),
            ) {
                "euler" => SoedDiscretization::Euler,
                _ => SoedDiscretization::Taylor,
            },
            acceleration: match item(&SOED_ACCELERATIONS, values.integer(vr::SOED_ACCELERATION)) {
                "z2" => SoedAcceleration::Z2,
                _ => SoedAcceleration::V1,
            },
        }),
    };
    let detection = match item(&DETECTIONS, values.integer(vr::DETECTION)) {
        "acceleration" => Detection::Acceleration(values.real3(vr::THRESHOLD)),
        "torque" => Detection::Torque(values.real3(vr::TORQUE_THRESHOLD)),
        _ => Detection::Adaptive {
            torque: values.real3(vr::TORQUE_THRESHOLD),
            widening: g("threshold_widening"),
            resolution: g("q_resolution"),
            filter_time: g("detection_filter_time"),
        },
    };
    let config = ControllerConfig {
        law,
        surface,
        reaching,
        velocity,
        filter_time: g("filter_time"),
        detection,
        detection_hysteresis: g("detection_hysteresis"),
    };
    config
        .validate()
        .map_err(|e| ModelError::error(e.to_string()))?;
    Ok(config)
}

/// The nominal model: the plant's rigid-body model without uncertainty and faults,
/// from the physics crate itself.
fn nominal(q: &Vec3, qd: &Vec3) -> (ftc::Mat3, Vec3) {
    let rb = puma560::rigid_body(q, qd);
    (rb.m, rb.v + rb.g)
}

/// One control update: when, from which measurement (as set), the controller state it
/// leads to and its outputs.
#[derive(Clone, Copy, Debug)]
struct Sample {
    time: f64,
    measurement: Measurement,
    state: ControllerState,
    output: ControlOutput,
}

#[derive(Clone, Debug)]
pub struct AftcFmu {
    controller: Option<Controller>,
    external_reference: bool,
    omega: f64,
    predict_held_measurement: bool,
    /// The last committed sample, `None` before the first step; its time is the
    /// communication point of the step that committed it. Its flags log changes once;
    /// its diagnosis is what a read of a predicted sample reports.
    committed: Option<Sample>,
    /// The update of the current inputs, committed by the next step; its time is the
    /// FMU's time it was computed at (which may differ by a few ulps from the
    /// communication point the master passes to the step).
    pending: Sample,
    /// Whether `pending` was computed from a predicted position (the inputs held the
    /// last sample's); the step then recomputes it from the inputs as set.
    pending_predicted: bool,
}

const DOCUMENTATION: &str = include_str!("aftc.html");

impl AftcFmu {
    /// One control update at `time` from the committed sample with measurement `meas`.
    fn update(
        &self,
        time: f64,
        values: &Values,
        meas: &Measurement,
    ) -> Result<(ControlOutput, ControllerState), ModelError> {
        let controller = self
            .controller
            .as_ref()
            .ok_or_else(|| ModelError::error("not initialized"))?;
        let reference = if self.external_reference {
            Reference {
                q: vec3(values, vr::Q_REF),
                qd: vec3(values, vr::QD_REF),
                qdd: vec3(values, vr::QDD_REF),
            }
        } else {
            paper_reference(self.omega, time)
        };
        let (state, dt) = match &self.committed {
            Some(c) => (c.state, time - c.time),
            None => (ControllerState::new(), 0.0),
        };
        controller
            .update(&nominal, &state, meas, &reference, dt)
            .map_err(|e| match e {
                ControlError::SurfaceSingular { joint } => ModelError::discard(format!(
                    "t = {time} s: the FTSM equivalent control is singular at joint {} (e = 0 with de/dt != 0); use NTSM or NFTSM",
                    joint + 1
                )),
                ControlError::NonFinite { what } => ModelError::discard(format!(
                    "t = {time} s: the control update produced a non-finite {what}; no torque is returned"
                )),
            })
    }
}

impl Model for AftcFmu {
    /// A control update divides by the time since the last sample, twice for an
    /// acceleration (backward differences, the TDE), and raises the results to the
    /// surface's powers: below a nanosecond (a 1 GHz sampling rate, far beyond any
    /// robot's) the rounding noise of the positions alone becomes accelerations of
    /// 1e2 rad/s2 and more, and at 1e-150 s and less the differences overflow, which
    /// would leave no output computable after an accepted step.
    const MIN_STEP: f64 = 1e-9;

    fn definition() -> ModelDefinition {
        ModelDefinition {
            model_identifier: "Aftc",
            model_name: "Aftc",
            description: "NFTSM fault tolerant controller with super-twisting reaching law and TDE fault diagnosis, with the CTC and PFTC baselines (Van, Ge, Ren)",
            author: crate::AUTHOR,
            version: env!("CARGO_PKG_VERSION"),
            copyright: crate::COPYRIGHT,
            license: crate::LICENSE,
            default_experiment: Some((0.0, 30.0, 1e-3)),
            units: units(),
            enumerations: enumeration_types(),
            variables: variables(),
            documentation_html: DOCUMENTATION.to_string(),
        }
    }

    fn new() -> Self {
        AftcFmu {
            controller: None,
            external_reference: false,
            omega: std::f64::consts::PI / 5.0,
            predict_held_measurement: true,
            committed: None,
            pending: Sample {
                time: 0.0,
                measurement: Measurement {
                    q: Vec3::zeros(),
                    qd: Vec3::zeros(),
                },
                state: ControllerState::new(),
                output: ControlOutput::default(),
            },
            pending_predicted: false,
        }
    }

    fn initialize(&mut self, _start: f64, values: &Values, log: &Logger) -> Result<(), ModelError> {
        let config = checked_configuration(values, log)?;
        *self = AftcFmu::new();
        self.controller = Some(Controller { config });
        self.external_reference = item(&REFERENCES, values.integer(vr::REFERENCE)) == "external";
        self.omega = values.real(vr::OMEGA);
        self.predict_held_measurement = values.boolean(vr::PREDICT_HELD_MEASUREMENT);
        if log.is_enabled(fmi2_export::Category::Events) {
            log.event(&format!("initialized: {config:?}"));
        }
        Ok(())
    }

    /// Retuned gains and thresholds: the next control update (the one at the current
    /// communication point) uses them; the controller's state (differentiator, TDE
    /// memory, super-twisting integral, flags) carries on.
    fn tune(&mut self, time: f64, values: &Values, log: &Logger) -> Result<(), ModelError> {
        let config = checked_configuration(values, log)?;
        if log.is_enabled(fmi2_export::Category::Events) {
            log.event(&format!("t = {time} s: tuned: {config:?}"));
        }
        self.controller = Some(Controller { config });
        Ok(())
    }

    /// One group: a control update computes every output.
    fn calculate_outputs(
        &mut self,
        _group: usize,
        time: f64,
        values: &mut Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        let measured = Measurement {
            q: vec3(values, vr::Q),
            qd: vec3(values, vr::QD),
        };
        // A position identical to the last sample's carries no news: a moving arm's angle
        // changes every sample. A Jacobi master reads the command at t_k before it sets
        // q(t_k); computed from q(t_(k-1)) as is, the differentiator would see the arm
        // stop for a sample.
        let held = self.committed.as_ref().filter(|c| {
            self.predict_held_measurement && time > c.time && c.measurement.q == measured.q
        });
        let meas = match held {
            Some(c) => Measurement {
                q: c.state.predicted_position(&measured, time - c.time),
                qd: measured.qd,
            },
            None => measured,
        };
        let (output, state) = self.update(time, values, &meas)?;
        set_vec3(values, vr::TAU, &output.tau);
        // The command of a predicted sample bridges the missing measurement; the
        // diagnosis stays the one of the last measured sample, the differentiator's
        // prediction being no evidence of a fault.
        let diagnosis = held.map_or(&output, |c| &c.output);
        set_vec3(values, vr::RESIDUAL, &diagnosis.residual);
        set_vec3(values, vr::FAULT_ESTIMATE, &diagnosis.fault_estimate);
        set_vec3(values, vr::ERROR, &diagnosis.error);
        set_vec3(values, vr::SLIDING, &diagnosis.sliding);
        set_vec3(values, vr::DETECTION_THRESHOLD, &diagnosis.threshold);
        for (r, d) in vr::FAULT_DETECTED.iter().zip(diagnosis.fault_detected) {
            values.set_boolean(*r, d);
        }
        self.pending_predicted = held.is_some();
        self.pending = Sample {
            time,
            measurement: measured,
            state,
            output,
        };
        Ok(())
    }

    fn do_step(
        &mut self,
        time: f64,
        _step: f64,
        values: &Values,
        log: &Logger,
    ) -> Result<(), ModelError> {
        // The state advances on the measurement as set, never on a prediction: a master
        // that never sets q must not have the controller coast on its own estimate.
        if self.pending_predicted {
            let p = self.pending;
            let (output, state) = self.update(p.time, values, &p.measurement)?;
            self.pending = Sample { output, state, ..p };
            self.pending_predicted = false;
        }
        // The message is formatted only when the category is on: fmi2DoStep does not
        // allocate when a flag changes with logging off.
        let events = log.is_enabled(fmi2_export::Category::Events);
        let before = self
            .committed
            .as_ref()
            .map_or([false; 3], |c| c.output.fault_detected);
        let now = self.pending.output.fault_detected;
        for (i, (now, before)) in now.into_iter().zip(before).enumerate() {
            if events && now != before {
                let what = if now {
                    "detected"
                } else {
                    "no longer detected"
                };
                log.event(&format!("t = {time} s: fault on actuator {} {what}", i + 1));
            }
        }
        self.committed = Some(Sample {
            time,
            ..self.pending
        });
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        w.bool(self.committed.is_some());
        write_sample(&mut w, self.committed.as_ref().unwrap_or(&self.pending));
        write_sample(&mut w, &self.pending);
        w.bool(self.pending_predicted);
    }

    fn load_state(&mut self, input: &mut Reader<'_>) -> Result<(), String> {
        let has_committed = input.bool()?;
        let committed = read_sample(input)?;
        self.committed = has_committed.then_some(committed);
        self.pending = read_sample(input)?;
        self.pending_predicted = input.bool()?;
        Ok(())
    }
}

fn write_sample(w: &mut Writer<'_>, s: &Sample) {
    w.f64(s.time);
    write_vec(w, &s.measurement.q);
    write_vec(w, &s.measurement.qd);
    write_state(w, &s.state);
    write_output(w, &s.output);
}

fn read_sample(r: &mut Reader<'_>) -> Result<Sample, String> {
    Ok(Sample {
        time: finite_time(r.f64()?)?,
        measurement: Measurement {
            q: read_vec(r)?,
            qd: read_vec(r)?,
        },
        state: read_state(r)?,
        output: read_output(r)?,
    })
}

fn finite_time(t: f64) -> Result<f64, String> {
    if t.is_finite() {
        Ok(t)
    } else {
        Err(format!(
            "the controller state holds a non-finite sample time {t}"
        ))
    }
}

fn write_output(w: &mut Writer<'_>, o: &ControlOutput) {
    for v in [
        &o.tau,
        &o.residual,
        &o.fault_estimate,
        &o.error,
        &o.sliding,
        &o.velocity,
        &o.acceleration,
        &o.threshold,
    ] {
        write_vec(w, v);
    }
    for d in o.fault_detected {
        w.bool(d);
    }
}

fn read_output(r: &mut Reader<'_>) -> Result<ControlOutput, String> {
    let mut o = ControlOutput {
        tau: read_vec(r)?,
        residual: read_vec(r)?,
        fault_estimate: read_vec(r)?,
        error: read_vec(r)?,
        sliding: read_vec(r)?,
        velocity: read_vec(r)?,
        acceleration: read_vec(r)?,
        threshold: read_vec(r)?,
        ..ControlOutput::default()
    };
    for d in o.fault_detected.iter_mut() {
        *d = r.bool()?;
    }
    Ok(o)
}

fn write_vec(w: &mut Writer<'_>, v: &Vec3) {
    w.f64s(v.as_slice());
}

fn read_vec(r: &mut Reader<'_>) -> Result<Vec3, String> {
    let mut x = [0.0; 3];
    r.f64_into(&mut x)?;
    if x.iter().any(|v| !v.is_finite()) {
        return Err("the controller state holds a non-finite value".into());
    }
    Ok(Vec3::from(x))
}

fn write_state(w: &mut Writer<'_>, s: &ControllerState) {
    match &s.estimator {
        None => w.u8(0),
        Some(EstimatorState::Measured { qd_prev }) => {
            w.u8(1);
            write_vec(w, qd_prev);
        }
        Some(EstimatorState::BackwardDifference { history, dt_prev }) => {
            w.u8(2);
            write_vec(w, &history.q1);
            write_vec(w, &history.q2);
            w.f64(*dt_prev);
        }
        Some(EstimatorState::SoedStart(z)) => {
            w.u8(4);
            write_vec(w, &z.z0);
            write_vec(w, &z.z1);
            write_vec(w, &z.z2);
        }
        Some(EstimatorState::Soed(z)) => {
            w.u8(3);
            write_vec(w, &z.z0);
            write_vec(w, &z.z1);
            write_vec(w, &z.z2);
        }
    }
    write_vec(w, &s.z);
    write_vec(w, &s.s_prev);
    w.bool(s.tde.is_some());
    let tde = s.tde.unwrap_or(TdeMemory {
        f: Vec3::zeros(),
        minv_u: Vec3::zeros(),
    });
    write_vec(w, &tde.f);
    write_vec(w, &tde.minv_u);
    write_vec(w, &s.hbar);
    for d in s.fault_detected {
        w.bool(d);
    }
    w.f64(s.dt_prev);
    write_vec(w, &s.soed_rates.v0);
    write_vec(w, &s.soed_rates.v1);
    write_vec(w, &s.soed_rates.w);
    w.bool(s.soed_rates.taylor);
    write_vec(w, &s.widening);
    write_vec(w, &s.q_prev);
    write_vec(w, &s.detection_residual);
    write_vec(w, &s.prior_bound);
}

fn read_soed(r: &mut Reader<'_>) -> Result<SoedState, String> {
    Ok(SoedState {
        z0: read_vec(r)?,
        z1: read_vec(r)?,
        z2: read_vec(r)?,
    })
}

fn read_state(r: &mut Reader<'_>) -> Result<ControllerState, String> {
    let estimator = match r.u8()? {
        0 => None,
        1 => Some(EstimatorState::Measured {
            qd_prev: read_vec(r)?,
        }),
        2 => Some(EstimatorState::BackwardDifference {
            history: BackwardDifferenceState {
                q1: read_vec(r)?,
                q2: read_vec(r)?,
            },
            dt_prev: r.f64()?,
        }),
        3 => Some(EstimatorState::Soed(read_soed(r)?)),
        4 => Some(EstimatorState::SoedStart(read_soed(r)?)),
        x => return Err(format!("unknown estimator tag {x}")),
    };
    let z = read_vec(r)?;
    let s_prev = read_vec(r)?;
    let has_tde = r.bool()?;
    let f = read_vec(r)?;
    let minv_u = read_vec(r)?;
    let hbar = read_vec(r)?;
    let mut fault_detected = [false; 3];
    for d in fault_detected.iter_mut() {
        *d = r.bool()?;
    }
    let dt_prev = r.f64()?;
    if !(dt_prev.is_finite() && dt_prev >= 0.0) {
        return Err(format!(
            "the controller state holds an invalid sampling interval {dt_prev}"
        ));
    }
    let soed_rates = ftc::SoedRates {
        v0: read_vec(r)?,
        v1: read_vec(r)?,
        w: read_vec(r)?,
        taylor: r.bool()?,
    };
    let widening = read_vec(r)?;
    let q_prev = read_vec(r)?;
    let detection_residual = read_vec(r)?;
    let prior_bound = read_vec(r)?;
    Ok(ControllerState {
        estimator,
        z,
        s_prev,
        tde: has_tde.then_some(TdeMemory { f, minv_u }),
        hbar,
        fault_detected,
        dt_prev,
        soed_rates,
        widening,
        q_prev,
        detection_residual,
        prior_bound,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_export::Description;

    #[test]
    fn definition_is_valid_and_follows_the_interface() {
        let d = Description::new(AftcFmu::definition()).expect("valid definition");
        for name in [
            "q[1]",
            "qd[3]",
            "q_ref[2]",
            "qd_ref[1]",
            "qdd_ref[3]",
            "tau[1]",
            "residual[2]",
            "fault_estimate[3]",
            "fault_detected[1]",
            "error[2]",
            "sliding[3]",
            "controller",
            "surface",
            "reaching",
            "velocity_source",
            "reference",
            "omega",
            "detection",
            "threshold[1]",
            "torque_threshold[3]",
            "sigma1",
            "K1",
            "lambda1",
            "filter_time",
            "Kp",
            "Kv",
            "eta",
            "epsilon_bar",
        ] {
            assert!(d.by_name(name).is_some(), "{name} missing");
        }
    }

    #[test]
    fn default_soed_gains_are_levant_gains_for_the_documented_bound() {
        let s = Soed::levant(SOED_C);
        let g = |n: &str| GAINS.iter().find(|g| g.name == n).unwrap().default;
        assert!((g("lambda1") - s.lambda1).abs() < 0.05);
        assert!((g("lambda2") - s.lambda2).abs() < 0.05);
        assert!((g("lambda3") - s.lambda3).abs() < 1e-9);
    }

    #[test]
    fn default_parameters_form_a_valid_configuration() {
        let d = Description::new(AftcFmu::definition()).unwrap();
        let c = configuration(&d.start_values).expect("defaults valid");
        assert_eq!(c.law, Law::Aftc);
        assert!(matches!(c.surface, Surface::Nftsm { .. }));
        assert!(matches!(c.reaching, ReachingLaw::SuperTwisting { .. }));
        assert!(matches!(c.velocity, VelocitySource::Soed(_)));
    }
}
