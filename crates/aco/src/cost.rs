//! The one extension point of the crate: the cost function to minimize.

use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::error::{CostError, EvaluationFailure};

/// A scalar cost over a box-bounded parameter vector, to be minimized.
///
/// `Sync` because the ants of an iteration are evaluated in parallel (rayon). The optimizer
/// never sees anything but this function: it knows nothing of robots.
///
/// A cost that returns `Err`, that is not finite (NaN, ±∞) or that panics counts as +∞: it is
/// counted, its reason is recorded, and it deposits no pheromone. It never aborts the run.
///
/// Closures `Fn(&[f64]) -> Result<f64, CostError> + Sync` implement the trait:
///
/// ```
/// use mecanum_aco::{CostError, CostFunction};
/// let sphere = |x: &[f64]| -> Result<f64, CostError> { Ok(x.iter().map(|v| v * v).sum()) };
/// assert_eq!(sphere.cost(&[3.0, 4.0]), Ok(25.0));
/// ```
pub trait CostFunction: Sync {
    /// The cost of the parameter vector `x` (its length is the number of bounds).
    fn cost(&self, x: &[f64]) -> Result<f64, CostError>;
}

impl<F> CostFunction for F
where
    F: Fn(&[f64]) -> Result<f64, CostError> + Sync,
{
    fn cost(&self, x: &[f64]) -> Result<f64, CostError> {
        self(x)
    }
}

/// One guarded evaluation, as the run driver ([`crate::Run::evaluate`]) makes it for every
/// method: an `Err`, a non-finite value or a panic of `cost` becomes an [`EvaluationFailure`]
/// (recorded in [`FailureRecord::reason`](crate::FailureRecord)), which the driver counts as
/// +∞.
///
/// Public so that code evaluating a cost outside a run treats failures exactly alike.
///
/// ```
/// use mecanum_aco::{CostError, EvaluationFailure, evaluate_guarded};
/// let f = |x: &[f64]| -> Result<f64, CostError> { Ok(1.0 / x[0]) };
/// assert_eq!(evaluate_guarded(&f, &[2.0]), Ok(0.5));
/// // 1/0 = ∞ is a failure:
/// assert_eq!(evaluate_guarded(&f, &[0.0]), Err(EvaluationFailure::NotFinite(f64::INFINITY)));
/// ```
pub fn evaluate_guarded(cost: &dyn CostFunction, x: &[f64]) -> Result<f64, EvaluationFailure> {
    // The cost function only gets `&self` and `&[f64]`; after a panic we drop its result and
    // never look at any state it may have left half-updated, so asserting unwind safety is
    // sound here. (The panic message is still printed by the panic hook.)
    match catch_unwind(AssertUnwindSafe(|| cost.cost(x))) {
        Ok(Ok(c)) if c.is_finite() => Ok(c),
        Ok(Ok(c)) => Err(EvaluationFailure::NotFinite(c)),
        Ok(Err(e)) => Err(EvaluationFailure::Cost(e)),
        Err(payload) => {
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "non-string panic payload".to_owned());
            Err(EvaluationFailure::Panicked(message))
        }
    }
}
