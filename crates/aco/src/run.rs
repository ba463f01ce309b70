//! The run driver: the rules of a tuner run, written once for every method (the crate's own
//! and the particle swarm adapter): the budget, parallel guarded evaluation, the best-so-far,
//! failure counting, the history, the progress callback and the seeded random streams.
//!
//! Determinism: the candidates' costs are collected into a `Vec` indexed by candidate (rayon's
//! indexed `collect` keeps order), and everything else — best-so-far, counts, means — is
//! reduced serially in candidate order, so the thread count cannot change a single bit. The
//! random stream of a candidate depends only on (seed, iteration, candidate).

use std::time::Instant;

use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::bounds::Bounds;
use crate::budget::Budget;
use crate::cost::{CostFunction, evaluate_guarded};
use crate::error::{AcoError, EvaluationFailure};
use crate::record::{
    FailureRecord, IterationRecord, MAX_FAILURE_RECORDS, OptimizationResult, StopReason,
    population_spread,
};
use crate::rng::ant_rng;

/// The progress callback of a run, called once per iteration with its record.
pub type Progress<'p> = Option<&'p mut dyn FnMut(&IterationRecord)>;

/// The state of one run of any method, and the only place that evaluates its cost.
///
/// A method's loop is: [`Run::allowance`] (how many candidates the budget allows; 0 ends the
/// run), [`Run::stream`] per candidate to sample it, [`Run::evaluate`] on the batch, its own
/// update, [`Run::record`]; then [`Run::finish`]. An [`Optimizer`](crate::Optimizer) written
/// this way follows every rule of the crate's docs (exact budget, failures as +∞, results
/// independent of the thread count):
///
/// ```
/// use mecanum_aco::{Bounds, Budget, Run};
/// use mecanum_aco::test_functions::Sphere;
/// use rand::Rng;
///
/// // Random search in six lines: 3 iterations of 4 candidates, stopped at 10 evaluations.
/// let bounds = Bounds::uniform(2, -1.0, 1.0)?;
/// let mut run = Run::new("sketch", 7, &Sphere, &bounds, Budget::evaluations(10), None)?;
/// for iteration in 1..=3 {
///     let n = run.allowance(4);
///     if n == 0 {
///         break;
///     }
///     let points: Vec<Vec<f64>> = (0..n)
///         .map(|k| {
///             let mut rng = run.stream(iteration, k);
///             (0..2).map(|_| rng.random_range(-1.0..=1.0)).collect()
///         })
///         .collect();
///     let costs = run.evaluate(iteration, &points);
///     run.record(iteration, &costs, &points);
/// }
/// let result = run.finish();
/// assert_eq!(result.evaluations, 10); // 4 + 4 + 2: the budget is exact
/// assert_eq!(result.history.len(), 3);
/// # Ok::<(), mecanum_aco::AcoError>(())
/// ```
pub struct Run<'a, 'p> {
    method: &'static str,
    seed: u64,
    cost: &'a dyn CostFunction,
    bounds: &'a Bounds,
    budget: Budget,
    progress: Progress<'p>,
    start: Instant,
    evaluations: usize,
    failed_evaluations: usize,
    failures: Vec<FailureRecord>,
    history: Vec<IterationRecord>,
    best_x: Option<Vec<f64>>,
    best_cost: f64,
    stop_reason: Option<StopReason>,
}

impl<'a, 'p> Run<'a, 'p> {
    /// A run of `method` (its name, kept in the result) minimizing `cost` over `bounds` with
    /// `seed`, stopped by `budget`; `progress` is called by [`Run::record`]. The clock of a
    /// time budget starts here.
    ///
    /// # Errors
    /// As [`Budget::validate`] (an evaluation budget of 0).
    pub fn new(
        method: &'static str,
        seed: u64,
        cost: &'a dyn CostFunction,
        bounds: &'a Bounds,
        budget: Budget,
        progress: Progress<'p>,
    ) -> Result<Self, AcoError> {
        budget.validate()?;
        Ok(Self {
            method,
            seed,
            cost,
            bounds,
            budget,
            progress,
            start: Instant::now(),
            evaluations: 0,
            failed_evaluations: 0,
            failures: Vec::new(),
            history: Vec::new(),
            best_x: None,
            best_cost: f64::INFINITY,
            stop_reason: None,
        })
    }

    /// How many of `wanted` candidates the budget allows in the next iteration: `wanted`, or
    /// fewer in the last one, so that the evaluation budget is spent exactly. 0 means stop
    /// (the time or evaluation budget is spent), and the reason is kept for the result.
    pub fn allowance(&mut self, wanted: usize) -> usize {
        if let Some(max_time) = self.budget.max_time
            && self.start.elapsed() >= max_time
        {
            self.stop_reason = Some(StopReason::TimeBudget);
            return 0;
        }
        match self.budget.max_evaluations {
            Some(max) if self.evaluations >= max => {
                self.stop_reason = Some(StopReason::EvaluationBudget);
                0
            }
            Some(max) => wanted.min(max - self.evaluations),
            None => wanted,
        }
    }

    /// The random stream of candidate `candidate` of `iteration`: ChaCha8 keyed by the run's
    /// seed, one non-overlapping stream per (iteration, candidate) (both below 2³²), so what a
    /// candidate draws never depends on threads or on the other candidates.
    pub fn stream(&self, iteration: usize, candidate: usize) -> ChaCha8Rng {
        ant_rng(self.seed, iteration, candidate)
    }

    /// Evaluates `points` (the candidates of `iteration`) in parallel on the current rayon
    /// pool, each through [`evaluate_guarded`], and returns their costs in candidate order,
    /// with every failure replaced by +∞. Counts every point as an evaluation, counts the
    /// failures and keeps the first [`MAX_FAILURE_RECORDS`] of them, and updates the
    /// best-so-far (ties go to the lowest candidate index: only a strictly lower cost replaces
    /// the incumbent; while every evaluation has failed it is the first point evaluated).
    ///
    /// The caller evaluates no more points than [`Run::allowance`] allowed.
    pub fn evaluate(&mut self, iteration: usize, points: &[Vec<f64>]) -> Vec<f64> {
        let cost = self.cost;
        let outcomes: Vec<Result<f64, EvaluationFailure>> = points
            .par_iter()
            .map(|x| evaluate_guarded(cost, x))
            .collect();
        let mut costs = Vec::with_capacity(points.len());
        for (ant, (x, outcome)) in points.iter().zip(outcomes).enumerate() {
            let c = match outcome {
                Ok(c) => c,
                Err(reason) => {
                    self.failed_evaluations += 1;
                    if self.failures.len() < MAX_FAILURE_RECORDS {
                        self.failures.push(FailureRecord {
                            iteration,
                            ant,
                            x: x.clone(),
                            reason,
                        });
                    }
                    f64::INFINITY
                }
            };
            if self.best_x.is_none() || c < self.best_cost {
                self.best_x = Some(x.clone());
                self.best_cost = c;
            }
            costs.push(c);
        }
        self.evaluations += points.len();
        costs
    }

    /// Appends the record of `iteration` (whose candidates had `costs`; `population` is what
    /// the spread is measured on: the candidates, or a method's archive) to the history and
    /// reports it to the progress callback.
    pub fn record(&mut self, iteration: usize, costs: &[f64], population: &[Vec<f64>]) {
        let finite: Vec<f64> = costs.iter().copied().filter(|c| c.is_finite()).collect();
        let iteration_mean =
            (!finite.is_empty()).then(|| finite.iter().sum::<f64>() / finite.len() as f64);
        let record = IterationRecord {
            iteration,
            evaluations: self.evaluations,
            best_cost: self.best_cost,
            iteration_best: costs.iter().copied().fold(f64::INFINITY, f64::min),
            iteration_mean,
            spread: population_spread(self.bounds, population),
            failures: costs.len() - finite.len(),
        };
        if let Some(progress) = self.progress.as_mut() {
            progress(&record);
        }
        self.history.push(record);
    }

    /// The result. The stop reason is the budget's if [`Run::allowance`] found it spent,
    /// otherwise [`StopReason::IterationsCompleted`] (also when the last iteration spent the
    /// evaluation budget exactly: it was never found exhausted before an iteration).
    pub fn finish(self) -> OptimizationResult {
        OptimizationResult {
            method: self.method,
            seed: self.seed,
            best_x: self.best_x.unwrap_or_default(),
            best_cost: self.best_cost,
            evaluations: self.evaluations,
            failed_evaluations: self.failed_evaluations,
            failures: self.failures,
            history: self.history,
            stop_reason: self.stop_reason.unwrap_or(StopReason::IterationsCompleted),
            elapsed: self.start.elapsed(),
        }
    }
}
