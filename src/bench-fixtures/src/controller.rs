//! [`TrivialController`]: Aftc.fmu's inputs and outputs, the PD law
//! `tau = qdd_ref - e - 2 de/dt` (which keeps the fixture loop bounded).

use fmi_model::state::{Reader, Writer};
use fmi_model::{vars, AnyVar, Boolean, Logger, Model, ModelDefinition, ModelError, Real, Values};

fmi_model::model_variables! {
    /// The variables of [`TrivialController`] (names and value references of Aftc.fmu's).
    pub struct ControllerVariables {
        q[3]: Real = input(0.0).describe("q"),
        qd[3]: Real = input(0.0).describe("qd"),
        q_ref[3]: Real = input(0.0).describe("q_ref"),
        qd_ref[3]: Real = input(0.0).describe("qd_ref"),
        qdd_ref[3]: Real = input(0.0).describe("qdd_ref"),
        tau[3]: Real = output(0).depends_on(inputs).describe("tau"),
        residual[3]: Real = output(0).depends_on(inputs).describe("residual"),
        fault_estimate[3]: Real = output(0).depends_on(inputs).describe("fault_estimate"),
        error[3]: Real = output(0).depends_on(inputs).describe("error"),
        sliding[3]: Real = output(0).depends_on(inputs).describe("sliding"),
        fault_detected[3]: Boolean = output(0).depends_on(inputs).describe("always false"),
    }
}

/// The controller's handles.
pub const V: ControllerVariables = ControllerVariables::HANDLES;

/// Every output depends on every input.
fn inputs(_: usize) -> Vec<AnyVar> {
    vars![V.q, V.qd, V.q_ref, V.qd_ref, V.qdd_ref]
}

/// The controller's interface, with the PD law `tau = qdd_ref - e - 2 de/dt`.
#[derive(Clone, Debug, Default)]
pub struct TrivialController {
    steps: u64,
}

impl Model for TrivialController {
    fixture_identity!(
        ControllerVariables,
        "TrivialController",
        "the controller's interface, tau = qdd_ref - e - 2 de/dt"
    );

    fn initialize(
        &mut self,
        _start: f64,
        _values: &Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        self.steps = 0;
        Ok(())
    }

    fn calculate_outputs(
        &mut self,
        _group: usize,
        _time: f64,
        values: &mut Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        let (q, qd) = (values.get(V.q), values.get(V.qd));
        let (q_ref, qd_ref, qdd_ref) = (
            values.get(V.q_ref),
            values.get(V.qd_ref),
            values.get(V.qdd_ref),
        );
        let e: [f64; 3] = std::array::from_fn(|i| q[i] - q_ref[i]);
        let tau: [f64; 3] = std::array::from_fn(|i| qdd_ref[i] - e[i] - 2.0 * (qd[i] - qd_ref[i]));
        values.set(V.tau, tau);
        values.set(V.residual, [0.0; 3]);
        values.set(V.fault_estimate, [0.0; 3]);
        values.set(V.error, e);
        values.set(V.sliding, e);
        values.set(V.fault_detected, [false; 3]);
        Ok(())
    }

    fn do_step(
        &mut self,
        _time: f64,
        _step: f64,
        _values: &Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        self.steps += 1;
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        Writer(out).u64(self.steps);
    }

    fn load_state(&mut self, input: &mut Reader<'_>) -> Result<(), String> {
        self.steps = input.u64()?;
        Ok(())
    }
}
