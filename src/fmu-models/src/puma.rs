//! Puma560.fmu: the 3-DOF PUMA560 with the paper's uncertainties and actuator faults.

use crate::{element_names, joints, per_joint, real_parameter, set_vec3, units, vec3};
use fmi2_export::state::{Reader, Writer};
use fmi2_export::{
    ContinuousModel, EnumerationType, Logger, Model, ModelDefinition, ModelError, Start, Values,
    Variable,
};
use puma560::{ActuatorFault, FaultKind, FaultScenario, Plant, State, Vec3};

/// Value references: Reals.
pub mod vr {
    use crate::joints;
    pub const TAU: [u32; 3] = joints(0);
    pub const Q: [u32; 3] = joints(3);
    pub const QD: [u32; 3] = joints(6);
    pub const QDD: [u32; 3] = joints(9);
    pub const TAU_ACTUAL: [u32; 3] = joints(12);
    pub const Q0: [u32; 3] = joints(15);
    pub const QD0: [u32; 3] = joints(18);
    pub const FAULT_TIME: [u32; 3] = joints(21);
    pub const FAULT_VALUE: [u32; 3] = joints(24);
    pub const FAULT_RATE: [u32; 3] = joints(27);
    pub const ENCODER_RESOLUTION: u32 = 30;
    pub const MAX_STEP: u32 = 31;
    /// Integers (enumerations).
    pub const FAULT_SCENARIO: u32 = 0;
    pub const FAULT_KIND: [u32; 3] = super::joints(1);
    /// Booleans.
    pub const UNCERTAINTY: u32 = 0;
}

/// `fault_scenario` items, in the order of the interface (values 1, 2, ...).
pub const SCENARIOS: [(&str, &str); 5] = [
    ("none", "no actuator fault"),
    ("paper1", "fault 1 of the paper: a 12 N.m bias on actuator 1 from t = 10 s"),
    (
        "paper2",
        "fault 2 of the paper as printed: 20 q1^2 + 15 q2^2 + 25 cos q1 on actuator 2 from t = 10 s, +0.75 tau0_3 on actuator 3 from t = 20 s",
    ),
    ("custom", "the per-actuator faults fault[i].kind/time/value/rate"),
    (
        "paper2Loss",
        "fault 2 of the paper read as the 75 % loss the text describes: actuator 3 gets -0.75 tau0_3 from t = 20 s",
    ),
];

pub const FAULT_KINDS: [(&str, &str); 3] = [
    ("none", "healthy actuator"),
    ("bias", "additive fault: delta tau = value (N.m)"),
    (
        "gain",
        "multiplicative fault: delta tau = value * tau0 (-0.75 is a 75 % loss)",
    ),
];

/// The most RK4 substeps one fmi2DoStep may take (seconds of computing): a
/// step that needs more is refused with fmi2Error instead of hanging the importer.
pub const MAX_SUBSTEPS: usize = 10_000_000;

/// Default ψ of the custom faults: γ reaches 1 within nanoseconds, i.e. abrupt.
pub const ABRUPT_RATE: f64 = 1e9;

#[derive(Clone, Debug)]
pub struct Puma560Fmu {
    plant: Plant,
    state: State,
    max_step: f64,
    encoder_resolution: f64,
}

fn enum_value(items: &[(&str, &str)], name: &str) -> i32 {
    1 + items
        .iter()
        .position(|(n, _)| *n == name)
        .expect("item names are constants of this file") as i32
}

/// The output groups: what one computation produces ([`Model::calculate_outputs`]).
pub mod group {
    /// `q`, `qd`: read from the state (and the encoder), no dynamics.
    pub const STATE: u8 = 0;
    /// `qdd`, `tau_actual`: one forward dynamics solve for the torque input.
    pub const DYNAMICS: u8 = 1;
}

/// The names of the per-actuator fault parameters `fault[i].kind/time/value/rate`.
fn fault_parameters(i: usize) -> [String; 4] {
    ["kind", "time", "value", "rate"].map(|p| format!("fault[{i}].{p}"))
}

/// What each output depends on directly, at initialization and at a communication
/// point, for some setting of the others (the one source of the model description's
/// dependencies and of which groups a set makes stale).
fn dependencies(output: &str, i: usize) -> Vec<String> {
    let joint = |name: &str| format!("{name}[{i}]");
    let mut deps = match output {
        // The state: the initial state (quantized by the encoder), nothing of the torque.
        "q" => vec![joint("q0"), "encoder_resolution".to_string()],
        "qd" => vec![joint("qd0")],
        // M(q)^-1 (tau_actual - V - G - F - tau_d): every torque, the whole state, the
        // uncertainty and every actuator's fault.
        "qdd" => {
            let mut d = [
                element_names("tau"),
                element_names("q0"),
                element_names("qd0"),
            ]
            .concat();
            d.extend(["uncertainty".to_string(), "fault_scenario".to_string()]);
            for j in 1..=3 {
                d.extend(fault_parameters(j));
            }
            d
        }
        // tau0_i + gamma_i delta tau_i: its own torque and fault; delta tau_2 of
        // paper2 is 20 q1^2 + 15 q2^2 + 25 cos q1.
        _ => {
            let mut d = vec![joint("tau"), "fault_scenario".to_string()];
            d.extend(fault_parameters(i));
            if i == 2 {
                d.extend(["q0[1]".to_string(), "q0[2]".to_string()]);
            }
            d
        }
    };
    deps.sort();
    deps
}

fn variables() -> Vec<Variable> {
    let mut v = Vec::new();
    v.extend(per_joint("tau", vr::TAU, |n, r, i| {
        Variable::real(n, r)
            .input(Start::Real(0.0))
            .unit("N.m")
            .describe(format!("commanded torque tau0 of actuator {i}"))
    }));
    v.extend(per_joint("q", vr::Q, |n, r, i| {
        Variable::real(n, r)
            .output(dependencies("q", i))
            .in_group(group::STATE)
            .unit("rad")
            .display_unit("deg")
            .describe(format!(
                "angle of joint {i} (quantized to encoder_resolution when it is > 0)"
            ))
    }));
    v.extend(per_joint("qd", vr::QD, |n, r, i| {
        Variable::real(n, r)
            .output(dependencies("qd", i))
            .in_group(group::STATE)
            .unit("rad/s")
            .display_unit("deg/s")
            .describe(format!("velocity of joint {i}"))
    }));
    v.extend(per_joint("qdd", vr::QDD, |n, r, i| {
        Variable::real(n, r)
            .output(dependencies("qdd", i))
            .in_group(group::DYNAMICS)
            .unit("rad/s2")
            .describe(format!(
                "acceleration of joint {i} at the current time, state and torque input"
            ))
    }));
    v.extend(per_joint("tau_actual", vr::TAU_ACTUAL, |n, r, i| {
        Variable::real(n, r)
            .output(dependencies("tau_actual", i))
            .in_group(group::DYNAMICS)
            .unit("N.m")
            .describe(format!(
                "torque actuator {i} delivers: tau0 + gamma(t) delta tau (faults included)"
            ))
    }));
    v.extend(per_joint("q0", vr::Q0, |n, r, i| {
        real_parameter(
            n,
            r,
            0.0,
            Some("rad"),
            format!("initial angle of joint {i}"),
        )
        .display_unit("deg")
    }));
    v.extend(per_joint("qd0", vr::QD0, |n, r, i| {
        real_parameter(
            n,
            r,
            0.0,
            Some("rad/s"),
            format!("initial velocity of joint {i}"),
        )
        .display_unit("deg/s")
    }));
    v.push(
        Variable::boolean("uncertainty", vr::UNCERTAINTY)
            .parameter(Start::Boolean(true))
            .describe("friction F (49) and disturbance tau_d (50) of the paper act on the arm"),
    );
    v.push(
        Variable::enumeration("fault_scenario", vr::FAULT_SCENARIO, "FaultScenario")
            .parameter(Start::Integer(enum_value(&SCENARIOS, "none")))
            .describe(
                "actuator fault scenario: none, paper1, paper2, custom (fault[i].*), paper2Loss",
            ),
    );
    for i in 0..3 {
        let j = i + 1;
        v.push(
            Variable::enumeration(format!("fault[{j}].kind"), vr::FAULT_KIND[i], "FaultKind")
                .parameter(Start::Integer(enum_value(&FAULT_KINDS, "none")))
                .tunable()
                .describe(format!(
                    "kind of the fault of actuator {j} when fault_scenario = custom (tunable: a master injects a fault during a run)"
                )),
        );
        v.push(
            real_parameter(
                format!("fault[{j}].time"),
                vr::FAULT_TIME[i],
                10.0,
                Some("s"),
                format!("occurrence time Tf of the fault of actuator {j}"),
            )
            .tunable(),
        );
        v.push(
            real_parameter(
                format!("fault[{j}].value"),
                vr::FAULT_VALUE[i],
                0.0,
                None,
                format!("bias (N.m) or gain (1) of the fault of actuator {j}"),
            )
            .tunable(),
        );
        v.push(
            real_parameter(
                format!("fault[{j}].rate"),
                vr::FAULT_RATE[i],
                ABRUPT_RATE,
                Some("1/s"),
                format!(
                    "rate psi of the profile 1 - exp(-psi (t - Tf)) of the fault of actuator {j}; large is abrupt, small incipient"
                ),
            )
            .range(Some(0.0), None)
            .tunable(),
        );
    }
    v.push(
        real_parameter(
            "encoder_resolution",
            vr::ENCODER_RESOLUTION,
            0.0,
            Some("rad"),
            "quantization step of the angle outputs q (0: ideal encoder)",
        )
        .range(Some(0.0), None),
    );
    v.push(
        real_parameter(
            "max_step",
            vr::MAX_STEP,
            1e-3,
            Some("s"),
            "largest internal RK4 step; a communication step is split into equal substeps no larger than this",
        )
        .range(Some(0.0), None),
    );
    v
}

const DOCUMENTATION: &str = r#"
<p>The first three joints of the PUMA 560 arm (joints 4 to 6 locked at 0) after Armstrong, Khatib
and Burdick (1986), "The explicit dynamic model and inertial parameters of the PUMA 560 arm",
abbreviated form, as used by Van, Ge and Ren, "Finite time fault tolerant control for robot
manipulators using time delay estimation and continuous nonsingular fast terminal sliding mode
control" (the paper's reference [71]).</p>
<pre>M(q) q'' + V(q, q') + G(q) + F(q, q') + tau_d(q') = tau0 + gamma(t) delta_tau</pre>
<ul>
<li>M, V, G: the abbreviated model with I12 cos q3 in m22, the reading consistent with the
Christoffel symbols of M (the tests check it).</li>
<li>F = [0.5 q1' + sin 3q1, 1.3 q2' - 1.8 sin 2q2, -1.8 q3' - 2 sin q3] and
tau_d = [0.5 sin q1', 1.1 sin q2', 0.15 sin q3'] (the paper's (49), (50)), switched by
<code>uncertainty</code>. As printed, -1.8 q3' feeds energy into joint 3 (negative damping); it is
kept as printed.</li>
<li>Faults: gamma_i(t) = 1 - exp(-psi_i (t - Tf_i)) after Tf_i (the paper's (4)); the presets
<code>paper1</code>, <code>paper2</code> (as printed, +0.75 tau0_3), <code>paper2Loss</code> (-0.75 tau0_3)
and <code>custom</code> per-actuator bias or gain faults.</li>
<li>Integration: classic RK4 inside fmi2DoStep with ceil(h / max_step) equal substeps, the torque
input held over the step. Any communication step size is accepted.</li>
<li><code>qdd</code> and <code>tau_actual</code> depend directly on <code>tau</code>: after fmi2SetReal on
<code>tau</code>, fmi2GetReal returns values for the new input without a step. <code>q</code> and
<code>qd</code> do not (the model structure declares it): they are read from the state, so they stay
readable whatever the torque; a torque the dynamics cannot take fails a read of <code>qdd</code> or
<code>tau_actual</code>, or the next step, with fmi2Discard.</li>
<li>The <code>fault[i].*</code> parameters are tunable: set between steps (with
<code>fault_scenario = custom</code> chosen at initialization), they act from the current communication
point on; an invalid combination (a fault with rate 0) is refused with fmi2Error and the previous
faults stay in force.</li>
<li>A communication step that would need more than 10<sup>7</sup> substeps of <code>max_step</code>
is refused with fmi2Error (rather than keeping the importer busy for hours).</li>
<li>A step whose state becomes non-finite ends with fmi2Discard; fmi2GetBooleanStatus(fmi2Terminated)
then answers true and fmi2GetRealStatus(fmi2LastSuccessfulTime) the time reached.</li>
</ul>
"#;

impl Puma560Fmu {
    fn faults(values: &Values) -> Result<FaultScenario, ModelError> {
        let scenario = values.integer(vr::FAULT_SCENARIO);
        let name = SCENARIOS[(scenario - 1) as usize].0;
        Ok(match name {
            "none" => FaultScenario::None,
            "paper1" => FaultScenario::Paper1,
            "paper2" => FaultScenario::Paper2,
            "paper2Loss" => FaultScenario::Paper2Loss,
            _ => {
                let mut faults = [ActuatorFault::NONE; 3];
                for (i, f) in faults.iter_mut().enumerate() {
                    let kind = match FAULT_KINDS[(values.integer(vr::FAULT_KIND[i]) - 1) as usize].0
                    {
                        "bias" => FaultKind::Bias,
                        "gain" => FaultKind::Gain,
                        _ => FaultKind::None,
                    };
                    let rate = values.real(vr::FAULT_RATE[i]);
                    if kind != FaultKind::None && rate <= 0.0 {
                        return Err(ModelError::error(format!(
                            "fault[{}].rate = {rate}: the rate of a fault must be > 0",
                            i + 1
                        )));
                    }
                    *f = ActuatorFault {
                        kind,
                        time: values.real(vr::FAULT_TIME[i]),
                        value: values.real(vr::FAULT_VALUE[i]),
                        rate,
                    };
                }
                FaultScenario::Custom(faults)
            }
        })
    }

    /// The dynamics group: qdd and tau_actual for the torque input. Not inlined into
    /// the output dispatch, so that a read of the state never pays for any of it (the
    /// optimizer may otherwise evaluate the pure trigonometry ahead of the branch).
    #[inline(never)]
    fn dynamics(&self, time: f64, values: &mut Values) -> Result<(), ModelError> {
        let tau = vec3(values, vr::TAU);
        let (qdd, tau_actual) = self
            .plant
            .acceleration(time, &self.state, &tau)
            .map_err(|e| ModelError::discard(format!("{e} (torque input {tau:?})")))?;
        set_vec3(values, vr::QDD, &qdd);
        set_vec3(values, vr::TAU_ACTUAL, &tau_actual);
        Ok(())
    }

    fn quantize(&self, q: f64) -> f64 {
        if self.encoder_resolution > 0.0 {
            let x = (q / self.encoder_resolution).round() * self.encoder_resolution;
            // A resolution so fine (subnormal) that q / resolution overflows would give
            // an infinite angle: such an encoder is ideal.
            if x.is_finite() {
                x
            } else {
                q
            }
        } else {
            q
        }
    }
}

impl Model for Puma560Fmu {
    /// The step integrates from the state and the torque input: the outputs
    /// (qdd, tau_actual for a torque just set) are not computed for it.
    const STEP_USES_OUTPUTS: bool = false;

    fn definition() -> ModelDefinition {
        ModelDefinition {
            model_identifier: "Puma560",
            model_name: "Puma560",
            description: "3-DOF PUMA560 arm with friction, disturbance and actuator faults (Van, Ge, Ren, section V)",
            author: crate::AUTHOR,
            version: env!("CARGO_PKG_VERSION"),
            copyright: crate::COPYRIGHT,
            license: crate::LICENSE,
            default_experiment: Some((0.0, 30.0, 1e-3)),
            units: units(),
            enumerations: vec![
                EnumerationType {
                    name: "FaultScenario",
                    description: "actuator fault scenario",
                    items: SCENARIOS.to_vec(),
                },
                EnumerationType {
                    name: "FaultKind",
                    description: "kind of a custom actuator fault",
                    items: FAULT_KINDS.to_vec(),
                },
            ],
            variables: variables(),
            documentation_html: DOCUMENTATION.to_string(),
        }
    }

    fn new() -> Self {
        Puma560Fmu {
            plant: Plant::new(true, FaultScenario::None),
            state: State::default(),
            max_step: 1e-3,
            encoder_resolution: 0.0,
        }
    }

    fn initialize(&mut self, _start: f64, values: &Values, log: &Logger) -> Result<(), ModelError> {
        let max_step = values.real(vr::MAX_STEP);
        if max_step <= 0.0 {
            return Err(ModelError::error(format!(
                "max_step = {max_step}: must be > 0"
            )));
        }
        self.max_step = max_step;
        self.encoder_resolution = values.real(vr::ENCODER_RESOLUTION);
        self.plant = Plant::new(values.boolean(vr::UNCERTAINTY), Self::faults(values)?);
        self.state = State::new(vec3(values, vr::Q0), vec3(values, vr::QD0));
        if log.is_enabled(fmi2_export::Category::Events) {
            log.event(&format!(
                "initialized: uncertainty {}, faults {:?}, max_step {max_step} s",
                self.plant.uncertainty, self.plant.faults
            ));
        }
        Ok(())
    }

    fn calculate_outputs(
        &mut self,
        group: usize,
        time: f64,
        values: &mut Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        if group == group::STATE as usize {
            let q = Vec3::new(
                self.quantize(self.state.q[0]),
                self.quantize(self.state.q[1]),
                self.quantize(self.state.q[2]),
            );
            set_vec3(values, vr::Q, &q);
            set_vec3(values, vr::QD, &self.state.qd);
            return Ok(());
        }
        self.dynamics(time, values)
    }

    /// A fault injected (or changed) between steps: the profile is evaluated with
    /// the new parameters from the current time on; the state is untouched.
    fn tune(&mut self, _time: f64, values: &Values, log: &Logger) -> Result<(), ModelError> {
        let faults = Self::faults(values)?;
        if log.is_enabled(fmi2_export::Category::Events) {
            log.event(&format!("faults tuned: {faults:?}"));
        }
        self.plant.faults = faults;
        Ok(())
    }

    fn do_step(
        &mut self,
        time: f64,
        step: f64,
        values: &Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        let substeps = puma560::substep_count(step, self.max_step);
        if substeps > MAX_SUBSTEPS {
            // ceil(h / max_step) saturates at usize::MAX: without this limit a huge step
            // or a tiny max_step would keep the importer's thread busy for ever.
            return Err(ModelError::error(format!(
                "the step of {step} s would need {substeps} RK4 substeps of at most max_step = {} s (limit {MAX_SUBSTEPS}); use smaller communication steps or a larger max_step",
                self.max_step
            )));
        }
        let tau = vec3(values, vr::TAU);
        self.state = self
            .plant
            .step(time, &self.state, &tau, step, self.max_step)
            .map_err(|e| {
                ModelError::discard(format!("{e}; the step from t = {time} s is discarded"))
            })?;
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        w.f64s(self.state.q.as_slice());
        w.f64s(self.state.qd.as_slice());
    }

    fn load_state(&mut self, input: &mut Reader<'_>) -> Result<(), String> {
        let mut x = [0.0; 6];
        input.f64_into(&mut x)?;
        if x.iter().any(|v| !v.is_finite()) {
            return Err("the plant state holds a non-finite value".into());
        }
        self.state = State::new(Vec3::new(x[0], x[1], x[2]), Vec3::new(x[3], x[4], x[5]));
        Ok(())
    }
}

/// Model Exchange: the states are q and qd, their derivatives the outputs qd and qdd
/// (computed by `calculate_outputs`, as a Co-Simulation step's RK4 stages use them);
/// fault onsets are time events. The encoder quantization is Co-Simulation only: in
/// Model Exchange q is the continuous state, so `encoder_resolution` must be 0.
impl ContinuousModel for Puma560Fmu {
    fn continuous_states() -> Vec<(String, String)> {
        let pairs = |state: &str, derivative: &str| {
            element_names(state)
                .into_iter()
                .zip(element_names(derivative))
                .collect::<Vec<_>>()
        };
        [pairs("q", "qd"), pairs("qd", "qdd")].concat()
    }

    fn get_continuous_states(&self, x: &mut [f64]) {
        x[..3].copy_from_slice(self.state.q.as_slice());
        x[3..6].copy_from_slice(self.state.qd.as_slice());
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(ModelError::error(format!(
                "continuous state {} = {} is not finite",
                i + 1,
                x[i]
            )));
        }
        self.state = State::new(Vec3::new(x[0], x[1], x[2]), Vec3::new(x[3], x[4], x[5]));
        Ok(())
    }

    fn next_time_event(&self, time: f64) -> Option<f64> {
        self.plant
            .faults
            .onsets()
            .into_iter()
            .flatten()
            .filter(|&t| t > time)
            .min_by(f64::total_cmp)
    }

    fn check_model_exchange(&self, _values: &Values) -> Result<(), ModelError> {
        if self.encoder_resolution > 0.0 {
            return Err(ModelError::error(format!(
                "encoder_resolution = {}: the encoder quantizes q in Co-Simulation only; in Model Exchange q is the continuous state (set encoder_resolution = 0)",
                self.encoder_resolution
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_export::{Description, Variability};

    #[test]
    fn definition_is_valid_and_follows_the_interface() {
        let d = Description::new(Puma560Fmu::definition()).expect("valid definition");
        for name in [
            "tau[1]",
            "q[3]",
            "qd[2]",
            "qdd[1]",
            "tau_actual[3]",
            "q0[1]",
            "qd0[3]",
            "uncertainty",
            "fault_scenario",
            "fault[2].kind",
            "fault[3].time",
            "fault[1].value",
            "fault[1].rate",
            "encoder_resolution",
            "max_step",
        ] {
            assert!(d.by_name(name).is_some(), "{name} missing");
        }
        assert_eq!(
            d.by_name("fault_scenario").map(|v| v.variability),
            Some(Variability::Fixed)
        );
        let e = d.enumeration("FaultScenario").unwrap();
        assert_eq!(e.value_of("none"), Some(1));
        assert_eq!(e.value_of("paper1"), Some(2));
        assert_eq!(e.value_of("paper2"), Some(3));
        assert_eq!(e.value_of("custom"), Some(4));
    }
}
