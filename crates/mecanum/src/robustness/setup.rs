//! What every run of a study shares: the nominal robot, the controller's settings and the
//! simulation settings after the study's overrides.

use mecanum_model::Robot;
use mecanum_sim::{HybridLqr, HybridLqrSettings, LqrDesign, SimError, SimulationSettings};

use super::error::{RobustnessError, StudyError};
use super::study::Study;
use crate::scenario::{ControllerSpec, Scenario};

/// The nominal closed loop of a study.
#[derive(Debug, Clone)]
pub struct StudySetup {
    /// The scenario's robot: the controller's design model, and the plant before perturbation.
    pub nominal: Robot,
    /// The scenario's hybrid-LQR settings; a discrete design takes the study's sample period.
    pub controller: HybridLqrSettings,
    /// The scenario's `[simulation]` with the study's overrides (the torque limit is the
    /// scenario's; configurations may replace it).
    pub simulation: SimulationSettings,
}

impl StudySetup {
    /// Applies `study`'s overrides to `scenario` and checks the result.
    ///
    /// # Errors
    /// [`RobustnessError::NotHybridLqr`] for an open-loop scenario; [`StudyError::InvalidValue`]
    /// naming `simulation.<key>` of the study file when the simulator rejects the overridden
    /// settings (for example a control period that is not a multiple of the scenario's step,
    /// or a duration shorter than the settling time); [`RobustnessError::Simulation`] when the
    /// nominal robot is rejected or the controller cannot be designed on it.
    pub fn new(scenario: &Scenario, study: &Study) -> Result<Self, RobustnessError> {
        let ControllerSpec::HybridLqr(settings) = *scenario.controller() else {
            return Err(RobustnessError::NotHybridLqr {
                file: scenario.source().to_owned(),
                kind: scenario.controller().kind(),
            });
        };
        let overrides = study.simulation;
        let simulation = SimulationSettings {
            duration: overrides.duration.unwrap_or(scenario.simulation().duration),
            settling_time: overrides
                .settling_time
                .unwrap_or(scenario.simulation().settling_time),
            control_period: overrides
                .control_period
                .or(scenario.simulation().control_period),
            ..*scenario.simulation()
        };
        simulation.validate().map_err(|error| match error {
            SimError::InvalidSetting {
                name,
                value,
                expected,
            } => RobustnessError::Study(StudyError::InvalidValue {
                file: study.source.clone(),
                key: format!("simulation.{name}"),
                value: format!("{value:?}"),
                expected: format!(
                    "{expected} (with the scenario {}: step = {} s)",
                    scenario.source(),
                    scenario.simulation().step
                ),
            }),
            other => RobustnessError::Simulation {
                context: study.source.clone(),
                error: other,
            },
        })?;
        let controller = match settings.design {
            LqrDesign::Continuous => settings,
            LqrDesign::Discrete { .. } => HybridLqrSettings {
                design: LqrDesign::Discrete {
                    period: sample_period(&simulation),
                },
                ..settings
            },
        };
        let nominal = Robot::new(*scenario.robot()).map_err(|e| RobustnessError::Simulation {
            context: scenario.source().to_owned(),
            error: e.into(),
        })?;
        Ok(Self {
            nominal,
            controller,
            simulation,
        })
    }

    /// The controller designed on the nominal robot.
    ///
    /// # Errors
    /// [`RobustnessError::Simulation`] when the LQR design fails.
    pub fn design(&self, context: &str) -> Result<HybridLqr, RobustnessError> {
        HybridLqr::design(&self.nominal, &self.controller).map_err(|error| {
            RobustnessError::Simulation {
                context: context.to_owned(),
                error,
            }
        })
    }
}

/// The controller's sample period: the control period, or the step when it samples every step.
pub(super) fn sample_period(settings: &SimulationSettings) -> f64 {
    settings.control_period.unwrap_or(settings.step)
}

/// `value / unit` as a whole number ≥ 1, within the simulator's relative tolerance.
pub(super) fn whole_multiple(value: f64, unit: f64) -> Option<usize> {
    let ratio = value / unit;
    let whole = ratio.round();
    let tolerance = mecanum_sim::MULTIPLE_TOLERANCE * whole;
    // Checked above: 1 ≤ whole ≤ 1e9, so the cast is exact.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    ((1.0..=mecanum_sim::MAX_STEPS).contains(&whole) && (ratio - whole).abs() <= tolerance)
        .then_some(whole as usize)
}
