//! The family of robots a robust tuning is for: one configuration of a robustness study, its
//! `[simulation]` overrides and torque limit applied to every scenario, and the robots drawn
//! once from the study's seed (the same draws as `mecanum robustness` makes for that
//! configuration's runs 0, 1, ...), plus the hold-out robots drawn from streams no study run
//! uses.

use mecanum_model::Robot;
use rand_chacha::ChaCha8Rng;

use super::RobustSettings;
use crate::robustness::{Configuration, StudySetup, perturbed_params, run_stream};
use crate::scenario::Scenario;
use crate::tuning::{TuningError, with_horizon};

/// The number of robots of the hold-out check ([`super::HoldOut`]).
pub const HOLDOUT_ROBOTS: usize = 256;

/// The first run index of the hold-out robots' streams, 2³¹: above every study run index
/// (at most [`crate::robustness::MAX_RUNS`]), so a hold-out robot is never a training robot.
pub const HOLDOUT_FIRST_RUN: u32 = 1 << 31;

/// One drawn robot: the plant, and its random stream after the parameter draws (the noise
/// stream of a configuration with sensor noise, cloned for every candidate: common random
/// numbers).
#[derive(Debug, Clone)]
pub(crate) struct FamilyRobot {
    pub(crate) plant: Robot,
    pub(crate) noise: ChaCha8Rng,
}

/// The scenarios under the configuration, and the training and hold-out robots of each.
#[derive(Debug, Clone)]
pub(crate) struct RobustFamily {
    /// The configuration, as the study file gives it.
    pub(crate) configuration: Configuration,
    /// The scenarios with the study's overrides, the configuration's torque limit and the
    /// tuning horizon applied.
    pub(crate) scenarios: Vec<Scenario>,
    /// Per scenario, the training robots (drawn from its robot).
    pub(crate) robots: Vec<Vec<FamilyRobot>>,
    /// Per scenario, the [`HOLDOUT_ROBOTS`] hold-out robots.
    pub(crate) holdout: Vec<Vec<FamilyRobot>>,
    /// The number of training robots.
    pub(crate) samples: usize,
}

impl RobustFamily {
    /// The family of `settings` over `scenarios`, each shortened to `horizon` if given.
    ///
    /// # Errors
    /// [`TuningError::InvalidSetting`] naming `robust-configuration` (unknown, missing for
    /// a study with several configurations, or with a `sensors` table) or `robust-samples` (0, or above the study's
    /// largest run count); [`TuningError::RobustFamily`] when a scenario refuses the study's
    /// overrides or the configuration's torque limit, or a drawn robot is rejected;
    /// [`TuningError::InvalidSetting`] naming `horizon` as [`with_horizon`].
    pub(crate) fn new(
        scenarios: &[Scenario],
        settings: &RobustSettings,
        horizon: Option<f64>,
    ) -> Result<Self, TuningError> {
        let study = &settings.study;
        let (index, configuration) = select_configuration(settings)?;
        if configuration.sensors.is_some() {
            // As a scenario's [sensors] with --robust: the family's robots run on the true state.
            return Err(TuningError::InvalidSetting {
                name: "robust-configuration",
                value: configuration.name.clone(),
                expected: "a configuration without a sensors table (the family's robots are \
                           simulated on the true state)"
                    .to_owned(),
            });
        }
        let samples = settings.samples.unwrap_or(study.runs);
        if samples == 0 || samples > crate::robustness::MAX_RUNS {
            return Err(TuningError::InvalidSetting {
                name: "robust-samples",
                value: samples.to_string(),
                expected: format!("a number of robots in 1..={}", crate::robustness::MAX_RUNS),
            });
        }
        let family_error = |e: &dyn std::fmt::Display| TuningError::RobustFamily(e.to_string());
        let mut family_scenarios = Vec::with_capacity(scenarios.len());
        let mut robots = Vec::with_capacity(scenarios.len());
        let mut holdout = Vec::with_capacity(scenarios.len());
        for scenario in scenarios {
            let setup = StudySetup::new(scenario, study).map_err(|e| family_error(&e))?;
            let mut under =
                crate::robustness::configuration_scenario(&setup, study, index, configuration)
                    .map_err(|e| family_error(&e))?;
            if let Some(horizon) = horizon {
                under = with_horizon(&under, horizon)?;
            }
            let draw = |run: u32| draw_robot(&under, settings, index, configuration, run);
            // Run indices fit: at most MAX_RUNS training robots.
            robots.push(
                (0..samples)
                    .map(|run| draw(u32::try_from(run).unwrap_or(u32::MAX)))
                    .collect::<Result<Vec<_>, _>>()?,
            );
            holdout.push(
                (0..HOLDOUT_ROBOTS as u32)
                    .map(|j| draw(HOLDOUT_FIRST_RUN + j))
                    .collect::<Result<Vec<_>, _>>()?,
            );
            family_scenarios.push(under);
        }
        Ok(Self {
            configuration: configuration.clone(),
            scenarios: family_scenarios,
            robots,
            holdout,
            samples,
        })
    }

    /// Whether the configuration perturbs the measurements or delays the commands (then every
    /// run goes through `PerturbedController`, one at a time).
    pub(crate) fn perturbs_the_controller(&self) -> bool {
        let c = &self.configuration;
        c.pose_noise != [0.0; 3] || c.wheel_speed_noise > 0.0 || c.delay > 0
    }
}

/// The configuration of `settings` and its index in the study.
fn select_configuration(settings: &RobustSettings) -> Result<(usize, &Configuration), TuningError> {
    let study = &settings.study;
    let names = || {
        study
            .configurations
            .iter()
            .map(|c| c.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    match &settings.configuration {
        Some(name) => study
            .configurations
            .iter()
            .enumerate()
            .find(|(_, c)| &c.name == name)
            .ok_or_else(|| TuningError::InvalidSetting {
                name: "robust-configuration",
                value: name.clone(),
                expected: format!(
                    "the name of a [[configuration]] of {}: {}",
                    study.source,
                    names()
                ),
            }),
        None => match study.configurations.as_slice() {
            [only] => Ok((0, only)),
            _ => Err(TuningError::InvalidSetting {
                name: "robust-configuration",
                value: "(not given)".to_owned(),
                expected: format!(
                    "one of the {} configurations of {}, by name: {}",
                    study.configurations.len(),
                    study.source,
                    names()
                ),
            }),
        },
    }
}

/// Robot `run` of the configuration: its parameters drawn around `scenario`'s robot from
/// stream (seed, configuration index, run), exactly as the Monte Carlo study draws them.
fn draw_robot(
    scenario: &Scenario,
    settings: &RobustSettings,
    index: usize,
    configuration: &Configuration,
    run: u32,
) -> Result<FamilyRobot, TuningError> {
    let study = &settings.study;
    let mut rng = run_stream(study.seed, u32::try_from(index).unwrap_or(u32::MAX), run);
    let params = perturbed_params(
        scenario.robot(),
        &configuration.parameters,
        study.distribution,
        &mut rng,
    );
    let plant = Robot::new(params).map_err(|e| {
        TuningError::RobustFamily(format!(
            "{}: configuration `{}`: the robot drawn for run {run} is rejected: {e}",
            study.source, configuration.name
        ))
    })?;
    Ok(FamilyRobot { plant, noise: rng })
}
