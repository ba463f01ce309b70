//! [`OutputError`]: why output files cannot be written, by kind, so that a caller can tell a
//! `--out` the user must change from a failure while writing (the command line maps the
//! kinds to its exit statuses; `docs/interfaces.md`, "Outputs").

/// Why an [`super::OutputSet`] (or [`super::write_atomically`]) could not do its work. The
/// message names the path at fault and says what was expected or what happened.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum OutputError {
    /// The output location is unusable as given: `--out` exists and is not a directory, is a
    /// dangling symbolic link, or cannot be created or written in. Nothing was computed yet;
    /// the user must name another location.
    #[error("{0}")]
    Unusable(String),
    /// A file at one of the set's names was not written there by the command, or changed
    /// since it was (its SHA-256 differs from the manifest's): the set would replace or
    /// remove the user's file. Refused with nothing changed, unless the set is forced.
    #[error("{0}")]
    Changed(String),
    /// A file at one of the set's names is one of the command's input files: refused with
    /// nothing changed, forced or not.
    #[error("{0}")]
    Input(String),
    /// Another run holds the lock of the output directory (or something else is at its name).
    #[error("{0}")]
    Busy(String),
    /// A file could not be written or put in place (a full disk, a name the file system
    /// refuses, a directory where a file of the set must go); the previous files are unchanged.
    #[error("{0}")]
    Write(String),
}
