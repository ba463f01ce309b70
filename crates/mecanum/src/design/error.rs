//! [`GainsFileError`]: why a gains file cannot be used.

/// A gains file that cannot be read or is not a valid gains file. The message names the file
/// and the key at fault and says what was expected (`gains.json: key `k`: expected ...`).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct GainsFileError(pub String);
