//! Why a comparison cannot be run or gives no result.

use mecanum_aco::AcoError;

use crate::tuning::TuningError;

/// The error of [`crate::comparison::compare_tuners`] and its helpers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ComparisonError {
    /// A setting of the study is out of range. `name` is the command-line option without
    /// `--` (`seeds`, `budget`, `methods`, `colony`, `horizon`).
    #[error("comparison setting `{name}` = {value}: expected {expected}")]
    InvalidSetting {
        /// The setting.
        name: &'static str,
        /// The value given.
        value: String,
        /// What is accepted.
        expected: String,
    },
    /// A method name is not one of the four.
    #[error("unknown tuner `{name}`; expected one of graph, acor, random, pso")]
    UnknownMethod {
        /// The name given.
        name: String,
    },
    /// The scenarios cannot define the controller cost.
    #[error(transparent)]
    Tuning(#[from] TuningError),
    /// An optimizer rejected its settings (not expected once the study's settings are valid).
    #[error("optimizer: {0}")]
    Optimizer(#[from] AcoError),
    /// A run ended without a single successful evaluation, so it has no best objective and
    /// the methods cannot be compared.
    #[error(
        "{method} with seed {seed}: all {evaluations} candidates failed; the first failure: \
         {first_failure}"
    )]
    AllCandidatesFailed {
        /// The method's name.
        method: &'static str,
        /// The seed of the run.
        seed: u64,
        /// Evaluations spent.
        evaluations: usize,
        /// Why the first candidate failed.
        first_failure: String,
    },
}
