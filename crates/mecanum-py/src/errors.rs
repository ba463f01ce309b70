//! How the library's errors reach Python: through the command line's one exit-code policy
//! (`mecanum_cli::CliError`), so that what the command line calls bad input (exit status 2)
//! raises `ValueError` and what it calls a failure at run time (exit status 1) raises
//! `RuntimeError`, each with the message the command line prints after `error: `.

use mecanum_cli::CliError;
use pyo3::PyErr;
use pyo3::exceptions::{PyRuntimeError, PyValueError};

/// The Python exception of a command-line error: `ValueError` for bad input, `RuntimeError`
/// for a failure at run time, with the same message.
pub(crate) fn to_py(error: CliError) -> PyErr {
    match error {
        CliError::Input(message) => PyValueError::new_err(message),
        CliError::Runtime(message) => PyRuntimeError::new_err(message),
    }
}

/// Any library error the command line classifies, as its Python exception.
pub(crate) fn py_err(error: impl Into<CliError>) -> PyErr {
    to_py(error.into())
}

/// Bad input found by the bindings themselves (an argument's shape, an unknown keyword).
pub(crate) fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}
