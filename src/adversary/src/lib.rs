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
//! What both versions share (the session, the check of every call, the calls made
//! alike, the legal runs, entropy, statuses) is the `adversary-core` crate,
//! re-exported here; this crate is one module per version with its oracle (the
//! model of the version's state machines), its driver (the calls of every function
//! of the version) and its target (the reference runs).

pub use adversary_core::{
    arguments, entropy, legal, recorder, report, rules, session, values, ByteSource, Entropy,
    Foreign, LegalCalls, Recorder, RunError, Sequence, Stats, Status, StepRules, Violation,
    XorShift, CALLS, CATEGORIES,
};
pub use recorder::record3;

/// For a driver type `$ty<'t, 'f>` (its session `s` of a run on its target `t`): its
/// counters, the [`Sequence`] of its inherent `one_call` with the session's cleanup,
/// and a `Drop` that frees what a run left.
macro_rules! sequence_of_driver {
    ($ty:ident) => {
        impl $ty<'_, '_> {
            /// The counters of the calls made so far, by the version's function numbers.
            pub fn stats(&self) -> &$crate::Stats {
                &self.s.stats
            }
        }

        impl $crate::Sequence for $ty<'_, '_> {
            fn one_call<E: $crate::Entropy>(&mut self, e: &mut E) -> Result<(), $crate::Violation> {
                $ty::one_call(self, e)
            }
            fn cleanup(&mut self) -> Result<(), $crate::Violation> {
                self.s.cleanup(self.t)
            }
        }

        impl Drop for $ty<'_, '_> {
            fn drop(&mut self) {
                let _ = self.s.cleanup(self.t);
            }
        }
    };
}

pub mod fmi2;
pub mod fmi3;

pub use fmi2::{Driver, Group, Mirror, State, Target};
