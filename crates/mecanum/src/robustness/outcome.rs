//! What one closed-loop run of a study gives: its figures of merit when it completes, where
//! and why it diverged otherwise (a divergence is a result of a robustness study, not an error).

use mecanum_sim::{Metrics, SimError, SimulationOutput};

use crate::scenario::ScenarioRunError;

/// Where and why a run diverged ([`SimError::Diverged`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Divergence {
    /// Simulated time, s.
    pub time: f64,
    /// The quantity that left its bounds, e.g. `x_dot`.
    pub quantity: &'static str,
}

/// How one Monte Carlo run ended: its figures of merit, or where and why it diverged. A few
/// numbers (72 bytes), kept for every run of a study so that its percentiles are exact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MonteCarloRun {
    /// The run completed.
    Completed(RunMetrics),
    /// The run diverged.
    Diverged(Divergence),
}

impl MonteCarloRun {
    /// The metrics of a completed run (`None` if it diverged).
    pub fn completed(&self) -> Option<&RunMetrics> {
        match self {
            Self::Completed(metrics) => Some(metrics),
            Self::Diverged(_) => None,
        }
    }

    /// Why it stopped early, if it did.
    pub fn divergence(&self) -> Option<Divergence> {
        match self {
            Self::Completed(_) => None,
            Self::Diverged(divergence) => Some(*divergence),
        }
    }
}

/// The metrics of a completed run (see `mecanum_sim::Metrics`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunMetrics {
    /// The paper's objective √(1/N Σ ‖e‖²).
    pub objective: f64,
    /// max |e| per axis (x m, y m, θ rad) over the run.
    pub max_abs_error: [f64; 3],
    /// max |e| per axis after the settling time.
    pub settled_max_abs_error: [f64; 3],
    /// max |τ_i| over wheels and steps (after saturation), N m.
    pub peak_torque: f64,
}

impl RunMetrics {
    /// The figures of merit of the simulator's metrics.
    pub fn of(metrics: &Metrics) -> Self {
        Self {
            objective: metrics.objective,
            max_abs_error: metrics.max_abs_error,
            settled_max_abs_error: metrics.settled_max_abs_error,
            peak_torque: metrics.torque_max.abs().max(metrics.torque_min.abs()),
        }
    }
}

/// A run's metrics or its divergence; any other failure (a rejected setting, a failed design)
/// is passed on as the error it is.
pub(super) fn finished(
    result: Result<SimulationOutput, ScenarioRunError>,
) -> Result<Result<RunMetrics, Divergence>, ScenarioRunError> {
    match result {
        Ok(output) => Ok(Ok(RunMetrics::of(&output.metrics))),
        Err(ScenarioRunError {
            error: SimError::Diverged { time, quantity, .. },
            ..
        }) => Ok(Err(Divergence { time, quantity })),
        Err(error) => Err(error),
    }
}
