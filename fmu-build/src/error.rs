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
    #[error("{}: {source}", path.display())]
    Ssd {
        path: PathBuf,
        #[source]
        source: Box<SsdError>,
    },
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

/// What is wrong with a system structure description: what the SSP packager refuses.
#[derive(Debug, thiserror::Error)]
pub enum SsdError {
    /// The document is not well-formed XML.
    #[error(transparent)]
    Xml(#[from] fmi2_host::xml::XmlError),
    #[error("<{tag}> at byte {at} has no {attribute} attribute")]
    MissingAttribute {
        tag: String,
        at: usize,
        attribute: String,
    },
    /// An element outside the one it belongs in (`a component`, `a connector`, ...).
    #[error("<{tag}> at byte {at} outside {parent}")]
    Outside {
        tag: String,
        at: usize,
        parent: &'static str,
    },
    #[error("two components named {0}")]
    TwoComponents(String),
    #[error("connector {0} has no type element")]
    UntypedConnector(String),
    #[error("parameter {0} has no value element")]
    NoValue(String),
    #[error("SSP version {0:?}, expected \"1.0\"")]
    Version(String),
    #[error("no component")]
    NoComponent,
    #[error("component {component}: source {file:?} is none of resources/<modelIdentifier>.fmu")]
    UnknownSource { component: String, file: String },
    /// A connector or a bound parameter (`what`: empty or `parameter `) that is no
    /// variable of the component's FMU.
    #[error("component {component}: {what}{name} is no variable of {file}")]
    NoVariable {
        component: String,
        what: &'static str,
        name: String,
        file: String,
    },
    #[error("component {component}: {connector} has causality {causality:?}, not a connector")]
    NotAConnector {
        component: String,
        connector: String,
        causality: fmi2_export::Causality,
    },
    #[error(
        "component {component}: connector {connector} is kind {kind}, the variable is {variable}"
    )]
    Kind {
        component: String,
        connector: String,
        kind: String,
        variable: &'static str,
    },
    #[error(
        "component {component}: connector {connector} is {element}, the variable is {variable}"
    )]
    ConnectorType {
        component: String,
        connector: String,
        element: String,
        variable: &'static str,
    },
    #[error("component {component}: {parameter} has causality {causality:?}, it cannot be bound")]
    Unbindable {
        component: String,
        parameter: String,
        causality: fmi2_export::Causality,
    },
    #[error("component {component}: parameter {parameter} = {value}: {why}")]
    BadValue {
        component: String,
        parameter: String,
        value: String,
        why: ValueError,
    },
    #[error("no connection")]
    NoConnection,
    /// A connection (`start -> end`) from or to an element that is no component.
    #[error("connection {connection}: no component {component}")]
    NoElement {
        connection: String,
        component: String,
    },
    #[error("connection {connection}: {component} has no connector {connector}")]
    NoConnector {
        connection: String,
        component: String,
        connector: String,
    },
    #[error("connection {connection} goes from {from} to {to}, not output to input")]
    Direction {
        connection: String,
        from: String,
        to: String,
    },
    #[error("connection {connection}: {from} to {to}")]
    Types {
        connection: String,
        from: String,
        to: String,
    },
    #[error("{0} is the end of two connections")]
    TwoConnections(String),
    #[error("input {0} is not connected")]
    Unconnected(String),
}

/// Why a bound parameter's value is refused.
#[derive(Debug, thiserror::Error)]
pub enum ValueError {
    #[error("not a finite number")]
    NotFinite,
    #[error(transparent)]
    Integer(#[from] std::num::ParseIntError),
    #[error(transparent)]
    Boolean(#[from] std::str::ParseBoolError),
    #[error("no item of {enumeration} has the value {value}")]
    NoItem { enumeration: String, value: i32 },
    #[error("bound as {element}, the variable is {variable}")]
    BoundAs { element: String, variable: String },
}
