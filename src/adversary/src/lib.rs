//! Adversarial call sequences, checked against a model of the calling sequence, for
//! FMI 2.0 Co-Simulation ([`Driver`]) and FMI 3.0 Co-Simulation and Model Exchange
//! ([`fmi3::Driver3`]): the oracle and its drivers, as a library. The conformance
//! suite (`conformance`: the fuzzers, the tools, the tests on the packaged FMUs)
//! uses it and re-exports it as `conformance::adversary`.
//!
//! A driver makes random calls of all the version's functions through the FMU's
//! function table (a dlopened FMU's, or `conformance::inprocess`'s for the
//! fuzz targets), in legal and illegal orders, with random arguments: null pointers,
//! unknown value references, zero and huge counts (huge ones only with null
//! pointers), wrong numbers of values for arrays (FMI 3.0), NaN and infinities,
//! negative and zero steps, steps off the current time, null and foreign FMU
//! states, a zeroed buffer where an instance or an FMU state is expected (the magic
//! checks of the layer catch it), damaged serialized states.
//!
//! After every call it checks the returned status against a model of what the FMU
//! must do (the version's `Mirror`): the state machine (which function is allowed in
//! which state: FMI 2.0, section 4.2.4; FMI 3.0, sections 3.2 and 4.3), the argument
//! checks of the export layer, and where the answer depends on the model's numbers (a
//! step that may diverge after hostile parameters) the set of statuses the standard
//! allows, with the state that each implies. A call not allowed in the current state
//! must return Error and put the instance in the error state; every Error and
//! Discard of an instance must come with a logged message (while that log category
//! is on); no output read with OK may be NaN or infinite.
//!
//! The pieces, by concern: `entropy` (where the choices come from), `report`
//! (statuses, expectations, counters, errors), `recorder` (the logger), `session`
//! (the instances and states of a run, the check of every call), `calls` (the
//! calls both versions make the same way), `fmu_state` (the
//! FMU-state calls, the same in both versions), `legal` (the legal runs the tests
//! compare, over each version's calls), `values` (the arguments of gets and
//! sets), `rules` (the models' step rules), and one module per version with its
//! oracle, its calls and its reference runs.

mod arguments;
mod calls;
mod entropy;
mod fmu_state;
pub mod legal;
pub mod recorder;
mod report;
mod rules;
pub mod session;
mod values;

pub mod fmi2;
pub mod fmi3;

pub use entropy::{ByteSource, Entropy, XorShift};
pub use fmi2::{Driver, Group, Mirror, State, Target};
pub use legal::LegalCalls;
pub use recorder::{record3, Recorder, CATEGORIES};
pub use report::{RunError, Stats, Status, Violation, CALLS};
pub use rules::{Foreign, StepRules};
pub use session::Sequence;
