//! The Monte Carlo study: every (configuration, run) pair is one closed-loop simulation of a
//! perturbed plant under the nominal controller, wrapped in noise and delay. Runs are
//! independent and seeded by their place in the study, evaluated in parallel (rayon) and
//! collected in run order, so the results are identical for any thread count. Each run keeps
//! its figures of merit (a [`MonteCarloRun`], 72 bytes); only the first
//! [`MAX_ENVELOPE_RUNS`] runs of a configuration keep their error over time, so that a study's
//! memory grows by a few numbers per run.

use mecanum_model::Robot;
use mecanum_sim::{
    ActuatorLimits, Controller, HybridLqr, Recording, SimulationOutput, SimulationSettings,
};
use rayon::prelude::*;
use std::sync::{Mutex, OnceLock, PoisonError};

use super::controller::PerturbedController;
use super::error::{RobustnessError, StudyError};
use super::outcome::{Divergence, MonteCarloRun, finished};
use super::perturb::perturbed_params;
use super::probe::EnvelopeProbe;
use super::random::{run_stream, sensor_seed};
use super::sensing::configuration_sensors;
use super::setup::{StudySetup, sample_period, whole_multiple};
use super::statistics::{ConfigurationResult, MAX_ENVELOPE_RUNS};
use super::study::{Configuration, Study};
use crate::scenario::{Scenario, ScenarioRunError};
use crate::sensors::{SensedController, SensorConfig};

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
    // One scenario per configuration, its torque limit validated once for all its runs.
    let scenarios = study
        .configurations
        .iter()
        .enumerate()
        .map(|(index, configuration)| configuration_scenario(&setup, study, index, configuration))
        .collect::<Result<Vec<_>, _>>()?;
    let sensors = study
        .configurations
        .iter()
        .enumerate()
        .map(|(index, configuration)| configuration_sensors(&setup, study, index, configuration))
        .collect::<Result<Vec<_>, _>>()?;
    let context = RunContext {
        scenarios: &scenarios,
        sensors: &sensors,
        period,
        study,
        setup: &setup,
        controller: &controller,
        every,
        capacity,
    };
    let kept = study.runs.min(MAX_ENVELOPE_RUNS);
    let envelopes: Vec<OnceLock<Vec<f64>>> = (0..study.configurations.len() * kept)
        .map(|_| OnceLock::new())
        .collect();
    // The first failure in run order, whatever the thread count; a failed run's place in
    // `outcomes` holds a placeholder that is never read.
    let failure: Mutex<Option<(usize, RobustnessError)>> = Mutex::new(None);
    let mut outcomes: Vec<MonteCarloRun> = Vec::new();
    (0..study.total_runs())
        .into_par_iter()
        .map(|job| {
            let (c, r) = (job / study.runs, job % study.runs);
            let outcome = match context.run(c, r, r < kept) {
                Ok((outcome, envelope)) => {
                    if r < kept {
                        let _ = envelopes[c * kept + r].set(envelope);
                    }
                    outcome
                }
                Err(error) => {
                    let mut first = failure.lock().unwrap_or_else(PoisonError::into_inner);
                    if first.as_ref().is_none_or(|(at, _)| job < *at) {
                        *first = Some((job, error));
                    }
                    MonteCarloRun::Diverged(Divergence {
                        time: f64::NAN,
                        quantity: "",
                    })
                }
            };
            progress();
            outcome
        })
        .collect_into_vec(&mut outcomes);
    if let Some((_, error)) = failure.into_inner().unwrap_or_else(PoisonError::into_inner) {
        return Err(error);
    }
    let envelopes: Vec<Vec<f64>> = envelopes
        .into_iter()
        .map(|e| e.into_inner().unwrap_or_default())
        .collect();
    let configurations = study
        .configurations
        .iter()
        .enumerate()
        .map(|(c, configuration)| {
            ConfigurationResult::new(
                configuration.clone(),
                &outcomes[c * study.runs..(c + 1) * study.runs],
                &envelopes[c * kept..(c + 1) * kept],
                study.error_bound,
                capacity,
            )
        })
        .collect();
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
    /// Per configuration: what its runs measure (`None`: the true state).
    sensors: &'a [Option<SensorConfig>],
    /// The controller's sample period, s.
    period: f64,
    study: &'a Study,
    setup: &'a StudySetup,
    controller: &'a HybridLqr,
    every: usize,
    capacity: usize,
}

impl RunContext<'_> {
    /// Run `run` of configuration `index`: how it ended and, if `envelope`, its error on the
    /// envelope grid (empty otherwise).
    fn run(
        &self,
        index: usize,
        run: usize,
        envelope: bool,
    ) -> Result<(MonteCarloRun, Vec<f64>), RobustnessError> {
        let configuration: &Configuration = &self.study.configurations[index];
        // Indices fit: at most MAX_RUNS runs, and a study file cannot hold 2³² tables.
        let (c, r) = (
            u32::try_from(index).unwrap_or(u32::MAX),
            u32::try_from(run).unwrap_or(u32::MAX),
        );
        let mut rng = run_stream(self.study.seed, c, r);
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
        // The same controller either way (the probe only records): the same run, bit for bit.
        let capacity = if envelope { self.capacity } else { 0 };
        let (result, envelope) = match self.sensors[index] {
            None => probed(scenario, &plant, perturbed, self.every, capacity),
            // The sensors read the true state and hand their estimate to the perturbed
            // controller (its pose noise then adds to the estimate, its delay to the torques).
            Some(config) => {
                let seed = sensor_seed(self.study.seed, c, r);
                let sensed = SensedController::new(
                    perturbed,
                    &self.setup.nominal,
                    SensorConfig { seed, ..config },
                    self.period,
                    self.setup.scenario.initial().q,
                    self.setup.simulation().settling_time,
                    run_stream(seed, 0, 0),
                );
                probed(scenario, &plant, sensed, self.every, capacity)
            }
        };
        match finished(result) {
            Ok(Ok(metrics)) => Ok((MonteCarloRun::Completed(metrics), envelope)),
            Ok(Err(divergence)) => Ok((MonteCarloRun::Diverged(divergence), envelope)),
            Err(e) => Err(RobustnessError::Simulation {
                context: format!("configuration `{}`, run {run}", configuration.name),
                error: e.error,
            }),
        }
    }
}

/// `controller` run on `plant` behind an [`EnvelopeProbe`] (which records the true error
/// every `every` calls, up to `capacity` samples): the run and the samples.
fn probed<C: Controller>(
    scenario: &Scenario,
    plant: &Robot,
    controller: C,
    every: usize,
    capacity: usize,
) -> (Result<SimulationOutput, ScenarioRunError>, Vec<f64>) {
    let mut probe = EnvelopeProbe::new(controller, every, capacity);
    let result = scenario.simulate(plant, &mut probe, Recording::MetricsOnly);
    (result, probe.into_samples())
}

/// The study's scenario for `configuration`: its torque limit replaces the scenario's
/// `actuator.max_torque` (keeping its torque-speed line and desaturation), or is a plain clamp.
pub(crate) fn configuration_scenario(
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
            max_torque: Some(limit),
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
