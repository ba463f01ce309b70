//! The crate's error type, [`AcoError`], the error a cost function may return, [`CostError`],
//! and why one guarded evaluation failed, [`EvaluationFailure`].

use thiserror::Error;

/// Everything that can go wrong when setting up or running an optimizer.
///
/// A *cost* that fails is not an error of the optimizer: it counts as +∞ and is reported in
/// [`crate::OptimizationResult::failures`]. These variants are about invalid input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AcoError {
    /// The bounds have no parameters.
    #[error("bounds must have at least one parameter, got none")]
    EmptyBounds,
    /// The lower and upper bound vectors have different lengths.
    #[error("bounds have {lower} lower and {upper} upper values; expected the same number")]
    BoundsLengthMismatch {
        /// Number of lower bounds.
        lower: usize,
        /// Number of upper bounds.
        upper: usize,
    },
    /// A bound is not a finite number or `lower >= upper`.
    #[error("bounds of parameter {index}: [{lower}, {upper}] must be finite with lower < upper")]
    InvalidBound {
        /// Index of the parameter.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// A setting has a value outside its valid range.
    #[error("setting `{name}` = {value} is invalid: expected {expected}")]
    InvalidSetting {
        /// Name of the settings field, e.g. `"evaporation"`.
        name: &'static str,
        /// The offending value, formatted.
        value: String,
        /// What is accepted, e.g. `"a number in (0, 1]"`.
        expected: &'static str,
    },
    /// The evaluation budget cannot pay for what the method needs before it can start.
    #[error(
        "budget of {max_evaluations} evaluations is too small: {method} needs at least {needed}"
    )]
    BudgetTooSmall {
        /// Method name (`"graph"`, `"acor"`, `"random"`).
        method: &'static str,
        /// Evaluations the method needs at least.
        needed: usize,
        /// The budget given.
        max_evaluations: usize,
    },
    /// Discretizing a parameter at the requested resolution gives too many levels.
    #[error(
        "parameter {index} has {levels} levels at resolution {resolution}; at most {max} are allowed"
    )]
    TooManyLevels {
        /// Index of the parameter.
        index: usize,
        /// Number of levels its range and the resolution would give.
        levels: f64,
        /// The resolution asked for.
        resolution: f64,
        /// The largest number of levels accepted ([`crate::MAX_LEVELS_PER_PARAMETER`]).
        max: usize,
    },
    /// An optimizer name is not one of the methods accepted where it was given
    /// ([`crate::Method::parse_among`]).
    #[error("unknown optimization method `{name}`; expected one of {expected}")]
    UnknownMethod {
        /// The name given.
        name: String,
        /// The accepted names, comma-separated (e.g. `"graph, acor, random"`).
        expected: String,
    },
    /// The method is known but this build of the crate leaves it out (its cargo feature is
    /// off), e.g. `pso` without the `pso` feature.
    #[error("method `{method}` is not in this build: it needs mecanum-aco's `{feature}` feature")]
    MethodNotBuilt {
        /// The method's name.
        method: &'static str,
        /// The cargo feature that builds it.
        feature: &'static str,
    },
}

/// The error a [`crate::CostFunction`] returns when it cannot evaluate a point
/// (for example, an LQR design without a stabilizing solution).
///
/// The optimizer treats the point as having cost +∞ and records the message.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{message}")]
pub struct CostError {
    /// Human-readable reason, kept in [`crate::FailureRecord::reason`].
    pub message: String,
}

impl CostError {
    /// A cost error with the given message.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }
}

/// Why one guarded evaluation ([`crate::evaluate_guarded`]) failed: the cost returned an
/// error, returned a value that is not finite, or panicked. The evaluation then counts as +∞;
/// the failure is kept in [`crate::FailureRecord::reason`], and its text (`Display`) is what
/// the outputs of a run write.
///
/// Equality compares the non-finite value by its bits, so a NaN failure equals itself and two
/// identical runs have equal [`crate::OptimizationResult`]s.
#[derive(Debug, Clone, Error)]
pub enum EvaluationFailure {
    /// The cost function returned an error.
    #[error("cost error: {0}")]
    Cost(CostError),
    /// The cost function returned NaN or ±∞.
    #[error("cost is not finite: {0}")]
    NotFinite(f64),
    /// The cost function panicked; the panic's message (or a note that it was not a string).
    #[error("cost function panicked: {0}")]
    Panicked(String),
}

impl PartialEq for EvaluationFailure {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Self::Cost(a), Self::Cost(b)) => a == b,
            (Self::NotFinite(a), Self::NotFinite(b)) => a.to_bits() == b.to_bits(),
            (Self::Panicked(a), Self::Panicked(b)) => a == b,
            _ => false,
        }
    }
}

impl Eq for EvaluationFailure {}
