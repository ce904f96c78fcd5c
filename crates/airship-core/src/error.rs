//! The core's errors as one type, for programs that handle several kinds with `?`. Each kind keeps
//! its own typed error (with its fields); the CLI and other front ends word the messages.

use crate::linear::LinearError;
use crate::modes::SweepError;
use crate::sim::SimError;
use crate::trim::TrimError;
use crate::vehicle::SpecError;

/// Anything the core can refuse or fail at.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A vehicle description that cannot be built (`Model::new`): the field and what is wrong.
    Spec(SpecError),
    /// No trim: the equation that does not close, by how much, and the best point.
    Trim(TrimError),
    /// A speed of a mode sweep that could not be trimmed.
    Sweep(SweepError),
    /// A simulation that could not start or stopped (non-finite state, bad step).
    Simulation(SimError),
    /// A linear analysis refused (a non-finite or non-square matrix, an index out of range).
    Linear(LinearError),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Spec(e) => e.fmt(f),
            Error::Trim(e) => e.fmt(f),
            Error::Sweep(e) => e.fmt(f),
            Error::Simulation(e) => e.fmt(f),
            Error::Linear(e) => e.fmt(f),
        }
    }
}

/// Transparent: `Display` already prints the inner error, so `source` is the inner error's own
/// source (none of the core's errors has one), and an error-chain printer shows each message once.
impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Spec(e) => std::error::Error::source(e),
            Error::Trim(e) => std::error::Error::source(e),
            Error::Sweep(e) => std::error::Error::source(e),
            Error::Simulation(e) => std::error::Error::source(e),
            Error::Linear(e) => std::error::Error::source(e),
        }
    }
}

impl From<SpecError> for Error {
    fn from(e: SpecError) -> Self {
        Error::Spec(e)
    }
}
impl From<TrimError> for Error {
    fn from(e: TrimError) -> Self {
        Error::Trim(e)
    }
}
impl From<SweepError> for Error {
    fn from(e: SweepError) -> Self {
        Error::Sweep(e)
    }
}
impl From<SimError> for Error {
    fn from(e: SimError) -> Self {
        Error::Simulation(e)
    }
}
impl From<LinearError> for Error {
    fn from(e: LinearError) -> Self {
        Error::Linear(e)
    }
}
