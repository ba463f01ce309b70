//! What the tuner minimizes: the paper's objective, or the paper's objective plus a measure of
//! the torques (`mecanum tune --objective paper|effort|torque-bound`).
//!
//! The paper's objective J = √(1/(N+1) Σ‖e_k‖²) (section 3.2) has no effort term, so over the
//! paper's box it is minimized at the corner Q = 30, R = 0.01, where the start-up transient
//! asks for wheel torques of hundreds of N m. The two other objectives make the tuner pay for
//! the torques it uses, one smoothly ([`Objective::Effort`]), one only above a bound
//! ([`Objective::TorqueBound`]).

use mecanum_sim::Metrics;

use super::TuningError;

/// The default weight w of [`Objective::Effort`], m/(N m) (`--effort-weight`).
///
/// Chosen so that the paper's weights (equations 35–36) on the paper's circle
/// (`fixtures/scenarios/paper-circle.toml`) give the two terms the same size. Measured there
/// (nonholonomic plant, RK4 at 1 ms): over the full lap J = 2.569·10⁻³ and
/// √(E/T) = √(34.82 N² m² s / 15.71 s) = 1.489 N m, a ratio J / √(E/T) = 1.73·10⁻³ m/(N m);
/// over the first 5 s (`--horizon 5`) J = 4.539·10⁻³ and √(E/T) = 2.638 N m, a ratio of
/// 1.72·10⁻³ (both terms are RMS values dominated by the start-up transient, so the ratio
/// hardly depends on the horizon). The default rounds it to one significant digit, 2·10⁻³:
/// 1 N m of RMS torque costs as much as 2 mm of RMS tracking error. (On the paper's
/// figure-eight the same ratio is 4.0·10⁻³ over the full run, 2.4·10⁻³ over 5 s.)
pub const DEFAULT_EFFORT_WEIGHT: f64 = 2e-3;

/// The objective names accepted by `--objective`, in the order of [`Objective`].
pub const OBJECTIVE_NAMES: [&str; 3] = ["paper", "effort", "torque-bound"];

/// What one closed-loop run of a scenario measured: the inputs of every [`Objective`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunMeasures {
    /// The paper's objective J of the run (`Metrics::objective`): the RMS over the logged rows
    /// of ‖e‖ = √(e_x² + e_y² + e_θ²), m and rad mixed as in the paper.
    pub tracking: f64,
    /// The control effort E = ∫₀ᵀ ‖τ‖² dt of the applied (saturated) wheel torques, N² m² s
    /// (`Metrics::effort`).
    pub effort: f64,
    /// The peak applied wheel torque max |τᵢ| over the wheels and the rows, N m.
    pub peak_abs_torque: f64,
    /// The simulated duration T, s (`simulation.duration`, after `--horizon`).
    pub duration: f64,
}

impl RunMeasures {
    /// The measures of a run of `duration` seconds from its metrics.
    pub fn from_metrics(metrics: &Metrics, duration: f64) -> Self {
        Self {
            tracking: metrics.objective,
            effort: metrics.effort,
            peak_abs_torque: metrics.peak_abs_torque(),
            duration,
        }
    }

    /// The RMS torque norm √(E / T), N m: the root mean square over time of ‖τ‖ (the
    /// Euclidean norm of the four wheel torques).
    pub fn rms_torque(&self) -> f64 {
        (self.effort / self.duration).sqrt()
    }
}

/// The cost of one scenario's run; the tuner minimizes the mean over the scenarios (summed in
/// the order given).
///
/// - [`Objective::Paper`]: c = J, the paper's objective (the default, and
///   [`crate::tuning::TuningSettings::paper`]'s).
/// - [`Objective::Effort`]: c = J + w·√(E/T), the tracking error plus w times the RMS torque
///   norm (see [`RunMeasures::rms_torque`]). Both terms are RMS values over the run, so the
///   cost does not grow with the duration, and w converts N m into the unit of J (m, the
///   paper mixing m and rad): w in m/(N m). w = 0 is the paper's objective.
/// - [`Objective::TorqueBound`]: c = J·max(1, peak|τ|/B) = J·(1 + max(0, peak|τ|/B − 1)): the
///   paper's objective while every applied wheel torque stays within ±B, and multiplied by the
///   factor by which the peak exceeds B otherwise. Unlike a saturation (`torque_limit`), the
///   run itself is unchanged; only its cost grows.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Objective {
    /// The paper's objective J alone (section 3.2).
    #[default]
    Paper,
    /// J + w·√(E/T).
    Effort {
        /// w, m/(N m), finite and ≥ 0 (`--effort-weight`, default [`DEFAULT_EFFORT_WEIGHT`]).
        weight: f64,
    },
    /// J·max(1, peak|τ|/B).
    TorqueBound {
        /// B, N m, finite and > 0 (`--torque-bound`).
        bound: f64,
    },
}

impl Objective {
    /// The effort objective with [`DEFAULT_EFFORT_WEIGHT`].
    pub fn effort() -> Self {
        Self::Effort {
            weight: DEFAULT_EFFORT_WEIGHT,
        }
    }

    /// The name `--objective` takes: `paper`, `effort` or `torque-bound`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Paper => OBJECTIVE_NAMES[0],
            Self::Effort { .. } => OBJECTIVE_NAMES[1],
            Self::TorqueBound { .. } => OBJECTIVE_NAMES[2],
        }
    }

    /// The per-scenario cost as a formula (written to `best.json`).
    pub fn formula(&self) -> &'static str {
        match self {
            Self::Paper => "J",
            Self::Effort { .. } => "J + effort_weight * sqrt(effort / duration)",
            Self::TorqueBound { .. } => "J * max(1, peak_abs_torque / torque_bound)",
        }
    }

    /// Checks the objective's parameter.
    ///
    /// # Errors
    /// [`TuningError::InvalidSetting`] naming `effort-weight` (not a finite number ≥ 0) or
    /// `torque-bound` (not a finite number > 0).
    pub fn validate(&self) -> Result<(), TuningError> {
        match *self {
            Self::Paper => Ok(()),
            Self::Effort { weight } if !(weight.is_finite() && weight >= 0.0) => {
                Err(TuningError::InvalidSetting {
                    name: "effort-weight",
                    value: weight.to_string(),
                    expected: "a finite weight >= 0, in m/(N m)".to_owned(),
                })
            }
            Self::TorqueBound { bound } if !(bound.is_finite() && bound > 0.0) => {
                Err(TuningError::InvalidSetting {
                    name: "torque-bound",
                    value: bound.to_string(),
                    expected: "a finite torque > 0, in N m".to_owned(),
                })
            }
            Self::Effort { .. } | Self::TorqueBound { .. } => Ok(()),
        }
    }

    /// The cost of one run (see [`Objective`]). [`Objective::Paper`] returns `run.tracking`
    /// unchanged, bit for bit.
    pub fn cost(&self, run: &RunMeasures) -> f64 {
        match *self {
            Self::Paper => run.tracking,
            Self::Effort { weight } => run.tracking + weight * run.rms_torque(),
            Self::TorqueBound { bound } => run.tracking * (run.peak_abs_torque / bound).max(1.0),
        }
    }
}
