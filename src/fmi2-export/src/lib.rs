//! The FMI 2.0 export layer: the C ABI of FMI 2.0 Co-Simulation, and of Model
//! Exchange for a model that also implements [`ContinuousModel`], over the
//! version-neutral machinery of `fmi-export`.
//!
//! Exporting a model means implementing [`Model`] (its variables, how it
//! initializes, computes its outputs and steps; the model API is `fmi-model`'s,
//! re-exported here) and invoking [`export_fmi2!`] in a `cdylib` crate. What is FMI
//! 2.0's own lives here: its C types ([`sys`]), entry points ([`ffi`], [`me`]), state
//! machines and masks ([`instance`]), logger callback ([`logger`]), modelDescription.xml
//! and GUID ([`xml`], [`description`]) and serialized state.

// The panic firewall (`catch_unwind` at every C entry point) needs unwinding panics:
// with `panic = "abort"` a panic in a model would abort the importer's process.
#[cfg(not(panic = "unwind"))]
compile_error!("fmi2-export needs panic = \"unwind\" (the panic firewall of every C entry point)");

// Leaf first: xml, description, logger; instance; ffi (the generic C entry points), me
// (those of Model Exchange); export (the macros that stamp them out).
pub mod description;
mod export;
pub mod ffi;
pub mod instance;
pub mod logger;
pub mod me;
pub mod xml;

pub use description::Description;
/// The C types and the function list of FMI 2.0 (for the macros and the layer's users).
pub use fmi2_sys as sys;
/// The version-neutral machinery (for the macros and the layer's users).
pub use fmi_export;
pub use fmi_export::time;
pub use fmi_export::ModelExchange;
/// The model API (for the macros and the layer's users).
pub use fmi_model;
/// The byte encoding of FMU states and which communication points a step accepts.
pub use fmi_model::state;
pub use fmi_model::{
    enumeration, model_variables, vars, AnyVar, Boolean, Category, Causality, ContinuousModel,
    Enumeration, EnumerationType, Failure, Initial, Integer, Logger, Model, ModelDefinition,
    ModelError, Real, Start, Store, Unit, Values, Var, VarType, Variability, Variable,
};
