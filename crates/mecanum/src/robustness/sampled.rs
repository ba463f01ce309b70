//! The sampled-data comparison: the controller sampled every T seconds with a zero-order hold,
//! its inner LQR designed either in continuous time (equation 26, then simply sampled) or in
//! discrete time (the discrete Riccati equation on the exactly discretized design model).
//!
//! For each period T and each design, the nominal closed loop is simulated (the scenario as
//! written, only the control period and the design changed) and the spectral radius of the
//! discrete-time inner loop A_d − B_d K is computed, with (A_d, B_d) the exact ZOH
//! discretization (matrix exponential, `mecanum_lqr::discretize_zoh`) of the wheel-space model.
//! The inner loop is stable at the samples exactly when that radius is below 1.

use faer::MatRef;
use mecanum_model::Robot;
use mecanum_sim::{
    HybridLqr, HybridLqrSettings, LqrDesign, Recording, SimError, SimulationSettings,
    wheel_space_design_model,
};
use nalgebra::Matrix4;
use rayon::prelude::*;
use serde::Serialize;

use super::error::RobustnessError;
use super::outcome::finished;
use crate::scenario::{Scenario, ScenarioRunError};

/// The outcome of one design at one sample period.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignOutcome {
    /// max |λ| of A_d − B_d K (dimensionless); < 1 means the sampled inner loop is stable.
    pub spectral_radius: f64,
    /// The paper's objective, if the run completed.
    pub objective: Option<f64>,
    /// max(settled max |e_x|, settled max |e_y|), m, if the run completed.
    pub settled_max_position_error: Option<f64>,
    /// Settled max |e_θ|, rad, if the run completed.
    pub settled_max_heading_error: Option<f64>,
    /// Peak |τ_i|, N m, if the run completed.
    pub peak_torque: Option<f64>,
    /// Time of the divergence, s, if the run diverged.
    pub diverged_at: Option<f64>,
    /// The quantity that diverged, if the run diverged.
    pub diverged_quantity: Option<&'static str>,
}

/// Both designs at one sample period.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampledDataRow {
    /// Sample period T, s.
    pub period: f64,
    /// The continuous-time design (the paper's), sampled with a zero-order hold.
    pub continuous: DesignOutcome,
    /// The discrete-time design at T.
    pub discrete: DesignOutcome,
}

/// Compares the continuous and the discrete design of `scenario`'s hybrid-LQR controller at
/// each of `periods` (s): one nominal closed-loop run per (period, design), in parallel, the
/// rows in the order of `periods`.
///
/// # Errors
/// [`RobustnessError::NotHybridLqr`] for an open-loop scenario; [`RobustnessError::Simulation`]
/// when a period is not a whole multiple of the scenario's step (or otherwise rejected), or a
/// design fails.
pub fn sampled_data_study(
    scenario: &Scenario,
    periods: &[f64],
) -> Result<Vec<SampledDataRow>, RobustnessError> {
    let settings = hybrid_settings(scenario)?;
    let robot = Robot::new(*scenario.robot()).map_err(|e| RobustnessError::Simulation {
        context: scenario.source().to_owned(),
        error: e.into(),
    })?;
    let context = |period: f64| format!("{}: sample period {period} s", scenario.source());
    let (a, b) = wheel_space_design_model(&robot).map_err(|error| RobustnessError::Simulation {
        context: scenario.source().to_owned(),
        error,
    })?;
    let jobs: Vec<(f64, LqrDesign)> = periods
        .iter()
        .flat_map(|&period| {
            [
                (period, LqrDesign::Continuous),
                (period, LqrDesign::Discrete { period }),
            ]
        })
        .collect();
    let outcomes: Vec<Result<DesignOutcome, RobustnessError>> = jobs
        .par_iter()
        .map(|&(period, design)| {
            let wrap = |error| RobustnessError::Simulation {
                context: context(period),
                error,
            };
            let sampled = scenario
                .with_simulation(SimulationSettings {
                    control_period: Some(period),
                    ..*scenario.simulation()
                })
                .map_err(|error| RobustnessError::SamplePeriod { period, error })?;
            let settings = HybridLqrSettings { design, ..settings };
            let mut controller = sampled.design(&settings).map_err(|e| wrap(e.error))?;
            let spectral_radius =
                inner_loop_spectral_radius(&a, &b, controller.gain(), period).map_err(wrap)?;
            let result = sampled.simulate(&robot, &mut controller, Recording::MetricsOnly);
            outcome(spectral_radius, result).map_err(|e| wrap(e.error))
        })
        .collect();
    let mut outcomes = outcomes.into_iter();
    let mut rows = Vec::with_capacity(periods.len());
    for &period in periods {
        let (Some(continuous), Some(discrete)) = (outcomes.next(), outcomes.next()) else {
            break;
        };
        rows.push(SampledDataRow {
            period,
            continuous: continuous?,
            discrete: discrete?,
        });
    }
    Ok(rows)
}

/// Longest sample period searched by [`continuous_breakdown_period`], s.
pub const BREAKDOWN_SEARCH_LIMIT: f64 = 10.0;

/// The shortest sample period T* (s) at which the *continuous* design's sampled inner loop
/// stops being stable (spectral radius of A_d − B_d K reaches 1), searched up to
/// [`BREAKDOWN_SEARCH_LIMIT`]; `None` if it stays stable that far.
///
/// T is scanned geometrically from 0.1 ms (factor 1.02) to the first period with ρ ≥ 1, then
/// bisected to a relative width of 1e-12. (For the paper's wheel-space model A = 0, so
/// A_d = I, B_d = T B and ρ(T) = max |1 − T μᵢ| over the eigenvalues μᵢ > 0 of B K: T* = 2 / max μᵢ.
/// The search does not rely on that.)
///
/// # Errors
/// [`RobustnessError::NotHybridLqr`] for an open-loop scenario; [`RobustnessError::Simulation`]
/// when the robot is rejected or the design fails.
pub fn continuous_breakdown_period(scenario: &Scenario) -> Result<Option<f64>, RobustnessError> {
    let settings = hybrid_settings(scenario)?;
    let wrap = |error| RobustnessError::Simulation {
        context: format!("{}: continuous design", scenario.source()),
        error,
    };
    let robot = Robot::new(*scenario.robot()).map_err(|e| wrap(e.into()))?;
    let settings = HybridLqrSettings {
        design: LqrDesign::Continuous,
        ..settings
    };
    let controller = HybridLqr::design(&robot, &settings).map_err(wrap)?;
    let (a, b) = wheel_space_design_model(&robot).map_err(wrap)?;
    let radius = |t: f64| inner_loop_spectral_radius(&a, &b, controller.gain(), t).map_err(wrap);
    let mut stable = 1e-4;
    if radius(stable)? >= 1.0 {
        return Ok(Some(stable));
    }
    let mut unstable = loop {
        let next = stable * 1.02;
        if next > BREAKDOWN_SEARCH_LIMIT {
            return Ok(None);
        }
        if radius(next)? >= 1.0 {
            break next;
        }
        stable = next;
    };
    while unstable - stable > 1e-12 * unstable {
        let mid = 0.5 * (stable + unstable);
        if radius(mid)? >= 1.0 {
            unstable = mid;
        } else {
            stable = mid;
        }
    }
    Ok(Some(unstable))
}

/// max |λ(A_d − B_d K)| for the ZOH discretization of ẋ = A x + B u at period T.
///
/// # Errors
/// [`SimError::Design`] when the discretization fails (non-finite input or period).
pub fn inner_loop_spectral_radius(
    a: &Matrix4<f64>,
    b: &Matrix4<f64>,
    k: &Matrix4<f64>,
    period: f64,
) -> Result<f64, SimError> {
    let view = |m: &Matrix4<f64>| MatRef::from_column_major_slice(m.as_slice(), 4, 4).to_owned();
    let (a_d, b_d) = mecanum_lqr::discretize_zoh(view(a).as_ref(), view(b).as_ref(), period)?;
    let a_d = Matrix4::from_fn(|i, j| a_d[(i, j)]);
    let b_d = Matrix4::from_fn(|i, j| b_d[(i, j)]);
    let closed = a_d - b_d * k;
    Ok(closed
        .complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max))
}

/// The scenario's hybrid-LQR settings, the only controller these studies sample.
fn hybrid_settings(scenario: &Scenario) -> Result<HybridLqrSettings, RobustnessError> {
    scenario
        .hybrid_lqr()
        .copied()
        .ok_or_else(|| RobustnessError::NotHybridLqr {
            file: scenario.source().to_owned(),
            kind: scenario.controller().kind(),
        })
}

/// The figures of a run (a divergence is an outcome, any other error is passed on).
fn outcome(
    spectral_radius: f64,
    result: Result<mecanum_sim::SimulationOutput, ScenarioRunError>,
) -> Result<DesignOutcome, ScenarioRunError> {
    Ok(match finished(result)? {
        Ok(m) => DesignOutcome {
            spectral_radius,
            objective: Some(m.objective),
            settled_max_position_error: Some(
                m.settled_max_abs_error[0].max(m.settled_max_abs_error[1]),
            ),
            settled_max_heading_error: Some(m.settled_max_abs_error[2]),
            peak_torque: Some(m.peak_torque),
            diverged_at: None,
            diverged_quantity: None,
        },
        Err(divergence) => DesignOutcome {
            spectral_radius,
            objective: None,
            settled_max_position_error: None,
            settled_max_heading_error: None,
            peak_torque: None,
            diverged_at: Some(divergence.time),
            diverged_quantity: Some(divergence.quantity),
        },
    })
}
