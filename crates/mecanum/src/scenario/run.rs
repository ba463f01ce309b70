//! Running a [`Scenario`]: the controller is designed on the scenario's robot and simulated on
//! a plant, by default the same robot ([`Scenario::run`]), or another one
//! ([`Scenario::run_on`]: a model mismatch, a perturbed plant).

use mecanum_model::{Robot, RobotParams};
use mecanum_sim::{
    ControlStep, Controller, HybridLqr, HybridLqrSettings, LogRow, OpenLoop, PlantState, Recording,
    RunContext, SimError, SimulationOutput, StreamError, simulate, simulate_streaming,
};
use mecanum_trajectories::Reference;
use nalgebra::{Vector3, Vector4};

use crate::robustness::run_stream;
use crate::sensors::{EstimationMetrics, SensedController};

use super::{ControllerSpec, Scenario, ScenarioRunError};

impl Scenario {
    /// Builds the plant, designs the controller on the same robot and simulates.
    ///
    /// # Errors
    /// A [`ScenarioRunError`] wrapping the simulator's error: a failed LQR design, a rejected
    /// setting, or a divergence ([`ScenarioRunError::is_divergence`]).
    pub fn run(&self, recording: Recording) -> Result<SimulationOutput, ScenarioRunError> {
        self.run_on(&self.robot, recording)
    }

    /// Designs the controller on the scenario's robot and simulates it on `plant` (the
    /// design model and the plant differ: the paper's model against the physical one, a
    /// perturbed robot).
    ///
    /// # Errors
    /// As [`Scenario::run`]; also when the model refuses `plant`.
    pub fn run_on(
        &self,
        plant: &RobotParams,
        recording: Recording,
    ) -> Result<SimulationOutput, ScenarioRunError> {
        let plant = Robot::new(*plant).map_err(|e| self.run_error(e.into()))?;
        let mut controller = self.controller_for_run()?;
        self.simulate(&plant, controller.as_controller(), recording)
    }

    /// The scenario's controller as [`Scenario::run`] runs it: the hybrid LQR designed on the
    /// scenario's robot, or the open-loop torques, behind the scenario's `[sensors]` when it
    /// has them ([`SensedController`], its sensor stream seeded by `sensors.seed`).
    ///
    /// # Errors
    /// As [`Scenario::design`].
    pub fn controller_for_run(&self) -> Result<ScenarioController, ScenarioRunError> {
        let controller = self.unsensed_controller()?;
        let Some(config) = self.sensors else {
            return Ok(controller);
        };
        let robot = Robot::new(self.robot).map_err(|e| self.run_error(e.into()))?;
        let period = self
            .simulation
            .control_period
            .unwrap_or(self.simulation.step);
        Ok(ScenarioController::Sensed(Box::new(SensedController::new(
            controller,
            &robot,
            config,
            period,
            self.initial.q,
            self.simulation.settling_time,
            run_stream(config.seed, 0, 0),
        ))))
    }

    /// The hybrid LQR designed on the scenario's robot, or the open-loop torques.
    fn unsensed_controller(&self) -> Result<ScenarioController, ScenarioRunError> {
        Ok(match &self.controller {
            ControllerSpec::HybridLqr(settings) => {
                ScenarioController::HybridLqr(self.design(settings)?)
            }
            ControllerSpec::OpenLoop(torques) => ScenarioController::OpenLoop(OpenLoop {
                torques: Vector4::from(*torques),
            }),
        })
    }

    /// The hybrid LQR controller with `settings` (the scenario's own, or a study's variant of
    /// them) designed on the scenario's robot.
    ///
    /// # Errors
    /// A [`ScenarioRunError`] when the robot is refused or the design fails.
    pub fn design(&self, settings: &HybridLqrSettings) -> Result<HybridLqr, ScenarioRunError> {
        let robot = Robot::new(self.robot).map_err(|e| self.run_error(e.into()))?;
        HybridLqr::design(&robot, settings).map_err(|e| self.run_error(e))
    }

    /// [`Scenario::run`], handing each row of the log to `rows` as the run makes it
    /// ([`mecanum_sim::simulate_streaming`]) instead of keeping the log: `mecanum simulate`
    /// writes log.csv this way, in memory that does not grow with the run.
    ///
    /// # Errors
    /// The outer `Err` is the sink's own error (the run stopped at the row it refused); the
    /// inner one the run's, as [`Scenario::run`].
    pub fn run_streaming<E>(
        &self,
        rows: &mut dyn FnMut(&LogRow) -> Result<(), E>,
    ) -> Result<Result<SimulationOutput, ScenarioRunError>, E> {
        self.run_streaming_sensed(&mut |row, _| rows(row))
            .map(|run| run.map(|run| run.output))
    }

    /// [`Scenario::run_streaming`] with the scenario's sensors seen: each row comes with the
    /// pose estimate (x̂, ŷ, θ̂) the controller used at the row's latest control sample
    /// (`None` without `[sensors]`, and before the first measurement arrives), and the run
    /// returns the estimation error with the output.
    ///
    /// # Errors
    /// As [`Scenario::run_streaming`].
    pub fn run_streaming_sensed<E>(
        &self,
        rows: &mut SensedRowSink<'_, E>,
    ) -> Result<Result<SensedRun, ScenarioRunError>, E> {
        let plant = match Robot::new(self.robot) {
            Ok(plant) => plant,
            Err(e) => return Ok(Err(self.run_error(e.into()))),
        };
        let mut controller = match self.controller_for_run() {
            Ok(controller) => controller,
            Err(e) => return Ok(Err(e)),
        };
        let tap = controller.sensed().map(SensedController::tap);
        let streamed = simulate_streaming(
            &plant,
            controller.as_controller(),
            self.trajectory.trajectory(),
            self.initial,
            &self.simulation,
            &mut |row: &LogRow| rows(row, tap.as_ref().and_then(|tap| tap.pose())),
        );
        match streamed {
            Ok(output) => Ok(Ok(SensedRun {
                output,
                estimation: controller
                    .sensed()
                    .map(SensedController::estimation_metrics),
            })),
            Err(StreamError::Simulation(e)) => Ok(Err(self.run_error(e))),
            Err(StreamError::Rows(e)) => Err(e),
        }
    }

    /// Simulates `controller` (for example the design of [`Scenario::design`] wrapped in noise
    /// and delay) on `plant`, tracking the scenario's trajectory from its initial state with
    /// its settings.
    ///
    /// # Errors
    /// A [`ScenarioRunError`] wrapping the simulator's error (a divergence included).
    pub fn simulate(
        &self,
        plant: &Robot,
        controller: &mut dyn Controller,
        recording: Recording,
    ) -> Result<SimulationOutput, ScenarioRunError> {
        simulate(
            plant,
            controller,
            self.trajectory.trajectory(),
            self.initial,
            &self.simulation,
            recording,
        )
        .map_err(|e| self.run_error(e))
    }

    /// The simulator's `error`, naming this scenario's file.
    fn run_error(&self, error: SimError) -> ScenarioRunError {
        ScenarioRunError {
            file: self.source.clone(),
            error,
        }
    }
}

/// The controller of a scenario's run ([`Scenario::controller_for_run`]).
// One value per run, held on the stack for its length: boxing the large variant would add an
// allocation to every run (a tuning runs thousands) to save stack space nobody needs.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum ScenarioController {
    /// The paper's hybrid LQR, designed on the scenario's robot.
    HybridLqr(HybridLqr),
    /// Constant wheel torques.
    OpenLoop(OpenLoop),
    /// One of the others behind the scenario's `[sensors]`.
    Sensed(Box<SensedController<ScenarioController>>),
}

impl ScenarioController {
    /// The controller, for [`mecanum_sim::simulate`].
    pub fn as_controller(&mut self) -> &mut dyn Controller {
        match self {
            Self::HybridLqr(controller) => controller,
            Self::OpenLoop(controller) => controller,
            Self::Sensed(controller) => controller.as_mut(),
        }
    }

    /// The sensors' wrapper, with `[sensors]`.
    pub fn sensed(&self) -> Option<&SensedController<ScenarioController>> {
        match self {
            Self::Sensed(controller) => Some(controller),
            _ => None,
        }
    }
}

/// The scenario's controller is a [`Controller`] itself (what [`SensedController`] wraps):
/// every call goes to the variant's own.
impl Controller for ScenarioController {
    fn torques(
        &mut self,
        t: f64,
        state: &PlantState,
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Vector4<f64> {
        self.as_controller()
            .torques(t, state, wheel_speeds, reference)
    }

    fn torques_with_heading(
        &mut self,
        t: f64,
        state: &PlantState,
        heading: (f64, f64),
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Vector4<f64> {
        self.as_controller()
            .torques_with_heading(t, state, heading, wheel_speeds, reference)
    }

    fn reset(&mut self, run: &RunContext) {
        self.as_controller().reset(run);
    }

    fn design_sample_period(&self) -> Option<f64> {
        match self {
            Self::HybridLqr(controller) => controller.design_sample_period(),
            Self::OpenLoop(controller) => controller.design_sample_period(),
            Self::Sensed(controller) => controller.design_sample_period(),
        }
    }

    fn as_control_step(&self) -> Option<&ControlStep> {
        match self {
            Self::HybridLqr(controller) => controller.as_control_step(),
            Self::OpenLoop(controller) => controller.as_control_step(),
            Self::Sensed(controller) => controller.as_control_step(),
        }
    }
}

/// What [`Scenario::run_streaming_sensed`] hands each row to: the row and the pose estimate
/// the controller read.
pub type SensedRowSink<'a, E> = dyn FnMut(&LogRow, Option<Vector3<f64>>) -> Result<(), E> + 'a;

/// A scenario's run with its sensors ([`Scenario::run_streaming_sensed`]).
#[derive(Debug, Clone)]
pub struct SensedRun {
    /// The simulator's output: metrics (of the true state against the reference) and log.
    pub output: SimulationOutput,
    /// The estimation error (estimate against truth), with `[sensors]`.
    pub estimation: Option<EstimationMetrics>,
}
