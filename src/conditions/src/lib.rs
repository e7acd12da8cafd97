//! The host conditions the fault diagnosis must hold in, through the packaged FMUs:
//! step sizes, variable steps, a Jacobi master and a quantized encoder ([`CONDITIONS`]),
//! the fault cases run under each ([`CUSTOM_FAULTS`], the paper's fault 1, a start-up
//! bias), and what a run of a case measures ([`Isolation`], [`flagged_samples`],
//! [`threshold_ratio`], [`widening_use`]). The tests (`tests/conditions.rs`,
//! `tests/conditions_encoder.rs`) judge the measures; the `conditions` binary prints
//! them as the README's table (or, with `--json`, for the fmpy test of the matrix).
//! [`ssp_cost`] measures what the SSP runners' Jacobi masters cost against the
//! interface page's order; the `ssp-cost` binary prints it as ssp/README.md's table.
//!
//! The loops are `cosim`'s; this crate only chooses how a host runs them.

// Per-joint arrays are indexed side by side (residual and threshold of joint i).
#![allow(clippy::needless_range_loop)]
// The matrix only calls the FMUs through fmi2-host's safe API.
#![forbid(unsafe_code)]

mod error;
mod matrix;
mod measures;
pub mod ssp_cost;

pub use error::Error;
pub use matrix::{
    fault_free_from_rest, fault_free_on_reference, paper1, paper1_onset, startup_bias, Condition,
    Fault, CONDITIONS, CUSTOM_FAULTS, ENCODER_16_BIT, STARTUP_FAULT_TIME,
};
pub use measures::{flagged_samples, threshold_ratio, widening_use, Isolation};
