//! The FMI 3.0 export layer: the C ABI of FMI 3.0 Co-Simulation and Model Exchange
//! over the version-neutral machinery of `fmi-export`, for the same models the FMI
//! 2.0 layer (`fmi2-export`) exports.
//!
//! The model is written once, as an [`fmi_model::Model`]: its variables, how it
//! initializes, computes its outputs and steps. This crate puts the FMI 3.0 C ABI,
//! calling sequence, argument checks, model description and FMU state around the
//! same model; [`export_fmi3!`] stamps out the symbols in a cdylib. It knows nothing
//! of the model's domain.
//!
//! FMI 2.0 has scalar variables only; a model declares a vector as the structured
//! names `x[1]`, `x[2]`, ... (FMI 2.0, 2.2.9). FMI 3.0 has arrays, so the elements
//! `x[1..n]` of one vector become one array variable `x` with `<Dimension start="n"/>`,
//! and `a[1..n].b` becomes the array `a.b` (see [`description`]). Scalars keep their
//! names. The values stay where the model reads them: an FMI 3.0 value reference is
//! a list of FMI 2.0 value references into the same [`fmi_model::Values`].

// Leaf first: logger, xml, description, value_table (what the hot gets and sets
// check of each value reference); instance (state machine, steps, FMU state),
// values (get and set); ffi (the generic C entry points), me (Model Exchange); export
// (the macro that stamps them out).
pub mod description;
mod export;
pub mod ffi;
pub mod instance;
pub mod logger;
pub mod me;
mod value_table;
pub mod values;
pub mod xml;

pub use description::{Fmi3Description, Fmi3Type, Fmi3Variable};

/// The version-neutral machinery (for the macros).
pub use fmi_export;
/// The model trait and value types the exported models implement.
pub use fmi_model;
