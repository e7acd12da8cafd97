//! The closed loops over the packaged FMUs, and the runs they are compared with.
//!
//! - [`closed_loop`]: one run of `Puma560.fmu` and `Aftc.fmu` through their FMI 2.0
//!   C ABI ([`closed_loop::run_fmus`], in the master order of the interface page;
//!   [`closed_loop::run_fmus_jacobi`], as the SSP runners step), the same loop on the
//!   models' Rust code ([`closed_loop::run_direct`], no FMI in between), what a run
//!   records ([`closed_loop::Trace`], [`closed_loop::Summary`]);
//! - [`closed_loop3`]: the loop through the FMI 3.0 FMUs, call for call;
//! - [`exchange`]: what that loop needs of each host ([`exchange::LoopInstance`]), so
//!   that it is written once for both;
//! - [`reference`]: the plant's physics alone for a documented input, which the
//!   importer tests compare Puma560.fmu with.
//!
//! The study, the campaigns and the conformance tests drive these loops; the binaries
//! `closed-loop` and `reference-plant` write their trajectories as CSV for the
//! importer tests (tests/python).

// Per-joint arrays are indexed side by side (q, qd, tau of joint i).
#![allow(clippy::needless_range_loop)]
// The loops only call the FMUs through the hosts' safe APIs.
#![forbid(unsafe_code)]

pub mod closed_loop;
pub mod closed_loop3;
mod error;
pub mod exchange;
pub mod reference;

pub use error::Error;
/// The exit of one of the project's tools (the closed-loop binary, the study's).
pub use fmu_build::exit_with;
