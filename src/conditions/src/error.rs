//! Why a run of the condition matrix failed.

/// An error of the condition matrix and its binary.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A closed loop, or a call on the FMUs in the matrix's own loop (what the host
    /// refused, with the function's name, status and log).
    #[error(transparent)]
    Loop(#[from] cosim::Error),
    /// A run that ended before its stop time (an FMU discarded a step).
    #[error("{condition}: the run stopped: {message}")]
    Stopped {
        /// The condition's name.
        condition: &'static str,
        /// What the FMU reported.
        message: String,
    },
}

impl Error {
    /// `trace` if its run reached the stop time, else [`Error::Stopped`] for `condition`.
    pub fn unless_stopped(
        condition: &'static str,
        mut trace: cosim::closed_loop::Trace,
    ) -> Result<cosim::closed_loop::Trace, Error> {
        match trace.stopped.take() {
            Some(message) => Err(Error::Stopped { condition, message }),
            None => Ok(trace),
        }
    }
}
