//! Aftc.fmu's variables and enumerations, each declared once.

use fmi_model::{vars, AnyVar, Boolean, Causality, Real, Variable};

/// The FMI enumerations of the controller's parameters (the control crate has its
/// own types, with data; [`super::configuration`] maps one onto the other).
pub mod items {
    fmi_model::enumeration! {
        /// `controller`.
        pub enum Controller: "Controller", "control law" {
            Ctc = "CTC", "computed-torque control (51), the baseline";
            Pftc = "PFTC", "passive fault tolerant control (16)-(18): equivalent control plus reaching law";
            Aftc = "AFTC", "active fault tolerant control (35)-(37): with time delay estimation of uncertainty and faults";
        }
        /// `surface`.
        pub enum Surface: "Surface", "sliding surface" {
            Ntsm = "NTSM", "nonsingular terminal sliding mode (10b)";
            Ftsm = "FTSM", "fast terminal sliding mode (11); singular when e = 0 with de/dt != 0";
            Nftsm = "NFTSM", "nonsingular fast terminal sliding mode (12)";
        }
        /// `reaching`.
        pub enum ReachingLaw: "ReachingLaw", "reaching law" {
            Sign = "sign", "discontinuous sign law (18)/(37)";
            Continuous = "continuous", "continuous law (39)";
            Sigmoid = "sigmoid", "sigmoid law (40)";
            SuperTwisting = "superTwisting", "super-twisting law (41)";
        }
        /// `velocity_source`.
        pub enum VelocitySource: "VelocitySource", "source of velocity and acceleration" {
            Measured = "measured", "velocity input qd; acceleration by its backward difference";
            BackwardDifference = "backwardDifference", "backward differences (43), (44) of q";
            Soed = "SOED", "second-order exact (Levant) differentiator (45) of q";
        }
        /// `soed_discretization`.
        pub enum SoedDiscretization: "SoedDiscretization", "how the SOED (45) is stepped over a sampling interval" {
            Euler = "euler", "explicit Euler step of (45), as written";
            Taylor = "taylor", "Euler plus the second-order term dt^2/2 z2 in z0 (Livne and Levant); default";
        }
        /// `soed_acceleration`.
        pub enum SoedAcceleration: "SoedAcceleration", "which SOED estimate is the acceleration the TDE uses" {
            Z2 = "z2", "z2 of (45), as written";
            V1 = "v1", "v1 = dz1/dt of (45): the same limit, one integration less lag; default";
        }
        /// `reference`.
        pub enum Reference: "Reference", "reference trajectory" {
            Paper = "paper", "the section V trajectory with frequency omega";
            External = "external", "the q_ref, qd_ref, qdd_ref inputs";
        }
        /// `detection`.
        pub enum Detection: "Detection", "fault detection test" {
            Torque = "torque", "compare |fault_estimate[i]|, the motion residual (the torque the measured angles need minus the commands applied, no differentiator), with torque_threshold[i], widened after the start by the differentiator's prior mismatch (see documentation)";
            Acceleration = "acceleration", "the paper's (30): compare |residual[i]| with threshold[i]";
            Adaptive = "adaptive", "compare |fault_estimate[i]| (the residual filtered over detection_filter_time) with torque_threshold[i] widened by Levant's accuracy bounds for the step and q_resolution, by the held command change and after the start by the differentiator's prior mismatch (see documentation)";
        }
    }
}

/// Defaults of the SOED gains: Levant's λ1 = 3 C^(1/3), λ2 = 1.5 C^(1/2), λ3 = 1.1 C for
/// a bound C on |q'''|, chosen so that an abrupt fault's acceleration step is followed
/// within a few milliseconds (the printed λ = 5 is too slow at 1 ms, see the tests).
pub const SOED_C: f64 = 2000.0;

/// Default of `detection_filter_time` (used only with `detection = adaptive`).
pub const DEFAULT_DETECTION_FILTER_TIME: f64 = 0.05;

/// Default of `threshold_widening` (used only with `detection = adaptive`).
pub const DEFAULT_THRESHOLD_WIDENING: f64 = 0.3;

/// Default detection thresholds; chosen from the healthy residual of a fault-free
/// closed-loop run (the paper's Fig. 2) with a margin; the test `thresholds` records it.
pub const DEFAULT_TORQUE_THRESHOLD: [f64; 3] = [3.0, 5.0, 5.0];
pub const DEFAULT_THRESHOLD: [f64; 3] = [2.0, 2.0, 5.0];

fmi_model::model_variables! {
    /// The variables of Aftc.fmu, in the order of its model description.
    ///
    /// The outputs name the inputs they depend on directly (structurally, for every
    /// setting); [`with_parameter_dependencies`] adds the parameters. The error and
    /// the sliding variable of joint i are computed from joint i only (diagonal gains,
    /// per-joint differentiators), the residual too (with the TDE memory of the last
    /// sample); the command and the torque-space residual mix the joints through
    /// M(q). Every diagnosis output also depends on all angles: a read while q holds
    /// the last sample's value reports that sample's diagnosis
    /// (`predict_held_measurement`), any change of q a new one.
    ///
    /// The gains are fixed or tunable (a master may retune them during a run,
    /// effective from the current communication point). The surface exponents (l, p,
    /// phi, ntsm_a, ftsm_a1, ftsm_a2) stay fixed: they choose the shape of the surface
    /// (with l and p odd, 1 < l/p < 2 and phi > l/p checked together), and the sliding
    /// variable's memory (the super-twisting integral, the previous s) would belong to
    /// another surface after a change. `nu` is the reaching law's exponent but only
    /// shapes how strongly |s| is pushed, so it is tuned like a gain. Defaults: section
    /// V of the paper, or the documented choices where it gives none.
    pub struct AftcVariables {
        q[3]: Real = input(0.0).unit("rad").describe("measured angle of joint {i}"),
        qd[3]: Real = input(0.0).unit("rad/s")
            .describe("measured velocity (used only when velocity_source = measured) of joint {i}"),
        q_ref[3]: Real = input(0.0).unit("rad")
            .describe("reference angle (used only when reference = external) of joint {i}"),
        qd_ref[3]: Real = input(0.0).unit("rad/s")
            .describe("reference velocity (used only when reference = external) of joint {i}"),
        qdd_ref[3]: Real = input(0.0).unit("rad/s2")
            .describe("reference acceleration (used only when reference = external) of joint {i}"),
        tau[3]: Real = output(0).depends_on(|_| vars![V.q, V.qd, V.q_ref, V.qd_ref, V.qdd_ref]).unit("N.m")
            .describe("torque command for the coming step, computed from the current inputs of joint {i}"),
        residual[3]: Real = output(0).depends_on(|i| vars![V.q, V.qd[i - 1]]).unit("rad/s2")
            .describe("filtered TDE residual H (estimate of uncertainty plus fault, as an acceleration) of joint {i}"),
        fault_estimate[3]: Real = output(0).depends_on(|_| vars![V.q, V.qd]).unit("N.m")
            .describe("estimated actuator fault plus uncertainty of joint {i} as a torque, the residual the detection test reads: detection = torque (default) with q_resolution = 0 the motion residual M(q) a + V + G - mean command (a the second difference of the angles over the true intervals, filtered with filter_time); torque with q_resolution > 0 M(q) H, H the quantized TDE's residual; adaptive M(q) r, r the TDE residual filtered with detection_filter_time; acceleration (which tests residual) M(q) H"),
        fault_detected[3]: Boolean = output(0).depends_on(|_| vars![V.q, V.qd])
            .describe("actuator {i} is faulty: its residual is beyond its threshold (see detection)"),
        // Widened by |M(q)| (all angles) and, for the adaptive test, by joint i's
        // command change (its velocity and reference).
        detection_threshold[3] @ 80: Real = output(0)
            .depends_on(|i| vars![V.q, V.qd[i - 1], V.q_ref[i - 1], V.qd_ref[i - 1], V.qdd_ref[i - 1]])
            .describe("the threshold |fault_estimate| (|residual| for detection = acceleration) is compared with at this sample, in the test's unit (N.m or rad/s2); a raised flag stays while the residual averaged since it was raised is above (1 - detection_hysteresis) x this of joint {i}"),
        error[3]: Real = output(0).depends_on(|i| vars![V.q, V.q_ref[i - 1]]).unit("rad")
            .describe("tracking error e = q - q_ref of joint {i}"),
        sliding[3]: Real = output(0).depends_on(|i| vars![V.q, V.qd[i - 1], V.q_ref[i - 1], V.qd_ref[i - 1]])
            .describe("sliding variable s of joint {i}"),
        controller: items::Controller = parameter(items::Controller::Aftc)
            .describe("control law: CTC, PFTC or AFTC"),
        surface: items::Surface = parameter(items::Surface::Nftsm)
            .describe("sliding surface: NTSM, FTSM or NFTSM"),
        reaching: items::ReachingLaw = parameter(items::ReachingLaw::SuperTwisting)
            .describe("reaching law: sign, continuous, sigmoid or superTwisting"),
        velocity_source: items::VelocitySource = parameter(items::VelocitySource::Soed)
            .describe("velocity and acceleration: measured, backwardDifference or SOED"),
        soed_discretization @ 6: items::SoedDiscretization = parameter(items::SoedDiscretization::Taylor)
            .describe("SOED step: euler ((45) as written) or taylor (default; see documentation)"),
        soed_acceleration @ 7: items::SoedAcceleration = parameter(items::SoedAcceleration::V1)
            .describe("SOED acceleration estimate used by the TDE: z2 ((45) as written) or v1 (default; see documentation)"),
        predict_held_measurement: Boolean = parameter(true)
            .describe("outputs read at a new communication point while q still holds the last sample's value (a Jacobi master reads before it sets) are computed from the controller's prediction of q; the step always uses q as set"),
        reference: items::Reference = parameter(items::Reference::Paper)
            .describe("reference trajectory: paper or external"),
        detection: items::Detection = parameter(items::Detection::Torque)
            .describe("fault detection test: torque (default, fixed thresholds), adaptive (widened where the command changes fast) or acceleration (the paper's (30))"),
        omega: Real = parameter(std::f64::consts::PI / 5.0).unit("rad/s")
            .describe("frequency of the paper trajectory; pi/5 reads the printed t/5pi as (t/5) pi, 1/(5 pi) is the other reading"),
        threshold[3]: Real = parameter_each(&DEFAULT_THRESHOLD).tunable().unit("rad/s2")
            .describe("threshold H_th on |residual[{i}]| (detection = acceleration); from a fault-free run with a margin"),
        torque_threshold[3]: Real = parameter_each(&DEFAULT_TORQUE_THRESHOLD).tunable().unit("N.m")
            .describe("threshold on |fault_estimate[{i}]| (detection = torque and adaptive), at any step; from fault-free runs with a margin"),
        l: Real = parameter(9.0).describe("NFTSM exponent numerator l (odd, 1 < l/p < 2); section V: 9"),
        p: Real = parameter(7.0).describe("NFTSM exponent denominator p (odd); section V: 7"),
        phi: Real = parameter(1.5).describe("NFTSM exponent phi (> l/p); section V: 1.5"),
        sigma1: Real = parameter(0.8).tunable().describe("NFTSM gain sigma1 (times identity); section V: 0.8"),
        sigma2: Real = parameter(1.0).tunable().describe("NFTSM gain sigma2 (times identity); section V: 1"),
        ntsm_k: Real = parameter(1.0).tunable()
            .describe("NTSM gain k of (10b); not in the paper: 1, so that NTSM is NFTSM without its sigma1 term"),
        ntsm_a: Real = parameter(9.0 / 7.0)
            .describe("NTSM exponent a of (10b), 1 < a < 2; not in the paper: l/p = 9/7"),
        ftsm_k1: Real = parameter(1.0).tunable().describe("FTSM gain k1 of (11); not in the paper: 1"),
        ftsm_a1: Real = parameter(1.0).describe("FTSM exponent a1 of (11), >= 1; not in the paper: 1"),
        ftsm_k2: Real = parameter(1.0).tunable().describe("FTSM gain k2 of (11); not in the paper: 1"),
        ftsm_a2: Real = parameter(7.0 / 9.0)
            .describe("FTSM exponent a2 of (11), 0 < a2 < 1; not in the paper: p/l = 7/9"),
        k1: Real = parameter(7.0).tunable().describe("continuous reaching law (39) gain k1; section V: 7"),
        k2: Real = parameter(7.0).tunable().describe("continuous reaching law (39) gain k2; section V: 7"),
        nu: Real = parameter(0.5).tunable()
            .describe("continuous reaching law (39) exponent nu, 0 < nu < 1; not in the paper: 0.5"),
        K1: Real = parameter(5.0).tunable().describe("super-twisting gain K1 of (41); section V: 5"),
        K2: Real = parameter(6.0).tunable().describe("super-twisting gain K2 of (41); section V: 6"),
        eta: Real = parameter(0.1).tunable()
            .describe("eta of the AFTC sign law gain eta + epsilon_bar (37); not in the paper: 0.1"),
        epsilon_bar: Real = parameter(0.3).tunable()
            .describe("bound epsilon_bar of the TDE error; not in the paper: 0.3, so that K1 = 5, K2 = 6 satisfy the gain rule (42)"),
        pftc_gain: Real = parameter(6.0).tunable()
            .describe("PFTC sign law gain delta + eta of (18), a bound of the uncertainty plus fault; not in the paper: 6"),
        sigmoid_gain: Real = parameter(6.0).tunable()
            .describe("sigmoid reaching law (40) gain; section V: rho + eta = 6"),
        b: Real = parameter(1000.0).tunable().describe("sigmoid reaching law (40) slope b; section V: 1000"),
        Kp: Real = parameter(15.0).tunable().describe("CTC position gain Kp (times identity); section V: 15"),
        Kv: Real = parameter(10.0).tunable().describe("CTC velocity gain Kv (times identity); section V: 10"),
        lambda1: Real = parameter(37.8).tunable()
            .describe("SOED (45) gain lambda1; printed 5, default 3 C^(1/3) with C = 2000 rad/s3 (see documentation)"),
        lambda2: Real = parameter(67.08).tunable()
            .describe("SOED (45) gain lambda2; printed 5, default 1.5 C^(1/2) with C = 2000 rad/s3"),
        lambda3: Real = parameter(2200.0).tunable()
            .describe("SOED (45) gain lambda3; printed 5, default 1.1 C with C = 2000 rad/s3"),
        filter_time: Real = parameter(0.01).tunable().unit("s")
            .describe("time constant T_f of the residual low-pass filter (48), also the TDE's compensation; not in the paper: 10 ms (see documentation)"),
        detection_hysteresis: Real = parameter(0.2).tunable()
            .describe("a raised fault_detected[i] drops only when its residual, averaged over 5 filter times since it was raised, falls below (1 - detection_hysteresis) x its threshold, 0 <= h < 1; 0 is (30) as written (no memory); not in the paper: 0.2, so that the flag neither flickers while a fault's residual rises through the threshold nor drops with the loop's sample-to-sample chatter at long steps"),
        q_resolution: Real = parameter(0.0).unit("rad")
            .describe("quantum of the measured angles q (an encoder's 2 pi / counts), 0 = ideal angles, >= 0; set it equal to the plant's encoder_resolution; when > 0 the TDE residual is computed in integrated form from the angles, the thresholds widen by the quantum's bound and the differentiator's gains are tuned to the quantum (see documentation); also used by detection = adaptive"),
        threshold_widening: Real = parameter(DEFAULT_THRESHOLD_WIDENING)
            .describe("detection = adaptive: gain on the held change of the command without its TDE term plus the differentiator's disagreement with the chord velocity (see documentation); not in the paper"),
        detection_filter_time: Real = parameter(DEFAULT_DETECTION_FILTER_TIME).unit("s")
            .describe("detection = adaptive: time constant of the detection's own low-pass of the TDE residual (filter_time serves the control); at least one sampling interval; not in the paper (see documentation)"),
    }
}

/// The controller's handles.
pub const V: AftcVariables = AftcVariables::HANDLES;

/// Adds to each output the parameters it depends on directly (the inputs are
/// declared with the output). One control update computes every output, from the
/// whole configuration; which parameters matter depends on the structural choices
/// (the gains of a law not selected move nothing), so each output names every
/// parameter that can move it for some choice: the detection parameters only the
/// flags and the thresholds they are compared with, the error only the reference
/// (and whether a held measurement is predicted, which decides the sample it reports).
pub fn with_parameter_dependencies(mut v: Vec<Variable>) -> Vec<Variable> {
    let detection_only = vars![
        V.detection,
        V.detection_hysteresis,
        V.q_resolution,
        V.threshold_widening,
        V.detection_filter_time,
        V.threshold,
        V.torque_threshold,
    ];
    let moves_the_error = vars![V.reference, V.omega, V.predict_held_measurement];
    let flags = vars![V.fault_detected, V.detection_threshold];
    let errors = vars![V.error];
    let is = |list: &[AnyVar], x: &Variable| list.iter().any(|h| h.is(x));
    let parameters: Vec<(String, bool, bool)> = v
        .iter()
        .filter(|x| x.causality == Causality::Parameter)
        .map(|x| {
            (
                x.name.clone(),
                is(&detection_only, x),
                is(&moves_the_error, x),
            )
        })
        .collect();
    for x in v.iter_mut().filter(|x| x.causality == Causality::Output) {
        let (flag, error) = (is(&flags, x), is(&errors, x));
        let deps = x.dependencies.get_or_insert_with(Vec::new);
        for (name, detection, error_parameter) in &parameters {
            let moves = if error {
                *error_parameter
            } else {
                flag || !detection
            };
            if moves {
                deps.push(name.clone());
            }
        }
    }
    v
}
