//! Why a run, the study or one of its tools failed.

use std::path::PathBuf;

/// An error of the study's loops, runner and tools.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Building or packaging the FMUs.
    #[error(transparent)]
    Build(#[from] fmu_build::BuildError),
    /// Loading an FMU.
    #[error(transparent)]
    Load(#[from] fmi2_host::LoadError),
    /// An FMI 2.0 call that returned an error status, with what the FMU logged.
    #[error(transparent)]
    Call(#[from] fmi2_host::CallError),
    /// An FMI 3.0 call that returned an error status, with what the FMU logged.
    #[error(transparent)]
    Call3(#[from] fmi3_host::CallError3),
    /// What a host's by-name API or instantiation refused (an unknown variable, a
    /// value that does not parse, an FMU that returned no instance), in its words.
    #[error("{0}")]
    Host(String),
    /// A parameter the models' own description refuses (the direct loop).
    #[error("{0}")]
    Parameter(String),
    /// A model refused to initialize or to step (the direct loop), with its message.
    #[error("{0}")]
    Model(String),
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

/// The exit of one of the study's tools: success, or `<tool>: <error>` on stderr
/// and failure.
pub fn exit_with<E: std::fmt::Display>(
    tool: &str,
    result: Result<(), E>,
) -> std::process::ExitCode {
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{tool}: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

/// The hosts' by-name API reports refusals as text.
impl From<String> for Error {
    fn from(message: String) -> Error {
        Error::Host(message)
    }
}

/// For the one module that still reports errors as text (the host-conditions
/// sweep); goes with it when that module returns [`Error`].
impl From<Error> for String {
    fn from(e: Error) -> String {
        e.to_string()
    }
}
