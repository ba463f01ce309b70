//! The error type of the command line: bad input (exit status 2) versus failure at run time
//! (exit status 1), as the interface contract requires. Which library error is which, and the
//! statuses themselves, are decided in [`crate::exit`].

use std::fmt;

/// An error that ends a `mecanum` subcommand.
///
/// The message is printed after `error: ` and must name the file, key or value at fault and
/// say what was expected.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CliError {
    /// Bad input: arguments, files or values. Exit status 2.
    Input(String),
    /// A failure at run time, such as a simulation that diverges. Exit status 1.
    Runtime(String),
}

impl CliError {
    /// Builds an input error from anything printable.
    pub fn input(message: impl Into<String>) -> Self {
        Self::Input(message.into())
    }

    /// Builds a run-time error from anything printable.
    pub fn runtime(message: impl Into<String>) -> Self {
        Self::Runtime(message.into())
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Input(message) | Self::Runtime(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for CliError {}
