//! Why a campaign could not run or keep its results.

use crate::spec::SpecError;
use std::path::PathBuf;

/// An error of a campaign run (a finding, such as a diverged scenario, is not one).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The campaign file.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// Loading an FMU.
    #[error(transparent)]
    Load(#[from] fmi2_host::LoadError),
    /// A scenario whose parameters or initialization the FMUs refuse.
    #[error("scenario {id}: {source}")]
    Scenario {
        id: usize,
        #[source]
        source: cosim::Error,
    },
    /// The `[controller]`/`[plant]` tables pass alone but not together.
    #[error("{origin}: the [controller]/[plant] tables are refused: {source}")]
    Tables {
        origin: String,
        #[source]
        source: Box<Error>,
    },
    /// A range of `--ids`.
    #[error("--ids {part}: {what}")]
    Ids { part: String, what: String },
    /// Reading or writing a file of the campaign's folder.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A line of a folder's scenarios.csv.
    #[error("{}: line {line}: {source}", path.display())]
    Csv {
        path: PathBuf,
        line: usize,
        #[source]
        source: crate::output::RowError,
    },
    /// The output folder is not the one this run can use (it holds another campaign,
    /// or not all of this one), with what to do.
    #[error("{0}")]
    Folder(String),
    /// A refusal reported as text.
    #[error("{0}")]
    Host(String),
    /// What the FMI 2.0 host refused (an unknown variable, a value that does not
    /// parse, an FMU that returned no instance).
    #[error(transparent)]
    Host2(#[from] fmi2_host::Error),
}

impl Error {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Error {
        let path = path.into();
        move |source| Error::Io { path, source }
    }
}

impl From<fmi2_host::VariableError> for Error {
    fn from(e: fmi2_host::VariableError) -> Error {
        Error::Host2(e.into())
    }
}

impl From<fmi2_host::InstantiateError> for Error {
    fn from(e: fmi2_host::InstantiateError) -> Error {
        Error::Host2(e.into())
    }
}

/// Other tools report refusals as text.
impl From<String> for Error {
    fn from(message: String) -> Error {
        Error::Host(message)
    }
}
