//! The text of an input file named on the command line, where `-` means standard input.
//!
//! Every command that reads one input file (`lqr`, and the scenario of `simulate`, `tune`,
//! `robustness`, `compare-tuners`, `design`, `kinematics`) reads it through [`read`], so that
//! `mecanum lqr - < problem.json` and `... | mecanum simulate - --out DIR` work alike.
//! Standard input is refused when it is empty (a forgotten redirection or a pipe whose writer
//! failed is far more likely than a deliberately empty file) and when it is a terminal (the
//! command would wait for typing instead of reporting what it expected).

use std::io::{self, IsTerminal, Read};
use std::path::Path;

/// The argument that names standard input.
pub const STDIN_ARGUMENT: &str = "-";

/// How standard input is named in messages and as the `source` of what was read from it.
pub const STDIN_NAME: &str = "<stdin>";

/// Whether `path` is the `-` that names standard input.
pub fn is_stdin(path: &Path) -> bool {
    path.as_os_str() == STDIN_ARGUMENT
}

/// The name of the input in messages: the path as given, or [`STDIN_NAME`].
pub fn source_name(path: &Path) -> String {
    if is_stdin(path) {
        STDIN_NAME.to_owned()
    } else {
        path.display().to_string()
    }
}

/// Reads the whole input: the file at `path`, or standard input when `path` is `-`.
///
/// `expected` says what the input should hold (`"a JSON object with keys a, b, q, r"`); it
/// completes the message for an empty or interactive standard input.
///
/// # Errors
/// The reason, without the input's name (callers put [`source_name`] in front), with its
/// kind: the operating system's error, invalid UTF-8 (`InvalidData`), or a standard input
/// that is a terminal or empty (`InvalidInput`).
pub fn read(path: &Path, expected: &str) -> Result<String, io::Error> {
    if !is_stdin(path) {
        return std::fs::read_to_string(path);
    }
    let mut stdin = std::io::stdin().lock();
    if stdin.is_terminal() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "standard input is a terminal: expected {expected} piped or redirected into \
                 it (`< FILE`), or give the file's path instead of `-`"
            ),
        ));
    }
    let mut text = String::new();
    stdin
        .read_to_string(&mut text)
        .map_err(|e| io::Error::new(e.kind(), format!("cannot read standard input: {e}")))?;
    if text.trim().is_empty() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "standard input is empty: expected {expected} (was the file redirected into it?)"
            ),
        ));
    }
    Ok(text)
}
