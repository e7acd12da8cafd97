//! How the project's tools end (the closed-loop and study binaries, the conformance
//! tools): what they return, or `<tool>: <error>` on standard error and a failure.

use std::process::{ExitCode, Termination};

/// The exit of a tool: what `result` holds (`()` is success), or `<tool>: <error>` on
/// standard error and exit code 1.
pub fn exit_with<T: Termination, E: std::fmt::Display>(
    tool: &str,
    result: Result<T, E>,
) -> ExitCode {
    exit_with_code(tool, result, 1)
}

/// [`exit_with`] with the exit code of an error (a tool whose code 1 says that a
/// property it checks does not hold fails with another one when it could not run).
pub fn exit_with_code<T: Termination, E: std::fmt::Display>(
    tool: &str,
    result: Result<T, E>,
    error_code: u8,
) -> ExitCode {
    match result {
        Ok(value) => value.report(),
        Err(e) => {
            eprintln!("{tool}: {e}");
            ExitCode::from(error_code)
        }
    }
}
