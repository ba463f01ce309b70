//! Random search: uniform samples in the box, the baseline any tuner must beat.

use crate::bounds::Bounds;
use crate::budget::Budget;
use crate::check::check_positive_count;
use crate::cost::CostFunction;
use crate::error::AcoError;
use crate::optimizer::Optimizer;
use crate::record::{IterationRecord, OptimizationResult};
use crate::rng::uniform;
use crate::run::Run;

/// Settings of [`RandomSearch`]. The default ([`RandomSearchSettings::paper_budget`]) spends
/// the paper's budget, 30 samples × 100 iterations.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomSearchSettings {
    /// Samples per iteration, evaluated in parallel (default 30, like the paper's ants).
    pub samples_per_iteration: usize,
    /// Iterations (default 100).
    pub iterations: usize,
}

impl RandomSearchSettings {
    /// 30 samples × 100 iterations = 3000 evaluations, the paper's ACO budget.
    pub fn paper_budget() -> Self {
        Self {
            samples_per_iteration: 30,
            iterations: 100,
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), AcoError> {
        check_positive_count("samples_per_iteration", self.samples_per_iteration)?;
        check_positive_count("iterations", self.iterations)
    }
}

impl Default for RandomSearchSettings {
    /// Same as [`RandomSearchSettings::paper_budget`].
    fn default() -> Self {
        Self::paper_budget()
    }
}

/// Uniform random search (method name `"random"`).
///
/// ```
/// use mecanum_aco::{Bounds, Budget, Optimizer, RandomSearch, RandomSearchSettings};
/// use mecanum_aco::test_functions::Sphere;
/// let bounds = Bounds::uniform(2, -1.0, 1.0)?;
/// let search = RandomSearch::new(RandomSearchSettings::paper_budget())?;
/// let result = search.minimize(&Sphere, &bounds, &Budget::evaluations(500), 3, None)?;
/// assert_eq!(result.evaluations, 500);
/// assert!(result.best_cost < 0.05);
/// # Ok::<(), mecanum_aco::AcoError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RandomSearch {
    settings: RandomSearchSettings,
}

impl RandomSearch {
    /// The method with validated settings.
    pub fn new(settings: RandomSearchSettings) -> Result<Self, AcoError> {
        settings.validate()?;
        Ok(Self { settings })
    }

    /// Its settings.
    pub fn settings(&self) -> &RandomSearchSettings {
        &self.settings
    }
}

impl Optimizer for RandomSearch {
    fn name(&self) -> &'static str {
        "random"
    }

    fn minimize(
        &self,
        cost: &dyn CostFunction,
        bounds: &Bounds,
        budget: &Budget,
        seed: u64,
        progress: Option<&mut dyn FnMut(&IterationRecord)>,
    ) -> Result<OptimizationResult, AcoError> {
        let s = &self.settings;
        let mut run = Run::new(self.name(), seed, cost, bounds, *budget, progress)?;
        for iteration in 1..=s.iterations {
            let n = run.allowance(s.samples_per_iteration);
            if n == 0 {
                break;
            }
            let points: Vec<Vec<f64>> = (0..n)
                .map(|ant| {
                    let mut rng = run.stream(iteration, ant);
                    (0..bounds.dimension())
                        .map(|i| uniform(&mut rng, bounds.lower()[i], bounds.upper()[i]))
                        .collect()
                })
                .collect();
            let costs = run.evaluate(iteration, &points);
            run.record(iteration, &costs, &points);
        }
        Ok(run.finish())
    }
}
