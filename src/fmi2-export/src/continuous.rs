//! What a model adds so that an importer's solver integrates it (Model Exchange):
//! its continuous states, and when its right-hand side jumps. Version-neutral: the
//! FMI 3.0 layer (`fmi3-export`) and the FMI 2.0 layer ([`crate::me`]) drive it.
//!
//! The derivatives are not computed here: each state's derivative is a variable the
//! model already declares and computes in [`Model::calculate_outputs`] (for a
//! mechanical model, `qd` is the derivative of `q` and `qdd` that of `qd`), so the
//! solver sees exactly the numbers a Co-Simulation step integrates.

use crate::{Model, ModelError, Values};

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

/// What a model description declares for Model Exchange: the continuous states and
/// their derivatives as Real value references, in state-vector order
/// ([`ContinuousModel::continuous_states`]), resolved and checked once.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelExchange {
    pub states: Vec<u32>,
    pub derivatives: Vec<u32>,
    /// The output groups a read of the derivatives needs current.
    pub derivative_needs: u64,
}

impl ModelExchange {
    /// Resolves the (state, derivative) names against the definition: both continuous
    /// Reals the model computes, each state and each derivative named once.
    pub fn resolve(
        def: &crate::ModelDefinition,
        states: &[(String, String)],
        all_groups: u64,
    ) -> Result<Self, String> {
        use crate::{Causality, VarType, Variability};
        let real = |name: &str| -> Result<&crate::Variable, String> {
            let v = def
                .variables
                .iter()
                .find(|v| v.name == name)
                .ok_or_else(|| {
                    format!("continuous state or derivative {name} is not a variable")
                })?;
            if !matches!(v.ty, VarType::Real { .. })
                || v.variability != Variability::Continuous
                || !v.is_computed()
            {
                return Err(format!(
                    "{name}: continuous states and derivatives are continuous Reals the model computes"
                ));
            }
            Ok(v)
        };
        let mut me = ModelExchange {
            states: Vec::with_capacity(states.len()),
            derivatives: Vec::with_capacity(states.len()),
            derivative_needs: 0,
        };
        for (state, derivative) in states {
            let (s, d) = (real(state)?, real(derivative)?);
            if me.states.contains(&s.value_reference) {
                return Err(format!("{state} is listed as a continuous state twice"));
            }
            if me.derivatives.contains(&d.value_reference) {
                return Err(format!("{derivative} is the derivative of two states"));
            }
            me.states.push(s.value_reference);
            me.derivatives.push(d.value_reference);
            me.derivative_needs |= match d.causality {
                Causality::Output => 1u64 << d.group,
                _ => all_groups,
            };
        }
        Ok(me)
    }

    /// The state whose derivative the Real with value reference `vr` is, if any.
    pub fn state_of_derivative(&self, vr: u32) -> Option<u32> {
        self.derivatives
            .iter()
            .position(|&d| d == vr)
            .map(|k| self.states[k])
    }
}
