//! What the layer's tests share: the definition of a toy model, without units,
//! enumerations or anything but its variables, and the FMU state of a toy whose
//! internal state is one number.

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

/// `save_state` and `load_state` of a toy model whose internal state is its field
/// `x: f64` (in its `impl Model`).
macro_rules! x_is_the_state {
    () => {
        fn save_state(&self, out: &mut Vec<u8>) {
            fmi2_export::state::Writer(out).f64(self.x);
        }
        fn load_state(&mut self, r: &mut fmi2_export::state::Reader<'_>) -> Result<(), String> {
            self.x = r.f64()?;
            Ok(())
        }
    };
}
pub(crate) use x_is_the_state;
