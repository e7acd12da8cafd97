//! What the binaries share: why a tool failed ([`ToolError`]), the resident set size
//! they watch (soak, reload) and how their tests read it, and the lifecycle of an
//! instance they repeat.

use crate::adversary::{LegalCalls, RunError, Target, Violation};
use fmi2_host::{Fmu, Instance};
use std::collections::HashMap;
use std::path::PathBuf;

/// Why a tool (`fuzz-fmu`, `soak`, `reload`, `fmu-state-tool`) failed.
#[derive(Debug, thiserror::Error)]
pub enum ToolError {
    /// A wrong command line.
    #[error("{0}")]
    Usage(String),
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Violation(#[from] Violation),
    /// What the FMI 2.0 importer refused (loading, a call's error status, an unknown
    /// variable, an FMU that returned no instance, a library that did not unload).
    #[error(transparent)]
    Host(#[from] fmi2_host::Error),
    /// What the FMI 3.0 importer refused.
    #[error(transparent)]
    Host3(#[from] fmi3_host::Error3),
    /// A property the tool checks does not hold.
    #[error("{0}")]
    Failed(String),
}

impl ToolError {
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| ToolError::Io { path, source }
    }
}

fmu_loader::from_host_errors!(ToolError {
    Host: fmi2_host,
    Host3: fmi3_host
});

/// The resident set size of this process in KiB (0 where /proc is not there).
pub fn rss_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    // SAFETY: sysconf has no preconditions.
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) }.max(1) as u64;
    pages * page / 1024
}

/// Runs a tool binary with `args`, fails the calling test if it fails, and returns
/// its `name number` lines (the RSS readings) with its standard output.
pub fn readings(binary: &str, args: &[&str]) -> (HashMap<String, u64>, String) {
    let out = std::process::Command::new(binary)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{binary} runs: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{binary} failed: {stdout}{stderr}");
    let values = stdout
        .lines()
        .filter_map(|l| {
            let (k, v) = l.split_once(' ')?;
            Some((k.to_string(), v.parse().ok()?))
        })
        .collect();
    (values, stdout)
}

/// A new instance of `fmu` set up for 1 s, initialized, stepped 100 times by 1 ms
/// with the reference inputs, handed to `then`, terminated and freed.
pub fn lifecycle(
    fmu: &Fmu,
    target: &Target<'_>,
    name: &str,
    then: impl FnOnce(&Instance<'_>) -> Result<(), ToolError>,
) -> Result<(), ToolError> {
    let mut inst = fmu.instantiate(name, false)?;
    inst.setup_experiment(0.0, Some(1.0))?;
    inst.enter_initialization_mode()?;
    inst.exit_initialization_mode()?;
    // SAFETY: a live instance of this FMU.
    let bits = unsafe { target.drive(inst.component, 0.0, 100) }?;
    if bits.is_empty() {
        return Err(ToolError::Failed("no outputs".into()));
    }
    then(&inst)?;
    inst.terminate()?;
    Ok(()) // dropped: fmi2FreeInstance
}

/// The exit status of a tool: success, 1 when a property it checks does not hold
/// (`Ok(false)`), 2 with the error on standard error when it could not run.
#[cfg(feature = "tools")]
pub fn exit_code(tool: &str, result: Result<bool, ToolError>) -> std::process::ExitCode {
    use std::process::ExitCode;
    let holds = |h| {
        if h {
            ExitCode::SUCCESS
        } else {
            ExitCode::FAILURE
        }
    };
    fmu_build::exit_with_code(tool, result.map(holds), 2)
}
