//! The FMUs' conformance tools, independent of what the models compute:
//!
//! - [`adversary`] (the `adversary` crate, re-exported): random and hostile FMI 2.0
//!   and FMI 3.0 call sequences, every status checked against a model of the
//!   standard's state machine (the oracle), then a clean run compared with a
//!   reference run;
//! - [`fuzzing`]: the entry points of the fuzzers (FMU state deserialization, call
//!   sequences), shared by `fuzz/` (libFuzzer) and `--bin fuzz-fmu` (stable);
//! - [`inprocess`]: the models' FMI functions linked into this process, for the
//!   fuzzers' coverage instrumentation and the allocation counts.
//!
//! - [`allocations`]: the allocation counter of the no-allocation tests;
//! - [`tools`]: what the binaries share (their error type, the resident set size).
//!
//! The binaries: `fuzz-fmu`, `soak`, `reload` and `fmu-state-tool`.

pub use adversary;
pub mod allocations;
pub mod fuzzing;
pub mod inprocess;
pub mod tools;
