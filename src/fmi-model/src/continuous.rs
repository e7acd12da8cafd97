//! What a model adds so that an importer's solver integrates it (Model Exchange):
//! its continuous states, and when its right-hand side jumps. Version-neutral: the
//! FMI 2.0 layer (`fmi2-export`) and the FMI 3.0 layer (`fmi3-export`) drive it.
//!
//! The derivatives are not computed here: each state's derivative is a variable the
//! model already declares and computes in [`Model::calculate_outputs`] (for a
//! mechanical model, `qd` is the derivative of `q` and `qdd` that of `qd`), so the
//! solver sees exactly the numbers a Co-Simulation step integrates.

use crate::model::{Model, ModelError};
use crate::variables::Values;

pub trait ContinuousModel: Model {
    /// The continuous states, element by element, as (state, derivative) names of
    /// variables of the definition; both Real and computed by `calculate_outputs`.
    /// The order is the order of the state vector.
    fn continuous_states() -> Vec<(String, String)>;

    /// Writes the state vector (in the order of [`ContinuousModel::continuous_states`]).
    fn get_continuous_states(&self, x: &mut [f64]);

    /// Takes a state vector from the solver; refuses a non-finite one.
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError>;

    /// The first time strictly after `time` at which the right-hand side changes
    /// discontinuously in time (a time event), if any.
    fn next_time_event(&self, time: f64) -> Option<f64>;

    /// Refuses parameters that only Co-Simulation supports; called when
    /// initialization ends in Model Exchange, after [`Model::initialize`].
    fn check_model_exchange(&self, _values: &Values) -> Result<(), ModelError> {
        Ok(())
    }
}
