//! Robust tuning: the Q, R (and optionally K_p) that are best over a family of robots, not for
//! one exact robot (`mecanum tune --robust STUDY.toml`).
//!
//! - **The family** is one `[[configuration]]` of a robustness study file: its `parameters`
//!   spreads, its `torque_limit`, its sensor noise and delay, with the study's `[simulation]`
//!   overrides applied to every scenario (then the tuning's `horizon`). A study with several
//!   configurations needs [`RobustSettings::configuration`].
//! - **The draws**: N robots ([`RobustSettings::samples`], by default the study's `runs`) are
//!   drawn once from the study's seed, exactly as `mecanum robustness` draws the runs 0..N of
//!   that configuration, around each scenario's robot. Every candidate and every scenario
//!   sees the same robots (common random numbers): comparisons between candidates are exact,
//!   and the result is the same for any thread count.
//! - **The cost** of a candidate: for each robot, the mean over the scenarios of the
//!   objective of its run with the candidate designed on the scenario's nominal robot; a run
//!   that diverges counts as [`DIVERGED_ROBOT_COST`]. Then the [`RobustStatistic`] of these N
//!   values: their mean, their CVaR90 (the mean of the worst ⌈0.1 N⌉) or the worst. The runs
//!   of a candidate are simulated four robots at a time ([`mecanum_sim::simulate_batch`], each
//!   lane bit for bit the scalar run), one at a time through the noise and delay of a
//!   configuration that has them.
//! - **The hold-out check**: after the search, the robust weights and the weights of a nominal
//!   tuning (the same settings on the scenarios' own robots under the configuration's torque
//!   limit) are each evaluated on [`HOLDOUT_ROBOTS`] = 256 fresh robots, drawn from streams
//!   that no study run uses ([`HoldOut`]).
//!
//! Without a torque limit or an effort term in the objective both tunings end at the corner
//! of the box (the largest Q, the smallest R) and the check is trivially equal; the
//! documented example uses a ±1.5 N m torque limit.
//!
//! ```
//! use std::path::Path;
//! use mecanum::robustness::Study;
//! use mecanum::scenario::Scenario;
//! use mecanum::tuning::{RobustSettings, RobustStatistic, TuningSettings, tune_robust};
//! use mecanum_aco::Method;
//!
//! let text = "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nduration = 0.3\nstep = 0.002\nsettling_time = 0.1\n";
//! let scenarios = [Scenario::from_toml_str(text, "short.toml", Path::new("."))?];
//! let study = Study::from_toml_str(
//!     "seed = 3\nruns = 8\n[[configuration]]\nname = \"mass\"\ntorque_limit = 1.5\n\
//!      [configuration.parameters]\nplatform_mass = 0.2\n",
//!     "family.toml",
//! )?;
//! let robust = RobustSettings { study, configuration: None, samples: None, statistic: RobustStatistic::Cvar90 };
//! let settings = TuningSettings { method: Method::Random, ants: 4, iterations: 2, ..TuningSettings::paper() };
//! let result = tune_robust(&scenarios, &settings, &robust, None)?;
//! let report = result.robust.as_ref().expect("a robust tuning reports its family");
//! assert_eq!((report.samples, report.configuration.as_str()), (8, "mass"));
//! assert_eq!(report.holdout.robots, 256);
//! assert!(report.holdout.robust.statistic.is_finite());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod cost;
mod family;
mod statistic;

use mecanum_aco::IterationRecord;

pub use family::{HOLDOUT_FIRST_RUN, HOLDOUT_ROBOTS};
pub use statistic::{DIVERGED_ROBOT_COST, ROBUST_STATISTIC_NAMES, RobustStatistic, cvar90_count};

use super::{Candidate, TuningError, TuningResult, TuningSettings, report_search, search, tune};
use crate::robustness::Study;
use crate::scenario::Scenario;
use cost::{Robots, RobustCost};
use family::RobustFamily;

/// What makes a tuning robust (`--robust`, `--robust-configuration`, `--robust-samples`,
/// `--robust-statistic`).
#[derive(Debug, Clone, PartialEq)]
pub struct RobustSettings {
    /// The study file whose configuration is the family.
    pub study: Study,
    /// The configuration's name; `None` for a study with one configuration.
    pub configuration: Option<String>,
    /// The number of robots N; `None` takes the study's `runs`.
    pub samples: Option<usize>,
    /// The statistic over the robots.
    pub statistic: RobustStatistic,
}

/// The statistics of one set of weights on the hold-out robots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldOutScores {
    /// The tuning's statistic ([`RobustReport::statistic`]).
    pub statistic: f64,
    /// The mean over the robots.
    pub mean: f64,
    /// CVaR90 over the robots.
    pub cvar90: f64,
    /// The worst robot's value.
    pub worst: f64,
    /// Robots whose value is [`DIVERGED_ROBOT_COST`]: their runs diverged on every scenario
    /// (with one scenario, exactly the robots that diverged).
    pub diverged: usize,
}

impl HoldOutScores {
    /// The scores of per-robot values under `statistic`.
    fn of(values: &[f64], statistic: RobustStatistic) -> Self {
        Self {
            statistic: statistic.of(values),
            mean: RobustStatistic::Mean.of(values),
            cvar90: RobustStatistic::Cvar90.of(values),
            worst: RobustStatistic::Worst.of(values),
            diverged: values.iter().filter(|v| **v == DIVERGED_ROBOT_COST).count(),
        }
    }
}

/// The hold-out check: the robust and the nominal weights on [`HOLDOUT_ROBOTS`] fresh robots.
#[derive(Debug, Clone, PartialEq)]
pub struct HoldOut {
    /// The number of hold-out robots.
    pub robots: usize,
    /// The robust weights' scores.
    pub robust: HoldOutScores,
    /// The nominal tuning's weights' scores.
    pub nominal: HoldOutScores,
    /// The nominal tuning's Q diagonal.
    pub nominal_q: [f64; 4],
    /// The nominal tuning's R diagonal.
    pub nominal_r: [f64; 4],
    /// The nominal tuning's K_p, when it was tuned.
    pub nominal_kinematic_gain: Option<f64>,
    /// The nominal tuning's objective on the nominal robots.
    pub nominal_objective: f64,
}

/// The family a robust tuning was for, and its hold-out check (`best.json`'s `robust` and
/// `holdout`).
#[derive(Debug, Clone, PartialEq)]
pub struct RobustReport {
    /// The configuration's name.
    pub configuration: String,
    /// The statistic minimized.
    pub statistic: RobustStatistic,
    /// The number of training robots N.
    pub samples: usize,
    /// The study's seed, which drew them.
    pub seed: u64,
    /// The study file.
    pub study: String,
    /// The hold-out check.
    pub holdout: HoldOut,
}

/// Tunes for the family of `robust` over `scenarios` (see the [module docs](self)): the
/// search minimizes the robust statistic with the method, budget and seed of `settings`,
/// then a nominal tuning with the same settings gives the weights the hold-out check compares
/// against. `progress` follows the robust search.
///
/// The returned [`TuningResult`] has `objective` (the robust statistic of the best weights on
/// the training robots), `baseline_objective` (the same for each scenario's own weights),
/// `scenarios` (the best and the own weights on each scenario's nominal robot, under the
/// configuration's torque limit) and `robust`.
///
/// # Errors
/// As [`tune`], and as the family's construction: [`TuningError::InvalidSetting`] naming
/// `robust-configuration` or `robust-samples`, [`TuningError::RobustFamily`] naming the
/// study file's key.
pub fn tune_robust(
    scenarios: &[Scenario],
    settings: &TuningSettings,
    robust: &RobustSettings,
    progress: Option<&mut dyn FnMut(&IterationRecord)>,
) -> Result<TuningResult, TuningError> {
    settings.validate()?;
    if scenarios.is_empty() {
        return Err(TuningError::NoScenarios);
    }
    if let Some(sensed) = scenarios.iter().find(|s| s.sensors().is_some()) {
        return Err(TuningError::SensorsInRobustTuning {
            file: sensed.source().to_owned(),
        });
    }
    let family = RobustFamily::new(scenarios, robust, settings.horizon)?;
    // The family's scenarios are already shortened to the horizon.
    let on_family = TuningSettings {
        horizon: None,
        ..*settings
    };
    let nominal_cost = super::ControllerCost::with_options(
        &family.scenarios,
        settings.objective,
        settings.tune_kinematic_gain,
    )?;
    let cost = RobustCost {
        family: &family,
        objective: settings.objective,
        tune_kinematic_gain: settings.tune_kinematic_gain,
        statistic: robust.statistic,
    };
    let optimization = search(cost, &cost.bounds(), &on_family, progress)?;
    let mut result = report_search(&nominal_cost, &on_family, optimization)?;
    result.settings = *settings;
    result.baseline_objective = cost.statistic_of(None, Robots::Training).ok();
    let nominal = tune(&family.scenarios, &on_family, None)?;
    let holdout_scores = |candidate: &Candidate| {
        cost.per_robot(Some(candidate), Robots::HoldOut)
            .map(|values| HoldOutScores::of(&values, robust.statistic))
            .map_err(|e| TuningError::NotReproducible {
                reason: format!("hold-out check: {e}"),
            })
    };
    let tuned = Candidate {
        q: result.q,
        r: result.r,
        kinematic_gain: result.kinematic_gain,
    };
    let nominal_candidate = Candidate {
        q: nominal.q,
        r: nominal.r,
        kinematic_gain: nominal.kinematic_gain,
    };
    let holdout = HoldOut {
        robots: HOLDOUT_ROBOTS,
        robust: holdout_scores(&tuned)?,
        nominal: holdout_scores(&nominal_candidate)?,
        nominal_q: nominal.q,
        nominal_r: nominal.r,
        nominal_kinematic_gain: nominal.kinematic_gain,
        nominal_objective: nominal.objective,
    };
    result.robust = Some(RobustReport {
        configuration: family.configuration.name.clone(),
        statistic: robust.statistic,
        samples: family.samples,
        seed: robust.study.seed,
        study: robust.study.source.clone(),
        holdout,
    });
    Ok(result)
}
