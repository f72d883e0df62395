//! One module per subcommand. Each exposes a clap `Args` struct and
//! `run(&Args) -> Result<(), CliError>`.

/// Writes a line to stdout. A write that fails (a closed pipe, a full disk)
/// ends the command with a failure (exit code 1) instead of a panic.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*).map_err(|e| {
            $crate::commands::CliError::Failure(format!("writing to stdout: {e}"))
        })?;
    }};
}

/// Writes a line to stderr, ignoring failure: diagnostics and progress
/// must never stop a command (a closed pipe on `2>&1 | head` included).
macro_rules! note {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

pub mod common;
pub mod evaluate;
pub mod hydro;
pub mod limits;
pub mod optimise;
pub mod plot;
pub mod sea;
pub mod study;
pub mod table;

use std::fmt;

/// A failed command: bad input (exit code 2, like clap's own usage errors) or
/// a failure while doing the work, such as I/O (exit code 1).
#[derive(Debug)]
pub enum CliError {
    /// The user asked for something invalid: flags, values, designs, files.
    Input(String),
    /// The request was valid but could not be carried out (I/O, ...).
    Failure(String),
}

impl CliError {
    /// Process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Failure(_) => 1,
        }
    }

    /// Wraps any displayable error as bad input.
    pub fn input(err: impl fmt::Display) -> Self {
        CliError::Input(err.to_string())
    }

    /// Wraps any displayable error as a failure.
    pub fn failure(err: impl fmt::Display) -> Self {
        CliError::Failure(err.to_string())
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Input(msg) | CliError::Failure(msg) => f.write_str(msg),
        }
    }
}
