//! An honest comparison of tuners: the paper's graph ACO, ACO_R, random search and particle
//! swarm optimization (argmin's SPSO 2011, an established derivative-free method from a
//! maintained crate), each run over many seeds at the same exact budget of cost evaluations.
//! The methods are `mecanum-aco`'s ([`mecanum_aco::Method`]), all run by its one driver
//! ([`mecanum_aco::Run`]: budget, failures, determinism); this module adds the study, its
//! statistics and its reports.
//!
//! A study ([`StudySettings`]) runs every method with every seed, each run spending exactly
//! `budget` evaluations, `colony` candidates per iteration for every method. It reports
//! ([`Comparison`]):
//! - per method, the mean, standard deviation, median, best and worst final objective
//!   ([`Summary`]), and the best-so-far against evaluations on a common grid ([`CurvePoint`]);
//! - per pair of methods, the relative difference of the means, on how many seeds one run
//!   ended lower than the other's run of the same seed, and a two-sided Mann–Whitney
//!   rank-sum test (exact for samples without ties; the seeds of different methods drive
//!   unrelated random streams, so the runs are independent samples) ([`PairwiseComparison`]);
//! - a [`Verdict`]: the ranking by mean, and a plain statement of which wins and by how much.
//!
//! For the controller, [`compare_tuners`] minimizes [`crate::tuning::ControllerCost`] (the mean
//! of the paper's objective over the scenarios) over [`crate::tuning::paper_bounds`]; for any
//! other cost, [`compare_cost`]. No I/O here: [`report`] and [`figure`] format the outputs of
//! `mecanum compare-tuners` as text, the caller writes them.
//!
//! **Parallelism and determinism.** The method × seed runs are independent and run in
//! parallel (rayon), each run's candidates in parallel too (nested); the runs are gathered in
//! the order of the settings and every method is deterministic for its seed, so the result
//! — and every file written from it — is bit-identical for any number of threads.
//!
//! ```
//! use mecanum::comparison::{StudySettings, compare_cost};
//! use mecanum_aco::{Bounds, Method};
//! use mecanum_aco::test_functions::Sphere;
//!
//! let settings = StudySettings::new(&Method::ALL, &[0, 1, 2], 200);
//! let bounds = Bounds::uniform(2, -5.0, 5.0)?;
//! let comparison = compare_cost(&Sphere, &bounds, &settings, None)?;
//! assert_eq!(comparison.methods.len(), 4);
//! for method in &comparison.methods {
//!     assert!(method.runs.iter().all(|run| run.evaluations == 200));
//! }
//! // Every serious method beats random search on a sphere.
//! let random = comparison.method(Method::Random).unwrap().final_objective.mean;
//! assert_ne!(comparison.verdict.winner, Method::Random);
//! assert!(comparison.method(comparison.verdict.winner).unwrap().final_objective.mean < random);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
pub mod figure;
pub mod report;
mod result;
mod settings;
pub mod statistics;

use mecanum_aco::{Bounds, Budget, CostFunction, Method, Optimizer};
use rayon::prelude::*;

pub use error::ComparisonError;
pub use result::{
    Comparison, CurvePoint, MethodResult, PairwiseComparison, SIGNIFICANCE_LEVEL, ScenarioEntry,
    TunerRun, Verdict,
};
pub use settings::{DEFAULT_BUDGET, DEFAULT_COLONY, DEFAULT_SEEDS, StudySettings, parse_method};
pub use statistics::{RankSumTest, Summary};

use crate::scenario::Scenario;
use crate::tuning::{ControllerCost, paper_bounds};

/// Called once per finished run, from whichever thread ran it (so in no fixed order); for
/// progress display only.
pub type RunProgress<'a> = &'a (dyn Fn(&TunerRun) + Sync);

/// Compares `methods` on the controller cost of `scenarios` ([`ControllerCost`]: the mean of
/// the paper's objective over the scenarios, over Q₁..Q₄, R₁..R₄ in [`paper_bounds`]), with
/// every seed of `seeds`, each run spending exactly `budget` evaluations, [`DEFAULT_COLONY`]
/// candidates per iteration.
///
/// One evaluation is one closed-loop simulation per scenario; shorten the scenarios with
/// [`with_horizon`] to make a study affordable.
///
/// # Errors
/// [`ComparisonError::Tuning`] when the scenarios cannot define the cost (none given, or a
/// controller that is not the hybrid LQR), [`ComparisonError::InvalidSetting`] for invalid
/// settings, [`ComparisonError::AllCandidatesFailed`] when a run finds no stable candidate.
pub fn compare_tuners(
    scenarios: &[Scenario],
    methods: &[Method],
    seeds: &[u64],
    budget: usize,
) -> Result<Comparison, ComparisonError> {
    compare_scenarios(scenarios, &StudySettings::new(methods, seeds, budget), None)
}

/// [`compare_tuners`] with any [`StudySettings`] and an optional per-run progress callback.
///
/// # Errors
/// As [`compare_tuners`].
pub fn compare_scenarios(
    scenarios: &[Scenario],
    settings: &StudySettings,
    progress: Option<RunProgress<'_>>,
) -> Result<Comparison, ComparisonError> {
    let cost = ControllerCost::new(scenarios)?;
    let mut comparison = compare_cost(&cost, &paper_bounds(), settings, progress)?;
    comparison.scenarios = scenarios
        .iter()
        .map(|s| ScenarioEntry {
            name: s.name().to_owned(),
            source: s.source().to_owned(),
            duration: s.simulation().duration,
            step: s.simulation().step,
        })
        .collect();
    Ok(comparison)
}

/// Compares the methods of `settings` on any cost over `bounds`.
///
/// # Errors
/// [`ComparisonError::InvalidSetting`] for invalid settings, [`ComparisonError::Optimizer`]
/// if a method rejects them, [`ComparisonError::AllCandidatesFailed`] for a run without a
/// single successful evaluation (the first such run in the order of the settings).
pub fn compare_cost(
    cost: &dyn CostFunction,
    bounds: &Bounds,
    settings: &StudySettings,
    progress: Option<RunProgress<'_>>,
) -> Result<Comparison, ComparisonError> {
    settings.validate()?;
    let grid = settings.evaluation_grid();
    let optimizers: Vec<Box<dyn Optimizer>> = settings
        .methods
        .iter()
        .map(|m| m.optimizer(settings.colony, settings.iterations()))
        .collect::<Result<_, _>>()?;
    let budget = Budget::evaluations(settings.budget);
    let jobs: Vec<(usize, u64)> = (0..settings.methods.len())
        .flat_map(|m| settings.seeds.iter().map(move |&seed| (m, seed)))
        .collect();
    // Indexed collect: the outcomes come back in job order whatever thread ran them.
    let outcomes: Vec<Result<TunerRun, ComparisonError>> = jobs
        .par_iter()
        .map(|&(m, seed)| {
            let method = settings.methods[m];
            let result = optimizers[m].minimize(cost, bounds, &budget, seed, None)?;
            if !result.best_cost.is_finite() {
                return Err(ComparisonError::AllCandidatesFailed {
                    method: method.name(),
                    seed,
                    evaluations: result.evaluations,
                    first_failure: result
                        .failures
                        .first()
                        .map_or_else(|| "none recorded".to_owned(), |f| f.reason.to_string()),
                });
            }
            let outcome = TunerRun::new(method, &result, &grid);
            if let Some(progress) = progress {
                progress(&outcome);
            }
            Ok(outcome)
        })
        .collect();
    let outcomes: Vec<TunerRun> = outcomes.into_iter().collect::<Result<_, _>>()?;
    let mut per_method: Vec<Vec<TunerRun>> = vec![Vec::new(); settings.methods.len()];
    for (&(m, _), outcome) in jobs.iter().zip(outcomes) {
        per_method[m].push(outcome);
    }
    // Every run has a finite best objective (checked above) and there are at least two seeds
    // (validated), so every method has statistics; a method without would be an error here,
    // never silently left out.
    let methods: Vec<MethodResult> = settings
        .methods
        .iter()
        .zip(per_method)
        .map(|(&method, runs)| {
            MethodResult::new(method, runs, &grid).ok_or(ComparisonError::InvalidSetting {
                name: "seeds",
                value: format!("{:?}", settings.seeds),
                expected: format!("runs of {} with finite results", method.name()),
            })
        })
        .collect::<Result<_, _>>()?;
    let mut pairwise = Vec::new();
    for i in 0..methods.len() {
        for j in i + 1..methods.len() {
            pairwise.push(PairwiseComparison::new(&methods[i], &methods[j]));
        }
    }
    // At least two methods, each with finite finals (checked above), so there is a verdict.
    let verdict = Verdict::new(&methods).ok_or_else(|| ComparisonError::InvalidSetting {
        name: "methods",
        value: methods.len().to_string(),
        expected: "at least two methods with results".to_owned(),
    })?;
    Ok(Comparison {
        budget: settings.budget,
        colony: settings.colony,
        seeds: settings.seeds.clone(),
        lower: bounds.lower().to_vec(),
        upper: bounds.upper().to_vec(),
        scenarios: Vec::new(),
        evaluation_grid: grid,
        methods,
        pairwise,
        verdict,
    })
}

/// `scenario` simulated over its first `horizon` seconds only: [`crate::tuning::with_horizon`]
/// (`simulation.duration` becomes `horizon`, and `simulation.settling_time`, if not below it,
/// becomes `horizon / 2`; the settled metrics are not part of the objective, so this changes
/// nothing the tuners see).
///
/// # Errors
/// [`ComparisonError::InvalidSetting`] naming `horizon` when it is not a finite number at
/// least one step long and at most the scenario's duration, or the shortened settings are
/// invalid (e.g. shorter than the control period).
pub fn with_horizon(scenario: &Scenario, horizon: f64) -> Result<Scenario, ComparisonError> {
    // The rule is `mecanum tune --horizon`'s: one definition of "the first S seconds".
    crate::tuning::with_horizon(scenario, horizon).map_err(|e| match e {
        crate::tuning::TuningError::InvalidSetting {
            name,
            value,
            expected,
        } => ComparisonError::InvalidSetting {
            name,
            value,
            expected,
        },
        other => ComparisonError::InvalidSetting {
            name: "horizon",
            value: horizon.to_string(),
            expected: other.to_string(),
        },
    })
}

#[cfg(test)]
mod tests;
