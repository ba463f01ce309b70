//! Errors of scenario files: every message names the file, the key path (for example
//! `controller.r[2]`) and what was expected, as the interface contract requires.

use mecanum_sim::SimError;

/// A scenario file that cannot be read, parsed or validated. Always bad input (exit status 2).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The file cannot be read (missing, unreadable, not UTF-8).
    #[error("{file}: cannot read the scenario file: {message}")]
    Read {
        /// The scenario file as given.
        file: String,
        /// What kind of failure it was (`NotFound`, `PermissionDenied`, `InvalidData` for a
        /// file that is not UTF-8, ...), for a caller that acts on it.
        kind: std::io::ErrorKind,
        /// The operating system's reason, as it words it.
        message: String,
    },
    /// The text is not valid TOML.
    #[error("{file}: line {line}, column {column}: invalid TOML: {message}")]
    Syntax {
        /// The scenario file.
        file: String,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// toml's description of the error.
        message: String,
    },
    /// A key the format does not have (every table is closed, so that a misspelt key is never
    /// silently ignored).
    #[error("{file}: line {line}, column {column}: unknown key `{key}`: {message}")]
    UnknownKey {
        /// The file.
        file: String,
        /// Key path of the unknown key, for example `robot.platfrom_inertia` or
        /// `configuration[2].dealy`.
        key: String,
        /// 1-based line of the key.
        line: usize,
        /// 1-based column of the key.
        column: usize,
        /// serde's description, with the keys accepted in that table ("unknown field `x`,
        /// expected one of `a`, `b`").
        message: String,
    },
    /// Valid TOML that does not fit the schema: a value of the wrong type.
    #[error("{file}: line {line}, column {column}: key `{key}`: {message}")]
    Schema {
        /// The scenario file.
        file: String,
        /// Key path of the offending entry, for example `robot.foo` or `controller.q[2]`
        /// (`<document>` when the error is not attached to a key).
        key: String,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A value of the right type but out of range, non-finite or inconsistent with another key.
    #[error("{file}: key `{key}` = {value}: expected {expected}")]
    InvalidValue {
        /// The scenario file.
        file: String,
        /// Key path, for example `simulation.step`.
        key: String,
        /// The value as written back (TOML-like).
        value: String,
        /// What the key accepts.
        expected: String,
    },
    /// An array with the wrong number of entries.
    #[error("{file}: key `{key}` has {found} entries, expected {expected}")]
    WrongLength {
        /// The scenario file.
        file: String,
        /// Key path, for example `controller.q`.
        key: String,
        /// Number of entries found.
        found: usize,
        /// Number of entries expected.
        expected: usize,
    },
    /// A key that this kind of table does not accept (for example `radius` for a line).
    #[error(
        "{file}: key `{key}` is not accepted for {table} kind \"{kind}\" (its keys: {accepted})"
    )]
    KeyNotForKind {
        /// The scenario file.
        file: String,
        /// Key path, for example `trajectory.radius`.
        key: String,
        /// The table, `trajectory` or `controller`.
        table: &'static str,
        /// The kind given in the file.
        kind: String,
        /// The keys that kind accepts, comma-separated.
        accepted: String,
    },
    /// A key that older scenario files used and that has moved.
    #[error("{file}: key `{key}` is no longer accepted: use `{replacement}` instead ({hint})")]
    Moved {
        /// The scenario file.
        file: String,
        /// The old key path, for example `controller.torque_limit`.
        key: String,
        /// The key that replaces it, for example `actuator.max_torque`.
        replacement: String,
        /// How to write the replacement.
        hint: String,
    },
    /// A table every scenario needs (`[robot]`, `[trajectory]`) is absent; an empty file lacks
    /// both.
    #[error("{file}: {missing} missing: {how}")]
    MissingTable {
        /// The scenario file.
        file: String,
        /// What is missing, e.g. "table `[robot]` is" or "tables `[robot]` and `[trajectory]` are".
        missing: String,
        /// How to write it.
        how: String,
    },
    /// A key that the chosen kind requires but the file omits.
    #[error("{file}: key `{key}` is missing: expected {expected}")]
    Missing {
        /// The scenario file.
        file: String,
        /// Key path, for example `trajectory.file`.
        key: String,
        /// What the key must hold.
        expected: String,
    },
    /// The waypoint CSV named by `trajectory.file` cannot be read or is malformed.
    #[error("{file}: key `trajectory.file` = \"{csv}\": {message}")]
    Waypoints {
        /// The scenario file.
        file: String,
        /// The CSV path as resolved against the scenario's directory.
        csv: String,
        /// The trajectory crate's message (it names the CSV line at fault).
        message: String,
    },
}

/// A scenario that was valid on paper but failed when run.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {}{error}", keys_at_fault(error))]
pub struct ScenarioRunError {
    /// The scenario file (or source name) that was run.
    pub file: String,
    /// What the simulator or the controller design reported.
    pub error: SimError,
}

/// The scenario keys a run-time error comes from, as a message prefix.
fn keys_at_fault(error: &SimError) -> &'static str {
    match error {
        // The design depends on the plant (fixed and validated) and on the weights.
        SimError::Design(_) => "keys `controller.q`, `controller.r`: ",
        // The wheel-space design model is built from the robot's inertias.
        SimError::InvalidSetting {
            name: "wheel_space_inertia",
            ..
        } => "table `robot`: ",
        _ => "",
    }
}

impl ScenarioRunError {
    /// Whether the failure happened at run time (the state diverged) rather than being caused
    /// by settings the simulator rejected before starting.
    pub fn is_divergence(&self) -> bool {
        matches!(self.error, SimError::Diverged { .. })
    }
}
