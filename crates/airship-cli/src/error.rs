//! How a command fails, and the exit code each kind of failure gives (documented in the README's
//! "Exit codes" paragraph and in `airship --help`).

use crate::input::InputError;
use std::fmt;

/// Every requested result exists.
pub const EXIT_OK: i32 = 0;
/// `airship validate`: at least one check failed.
pub const EXIT_CHECK_FAILED: i32 = 1;
/// Bad input, or a request the model cannot fulfil (no trim, a diverging run): nothing written.
pub const EXIT_INPUT: i32 = 2;
/// Some items of a sweep or batch failed; the others were written, the failed ones are marked.
pub const EXIT_PARTIAL: i32 = 3;
/// An output could not be written (disk full, permissions): nothing written.
pub const EXIT_IO: i32 = 4;
/// Interrupted by SIGINT (Ctrl-C) or SIGTERM: nothing written (128 + signal number).
pub const EXIT_SIGINT: i32 = 130;
pub const EXIT_SIGTERM: i32 = 143;
/// stdout was closed by the reader (e.g. `| head`): a quiet end, as for SIGPIPE (128 + 13).
pub const EXIT_BROKEN_PIPE: i32 = 141;

#[derive(Debug)]
pub enum Failure {
    /// Bad input or no result (exit 2).
    Input(String),
    /// Some items failed, the rest were written (exit 3).
    Partial(String),
    /// Writing an output failed (exit 4).
    Io(String),
}

impl Failure {
    pub fn exit_code(&self) -> i32 {
        match self {
            Failure::Input(_) => EXIT_INPUT,
            Failure::Partial(_) => EXIT_PARTIAL,
            Failure::Io(_) => EXIT_IO,
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Input(s) | Failure::Partial(s) | Failure::Io(s) => f.write_str(s),
        }
    }
}

impl std::error::Error for Failure {}

impl From<InputError> for Failure {
    fn from(e: InputError) -> Self {
        Failure::Input(e.0)
    }
}
