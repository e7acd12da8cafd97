//! Why a control update fails; a leaf module, so that the surfaces, the estimators
//! and the controller all return it without depending on each other.

use std::fmt;

/// Why a control update failed. No output is produced then (never a non-finite torque).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControlError {
    /// The FTSM equivalent control is singular (`e = 0` with `ė ≠ 0`) at joint index `joint`
    /// (0-based).
    SurfaceSingular {
        /// 0-based joint index.
        joint: usize,
    },
    /// A value was not finite (or, for `dt`, not positive): `what` names it.
    NonFinite {
        /// What was not finite, e.g. `"q"`, `"model"`, `"tau"`.
        what: &'static str,
    },
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::SurfaceSingular { joint } => write!(
                f,
                "FTSM sliding surface singular at joint index {joint} (e = 0 with nonzero error rate)"
            ),
            ControlError::NonFinite { what } => write!(f, "non-finite or invalid value: {what}"),
        }
    }
}

impl std::error::Error for ControlError {}
