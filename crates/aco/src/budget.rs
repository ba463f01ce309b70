//! When to stop besides the method's own iteration count.

use std::time::Duration;

use crate::error::AcoError;

/// A stop after a number of cost evaluations and/or an amount of wall-clock time, checked
/// between iterations; whichever comes first (or the method's `iterations`) ends the run.
///
/// The evaluation budget is exact: the last iteration evaluates only as many ants as remain,
/// so two methods given the same `max_evaluations` spend the same number of evaluations.
///
/// **A time budget breaks determinism**: where the run stops depends on the machine's speed,
/// so results are reproducible from the seed only when `max_time` is `None`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Budget {
    /// Largest number of cost evaluations, `None` for no limit. Must be > 0.
    pub max_evaluations: Option<usize>,
    /// Largest wall-clock time, `None` for no limit. Checked before each iteration.
    pub max_time: Option<Duration>,
}

impl Budget {
    /// No limit besides the method's iteration count.
    pub fn unlimited() -> Self {
        Self::default()
    }

    /// At most `max_evaluations` cost evaluations.
    pub fn evaluations(max_evaluations: usize) -> Self {
        Self {
            max_evaluations: Some(max_evaluations),
            max_time: None,
        }
    }

    /// Checks that an evaluation limit, if any, pays for the `needed` evaluations `method`
    /// makes before it can start (ACO_R's archive, PSO's swarm).
    ///
    /// # Errors
    /// [`AcoError::BudgetTooSmall`] naming the method.
    pub fn require_at_least(&self, method: &'static str, needed: usize) -> Result<(), AcoError> {
        match self.max_evaluations {
            Some(max) if max < needed => Err(AcoError::BudgetTooSmall {
                method,
                needed,
                max_evaluations: max,
            }),
            _ => Ok(()),
        }
    }

    /// Checks that an evaluation limit, if any, is positive.
    pub fn validate(&self) -> Result<(), AcoError> {
        if self.max_evaluations == Some(0) {
            return Err(AcoError::InvalidSetting {
                name: "max_evaluations",
                value: "0".to_owned(),
                expected: "at least one evaluation",
            });
        }
        Ok(())
    }
}
