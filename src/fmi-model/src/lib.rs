//! A model as the FMI export layers see it, whatever the FMI version.
//!
//! Exporting a model means implementing [`Model`] (its variables, how it initializes,
//! computes its outputs and steps; [`ContinuousModel`] too for Model Exchange) and
//! declaring its variables once with [`model_variables!`]. The layers (`fmi2-export`,
//! `fmi3-export`, over the version-neutral `fmi-export`) own the values, the calling
//! sequence and the C ABI; nothing here knows of either version's C types.

#![forbid(unsafe_code)]

// Leaf first: variables, definition; handles (with the macros of declare); logger,
// state; model (the Model trait); continuous (what Model Exchange adds).
pub mod continuous;
mod declare;
pub mod definition;
pub mod handles;
pub mod logger;
pub mod model;
pub mod state;
pub mod variables;

pub use continuous::ContinuousModel;
pub use definition::ModelDefinition;
pub use handles::{AnyVar, Boolean, Enumeration, Integer, Real, Var};
pub use logger::{Category, LogSink, Logger};
pub use model::{Failure, Model, ModelError};
pub use variables::{
    Causality, EnumerationType, Initial, Start, Store, Unit, Values, VarType, Variability, Variable,
};
