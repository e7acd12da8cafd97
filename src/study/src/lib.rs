//! The paper's section V study, run through the packaged FMUs.
//!
//! [`run_study`] builds and packages `Puma560.fmu` and `Aftc.fmu` if needed, loads
//! them with the master of [`fmi2_host`] (unzip, dlopen, C ABI), runs every
//! scenario of section V in parallel through [`cosim::closed_loop::run_fmus`] (each
//! scenario with its own instances), and evaluates the runs: Tables I and II (RMSE of
//! the tracking error per link against the published values), the fault detection
//! and isolation of Figs. 2, 4 and 6, the BD / SOED comparison of Fig. 7, the surface
//! comparison of Fig. 11, and the paper's claims, each judged HOLDS or FAILS with the
//! numbers behind it. [`write_outputs`] writes `tables.csv`, `tables.md`,
//! `claims.md`, `study.json` and one decimated time series per scenario
//! (`series/<id>.csv`), which `scripts/plot_study.py` turns into the figures.
//!
//! Every number comes from the FMUs' outputs; the model crates are not called.
//!
//! Readings (see the paper's equations page, section 5): the arm starts at rest at
//! q = 0 (so joint 2 starts with an error rate of ω, since qd_ref(0) = (0, -ω, 0)),
//! 30 s at h = 1 ms, the controller's defaults except what a scenario selects.

// Per-joint arrays are indexed side by side (error, flags, onsets of joint i).
#![allow(clippy::needless_range_loop)]
// The study only calls the FMUs through fmi2-host's safe API.
#![forbid(unsafe_code)]

pub mod claims;
mod error;
pub mod evaluation;
mod format;
pub mod options;
pub mod output;
pub mod runner;
pub mod scenarios;
pub mod settings;

// The study's API at the crate root, as before the split into modules.
pub use claims::{claims, claims_markdown, claims_text};
pub use error::Error;
pub use evaluation::{
    convergence_time, CaseResult, Claim, Convergence, Detection, Row, Stop, Study, Table,
    VelocityEstimate,
};
pub use options::{parse_params, usage, Options};
pub use output::{
    series_csv, study_json, tables_csv, tables_markdown, tables_text, write_outputs, DECIMATION,
};
pub use runner::{run_cases, run_study, run_study_with};
pub use scenarios::{
    cases, Case, Fault, Purpose, AFTC_STW, CONVERGENCE_BOUND, DETECTION_WINDOW, ENCODER_RESOLUTION,
    FAULT_1_TIME, FAULT_2_TIMES, OFFSET, PAPER_TABLE_I, PAPER_TABLE_II, STARTUP, VARIANTS,
};
pub use settings::{controller_settings, ControllerSettings};
