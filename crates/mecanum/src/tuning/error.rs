//! Errors of a tuning run: bad input (the scenarios, the settings) versus a run in which no
//! candidate could be evaluated.

use mecanum_aco::AcoError;

/// Why [`crate::tuning::tune`] (or [`crate::tuning::ControllerCost::new`]) cannot give a result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TuningError {
    /// No scenario was given: the cost, a mean over scenarios, would be undefined.
    #[error("no scenario to tune on: expected at least one scenario file")]
    NoScenarios,
    /// A scenario's controller has no Q and R to tune.
    #[error(
        "{file}: key `controller.kind` = \"{kind}\": expected \"hybrid-lqr\" (only its Q and R \
         can be tuned)"
    )]
    NotHybridLqr {
        /// The scenario file.
        file: String,
        /// Its `controller.kind`.
        kind: &'static str,
    },
    /// A scenario with `[sensors]` given to the robust tuning, whose robots run on the true
    /// state.
    #[error(
        "{file}: table `[sensors]` with --robust: expected a scenario without it (the robust \
         family's robots are simulated on the true state); tune it without --robust, or remove \
         the table"
    )]
    SensorsInRobustTuning {
        /// The scenario file.
        file: String,
    },
    /// A tuning setting is out of range (for example zero ants).
    #[error("tuning setting `{name}` = {value}: expected {expected}")]
    InvalidSetting {
        /// The setting, as the command line spells it without `--` (`ants`, `iterations`,
        /// `effort-weight`, `torque-bound`, `horizon`).
        name: &'static str,
        /// The value given.
        value: String,
        /// What is accepted.
        expected: String,
    },
    /// The `--robust` study gives no family of robots for these scenarios: a configuration
    /// that is not there, a study the scenarios refuse, a drawn robot the model rejects. The
    /// message names the study file and its key.
    #[error("{0}")]
    RobustFamily(String),
    /// The optimizer rejected its settings or budget.
    #[error("optimizer: {0}")]
    Optimizer(#[from] AcoError),
    /// Every candidate failed (design failure or divergence), so there is no best Q, R.
    #[error(
        "all {evaluations} candidate (Q, R) failed, none can be reported; the first failure: \
         {first_failure}"
    )]
    AllCandidatesFailed {
        /// Evaluations spent.
        evaluations: usize,
        /// Why the first one failed.
        first_failure: String,
    },
    /// The best candidate failed when simulated again after the search, which a deterministic
    /// simulation rules out; reported rather than hidden.
    #[error("the best candidate failed when simulated again: {reason}")]
    NotReproducible {
        /// Why the second run failed.
        reason: String,
    },
}
