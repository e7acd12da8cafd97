//! Why a closed loop or a reference run failed.

use std::path::PathBuf;

/// An error of the closed loops, the reference runs and their binaries.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A refusal reported as text (the host-conditions sweep).
    #[error("{0}")]
    Host(String),
    /// What the FMI 2.0 host refused (loading an FMU, a call's error status with what
    /// the FMU logged, an unknown variable, a value that does not parse, an FMU that
    /// returned no instance).
    #[error(transparent)]
    Host2(#[from] fmi2_host::Error),
    /// What the FMI 3.0 host refused.
    #[error(transparent)]
    Host3(#[from] fmi3_host::Error3),
    /// A parameter the models' own description refuses (the direct loop).
    #[error("{0}")]
    Parameter(String),
    /// A model refused to initialize or to step (the direct loop), with its message.
    #[error("{0}")]
    Model(String),
    /// A reference experiment that cannot run (a step that is not positive, an
    /// unknown input signal).
    #[error("{0}")]
    Experiment(String),
    /// Reading or writing a file.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

impl Error {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Error {
        let path = path.into();
        move |source| Error::Io { path, source }
    }
}

fmu_loader::from_host_errors!(Error {
    Host2: fmi2_host,
    Host3: fmi3_host
});

/// Other tools report refusals as text.
impl From<String> for Error {
    fn from(message: String) -> Error {
        Error::Host(message)
    }
}

/// For the one module that still reports errors as text (the study's host-conditions
/// sweep); goes with it when that module returns a typed error.
impl From<Error> for String {
    fn from(e: Error) -> String {
        e.to_string()
    }
}
