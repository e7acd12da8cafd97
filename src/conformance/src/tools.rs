//! What the binaries share: why a tool failed ([`ToolError`]), and the resident set
//! size they watch (soak, reload).

use crate::adversary::{RunError, Violation};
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
    Load(#[from] fmi2_host::LoadError),
    #[error(transparent)]
    Call(#[from] fmi2_host::CallError),
    #[error(transparent)]
    Call3(#[from] fmi3_host::CallError3),
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Violation(#[from] Violation),
    /// An importer function that reports its failure as text.
    #[error("{0}")]
    Host(String),
    /// A property the tool checks does not hold.
    #[error("{0}")]
    Failed(String),
}

impl ToolError {
    /// The error of an importer function that reports its failure as text.
    pub fn host(message: impl Into<String>) -> Self {
        ToolError::Host(message.into())
    }
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| ToolError::Io { path, source }
    }
}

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
