//! The errors every FMI host has, whatever its version: loading an archive
//! ([`LoadError`]), a call's error status ([`CallError`]) and any refusal of the
//! host ([`HostError`]). What differs between versions (the model description's
//! errors, the variables', the binary's, instantiation's, the status type) is named
//! by the version's [`FmiVersion`].

use crate::{ExtractError, LibraryError};
use std::fmt::Debug;
use std::path::Path;

/// The error types of one FMI version's host (a marker type in `fmi2-host` and
/// `fmi3-host`).
pub trait FmiVersion: Debug + 'static {
    /// What a function returns (`fmi2Status`, `fmi3Status`).
    type Status: Debug + Clone + PartialEq + Eq + Send + Sync + 'static;
    /// What the host cannot read in a model description.
    type Description: std::error::Error + Send + Sync + 'static;
    /// A variable or a value named by the caller that the description does not have.
    type Variable: std::error::Error + Send + Sync + 'static;
    /// What is wrong with the binary of an FMU.
    type Binary: std::error::Error + Send + Sync + 'static;
    /// Why an instance was not made.
    type Instantiate: std::error::Error + Send + Sync + 'static;
}

/// Why loading an FMU failed; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum LoadError<V: FmiVersion> {
    #[error("{0}: {1}")]
    Open(String, #[source] std::io::Error),
    #[error("{0}: not a readable FMU archive: {1}")]
    Archive(String, #[source] zip::result::ZipError),
    #[error("{0}: modelDescription.xml: {1}")]
    ModelDescription(String, #[source] V::Description),
    #[error("{0}: {1}")]
    Binary(String, #[source] V::Binary),
}

/// Unzips the FMU at `path` into a fresh folder named after `prefix` ([`crate::extract`])
/// and reads its modelDescription.xml with `parse`: the folder and what `parse` read.
pub fn unpack<V: FmiVersion, Info>(
    path: &Path,
    prefix: &str,
    parse: impl FnOnce(&str) -> Result<Info, V::Description>,
) -> Result<(std::path::PathBuf, Info), LoadError<V>> {
    let at = || path.display().to_string();
    let dir = crate::extract(path, prefix).map_err(|e| match e {
        ExtractError::Open(e) => LoadError::Open(at(), e),
        ExtractError::Archive(e) | ExtractError::Extract(e) => LoadError::Archive(at(), e),
    })?;
    let xml = std::fs::read_to_string(dir.join("modelDescription.xml"))
        .map_err(|e| LoadError::Open(format!("{}: modelDescription.xml", at()), e))?;
    let info = parse(&xml).map_err(|e| LoadError::ModelDescription(at(), e))?;
    Ok((dir, info))
}

/// A status other than OK and Warning from a call, with what the FMU logged.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{function} returned {status:?}: {}", log.join("; "))]
pub struct CallError<S: Debug> {
    pub status: S,
    pub function: &'static str,
    pub log: Vec<String>,
}

/// Any error of a host (what its by-name API returns).
#[derive(Debug, thiserror::Error)]
pub enum HostError<V: FmiVersion> {
    #[error(transparent)]
    Load(#[from] LoadError<V>),
    #[error(transparent)]
    Description(V::Description),
    #[error(transparent)]
    Variable(V::Variable),
    #[error(transparent)]
    Instantiate(V::Instantiate),
    #[error(transparent)]
    Call(#[from] CallError<V::Status>),
    #[error(transparent)]
    Library(#[from] LibraryError),
}

/// For the callers that still report errors as text.
impl<V: FmiVersion> From<HostError<V>> for String {
    fn from(e: HostError<V>) -> String {
        e.to_string()
    }
}

/// Declares a host's FMI version for the errors every host has, in the host's error
/// module: the marker type and its [`FmiVersion`] impl, the host's names of
/// [`LoadError`], [`CallError`] and [`HostError`] for it, the `From` impls of its
/// [`HostError`] for the version's own errors (generic ones would overlap), and the
/// module `host_errors` that [`from_host_errors!`] reads. Each type is named by an
/// identifier in scope.
#[macro_export]
macro_rules! fmi_version {
    (
        $(#[$doc:meta])*
        $version:ident {
            Status = $status:ident, Description = $description:ident, Variable = $variable:ident,
            Binary = $binary:ident, Instantiate = $instantiate:ident $(,)?
        }
        Load = $load:ident, Call = $call:ident, Any = $any:ident;
    ) => {
        $(#[$doc])*
        #[derive(Debug)]
        pub enum $version {}

        impl $crate::FmiVersion for $version {
            type Status = $status;
            type Description = $description;
            type Variable = $variable;
            type Binary = $binary;
            type Instantiate = $instantiate;
        }

        /// Why loading the FMU failed; each names the file.
        pub type $load = $crate::LoadError<$version>;
        /// An error status from a call, with what the FMU logged.
        pub type $call = $crate::CallError<$status>;
        /// Any error of the host (what its by-name API returns).
        pub type $any = $crate::HostError<$version>;

        $crate::fmi_version!(@from $any: Description = $description, Variable = $variable,
            Instantiate = $instantiate);

        /// The host's error types under the names every host gives them (what
        /// `fmu_loader::from_host_errors!` converts).
        pub mod host_errors {
            pub use super::{
                $any as Any, $call as Call, $description as Description,
                $instantiate as Instantiate, $load as Load, $variable as Variable,
            };
        }
    };
    (@from $any:ident: $($variant:ident = $e:ident),*) => {$(
        impl From<$e> for $any {
            fn from(e: $e) -> Self {
                $crate::HostError::$variant(e)
            }
        }
    )*};
}

/// The `From` impls of an error type with one variant per host (holding that host's
/// [`HostError`]) for every kind of the hosts' errors, so that `?` works on any call
/// of either host; a [`LibraryError`] goes to the first. Each host names its kinds
/// in its module `host_errors` ([`fmi_version!`]):
/// `from_host_errors!(ToolError { Host: fmi2_host, Host3: fmi3_host })`.
#[macro_export]
macro_rules! from_host_errors {
    ($target:ident { $first:ident: $first_host:ident $(, $variant:ident: $host:ident)* $(,)? }) => {
        impl From<$crate::LibraryError> for $target {
            fn from(e: $crate::LibraryError) -> Self {
                $target::$first(e.into())
            }
        }
        $crate::from_host_errors!(@kinds $target $first: $first_host $(, $variant: $host)*);
    };
    (@kinds $target:ident $($variant:ident: $host:ident),*) => {$(
        $crate::from_host_errors!(@kind $target $variant: $host => Load, Call, Description, Variable, Instantiate);
    )*};
    (@kind $target:ident $variant:ident: $host:ident => $($kind:ident),*) => {$(
        impl From<$host::host_errors::$kind> for $target {
            fn from(e: $host::host_errors::$kind) -> Self {
                $target::$variant($host::host_errors::Any::from(e))
            }
        }
    )*};
}
