//! Tuning the controller: the diagonals of Q and R of the hybrid LQR controller chosen by
//! ant colony optimization (section 3.2 of the paper, equations 29–33), the cost of a
//! candidate being a closed-loop simulation of one or more scenarios.
//!
//! - [`ControllerCost`] turns scenarios into a [`mecanum_aco::CostFunction`] over
//!   x = (Q₁..Q₄, R₁..R₄): the mean over the scenarios of the paper's objective (the paper
//!   uses one Q, R for both of its trajectories). A candidate whose LQR design fails or whose
//!   run diverges costs +∞ and is counted in the history. Optionally the per-run cost is an
//!   effort-aware [`Objective`] instead, and the kinematic gain K_p is a ninth parameter.
//! - [`paper_bounds`] is the search box, the paper's [0, 30] for every entry except that R
//!   starts at [`R_LOWER_BOUND`] = 0.01 to stay positive definite; [`search_bounds`] adds
//!   K_p ∈ [[`KINEMATIC_GAIN_LOWER_BOUND`], [`KINEMATIC_GAIN_UPPER_BOUND`]] when it is tuned.
//! - [`with_horizon`] shortens a scenario to its first seconds (`--horizon`).
//! - [`tune`] runs a method of `mecanum-aco` ([`TuningSettings`]; `mecanum tune` offers
//!   [`TUNING_METHODS`]) and returns
//!   a [`TuningResult`]; [`report`] formats it as the `best.json` and `history.csv` of
//!   `mecanum tune`. There is no I/O here: callers read the scenarios and write the files.
//!
//! The result depends only on the scenarios and the settings (seed included), never on the
//! number of rayon threads: `mecanum-aco` evaluates an iteration's ants in parallel and reduces
//! their costs in ant order, and each cost is a deterministic serial simulation.
//!
//! ```
//! use std::path::Path;
//! use mecanum::scenario::Scenario;
//! use mecanum::tuning::{TuningSettings, tune};
//! use mecanum_aco::Method;
//!
//! // A 0.2 s circle starting at rest: the weights decide how fast the robot catches up.
//! let text = "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nduration = 0.2\nstep = 0.002\n";
//! let scenarios = [Scenario::from_toml_str(text, "short.toml", Path::new("."))?];
//! let settings = TuningSettings {
//!     method: Method::Graph,
//!     ants: 4,
//!     iterations: 3,
//!     seed: 7,
//!     ..TuningSettings::paper()
//! };
//! let result = tune(&scenarios, &settings, None)?;
//! assert_eq!(result.evaluations, 12);
//! assert_eq!(result.optimization.history.len(), 3);
//! assert!(result.objective.is_finite());
//! assert_eq!(result.scenarios[0].tuned, result.objective); // one scenario: its objective
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod bounds;
mod cost;
mod error;
mod objective;
pub mod report;
mod result;
pub mod robust;
mod settings;
pub mod tuned_scenario;

use mecanum_aco::{CostFunction, IterationRecord, Memoized, OptimizationResult};
use mecanum_sim::Recording;

pub use bounds::{
    Candidate, KINEMATIC_GAIN_LOWER_BOUND, KINEMATIC_GAIN_NAME, KINEMATIC_GAIN_UPPER_BOUND,
    PARAMETER_NAMES, PARAMETER_NAMES_WITH_KINEMATIC_GAIN, Q_LOWER_BOUND, R_LOWER_BOUND,
    WEIGHT_UPPER_BOUND, join_parameters, paper_bounds, parameter_names, search_bounds,
    split_parameters,
};
pub use cost::ControllerCost;
pub use error::TuningError;
pub use objective::{DEFAULT_EFFORT_WEIGHT, OBJECTIVE_NAMES, Objective, RunMeasures};
pub use result::{ScenarioObjective, TuningResult};
pub use robust::{
    DIVERGED_ROBOT_COST, HOLDOUT_FIRST_RUN, HOLDOUT_ROBOTS, HoldOut, HoldOutScores,
    ROBUST_STATISTIC_NAMES, RobustReport, RobustSettings, RobustStatistic, tune_robust,
};
pub use settings::{DEFAULT_SEED, TUNING_METHODS, TuningSettings};

use crate::scenario::Scenario;

/// Tunes the diagonals of Q and R over [`paper_bounds`] for the mean objective of
/// `scenarios` ([`ControllerCost`]), with the method, colony and seed of `settings`.
///
/// The other settings: `objective` is the per-run cost averaged ([`Objective`]);
/// `tune_kinematic_gain` adds K_p to the search ([`search_bounds`]); `horizon` shortens every
/// scenario first ([`with_horizon`]), for the search and for the runs after it.
/// [`TuningSettings::paper`] is the paper's objective over (Q, R) on the full scenarios.
///
/// The candidates of an iteration are simulated in parallel on the current rayon pool (choose
/// one with `ThreadPool::install`); the result is bit-identical for any number of threads.
/// `progress`, if given, is called on the calling thread after every iteration.
///
/// After the search, each scenario is run once more with the best weights and once with its
/// own file's weights (and K_p), for [`TuningResult::scenarios`] and
/// [`TuningResult::baseline_objective`], both under `settings.objective`; these runs are not
/// counted in `evaluations`.
///
/// # Errors
/// [`TuningError::NoScenarios`], [`TuningError::NotHybridLqr`], [`TuningError::InvalidSetting`]
/// or [`TuningError::Optimizer`] for bad input; [`TuningError::AllCandidatesFailed`] when no
/// candidate could be simulated ([`TuningError::NotReproducible`] cannot happen with a
/// deterministic simulation).
pub fn tune(
    scenarios: &[Scenario],
    settings: &TuningSettings,
    progress: Option<&mut dyn FnMut(&IterationRecord)>,
) -> Result<TuningResult, TuningError> {
    settings.validate()?;
    let shortened;
    let scenarios = match settings.horizon {
        None => scenarios,
        Some(horizon) => {
            shortened = scenarios
                .iter()
                .map(|s| with_horizon(s, horizon))
                .collect::<Result<Vec<_>, _>>()?;
            &shortened
        }
    };
    let cost =
        ControllerCost::with_options(scenarios, settings.objective, settings.tune_kinematic_gain)?;
    let optimization = search(cost, &cost.bounds(), settings, progress)?;
    report_search(&cost, settings, optimization)
}

/// Minimizes `cost` over `bounds` with the optimizer of `settings`, each distinct candidate
/// simulated once: a closed-loop run is a deterministic function of the weights, and the
/// graph ACO's grid makes its ants ask for the same weights again once the pheromone
/// concentrates (same values, same evaluation count).
fn search<C: CostFunction>(
    cost: C,
    bounds: &mecanum_aco::Bounds,
    settings: &TuningSettings,
    progress: Option<&mut dyn FnMut(&IterationRecord)>,
) -> Result<OptimizationResult, TuningError> {
    let remembered = Memoized::new(cost);
    let (optimizer, budget) = settings.optimizer()?;
    Ok(optimizer.minimize(&remembered, bounds, &budget, settings.seed, progress)?)
}

/// The [`TuningResult`] of a search over `cost`'s parameters: the best candidate run again on
/// each scenario and each scenario's own weights run once (not counted in `evaluations`).
fn report_search(
    cost: &ControllerCost<'_>,
    settings: &TuningSettings,
    optimization: OptimizationResult,
) -> Result<TuningResult, TuningError> {
    let scenarios = cost.scenarios();
    let all_failed = || TuningError::AllCandidatesFailed {
        evaluations: optimization.evaluations,
        first_failure: optimization
            .failures
            .first()
            .map_or_else(|| "none recorded".to_owned(), |f| f.reason.to_string()),
    };
    if !optimization.best_cost.is_finite() {
        return Err(all_failed());
    }
    let best = cost
        .candidate(&optimization.best_x)
        .map_err(|_| all_failed())?;
    // The best candidate was simulated successfully and the simulation is deterministic, so
    // running it again cannot fail; should it anyway, that is reported, not hidden.
    let tuned = cost
        .measures(&best)
        .map_err(|e| TuningError::NotReproducible {
            reason: e.to_string(),
        })?;
    let objective = settings.objective;
    let baselines: Vec<Option<RunMeasures>> = scenarios
        .iter()
        .map(|s| {
            s.run(Recording::MetricsOnly)
                .ok()
                .map(|o| RunMeasures::from_metrics(&o.metrics, s.simulation().duration))
        })
        .collect();
    let baseline_objective = baselines
        .iter()
        .map(|b| b.map(|m| objective.cost(&m)))
        .sum::<Option<f64>>()
        .map(|sum| sum / scenarios.len() as f64);
    let per_scenario = scenarios
        .iter()
        .zip(tuned)
        .zip(baselines)
        .map(|((s, tuned), baseline)| ScenarioObjective {
            name: s.name().to_owned(),
            source: s.source().to_owned(),
            tuned: objective.cost(&tuned),
            baseline: baseline.map(|m| objective.cost(&m)),
            tuned_measures: tuned,
            baseline_measures: baseline,
        })
        .collect();
    Ok(TuningResult {
        q: best.q,
        r: best.r,
        kinematic_gain: best.kinematic_gain,
        objective: optimization.best_cost,
        baseline_objective,
        scenarios: per_scenario,
        settings: *settings,
        evaluations: optimization.evaluations,
        failed_evaluations: optimization.failed_evaluations,
        robust: None,
        optimization,
    })
}

/// `scenario` simulated over its first `horizon` seconds only (`mecanum tune --horizon`):
/// `simulation.duration` becomes `horizon`, everything else is unchanged, except that
/// `simulation.settling_time`, if not below the horizon, becomes `horizon / 2` (a scenario's
/// settling time must be below its duration; the settled metrics are not part of any
/// [`Objective`], so this changes no cost). This is what `cargo xtask reproduce` does to tune
/// on a 5 s horizon (it sets the duration only; the paper's 3 s settling time is below 5 s).
///
/// # Errors
/// [`TuningError::InvalidSetting`] naming `horizon` when it is not a finite number > 0, is
/// longer than the scenario's `simulation.duration`, shorter than its `simulation.step`, or
/// the shortened settings are otherwise invalid; the message names the scenario file.
pub fn with_horizon(scenario: &Scenario, horizon: f64) -> Result<Scenario, TuningError> {
    let sim = &scenario.simulation();
    let invalid = |expected: String| TuningError::InvalidSetting {
        name: "horizon",
        value: horizon.to_string(),
        expected,
    };
    if !(horizon.is_finite() && horizon > 0.0) {
        return Err(invalid("a finite time > 0, in s".to_owned()));
    }
    if horizon > sim.duration {
        return Err(invalid(format!(
            "a time no longer than simulation.duration = {} s of {}",
            sim.duration,
            scenario.source()
        )));
    }
    if horizon < sim.step {
        return Err(invalid(format!(
            "a time at least simulation.step = {} s of {}",
            sim.step,
            scenario.source()
        )));
    }
    let settling_time = if sim.settling_time >= horizon {
        0.5 * horizon
    } else {
        sim.settling_time
    };
    scenario
        .with_duration(horizon, settling_time)
        .map_err(|e| invalid(format!("a horizon valid for {}: {e}", scenario.source())))
}

#[cfg(test)]
mod tests;
