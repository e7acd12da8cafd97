//! Why a call of the importer failed, one type per kind of operation: loading the
//! archive ([`LoadError`]), reading its model description ([`DescriptionError`]),
//! finding a variable or a value by name ([`VariableError`]), instantiating
//! ([`InstantiateError`]), an FMI function's error status ([`CallError`]), and
//! [`Error`], any of them (what the by-name API returns). Those every host has are
//! `fmu-loader`'s, for the version [`Fmi2`].

use crate::xml::XmlError;
use fmi2_sys::Fmi2Status;
use fmu_loader::LibraryError;

fmu_loader::fmi_version! {
    /// FMI 2.0, for the errors every host has ([`fmu_loader`]'s).
    Fmi2 { Status = Fmi2Status, Description = DescriptionError, Variable = VariableError,
        Binary = BinaryError, Instantiate = InstantiateError }
    Load = LoadError, Call = CallError, Any = Error;
}

/// What is wrong with the binary of an FMU.
#[derive(Debug, thiserror::Error)]
pub enum BinaryError {
    /// It does not load, or lacks one of the 34 common and Co-Simulation functions.
    #[error(transparent)]
    Library(#[from] LibraryError),
    /// It exports some of the ten Model Exchange functions but not this one.
    #[error("the binary exports Model Exchange functions but not {0}")]
    PartialModelExchange(&'static str),
}

/// What the master cannot read in a model description.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DescriptionError {
    #[error(transparent)]
    Xml(#[from] XmlError),
    /// An element the master needs is not there (`fmiModelDescription`, `CoSimulation`).
    #[error("no {0} element")]
    NoElement(&'static str),
    /// An element lacks an attribute the master needs.
    #[error("{element} without {attribute}")]
    NoAttribute {
        element: &'static str,
        attribute: &'static str,
    },
    #[error("Item outside a SimpleType")]
    ItemOutsideType,
    /// A ScalarVariable without a Real, Integer, Boolean or Enumeration element.
    #[error("variable {0}: no type element")]
    NoTypeElement(String),
    /// A ScalarVariable of a type the master does not read (String).
    #[error("variable {0}: unsupported type element")]
    UnsupportedType(String),
}

/// A variable or a value named by the caller that the description does not have.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum VariableError {
    #[error("{model}: no variable named {name}")]
    Unknown { model: String, name: String },
    #[error("{0} is not an enumeration")]
    NotEnumeration(String),
    #[error("{item} is not an item of {enumeration}")]
    NoItem { item: String, enumeration: String },
    /// A value that does not parse as the variable's type.
    #[error("{name} = {value}: {reason}")]
    BadValue {
        name: String,
        value: String,
        reason: String,
    },
}

/// Why an instance was not made.
#[derive(Debug, thiserror::Error)]
pub enum InstantiateError {
    /// The instance name, GUID or resource location holds a NUL byte.
    #[error("an argument of fmi2Instantiate holds a NUL byte: {0}")]
    Nul(#[from] std::ffi::NulError),
    /// The FMU returned NULL, with what it logged.
    #[error("fmi2Instantiate returned NULL: {}", log.join("; "))]
    Refused { log: Vec<String> },
}

/// For the callers that still report errors as text.
macro_rules! into_text {
    ($($e:ty),*) => {$(
        impl From<$e> for String {
            fn from(e: $e) -> String {
                e.to_string()
            }
        }
    )*};
}
into_text!(VariableError, InstantiateError);
