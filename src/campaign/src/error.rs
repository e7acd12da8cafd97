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
    /// What a host's by-name API refused, in its words.
    #[error("{0}")]
    Host(String),
}

impl Error {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Error {
        let path = path.into();
        move |source| Error::Io { path, source }
    }
}

/// The hosts' by-name API reports refusals as text.
impl From<String> for Error {
    fn from(message: String) -> Error {
        Error::Host(message)
    }
}
