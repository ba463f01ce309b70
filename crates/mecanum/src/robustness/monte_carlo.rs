//! The Monte Carlo study: every (configuration, run) pair is one closed-loop simulation of a
//! perturbed plant under the nominal controller, wrapped in noise and delay. Runs are
//! independent and seeded by their place in the study, evaluated in parallel (rayon) and
//! collected in run order, so the results are identical for any thread count.

use mecanum_model::Robot;
use mecanum_sim::{ActuatorLimits, HybridLqr, Recording, SimulationSettings};
use rayon::prelude::*;

use super::controller::PerturbedController;
use super::error::{RobustnessError, StudyError};
use super::outcome::{MonteCarloRun, finished};
use super::perturb::perturbed_params;
use super::probe::EnvelopeProbe;
use super::random::run_stream;
use super::setup::{StudySetup, sample_period, whole_multiple};
use super::statistics::ConfigurationResult;
use super::study::{Configuration, Study};
use crate::scenario::Scenario;

/// The results of a study.
#[derive(Debug, Clone)]
pub struct StudyResult {
    /// The study that was run (with any command-line overrides of runs and seed).
    pub study: Study,
    /// The scenario's name.
    pub scenario: String,
    /// The simulation settings every run used (before a configuration's torque limit).
    pub simulation: SimulationSettings,
    /// The times of the envelope grid, s.
    pub envelope_times: Vec<f64>,
    /// One result per configuration, in study order.
    pub configurations: Vec<ConfigurationResult>,
}

/// Runs `study` on `scenario`. `progress` is called once after each run (from worker threads).
///
/// # Errors
/// [`RobustnessError`] when the study does not fit the scenario, the controller cannot be
/// designed, or a perturbed plant is rejected; diverging runs are results, not errors.
pub fn run_study(
    scenario: &Scenario,
    study: &Study,
    progress: &(dyn Fn() + Sync),
) -> Result<StudyResult, RobustnessError> {
    let setup = StudySetup::new(scenario, study)?;
    let controller = setup.design()?;
    let period = sample_period(setup.simulation());
    let every = whole_multiple(study.envelope_interval, period).ok_or_else(|| {
        StudyError::InvalidValue {
            file: study.source.clone(),
            key: "envelope_interval".to_owned(),
            value: format!("{:?}", study.envelope_interval),
            expected: format!("a whole multiple of the controller's sample period {period} s"),
        }
    })?;
    let interval = every as f64 * period;
    // Samples at j·interval for j·interval ≤ duration (the controller is called at t = 0 and
    // then every period; the last call is at or before the end).
    let capacity = (setup.simulation().duration / interval * (1.0 + 1e-9)).floor() as usize + 1;
    let jobs: Vec<(usize, usize)> = (0..study.configurations.len())
        .flat_map(|c| (0..study.runs).map(move |r| (c, r)))
        .collect();
    // One scenario per configuration, its torque limit validated once for all its runs.
    let scenarios = study
        .configurations
        .iter()
        .enumerate()
        .map(|(index, configuration)| configuration_scenario(&setup, study, index, configuration))
        .collect::<Result<Vec<_>, _>>()?;
    let context = RunContext {
        scenarios: &scenarios,
        study,
        setup: &setup,
        controller: &controller,
        every,
        capacity,
    };
    let outcomes: Vec<Result<MonteCarloRun, RobustnessError>> = jobs
        .par_iter()
        .map(|&(c, r)| {
            let outcome = context.run(c, r);
            progress();
            outcome
        })
        .collect();
    let mut outcomes = outcomes.into_iter();
    let mut configurations = Vec::with_capacity(study.configurations.len());
    for configuration in &study.configurations {
        let runs: Vec<MonteCarloRun> = outcomes
            .by_ref()
            .take(study.runs)
            .collect::<Result<_, _>>()?;
        configurations.push(ConfigurationResult::new(
            configuration.clone(),
            &runs,
            study.error_bound,
            capacity,
        ));
    }
    Ok(StudyResult {
        study: study.clone(),
        scenario: scenario.name().to_owned(),
        simulation: *setup.simulation(),
        envelope_times: (0..capacity).map(|j| j as f64 * interval).collect(),
        configurations,
    })
}

/// Everything a run needs, shared by reference across threads.
struct RunContext<'a> {
    /// Per configuration: the study's scenario with its torque limit.
    scenarios: &'a [Scenario],
    study: &'a Study,
    setup: &'a StudySetup,
    controller: &'a HybridLqr,
    every: usize,
    capacity: usize,
}

impl RunContext<'_> {
    /// Run `run` of configuration `index`.
    fn run(&self, index: usize, run: usize) -> Result<MonteCarloRun, RobustnessError> {
        let configuration: &Configuration = &self.study.configurations[index];
        // Indices fit: at most MAX_RUNS runs, and a study file cannot hold 2³² tables.
        let mut rng = run_stream(
            self.study.seed,
            u32::try_from(index).unwrap_or(u32::MAX),
            u32::try_from(run).unwrap_or(u32::MAX),
        );
        let scenario = &self.scenarios[index];
        let params = perturbed_params(
            scenario.robot(),
            &configuration.parameters,
            self.study.distribution,
            &mut rng,
        );
        let plant = Robot::new(params).map_err(|error| RobustnessError::Plant {
            configuration: configuration.name.clone(),
            run,
            error,
        })?;
        let perturbed = PerturbedController::new(
            self.controller.clone(),
            &self.setup.nominal,
            configuration.pose_noise,
            configuration.wheel_speed_noise,
            configuration.delay,
            rng,
        )
        .map_err(|e| StudyError::InvalidValue {
            file: self.study.source.clone(),
            key: format!("configuration[{index}].delay"),
            value: e.delay.to_string(),
            expected: e.to_string(),
        })?;
        let mut probe = EnvelopeProbe::new(perturbed, self.every, self.capacity);
        let result = scenario.simulate(&plant, &mut probe, Recording::MetricsOnly);
        let envelope = probe.into_samples();
        match finished(result) {
            Ok(Ok(metrics)) => Ok(MonteCarloRun {
                completed: Some(metrics),
                divergence: None,
                envelope,
            }),
            Ok(Err(divergence)) => Ok(MonteCarloRun {
                completed: None,
                divergence: Some(divergence),
                envelope,
            }),
            Err(e) => Err(RobustnessError::Simulation {
                context: format!("configuration `{}`, run {run}", configuration.name),
                error: e.error,
            }),
        }
    }
}

/// The study's scenario for `configuration`: its torque limit replaces the scenario's
/// `actuator.max_torque` (keeping its torque-speed line and desaturation), or is a plain clamp.
fn configuration_scenario(
    setup: &StudySetup,
    study: &Study,
    index: usize,
    configuration: &Configuration,
) -> Result<Scenario, RobustnessError> {
    let Some(limit) = configuration.torque_limit else {
        return Ok(setup.scenario.clone());
    };
    let simulation = setup.simulation();
    let actuator = match simulation.actuator {
        Some(actuator) => ActuatorLimits {
            max_torque: limit,
            ..actuator
        },
        None => ActuatorLimits::clamp(limit),
    };
    setup
        .scenario
        .with_simulation(SimulationSettings {
            actuator: Some(actuator),
            ..*simulation
        })
        .map_err(|e| {
            StudyError::InvalidValue {
                file: study.source.clone(),
                key: format!("configuration[{index}].torque_limit"),
                value: format!("{limit:?}"),
                expected: format!("a limit the scenario accepts: {e}"),
            }
            .into()
        })
}
