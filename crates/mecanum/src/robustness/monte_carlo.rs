//! The Monte Carlo study: every (configuration, run) pair is one closed-loop simulation of a
//! perturbed plant under the nominal controller, wrapped in noise and delay. Runs are
//! independent and seeded by their place in the study, evaluated in parallel (rayon) and
//! collected in run order, so the results are identical for any thread count.

use mecanum_model::Robot;
use mecanum_sim::{ActuatorLimits, HybridLqr, Recording, SimError, SimulationSettings, simulate};
use rayon::prelude::*;

use super::controller::PerturbedController;
use super::error::{RobustnessError, StudyError};
use super::perturb::perturbed_params;
use super::probe::EnvelopeProbe;
use super::random::run_stream;
use super::setup::{StudySetup, sample_period, whole_multiple};
use super::statistics::ConfigurationResult;
use super::study::{Configuration, Study};
use crate::scenario::Scenario;

/// Where and why a run diverged ([`SimError::Diverged`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Divergence {
    /// Simulated time, s.
    pub time: f64,
    /// The quantity that left its bounds, e.g. `x_dot`.
    pub quantity: &'static str,
}

/// The figures of merit of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// The metrics of a completed run (`None` if it diverged).
    pub completed: Option<RunMetrics>,
    /// Why it stopped early, if it did.
    pub divergence: Option<Divergence>,
    /// |(e_x, e_y)| (m) on the envelope grid, up to the divergence if any.
    pub envelope: Vec<f64>,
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
    let controller = setup.design(scenario.source())?;
    let period = sample_period(&setup.simulation);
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
    let capacity = (setup.simulation.duration / interval * (1.0 + 1e-9)).floor() as usize + 1;
    let jobs: Vec<(usize, usize)> = (0..study.configurations.len())
        .flat_map(|c| (0..study.runs).map(move |r| (c, r)))
        .collect();
    let context = RunContext {
        scenario,
        study,
        setup: &setup,
        controller: &controller,
        every,
        capacity,
    };
    let outcomes: Vec<Result<RunOutcome, RobustnessError>> = jobs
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
        let runs: Vec<RunOutcome> = outcomes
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
        simulation: setup.simulation,
        envelope_times: (0..capacity).map(|j| j as f64 * interval).collect(),
        configurations,
    })
}

/// Everything a run needs, shared by reference across threads.
struct RunContext<'a> {
    scenario: &'a Scenario,
    study: &'a Study,
    setup: &'a StudySetup,
    controller: &'a HybridLqr,
    every: usize,
    capacity: usize,
}

impl RunContext<'_> {
    /// Run `run` of configuration `index`.
    fn run(&self, index: usize, run: usize) -> Result<RunOutcome, RobustnessError> {
        let configuration: &Configuration = &self.study.configurations[index];
        // Indices fit: at most MAX_RUNS runs, and a study file cannot hold 2³² tables.
        let mut rng = run_stream(
            self.study.seed,
            u32::try_from(index).unwrap_or(u32::MAX),
            u32::try_from(run).unwrap_or(u32::MAX),
        );
        let params = perturbed_params(
            self.scenario.robot(),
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
        let settings = SimulationSettings {
            // The configuration's torque limit replaces the scenario's `actuator.max_torque`
            // (keeping its torque-speed line and desaturation), or is a plain clamp.
            actuator: match (configuration.torque_limit, self.setup.simulation.actuator) {
                (Some(limit), Some(actuator)) => Some(ActuatorLimits {
                    max_torque: limit,
                    ..actuator
                }),
                (Some(limit), None) => Some(ActuatorLimits::clamp(limit)),
                (None, actuator) => actuator,
            },
            ..self.setup.simulation
        };
        let result = simulate(
            &plant,
            &mut probe,
            self.scenario.trajectory().trajectory(),
            *self.scenario.initial(),
            &settings,
            Recording::MetricsOnly,
        );
        let envelope = probe.into_samples();
        match result {
            Ok(output) => {
                let m = output.metrics;
                Ok(RunOutcome {
                    completed: Some(RunMetrics {
                        objective: m.objective,
                        max_abs_error: m.max_abs_error,
                        settled_max_abs_error: m.settled_max_abs_error,
                        peak_torque: m.torque_max.abs().max(m.torque_min.abs()),
                    }),
                    divergence: None,
                    envelope,
                })
            }
            Err(SimError::Diverged { time, quantity, .. }) => Ok(RunOutcome {
                completed: None,
                divergence: Some(Divergence { time, quantity }),
                envelope,
            }),
            Err(error) => Err(RobustnessError::Simulation {
                context: format!("configuration `{}`, run {run}", configuration.name),
                error,
            }),
        }
    }
}
