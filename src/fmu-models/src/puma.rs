//! Puma560.fmu: the 3-DOF PUMA560 with the paper's uncertainties and actuator faults.

use crate::{element_names, set_vec3, vec3};
use fmi_model::state::{Reader, Writer};
use fmi_model::{
    vars, AnyVar, Boolean, ContinuousModel, Logger, Model, ModelDefinition, ModelError, Real,
    Values,
};
use puma560::{ActuatorFault, FaultScenario, Plant, State, Vec3};

/// The FMI enumerations of the plant's parameters (the physics crate has its own
/// types, with data; [`Puma560Fmu::faults`] maps one onto the other).
pub mod items {
    fmi_model::enumeration! {
        /// `fault_scenario`.
        pub enum FaultScenario: "FaultScenario", "actuator fault scenario" {
            None = "none", "no actuator fault";
            Paper1 = "paper1", "fault 1 of the paper: a 12 N.m bias on actuator 1 from t = 10 s";
            Paper2 = "paper2", "fault 2 of the paper as printed: 20 q1^2 + 15 q2^2 + 25 cos q1 on actuator 2 from t = 10 s, +0.75 tau0_3 on actuator 3 from t = 20 s";
            Custom = "custom", "the per-actuator faults fault[i].kind/time/value/rate";
            Paper2Loss = "paper2Loss", "fault 2 of the paper read as the 75 % loss the text describes: actuator 3 gets -0.75 tau0_3 from t = 20 s";
        }
        /// `fault[i].kind`.
        pub enum FaultKind: "FaultKind", "kind of a custom actuator fault" {
            None = "none", "healthy actuator";
            Bias = "bias", "additive fault: delta tau = value (N.m)";
            Gain = "gain", "multiplicative fault: delta tau = value * tau0 (-0.75 is a 75 % loss)";
        }
    }
}
use items::FaultKind;

/// The output groups: what one computation produces ([`Model::calculate_outputs`]).
pub mod group {
    /// `q`, `qd`: read from the state (and the encoder), no dynamics.
    pub const STATE: u8 = 0;
    /// `qdd`, `tau_actual`: one forward dynamics solve for the torque input.
    pub const DYNAMICS: u8 = 1;
}

fmi_model::model_variables! {
    /// The variables of Puma560.fmu, in the order of its model description. What
    /// each output depends on directly, at initialization and at a communication
    /// point, for some setting of the others, is the one source of the model
    /// description's dependencies and of which groups a set makes stale.
    pub struct PumaVariables {
        tau[3]: Real = input(0.0).unit("N.m").describe("commanded torque tau0 of actuator {i}"),
        // The state: the initial state (quantized by the encoder), nothing of the torque.
        q[3]: Real = output(group::STATE).depends_on(|i| vars![V.q0[i - 1], V.encoder_resolution])
            .unit("rad").display_unit("deg")
            .describe("angle of joint {i} (quantized to encoder_resolution when it is > 0)"),
        qd[3]: Real = output(group::STATE).depends_on(|i| vars![V.qd0[i - 1]])
            .unit("rad/s").display_unit("deg/s").describe("velocity of joint {i}"),
        // M(q)^-1 (tau_actual - V - G - F - tau_d): every torque, the whole state, the
        // uncertainty and every actuator's fault.
        qdd[3]: Real = output(group::DYNAMICS)
            .depends_on(|_| vars![V.tau, V.q0, V.qd0, V.uncertainty, V.fault_scenario, V.fault])
            .unit("rad/s2")
            .describe("acceleration of joint {i} at the current time, state and torque input"),
        tau_actual[3]: Real = output(group::DYNAMICS).depends_on(delivered_torque_dependencies)
            .unit("N.m")
            .describe("torque actuator {i} delivers: tau0 + gamma(t) delta tau (faults included)"),
        q0[3]: Real = parameter(0.0).unit("rad").display_unit("deg").describe("initial angle of joint {i}"),
        qd0[3]: Real = parameter(0.0).unit("rad/s").display_unit("deg/s").describe("initial velocity of joint {i}"),
        uncertainty: Boolean = parameter(true)
            .describe("friction F (49) and disturbance tau_d (50) of the paper act on the arm"),
        fault_scenario: items::FaultScenario = parameter(items::FaultScenario::None)
            .describe("actuator fault scenario: none, paper1, paper2, custom (fault[i].*), paper2Loss"),
        fault[3]: FaultParameters {
            kind: FaultKind = parameter(FaultKind::None).tunable()
                .describe("kind of the fault of actuator {i} when fault_scenario = custom (tunable: a master injects a fault during a run)"),
            time: Real = parameter(10.0).tunable().unit("s")
                .describe("occurrence time Tf of the fault of actuator {i}"),
            value: Real = parameter(0.0).tunable()
                .describe("bias (N.m) or gain (1) of the fault of actuator {i}"),
            rate: Real = parameter(ABRUPT_RATE).tunable().unit("1/s").min(0.0)
                .describe("rate psi of the profile 1 - exp(-psi (t - Tf)) of the fault of actuator {i}; large is abrupt, small incipient"),
        },
        encoder_resolution: Real = parameter(0.0).unit("rad").min(0.0)
            .describe("quantization step of the angle outputs q (0: ideal encoder)"),
        max_step: Real = parameter(1e-3).unit("s").min(0.0)
            .describe("largest internal RK4 step; a communication step is split into equal substeps no larger than this"),
    }
}

/// The plant's handles.
pub const V: PumaVariables = PumaVariables::HANDLES;

/// tau0_i + gamma_i delta tau_i: its own torque and fault; delta tau_2 of paper2 is
/// 20 q1^2 + 15 q2^2 + 25 cos q1.
fn delivered_torque_dependencies(i: usize) -> Vec<AnyVar> {
    let mut d = vars![V.tau[i - 1], V.fault_scenario, V.fault[i - 1]];
    if i == 2 {
        d.extend(vars![V.q0[0], V.q0[1]]);
    }
    d
}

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
        Ok(match values.item(V.fault_scenario)? {
            items::FaultScenario::None => FaultScenario::None,
            items::FaultScenario::Paper1 => FaultScenario::Paper1,
            items::FaultScenario::Paper2 => FaultScenario::Paper2,
            items::FaultScenario::Paper2Loss => FaultScenario::Paper2Loss,
            items::FaultScenario::Custom => {
                let mut faults = [ActuatorFault::NONE; 3];
                for (i, (f, p)) in faults.iter_mut().zip(V.fault).enumerate() {
                    let kind = match values.item(p.kind)? {
                        FaultKind::None => puma560::FaultKind::None,
                        FaultKind::Bias => puma560::FaultKind::Bias,
                        FaultKind::Gain => puma560::FaultKind::Gain,
                    };
                    let rate = values.get(p.rate);
                    if kind != puma560::FaultKind::None && rate <= 0.0 {
                        return Err(ModelError::error(format!(
                            "fault[{}].rate = {rate}: the rate of a fault must be > 0",
                            i + 1
                        )));
                    }
                    *f = ActuatorFault {
                        kind,
                        time: values.get(p.time),
                        value: values.get(p.value),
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
        let tau = vec3(values, V.tau);
        let (qdd, tau_actual) = self
            .plant
            .acceleration(time, &self.state, &tau)
            .map_err(|e| ModelError::discard(format!("{e} (torque input {tau:?})")))?;
        set_vec3(values, V.qdd, &qdd);
        set_vec3(values, V.tau_actual, &tau_actual);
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
        crate::definition(
            "Puma560",
            "3-DOF PUMA560 arm with friction, disturbance and actuator faults (Van, Ge, Ren, section V)",
            PumaVariables::declarations(),
            DOCUMENTATION,
        )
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
        let max_step = values.get(V.max_step);
        if max_step <= 0.0 {
            return Err(ModelError::error(format!(
                "max_step = {max_step}: must be > 0"
            )));
        }
        self.max_step = max_step;
        self.encoder_resolution = values.get(V.encoder_resolution);
        self.plant = Plant::new(values.get(V.uncertainty), Self::faults(values)?);
        self.state = State::new(vec3(values, V.q0), vec3(values, V.qd0));
        if log.is_enabled(fmi_model::Category::Events) {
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
            set_vec3(values, V.q, &q);
            set_vec3(values, V.qd, &self.state.qd);
            return Ok(());
        }
        self.dynamics(time, values)
    }

    /// A fault injected (or changed) between steps: the profile is evaluated with
    /// the new parameters from the current time on; the state is untouched.
    fn tune(&mut self, _time: f64, values: &Values, log: &Logger) -> Result<(), ModelError> {
        let faults = Self::faults(values)?;
        if log.is_enabled(fmi_model::Category::Events) {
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
        let tau = vec3(values, V.tau);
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
    use fmi_model::Variability;

    #[test]
    fn definition_is_valid_and_follows_the_interface() {
        let d = crate::assert_declares(
            Puma560Fmu::definition(),
            &[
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
            ],
        );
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
