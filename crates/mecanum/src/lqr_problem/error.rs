//! The one error type of an lqr problem file: the file, the key at fault (when there is one)
//! and what kind of fault it is; its messages are those of `mecanum lqr` since its first
//! version (`docs/interfaces.md`).

use std::fmt;

/// A problem file that cannot be used.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LqrProblemError {
    /// The file as given (`<stdin>` for standard input).
    pub file: String,
    /// The key at fault, when the fault is in one key's value.
    pub key: Option<String>,
    /// What is wrong.
    pub kind: LqrProblemErrorKind,
}

/// What is wrong with a problem file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LqrProblemErrorKind {
    /// The input cannot be read.
    Read {
        /// The failure's kind (`NotFound`, `InvalidData`, `InvalidInput` for an empty or
        /// interactive standard input, ...).
        kind: std::io::ErrorKind,
        /// The reason, as the operating system (or the standard-input check) words it.
        message: String,
    },
    /// Not JSON, or a key given twice (the parser's message, with line and column).
    Syntax(String),
    /// The top-level value is not an object (its description).
    NotAnObject(String),
    /// A key that is not one of [`super::KEYS`].
    UnknownKey(String),
    /// A required matrix is missing (the error's `key`).
    Missing,
    /// A matrix that is not a nonempty rectangular list of rows of numbers (why).
    Matrix(String),
    /// `discrete` is not a boolean (what it is).
    NotBoolean(String),
}

impl LqrProblemError {
    pub(super) fn new(file: &str, key: Option<&str>, kind: LqrProblemErrorKind) -> Self {
        LqrProblemError {
            file: file.to_owned(),
            key: key.map(str::to_owned),
            kind,
        }
    }
}

impl fmt::Display for LqrProblemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = &self.file;
        let key = self.key.as_deref().unwrap_or("");
        match &self.kind {
            LqrProblemErrorKind::Read { message, .. } => {
                write!(f, "{file}: cannot read the file: {message}")
            }
            LqrProblemErrorKind::Syntax(message) => write!(f, "{file}: not valid JSON: {message}"),
            LqrProblemErrorKind::NotAnObject(found) => write!(
                f,
                "{file}: expected a JSON object with keys a, b, q, r (and optionally c, \
                 discrete), found {found}"
            ),
            LqrProblemErrorKind::UnknownKey(unknown) => write!(
                f,
                "{file}: unknown key `{unknown}` (expected a, b, q, r, c, discrete)"
            ),
            LqrProblemErrorKind::Missing => write!(
                f,
                "{file}: missing key `{key}` (a matrix, as a list of rows)"
            ),
            LqrProblemErrorKind::Matrix(why) => write!(f, "{file}: key `{key}`: {why}"),
            LqrProblemErrorKind::NotBoolean(found) => write!(
                f,
                "{file}: key `{key}`: expected true or false, found {found}"
            ),
        }
    }
}

impl std::error::Error for LqrProblemError {}
