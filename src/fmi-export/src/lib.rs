//! What the FMI 2.0 and FMI 3.0 export layers share, written once: the checked
//! description of a model ([`description`]), an instance whatever the version
//! ([`core`]: values, model, time, output groups, steps; [`session`]: the logger, the
//! state machine's state and the transitions both versions make), the C-boundary
//! firewall and pointer checks ([`boundary`]), the six FMU-state calls
//! ([`fmu_state`]) and the envelope of a serialized state ([`envelope`]), the
//! per-binary description cache ([`cache`]), the value-reference table of the hot gets
//! and sets with the checks they remember ([`value_table`]), the logger of an importer's C callback
//! ([`log`]), which communication points a step
//! accepts ([`time`]) and what both modelDescription.xml share ([`xml`]).
//!
//! Each version (`fmi2-export`, `fmi3-export`) adds its C types, state machine and
//! masks, entry points, value references, XML and serialized state. Nothing here
//! knows of a model's domain, nor of either version's C types.

// The panic firewall (`catch_unwind` at every C entry point) needs unwinding panics:
// with `panic = "abort"` a panic in a model would abort the importer's process.
#[cfg(not(panic = "unwind"))]
compile_error!("fmi-export needs panic = \"unwind\" (the panic firewall of every C entry point)");

// Leaf first: time, xml, description, envelope, log; boundary; fmu_state, cache;
// core; session; value_table (the hot gets' and sets' checks).
pub mod boundary;
pub mod cache;
pub mod core;
pub mod description;
pub mod envelope;
pub mod fmu_state;
pub mod log;
pub mod session;
pub mod time;
pub mod value_table;
pub mod xml;

pub use boundary::Status;
pub use description::{Access, Description, ModelExchange};
/// The model API the layers drive (for the macros and the layers' users).
pub use fmi_model;
