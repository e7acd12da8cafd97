//! What a model declares about itself: identity, units, enumerations and variables.

use crate::variables::{EnumerationType, Unit, Variable};

/// What a model declares about itself.
#[derive(Clone, Debug)]
pub struct ModelDefinition {
    pub model_identifier: &'static str,
    pub model_name: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub copyright: &'static str,
    pub license: &'static str,
    /// (start, stop, step size) of the default experiment.
    pub default_experiment: Option<(f64, f64, f64)>,
    pub units: Vec<Unit>,
    pub enumerations: Vec<EnumerationType>,
    pub variables: Vec<Variable>,
    /// HTML body of the FMU's documentation (model, equations, sources).
    pub documentation_html: String,
}
