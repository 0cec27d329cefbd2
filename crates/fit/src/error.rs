//! What can go wrong in a fit.

/// A fit that cannot start (bad data, bad keys, bad bounds: the caller's input) or
/// whose computation failed.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// The input is wrong; the message names the file or key, the value and what is
    /// valid.
    #[error("{0}")]
    Input(String),
    /// The model could not be evaluated at the start values, or no start converged.
    #[error("{0}")]
    Computation(String),
}

impl FitError {
    /// An input error.
    pub fn input(m: impl Into<String>) -> Self {
        Self::Input(m.into())
    }

    /// A computation error.
    pub fn computation(m: impl Into<String>) -> Self {
        Self::Computation(m.into())
    }

    /// Whether the caller's input is at fault (exit code 2 on the command line).
    pub fn is_input(&self) -> bool {
        matches!(self, Self::Input(_))
    }
}
