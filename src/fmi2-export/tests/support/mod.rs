//! What the layer's tests share: the definition of a toy model, without units,
//! enumerations or anything but its variables.

use fmi2_export::{ModelDefinition, Variable};

/// A model definition named `id` with these variables and empty metadata.
pub fn toy_definition(id: &'static str, variables: Vec<Variable>) -> ModelDefinition {
    ModelDefinition {
        model_identifier: id,
        model_name: id,
        description: "toy",
        author: "",
        version: "1",
        copyright: "",
        license: "",
        default_experiment: None,
        units: vec![],
        enumerations: vec![],
        variables,
        documentation_html: String::new(),
    }
}
