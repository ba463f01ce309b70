//! What a tuning run returns.

use mecanum_aco::OptimizationResult;

use super::{RobustReport, RunMeasures, TuningSettings};

/// One scenario's objective with the tuned weights and with the weights of its own file.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioObjective {
    /// The scenario's name.
    pub name: String,
    /// The file it was read from.
    pub source: String,
    /// Its cost with the tuned Q and R (and K_p), under the run's
    /// [`crate::tuning::Objective`] (the paper's objective by default).
    pub tuned: f64,
    /// Its cost with the Q and R (and K_p) written in the file (the paper's equations 35–36
    /// unless the file says otherwise); `None` if that run fails (design failure or
    /// divergence).
    pub baseline: Option<f64>,
    /// What the run with the tuned parameters measured (tracking objective, effort, peak
    /// torque, duration): `tuned` is computed from it.
    pub tuned_measures: RunMeasures,
    /// What the run with the file's parameters measured; `None` if it fails.
    pub baseline_measures: Option<RunMeasures>,
}

/// The outcome of [`crate::tuning::tune`].
#[derive(Debug, Clone, PartialEq)]
pub struct TuningResult {
    /// The best diagonal of Q found (equation 24; the paper's result is equation 35).
    pub q: [f64; 4],
    /// The best diagonal of R found (equation 25; the paper's result is equation 36).
    pub r: [f64; 4],
    /// The best kinematic gain K_p found, 1/s, set on the three axes, when it was tuned
    /// ([`TuningSettings::tune_kinematic_gain`]); `None` otherwise (each scenario keeps its own).
    pub kinematic_gain: Option<f64>,
    /// Its cost: the mean over the scenarios of the objective of the settings (the paper's by
    /// default); finite.
    pub objective: f64,
    /// The mean over the scenarios of their own weights' objectives, `None` if any of those
    /// runs fails. The tuned `objective` can be compared with it.
    pub baseline_objective: Option<f64>,
    /// Per scenario, in the order given: the objective with the tuned and the file's weights.
    pub scenarios: Vec<ScenarioObjective>,
    /// The settings of the run.
    pub settings: TuningSettings,
    /// Cost evaluations spent (each is one closed-loop run per scenario).
    pub evaluations: usize,
    /// Evaluations that failed (design failure or divergence) and counted as +∞.
    pub failed_evaluations: usize,
    /// With [`crate::tuning::tune_robust`]: the family the weights were tuned for and the
    /// hold-out check against the nominal tuning; `None` for [`crate::tuning::tune`]. Under
    /// it, `objective` and `baseline_objective` are the robust statistic over the family, and
    /// `scenarios` are the runs on each scenario's nominal robot.
    pub robust: Option<RobustReport>,
    /// The optimizer's full report: per-iteration history, the first failures with their
    /// reasons, the stop reason and the wall-clock time.
    pub optimization: OptimizationResult,
}
