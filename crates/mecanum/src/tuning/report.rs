//! What `mecanum tune` writes: `best.json` (the tuned weights and how they were found) and
//! `history.csv` (one row per iteration), as text; the caller writes the files.
//!
//! Both are deterministic functions of the [`TuningResult`] without its wall-clock time, so
//! the same seed gives byte-identical files whatever the number of threads.

use std::fmt::Write as _;

use mecanum_aco::{IterationRecord, StopReason};
use serde::Serialize;

use super::{
    Candidate, DIVERGED_ROBOT_COST, HoldOutScores, Objective, RunMeasures, TuningResult,
    parameter_names, search_bounds,
};

/// The header row of `history.csv`, the column order of every row.
pub const HISTORY_HEADER: &str =
    "iteration,evaluations,best_objective,iteration_best,iteration_mean,spread,failures";

/// `history.csv`: [`HISTORY_HEADER`], then one row per [`IterationRecord`] in order.
///
/// - `iteration`: from 1 (ACO_R's row 0 is the evaluation of its initial archive);
/// - `evaluations`: cost evaluations so far, this iteration included;
/// - `best_objective`: the best cost so far, `inf` while every candidate has failed;
/// - `iteration_best`: the best cost of this iteration's candidates, `inf` if all failed;
/// - `iteration_mean`: the mean of this iteration's finite costs, empty if all failed;
/// - `spread`: the population's diversity (mean over parameters of the standard deviation
///   divided by the box width; 0 when collapsed, about 0.29 for uniform samples);
/// - `failures`: this iteration's failed candidates.
///
/// Numbers are in Rust's shortest round-trip form (`{:?}`: `0.001`, `1.0`, `3.2e-17`, `inf`).
pub fn history_csv(history: &[IterationRecord]) -> String {
    let mut csv = String::with_capacity(HISTORY_HEADER.len() + 1 + history.len() * 96);
    csv.push_str(HISTORY_HEADER);
    csv.push('\n');
    for r in history {
        let mean = r
            .iteration_mean
            .map(|m| format!("{m:?}"))
            .unwrap_or_default();
        // Writing into a String cannot fail.
        let _ = writeln!(
            csv,
            "{},{},{:?},{:?},{},{:?},{}",
            r.iteration, r.evaluations, r.best_cost, r.iteration_best, mean, r.spread, r.failures
        );
    }
    csv
}

/// A scenario as listed in `best.json`.
#[derive(Debug, Serialize)]
struct ScenarioEntry<'a> {
    name: &'a str,
    source: &'a str,
    objective: f64,
    baseline_objective: Option<f64>,
    duration: f64,
    tuned: Measures,
    baseline: Option<Measures>,
}

/// What a run measured, as listed in `best.json`.
#[derive(Debug, Serialize)]
struct Measures {
    tracking_objective: f64,
    effort: f64,
    rms_torque: f64,
    peak_abs_torque: f64,
}

impl From<&RunMeasures> for Measures {
    fn from(m: &RunMeasures) -> Self {
        Self {
            tracking_objective: m.tracking,
            effort: m.effort,
            rms_torque: m.rms_torque(),
            peak_abs_torque: m.peak_abs_torque,
        }
    }
}

/// The objective's definition, as written in `best.json`.
#[derive(Debug, Serialize)]
struct ObjectiveEntry {
    kind: &'static str,
    formula: &'static str,
    effort_weight: Option<f64>,
    torque_bound: Option<f64>,
}

impl From<Objective> for ObjectiveEntry {
    fn from(objective: Objective) -> Self {
        let (effort_weight, torque_bound) = match objective {
            Objective::Paper => (None, None),
            Objective::Effort { weight } => (Some(weight), None),
            Objective::TorqueBound { bound } => (None, Some(bound)),
        };
        Self {
            kind: objective.name(),
            formula: objective.formula(),
            effort_weight,
            torque_bound,
        }
    }
}

/// A failed candidate as listed in `best.json`.
#[derive(Debug, Serialize)]
struct FailureEntry {
    iteration: usize,
    ant: usize,
    q: Option<[f64; 4]>,
    r: Option<[f64; 4]>,
    kinematic_gain: Option<f64>,
    /// The failure's text (`EvaluationFailure`'s `Display`).
    reason: String,
}

/// The robust family, as listed in `best.json`.
#[derive(Debug, Serialize)]
struct RobustEntry<'a> {
    configuration: &'a str,
    statistic: &'static str,
    samples: usize,
    seed: u64,
    study: &'a str,
    diverged_robot_cost: f64,
}

/// One set of weights' hold-out scores, as listed in `best.json`.
#[derive(Debug, Serialize)]
struct HoldOutScoresEntry {
    q: [f64; 4],
    r: [f64; 4],
    kinematic_gain: Option<f64>,
    statistic: f64,
    mean: f64,
    cvar90: f64,
    worst: f64,
    diverged: usize,
}

impl HoldOutScoresEntry {
    fn new(candidate: Candidate, scores: &HoldOutScores) -> Self {
        Self {
            q: candidate.q,
            r: candidate.r,
            kinematic_gain: candidate.kinematic_gain,
            statistic: scores.statistic,
            mean: scores.mean,
            cvar90: scores.cvar90,
            worst: scores.worst,
            diverged: scores.diverged,
        }
    }
}

/// The hold-out check, as listed in `best.json`.
#[derive(Debug, Serialize)]
struct HoldOutEntry {
    robots: usize,
    statistic: &'static str,
    robust: HoldOutScoresEntry,
    nominal: HoldOutScoresEntry,
    nominal_objective: f64,
}

/// `best.json`.
#[derive(Debug, Serialize)]
struct Best<'a> {
    q: [f64; 4],
    r: [f64; 4],
    kinematic_gain: Option<f64>,
    objective: f64,
    baseline_objective: Option<f64>,
    objective_definition: ObjectiveEntry,
    horizon: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    robust: Option<RobustEntry<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    holdout: Option<HoldOutEntry>,
    evaluations: usize,
    failed_evaluations: usize,
    method: &'static str,
    seed: u64,
    ants: usize,
    iterations: usize,
    iterations_run: usize,
    stop_reason: &'static str,
    parameters: &'static [&'static str],
    bounds: Bounds,
    scenarios: Vec<ScenarioEntry<'a>>,
    failures: Vec<FailureEntry>,
}

/// The search box, as lists in the order of `parameters`.
#[derive(Debug, Serialize)]
struct Bounds {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

/// `best.json`, pretty-printed with a fixed key order and a final newline:
///
/// - `q`, `r`: the tuned diagonals (equations 35–36 are the paper's);
/// - `kinematic_gain`: the tuned K_p (1/s, on the three axes), `null` when it was not tuned;
/// - `objective`: their cost, the mean over the scenarios of the objective (the paper's by
///   default);
/// - `baseline_objective`: the same mean with each scenario's own weights (`null` if one of
///   those runs fails);
/// - `objective_definition`: `kind` (`paper`, `effort`, `torque-bound`), `formula` (the
///   per-scenario cost), `effort_weight` and `torque_bound` (`null` unless used);
/// - `horizon`: the `--horizon` in s, `null` when the scenarios ran their full duration;
/// - only with `--robust`: `robust` (`configuration`, `statistic`, `samples`, `seed`, `study`,
///   `diverged_robot_cost`: the family, see [`crate::tuning::robust`]) and `holdout`
///   (`robots`, `statistic`, and for `robust` and `nominal` weights their `q`, `r`,
///   `kinematic_gain`, `statistic`, `mean`, `cvar90`, `worst`, `diverged` on the hold-out
///   robots; `nominal_objective`, the nominal tuning's own objective); `objective` and
///   `baseline_objective` are then the robust statistic over the training robots;
/// - `evaluations`, `failed_evaluations`: cost evaluations spent and failed (counted as +∞);
/// - `method`, `seed`, `ants`, `iterations`: the settings; `iterations_run`: rows of the
///   history; `stop_reason`: `"iterations"` or `"evaluation-budget"`;
/// - `parameters`, `bounds`: the names and box of the eight (nine with K_p) decision
///   variables;
/// - `scenarios`: per scenario `name`, `source`, `objective` (tuned weights) and
///   `baseline_objective` (its own weights), `duration` (simulated, s), and `tuned` and
///   `baseline` (`null` if that run failed): `tracking_objective` (the paper's J), `effort`
///   (∫‖τ‖² dt, N² m² s), `rms_torque` (√(effort/duration), N m), `peak_abs_torque` (N m);
/// - `failures`: the first failed candidates (at most [`mecanum_aco::MAX_FAILURE_RECORDS`])
///   with `iteration`, `ant`, `q`, `r`, `kinematic_gain` (`null` unless tuned) and `reason`.
///
/// Numbers round-trip (serde_json writes the shortest representation that parses back
/// exactly).
///
/// # Errors
/// Only if serde_json fails, which it does not for these plain fields (non-finite numbers
/// would become `null`); the error is returned rather than assumed away.
pub fn best_json(result: &TuningResult) -> Result<String, serde_json::Error> {
    let opt = &result.optimization;
    let tune_kinematic_gain = result.settings.tune_kinematic_gain;
    let bounds = search_bounds(tune_kinematic_gain);
    let best = Best {
        q: result.q,
        r: result.r,
        kinematic_gain: result.kinematic_gain,
        objective: result.objective,
        baseline_objective: result.baseline_objective,
        objective_definition: result.settings.objective.into(),
        horizon: result.settings.horizon,
        robust: result.robust.as_ref().map(|robust| RobustEntry {
            configuration: &robust.configuration,
            statistic: robust.statistic.name(),
            samples: robust.samples,
            seed: robust.seed,
            study: &robust.study,
            diverged_robot_cost: DIVERGED_ROBOT_COST,
        }),
        holdout: result.robust.as_ref().map(|robust| {
            let h = &robust.holdout;
            HoldOutEntry {
                robots: h.robots,
                statistic: robust.statistic.name(),
                robust: HoldOutScoresEntry::new(
                    Candidate {
                        q: result.q,
                        r: result.r,
                        kinematic_gain: result.kinematic_gain,
                    },
                    &h.robust,
                ),
                nominal: HoldOutScoresEntry::new(
                    Candidate {
                        q: h.nominal_q,
                        r: h.nominal_r,
                        kinematic_gain: h.nominal_kinematic_gain,
                    },
                    &h.nominal,
                ),
                nominal_objective: h.nominal_objective,
            }
        }),
        evaluations: result.evaluations,
        failed_evaluations: result.failed_evaluations,
        method: result.settings.method.name(),
        seed: result.settings.seed,
        ants: result.settings.ants,
        iterations: result.settings.iterations,
        iterations_run: opt.history.len(),
        stop_reason: match opt.stop_reason {
            StopReason::IterationsCompleted => "iterations",
            StopReason::EvaluationBudget => "evaluation-budget",
            StopReason::TimeBudget => "time-budget",
        },
        parameters: parameter_names(tune_kinematic_gain),
        bounds: Bounds {
            lower: bounds.lower().to_vec(),
            upper: bounds.upper().to_vec(),
        },
        scenarios: result
            .scenarios
            .iter()
            .map(|s| ScenarioEntry {
                name: &s.name,
                source: &s.source,
                objective: s.tuned,
                baseline_objective: s.baseline,
                duration: s.tuned_measures.duration,
                tuned: (&s.tuned_measures).into(),
                baseline: s.baseline_measures.as_ref().map(Measures::from),
            })
            .collect(),
        failures: opt
            .failures
            .iter()
            .map(|f| {
                let candidate = Candidate::from_parameters(&f.x, tune_kinematic_gain);
                FailureEntry {
                    iteration: f.iteration,
                    ant: f.ant,
                    q: candidate.map(|c| c.q),
                    r: candidate.map(|c| c.r),
                    kinematic_gain: candidate.and_then(|c| c.kinematic_gain),
                    reason: f.reason.to_string(),
                }
            })
            .collect(),
    };
    let mut text = serde_json::to_string_pretty(&best)?;
    text.push('\n');
    Ok(text)
}
