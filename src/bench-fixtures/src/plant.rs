//! [`TrivialPlant`]: Puma560.fmu's inputs and outputs, `q'' = tau` by one explicit
//! Euler step per communication step.

use fmi_model::state::{Reader, Writer};
use fmi_model::{vars, Logger, Model, ModelDefinition, ModelError, Real, Values};

fmi_model::model_variables! {
    /// The variables of [`TrivialPlant`] (names and value references of Puma560.fmu's).
    pub struct PlantVariables {
        tau[3]: Real = input(0.0).describe("torque"),
        q[3]: Real = output(0).depends_on(|_| vars![]).describe("angle"),
        qd[3]: Real = output(0).depends_on(|_| vars![]).describe("velocity"),
        qdd[3]: Real = output(0).depends_on(|_| vars![V.tau]).describe("acceleration (= tau)"),
        tau_actual[3]: Real = output(0).depends_on(|_| vars![V.tau]).describe("delivered torque (= tau)"),
    }
}

/// The plant's handles.
pub const V: PlantVariables = PlantVariables::HANDLES;

/// The initial angle of every joint, so that the fixture loop has something to do.
pub const Q0: f64 = 0.1;

/// The plant's interface, with `q'' = tau` integrated by one Euler step per step.
#[derive(Clone, Debug, Default)]
pub struct TrivialPlant {
    q: [f64; 3],
    qd: [f64; 3],
}

impl Model for TrivialPlant {
    /// The step reads only the state and the input.
    const STEP_USES_OUTPUTS: bool = false;

    fixture_identity!(
        PlantVariables,
        "TrivialPlant",
        "the plant's interface, q'' = tau"
    );

    fn initialize(
        &mut self,
        _start: f64,
        _values: &Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        self.q = [Q0; 3];
        self.qd = [0.0; 3];
        Ok(())
    }

    fn calculate_outputs(
        &mut self,
        _group: usize,
        _time: f64,
        values: &mut Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        let tau = values.get(V.tau);
        values.set(V.q, self.q);
        values.set(V.qd, self.qd);
        values.set(V.qdd, tau);
        values.set(V.tau_actual, tau);
        Ok(())
    }

    fn do_step(
        &mut self,
        _time: f64,
        step: f64,
        values: &Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        let tau = values.get(V.tau);
        for ((q, qd), tau) in self.q.iter_mut().zip(&mut self.qd).zip(tau) {
            *q += step * *qd;
            *qd += step * tau;
        }
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        w.f64s(&self.q);
        w.f64s(&self.qd);
    }

    fn load_state(&mut self, input: &mut Reader<'_>) -> Result<(), String> {
        input.f64_into(&mut self.q)?;
        input.f64_into(&mut self.qd)
    }
}
