//! The compliance suite of the packaged FMUs (its tests are in `tests/`): what they
//! compute and declare, checked through real importers (this project's hosts) on
//! the archives `fmu-build` packages: the plant's step against the physics crate,
//! the declared dependencies, exact times, final values, tunable parameters, short
//! steps, divergence, Model Exchange, FMI 3.0, no allocation per step.
//!
//! The library is what tests of the packaged FMI 2.0 FMUs share, here and in the
//! other suites (`conformance`'s, `puma560-fmu`'s C-ABI tests): loading an FMU, an
//! initialized instance, the search of what an error logged ([`support`]), and the
//! FMU-state functions called on raw pointers ([`raw_state`]).

#![deny(unsafe_op_in_unsafe_fn, clippy::undocumented_unsafe_blocks)]

pub mod raw_state;
pub mod support;
