//! Why building or packaging failed: each error names the file, entry or program.

use std::path::PathBuf;

/// An error of the packager.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The build command could not be started.
    #[error("cannot run {program:?}: {source}")]
    Spawn {
        program: std::ffi::OsString,
        #[source]
        source: std::io::Error,
    },
    /// The build command ran and failed.
    #[error("{program:?} failed: {status}")]
    Command {
        program: std::ffi::OsString,
        status: std::process::ExitStatus,
    },
    /// Reading or writing a file.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Writing an entry of an archive (or finishing the archive, named by its path).
    #[error("{entry}: {source}")]
    Zip {
        entry: String,
        #[source]
        source: zip::result::ZipError,
    },
    /// A committed model description is missing.
    #[error("{}: {source} (run `cargo run -p fmu-build -- --write-descriptions`)", path.display())]
    NoCommittedDescription {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A committed model description differs from the code's.
    #[error("{} is out of date with the variables declared in the code; run `cargo run -p fmu-build -- --write-descriptions` and commit it", .0.display())]
    StaleDescription(PathBuf),
    /// The committed SSD is not the system of the FMUs (what is wrong, and where).
    #[error("{}: {message}", path.display())]
    Ssd { path: PathBuf, message: String },
    /// The SSP needs an FMU that was not packaged.
    #[error("{0} was not packaged")]
    NotPackaged(String),
    /// The README lacks a marker of its generated section.
    #[error("README.md has no {0}")]
    ReadmeMarker(&'static str),
}

impl BuildError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> BuildError {
        let path = path.into();
        move |source| BuildError::Io { path, source }
    }
    /// A zip error on `entry`.
    pub fn zip(entry: impl ToString) -> impl FnOnce(zip::result::ZipError) -> BuildError {
        let entry = entry.to_string();
        move |source| BuildError::Zip { entry, source }
    }
}
