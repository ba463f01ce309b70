//! Errors of the robustness study: a study file that cannot be read or validated (bad input,
//! every message naming the file and the key path), or a study that cannot be run.

use mecanum_sim::SimError;

use crate::scenario::ScenarioError;

/// A study file that cannot be read, parsed or validated. Always bad input (exit status 2).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// The file cannot be read (missing, unreadable, not UTF-8).
    #[error("{file}: cannot read the study file: {message}")]
    Read {
        /// The study file as given.
        file: String,
        /// What kind of failure it was (`NotFound`, `PermissionDenied`, `InvalidData`, ...).
        kind: std::io::ErrorKind,
        /// The operating system's reason, as it words it.
        message: String,
    },
    /// The text is not valid TOML.
    #[error("{file}: invalid TOML: {message}")]
    Syntax {
        /// The study file.
        file: String,
        /// toml's description of the error, with its line and column.
        message: String,
    },
    /// A key the study format does not have (every table is closed: unknown keys are errors,
    /// so that a misspelt key is never silently ignored).
    #[error("{file}: unknown key `{key}` (accepted here: {accepted})")]
    UnknownKey {
        /// The study file.
        file: String,
        /// Key path, for example `configuration[2].dealy`.
        key: String,
        /// The keys accepted in that table, comma-separated.
        accepted: String,
    },
    /// A value of the wrong type, out of range, or inconsistent with another key or with the
    /// scenario.
    #[error("{file}: key `{key}` = {value}: expected {expected}")]
    InvalidValue {
        /// The study file.
        file: String,
        /// Key path, for example `configuration[1].parameters.wheel_radius`.
        key: String,
        /// The value as written back.
        value: String,
        /// What the key accepts.
        expected: String,
    },
    /// Valid TOML of the wrong shape (for example `parameters = true`), located by the
    /// scenario layer's TOML locator.
    #[error("{file}: line {line}, column {column}: key `{key}`: {message}")]
    Schema {
        /// The study file.
        file: String,
        /// Key path of the offending entry.
        key: String,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A key the study requires but the file omits.
    #[error("{file}: key `{key}` is missing: expected {expected}")]
    Missing {
        /// The study file.
        file: String,
        /// Key path, for example `configuration[0].name`.
        key: String,
        /// What the key must hold.
        expected: String,
    },
}

/// The study file is read by the scenario layer's reader machinery (locator, checker); its
/// errors keep the study file's message forms (`invalid TOML: line …`, `unknown key … (accepted
/// here: …)`).
impl From<ScenarioError> for StudyError {
    fn from(error: ScenarioError) -> Self {
        match error {
            ScenarioError::Read {
                file,
                kind,
                message,
            } => StudyError::Read {
                file,
                kind,
                message,
            },
            ScenarioError::Syntax {
                file,
                line,
                column,
                message,
            } => StudyError::Syntax {
                file,
                message: format!("line {line}, column {column}: {message}"),
            },
            ScenarioError::UnknownKey {
                file,
                key,
                line,
                column,
                message,
            } => StudyError::UnknownKey {
                file,
                key,
                accepted: accepted_keys(&message)
                    .map(|keys| format!("{keys}; line {line}, column {column}"))
                    .unwrap_or_else(|| format!("line {line}, column {column}: {message}")),
            },
            ScenarioError::Schema {
                file,
                key,
                line,
                column,
                message,
            } => StudyError::Schema {
                file,
                key,
                line,
                column,
                message,
            },
            ScenarioError::InvalidValue {
                file,
                key,
                value,
                expected,
            } => StudyError::InvalidValue {
                file,
                key,
                value,
                expected,
            },
            ScenarioError::Missing {
                file,
                key,
                expected,
            } => StudyError::Missing {
                file,
                key,
                expected,
            },
            ScenarioError::WrongLength {
                file,
                key,
                found,
                expected,
            } => StudyError::InvalidValue {
                file,
                key,
                value: format!("(an array of {found})"),
                expected: format!("an array of {expected}"),
            },
            // Not produced by the study reader (no kinds, moved keys or CSV files); kept whole,
            // with its file and key, should that change.
            ref other @ (ScenarioError::KeyNotForKind {
                ref file, ref key, ..
            }
            | ScenarioError::Moved {
                ref file, ref key, ..
            }) => StudyError::InvalidValue {
                file: file.clone(),
                key: key.clone(),
                value: "(as written)".to_owned(),
                expected: other.to_string(),
            },
            ScenarioError::Waypoints { file, csv, message } => StudyError::InvalidValue {
                file,
                key: "trajectory.file".to_owned(),
                value: format!("{csv:?}"),
                expected: message,
            },
            // Not produced by the study reader either (a study has no [robot] or [trajectory]).
            ScenarioError::MissingTable { file, missing, how } => StudyError::InvalidValue {
                file,
                key: "(the file)".to_owned(),
                value: format!("({missing} missing)"),
                expected: how,
            },
        }
    }
}

/// `a, b, c` from serde's "unknown field `x`, expected one of `a`, `b`, `c`" (or "expected
/// `a`" for a single key).
fn accepted_keys(message: &str) -> Option<String> {
    let list = message
        .split_once("expected one of ")
        .or_else(|| message.split_once("expected "))?
        .1;
    Some(list.replace('`', ""))
}

/// A study that was valid on paper but cannot be run on the given scenario.
#[derive(Debug, thiserror::Error)]
pub enum RobustnessError {
    /// The study file does not fit the scenario (for example an envelope interval that is not a
    /// whole multiple of the controller's sample period).
    #[error(transparent)]
    Study(#[from] StudyError),
    /// The scenario's controller is not the hybrid LQR controller, the only one the study
    /// perturbs (an open-loop run has no controller to be robust).
    #[error(
        "{file}: key `controller.kind` = \"{kind}\": expected \"hybrid-lqr\" for a robustness study"
    )]
    NotHybridLqr {
        /// The scenario file.
        file: String,
        /// The scenario's controller kind.
        kind: &'static str,
    },
    /// The controller cannot be designed on the nominal robot, or the simulator rejects a
    /// setting before starting (never a divergence: diverging runs are part of the results).
    #[error("{context}: {error}")]
    Simulation {
        /// Which part of the study: the configuration, run and file.
        context: String,
        /// What the simulator or the design reported.
        error: SimError,
    },
    /// A sample period of the sampled-data comparison that the scenario refuses as its control
    /// period (not a whole multiple of its step, or with the Dormand–Prince integrator).
    #[error("sample period {period} s: {error}")]
    SamplePeriod {
        /// The period, s.
        period: f64,
        /// The scenario's refusal, naming its file and key.
        error: crate::scenario::ScenarioError,
    },
    /// A perturbed plant that the model rejects (impossible for validated spreads below 1,
    /// reported rather than assumed).
    #[error("configuration `{configuration}`, run {run}: perturbed robot rejected: {error}")]
    Plant {
        /// Configuration name.
        configuration: String,
        /// Run index within the configuration (0-based).
        run: usize,
        /// The model's reason.
        error: mecanum_model::ModelError,
    },
}
