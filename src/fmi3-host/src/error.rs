//! Why a call of the FMI 3.0 importer failed, one type per kind of operation:
//! loading ([`LoadError3`]), reading the model description ([`DescriptionError3`]),
//! a variable or value by name ([`VariableError3`]), instantiating
//! ([`InstantiateError3`]), an FMI function's error status ([`CallError3`]), and
//! [`Error3`], any of them (what the by-name API returns). Those every host has are
//! `fmu-loader`'s, for the version [`Fmi3`].

use fmu_loader::LibraryError;
use std::ffi::c_int;

fmu_loader::fmi_version! {
    /// FMI 3.0, for the errors every host has ([`fmu_loader`]'s); a binary that does
    /// not load or lacks a function of [`crate::Functions`] is a `LibraryError`.
    Fmi3 { Status = c_int, Description = DescriptionError3, Variable = VariableError3,
        Binary = LibraryError, Instantiate = InstantiateError3 }
    Load = LoadError3, Call = CallError3, Any = Error3;
}

/// What the master cannot read in an FMI 3.0 model description.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DescriptionError3 {
    #[error("not an FMI 3.0 model description")]
    NotFmi3,
    #[error("no {0} element")]
    NoElement(&'static str),
    /// An element lacks an attribute the master needs (for a variable, its name).
    #[error("{element} without {attribute}")]
    NoAttribute {
        element: String,
        attribute: &'static str,
    },
    #[error("Item outside an EnumerationType")]
    ItemOutsideType,
    #[error("Dimension before any variable")]
    DimensionFirst,
}

/// A variable or a value named by the caller that the description does not have.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum VariableError3 {
    #[error("no variable {0}")]
    Unknown(String),
    /// `name[k]` with a missing bracket or an index that is not a number.
    #[error("{0}: bad index")]
    BadIndex(String),
    #[error("{name}: {array} has {len} elements, not {index}")]
    OutOfRange {
        name: String,
        array: String,
        len: usize,
        index: usize,
    },
    /// A value that does not parse as the variable's type.
    #[error("{name} = {value}: not {expected}")]
    BadValue {
        name: String,
        value: String,
        expected: &'static str,
    },
    #[error("{0}: no enumeration type")]
    NoEnumerationType(String),
    #[error("{name}: type {kind} is not settable here")]
    NotSettable { name: String, kind: String },
}

/// Why an instance was not made.
#[derive(Debug, thiserror::Error)]
pub enum InstantiateError3 {
    /// The instance name, token or resource location holds a NUL byte.
    #[error("an argument of fmi3Instantiate* holds a NUL byte: {0}")]
    Nul(#[from] std::ffi::NulError),
    /// The FMU returned NULL, with what it logged.
    #[error("{function} returned NULL: {}", log.join("; "))]
    Refused {
        function: &'static str,
        log: Vec<String>,
    },
}
