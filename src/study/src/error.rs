//! Why the study or one of its tools failed.

use std::path::PathBuf;

/// An error of the study's runner and tools.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Building or packaging the FMUs.
    #[error(transparent)]
    Build(#[from] fmu_build::BuildError),
    /// A closed loop, or a call on the FMUs outside one (the controller's settings).
    #[error(transparent)]
    Loop(#[from] cosim::Error),
    /// The command line or a `--params` file.
    #[error("{0}")]
    Usage(String),
    /// Reading or writing a file.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// One case of the study failed.
    #[error("{case}: {source}")]
    Case {
        case: String,
        #[source]
        source: Box<Error>,
    },
    /// A case the workers did not run.
    #[error("a case was not run")]
    NotRun,
}

impl Error {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Error {
        let path = path.into();
        move |source| Error::Io { path, source }
    }
}

/// What the hosts refuse is a [`cosim::Error`] whether in a loop or not.
macro_rules! through_cosim {
    ($($from:ty),*) => {$(
        impl From<$from> for Error {
            fn from(e: $from) -> Error {
                Error::Loop(e.into())
            }
        }
    )*};
}
through_cosim!(
    fmi2_host::LoadError,
    fmi2_host::CallError,
    fmi2_host::Error,
    fmi2_host::VariableError,
    fmi2_host::InstantiateError
);
