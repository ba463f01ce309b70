//! What every run of a study shares: the scenario with the study's `[simulation]` overrides
//! (validated once, by the scenario's own modifier), the nominal robot and the controller's
//! settings.

use mecanum_model::Robot;
use mecanum_sim::{HybridLqr, HybridLqrSettings, SimulationSettings};

use super::error::{RobustnessError, StudyError};
use super::study::Study;
use crate::scenario::{Scenario, ScenarioError};

/// The nominal closed loop of a study.
#[derive(Debug, Clone)]
pub struct StudySetup {
    /// The scenario with the study's overrides: its robot is the controller's design model
    /// and the plant before perturbation; a discrete design is at the study's sample period.
    pub scenario: Scenario,
    /// The scenario's robot, built.
    pub nominal: Robot,
    /// The scenario's hybrid-LQR settings (a discrete design at the study's sample period).
    pub controller: HybridLqrSettings,
}

impl StudySetup {
    /// Applies `study`'s overrides to `scenario` and checks the result.
    ///
    /// # Errors
    /// [`RobustnessError::NotHybridLqr`] for an open-loop scenario; [`StudyError::InvalidValue`]
    /// naming `simulation.<key>` of the study file when the scenario refuses the overridden
    /// settings (for example a control period that is not a multiple of the scenario's step,
    /// or a duration not longer than the settling time); [`RobustnessError::Simulation`] when
    /// the nominal robot is rejected.
    pub fn new(scenario: &Scenario, study: &Study) -> Result<Self, RobustnessError> {
        if scenario.hybrid_lqr().is_none() {
            return Err(RobustnessError::NotHybridLqr {
                file: scenario.source().to_owned(),
                kind: scenario.controller().kind(),
            });
        }
        let overrides = study.simulation;
        let own = scenario.simulation();
        let simulation = SimulationSettings {
            duration: overrides.duration.unwrap_or(own.duration),
            settling_time: overrides.settling_time.unwrap_or(own.settling_time),
            control_period: overrides.control_period.or(own.control_period),
            ..*own
        };
        let scenario = scenario
            .with_simulation(simulation)
            .map_err(|error| study_key_error(study, scenario, error))?;
        // Checked above; the modifier keeps the controller's kind.
        let controller =
            scenario
                .hybrid_lqr()
                .copied()
                .ok_or_else(|| RobustnessError::NotHybridLqr {
                    file: scenario.source().to_owned(),
                    kind: scenario.controller().kind(),
                })?;
        let nominal = Robot::new(*scenario.robot()).map_err(|e| RobustnessError::Simulation {
            context: scenario.source().to_owned(),
            error: e.into(),
        })?;
        Ok(Self {
            scenario,
            nominal,
            controller,
        })
    }

    /// The study's simulation settings (the scenario's, with the study's overrides).
    pub fn simulation(&self) -> &SimulationSettings {
        self.scenario.simulation()
    }

    /// The controller designed on the nominal robot.
    ///
    /// # Errors
    /// [`RobustnessError::Simulation`] when the LQR design fails.
    pub fn design(&self) -> Result<HybridLqr, RobustnessError> {
        self.scenario
            .design(&self.controller)
            .map_err(|e| RobustnessError::Simulation {
                context: e.file,
                error: e.error,
            })
    }
}

/// The scenario's refusal of the overridden settings, as an error of the study file's key of
/// the same name (the study's `[simulation]` keys are the scenario's).
fn study_key_error(study: &Study, scenario: &Scenario, error: ScenarioError) -> RobustnessError {
    let with_scenario = format!(
        "(with the scenario {}: step = {} s)",
        scenario.source(),
        scenario.simulation().step
    );
    match error {
        ScenarioError::InvalidValue {
            key,
            value,
            expected,
            ..
        } => StudyError::InvalidValue {
            file: study.source.clone(),
            key,
            value,
            expected: format!("{expected} {with_scenario}"),
        },
        other => StudyError::InvalidValue {
            file: study.source.clone(),
            key: "simulation".to_owned(),
            value: "(this table)".to_owned(),
            expected: format!("overrides the scenario accepts {with_scenario}: {other}"),
        },
    }
    .into()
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
