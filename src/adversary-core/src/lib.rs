//! What the adversarial drivers of both FMI versions share (the drivers and their
//! models of each version's state machines are in the `adversary` crate): where the
//! choices come from, the statuses and what a call is expected to return, the
//! logger that records what an FMU says, the session of a run (its instances and
//! FMU states, the check of every call against the version's model), the calls both
//! versions make alike (instance freeing, debug logging, the six FMU-state calls),
//! hostile arguments, the legal reference runs over a version's calls, and the
//! models' step rules.
//!
//! A version plugs in by implementing [`session::Version`] (its function table, its
//! states, which [`Mirror`] models an instance in, the FMU-state functions) and a
//! driver that owns a [`session::Session`] of it.
//!
//! The pieces, by concern: `entropy` (where the choices come from), `report`
//! (statuses, expectations, counters, errors), `recorder` (the logger), `mirror`
//! (the model of one instance), `session`
//! (the instances and states of a run, the check of every call), `calls` (the
//! calls both versions make the same way), `fmu_state` (the FMU-state calls, the
//! same in both versions), `legal` (the legal runs the tests compare, over each
//! version's calls), `values` (the arguments of gets and sets), `arguments`
//! (instance names, categories, experiments), `rules` (the models' step rules).

pub mod arguments;
mod calls;
pub mod entropy;
mod fmu_state;
pub mod legal;
pub mod mirror;
pub mod recorder;
pub mod report;
pub mod rules;
pub mod session;
pub mod values;

pub use entropy::{ByteSource, Entropy, XorShift};
pub use legal::LegalCalls;
pub use mirror::{Mirror, StateMachine};
pub use recorder::{record3, Recorder, CATEGORIES};
pub use report::{RunError, Stats, Status, Violation, CALLS};
pub use rules::{Foreign, StepRules};
pub use session::Sequence;
