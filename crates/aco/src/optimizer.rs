//! The interface every method implements.

use crate::bounds::Bounds;
use crate::budget::Budget;
use crate::cost::CostFunction;
use crate::error::AcoError;
use crate::record::{IterationRecord, OptimizationResult};

/// A minimizer of a [`CostFunction`] over [`Bounds`]. Object-safe, so a caller can pick the
/// method at run time (`Box<dyn Optimizer>`).
///
/// The result depends only on the settings, the cost function and `seed` — not on the number
/// of rayon threads — unless [`Budget::max_time`] is set.
pub trait Optimizer: Sync {
    /// The method's name ([`crate::Method::name`]): `"graph"`, `"acor"`, `"random"` or
    /// `"pso"`.
    fn name(&self) -> &'static str;

    /// Minimizes `cost` over `bounds`. The ants of each iteration are evaluated in parallel
    /// on the current rayon pool (use `ThreadPool::install` to choose one); `progress`, if
    /// given, is called after every iteration, on the calling thread.
    ///
    /// Errors only for an invalid budget (or one too small for the method to start) and
    /// for bounds the method cannot handle; failed costs are reported in the result.
    fn minimize(
        &self,
        cost: &dyn CostFunction,
        bounds: &Bounds,
        budget: &Budget,
        seed: u64,
        progress: Option<&mut dyn FnMut(&IterationRecord)>,
    ) -> Result<OptimizationResult, AcoError>;
}
