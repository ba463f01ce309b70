//! What a run reports: one [`IterationRecord`] per iteration, the failures, and the result.

use std::time::Duration;

use crate::bounds::Bounds;
use crate::error::EvaluationFailure;

/// How many failed evaluations are kept with their reason in
/// [`OptimizationResult::failures`]; all of them are counted in
/// [`OptimizationResult::failed_evaluations`].
pub const MAX_FAILURE_RECORDS: usize = 32;

/// The state of the run after one iteration. Deterministic (no timing), so a history written
/// to a file is byte-identical for a given seed whatever the thread count.
#[derive(Debug, Clone, PartialEq)]
pub struct IterationRecord {
    /// Iteration number, from 1. For ACO_R, iteration 0 is the evaluation of the initial
    /// solution archive.
    pub iteration: usize,
    /// Cost evaluations so far, this iteration included.
    pub evaluations: usize,
    /// Best cost found so far (+∞ while every evaluation has failed).
    pub best_cost: f64,
    /// Best cost among this iteration's ants (+∞ if they all failed).
    pub iteration_best: f64,
    /// Mean of this iteration's finite costs, `None` if they all failed.
    pub iteration_mean: Option<f64>,
    /// Diversity of the population, the mean over parameters of the standard deviation of the
    /// parameter divided by its box width (0 when the population has collapsed to a point,
    /// about 0.29 for uniform samples). The population is this iteration's ants (graph,
    /// random) or the solution archive after the update (ACO_R).
    pub spread: f64,
    /// Failed evaluations in this iteration.
    pub failures: usize,
}

/// One failed evaluation, kept for diagnosis.
#[derive(Debug, Clone, PartialEq)]
pub struct FailureRecord {
    /// Iteration in which it happened.
    pub iteration: usize,
    /// Index of the ant within the iteration.
    pub ant: usize,
    /// The parameters evaluated.
    pub x: Vec<f64>,
    /// Why it failed: the [`crate::CostError`], the non-finite value, or the panic's message
    /// (its `Display` is the text the outputs write).
    pub reason: EvaluationFailure,
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The method ran all its `iterations`.
    IterationsCompleted,
    /// [`crate::Budget::max_evaluations`] was reached.
    EvaluationBudget,
    /// [`crate::Budget::max_time`] was reached (the result is then not reproducible).
    TimeBudget,
}

/// The outcome of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizationResult {
    /// Method name ([`crate::Method::name`]): `"graph"`, `"acor"`, `"random"` or `"pso"`.
    pub method: &'static str,
    /// The seed the run was started with.
    pub seed: u64,
    /// Best parameters found. If every evaluation failed, the first point evaluated; empty if
    /// nothing was evaluated (a time budget already spent at the start).
    pub best_x: Vec<f64>,
    /// Their cost; +∞ if every evaluation failed (check with `is_finite`).
    pub best_cost: f64,
    /// Cost evaluations spent.
    pub evaluations: usize,
    /// Evaluations that failed (error, non-finite or panic) and counted as +∞.
    pub failed_evaluations: usize,
    /// The first [`MAX_FAILURE_RECORDS`] failures, in evaluation order.
    pub failures: Vec<FailureRecord>,
    /// One record per iteration, in order.
    pub history: Vec<IterationRecord>,
    /// Why the run ended.
    pub stop_reason: StopReason,
    /// Wall-clock duration of the run (not deterministic; kept out of the history on purpose).
    pub elapsed: Duration,
}

/// Mean over parameters of the population's standard deviation divided by the box width: the
/// definition of [`IterationRecord::spread`] (about 0.29 for uniform samples, 0 when the
/// population has collapsed onto one point).
pub fn population_spread(bounds: &Bounds, population: &[Vec<f64>]) -> f64 {
    let n = population.len();
    if n < 2 {
        return 0.0;
    }
    let d = bounds.dimension();
    let mut total = 0.0;
    for i in 0..d {
        let mean = population.iter().map(|x| x[i]).sum::<f64>() / n as f64;
        let variance = population
            .iter()
            .map(|x| (x[i] - mean).powi(2))
            .sum::<f64>()
            / n as f64;
        total += variance.sqrt() / bounds.width(i);
    }
    total / d as f64
}
