//! The text of an input file named on the command line, where `-` means standard input.
//!
//! Every command that reads one input file (`lqr`, and the scenario of `simulate`, `tune`,
//! `robustness`, `compare-tuners`, `design`, `kinematics`) reads it through [`read`], so that
//! `mecanum lqr - < problem.json` and `... | mecanum simulate - --out DIR` work alike.
//! Standard input is refused when it is empty (a forgotten redirection or a pipe whose writer
//! failed is far more likely than a deliberately empty file) and when it is a terminal (the
//! command would wait for typing instead of reporting what it expected).
//!
//! Every input is bounded ([`MAX_INPUT_BYTES`], 64 MiB, checked while reading, so that
//! `mecanum lqr /dev/zero` or an endless pipe is refused instead of filling the memory);
//! [`read_file`] reads a file named inside another (a trajectory's CSV, a gains file) with the
//! same bound.

use std::io::{self, IsTerminal, Read};
use std::path::Path;

/// The largest input file accepted, in bytes: 64 MiB. A scenario, a study or an lqr problem
/// file is a few kilobytes; a waypoint or twist CSV of 64 MiB holds about two million rows
/// (the trajectories crate's own CSV bound, `mecanum_trajectories::MAX_CSV_BYTES`).
pub const MAX_INPUT_BYTES: u64 = mecanum_trajectories::MAX_CSV_BYTES;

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
        return read_file(path);
    }
    let stdin = std::io::stdin().lock();
    if stdin.is_terminal() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "standard input is a terminal: expected {expected} piped or redirected into \
                 it (`< FILE`), or give the file's path instead of `-`"
            ),
        ));
    }
    let text = read_bounded(stdin).map_err(|e| match e.kind() {
        io::ErrorKind::FileTooLarge => e,
        kind => io::Error::new(kind, format!("cannot read standard input: {e}")),
    })?;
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

/// Reads the whole file at `path` as UTF-8, refusing more than [`MAX_INPUT_BYTES`].
///
/// # Errors
/// The operating system's error, invalid UTF-8 (`InvalidData`), or a file larger than the
/// bound (`FileTooLarge`, with a message that states the bound).
pub fn read_file(path: &Path) -> Result<String, io::Error> {
    read_bounded(std::fs::File::open(path)?)
}

/// Reads `source` to its end as UTF-8, at most [`MAX_INPUT_BYTES`] of it.
fn read_bounded(source: impl Read) -> Result<String, io::Error> {
    let mut bytes = Vec::new();
    source.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(io::Error::new(
            io::ErrorKind::FileTooLarge,
            format!(
                "larger than {} MiB ({MAX_INPUT_BYTES} bytes), the largest input accepted",
                MAX_INPUT_BYTES >> 20
            ),
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("stream did not contain valid UTF-8: {e}"),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_input_past_the_bound_is_refused_stating_it_and_one_at_it_is_read() {
        let at = vec![b'#'; MAX_INPUT_BYTES as usize];
        assert_eq!(
            read_bounded(at.as_slice()).expect("at the bound").len() as u64,
            MAX_INPUT_BYTES
        );
        // An endless source (`/dev/zero`) stops at the bound.
        let error = read_bounded(io::repeat(0)).expect_err("endless");
        assert_eq!(error.kind(), io::ErrorKind::FileTooLarge);
        assert!(error.to_string().contains("64 MiB"), "{error}");
    }
}
