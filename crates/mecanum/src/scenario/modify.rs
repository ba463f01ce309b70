//! What a [`Scenario`] holds (read-only accessors) and how a validated scenario becomes another
//! one: each modifier changes one part and validates the result with the same rules as a file
//! (one key's range, and the rules tying the tables together), naming the scenario file and the
//! key in its error.

use mecanum_model::{ModelError, Robot, RobotParams};
use mecanum_sim::{HybridLqrSettings, LqrDesign, PlantState, SimulationSettings};

use super::check::{Checker, Range, toml_number};
use super::{ControllerSpec, Scenario, ScenarioError, TrajectorySpec, consistency, controller};

impl Scenario {
    /// `name`, or the file name without its extension.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The file (or source name) the scenario was read from, used in messages.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// `[robot]`: the physical parameters, the controller's design model (and the plant of
    /// [`Scenario::run`]).
    pub fn robot(&self) -> &RobotParams {
        &self.robot
    }

    /// `[trajectory]`: the desired motion q_d(t).
    pub fn trajectory(&self) -> &TrajectorySpec {
        &self.trajectory
    }

    /// `[initial]`: the plant's state at t = 0.
    pub fn initial(&self) -> &PlantState {
        &self.initial
    }

    /// `[controller]`.
    pub fn controller(&self) -> &ControllerSpec {
        &self.controller
    }

    /// `[simulation]`, with `[actuator]` as its actuator limits.
    pub fn simulation(&self) -> &SimulationSettings {
        &self.simulation
    }

    /// `[sensors]`: what the controller measures (`None`: the true state).
    pub fn sensors(&self) -> Option<&crate::sensors::SensorConfig> {
        self.sensors.as_ref()
    }

    /// The hybrid LQR controller's settings, or `None` for open-loop torques.
    pub fn hybrid_lqr(&self) -> Option<&HybridLqrSettings> {
        match &self.controller {
            ControllerSpec::HybridLqr(settings) => Some(settings),
            ControllerSpec::OpenLoop(_) => None,
        }
    }

    /// The same scenario with other diagonals of Q and R (the tuner's decision variables).
    ///
    /// The LQR design with the new weights is not tried here (the tuner counts a failed design
    /// as an infinite cost); [`Scenario::run`] reports it.
    ///
    /// # Errors
    /// [`ScenarioError::InvalidValue`] naming `controller.q[i]` / `controller.r[i]` when an
    /// entry is not finite, a Q entry is negative or an R entry is not positive, or
    /// naming `controller.kind` when the scenario's controller is not the hybrid LQR.
    pub fn with_weights(&self, q: [f64; 4], r: [f64; 4]) -> Result<Scenario, ScenarioError> {
        let check = self.checker();
        let settings = self.hybrid_or_refuse("only its Q and R can be changed")?;
        let settings = HybridLqrSettings {
            q: check.array("controller.q", &q, Range::NonNegative)?,
            r: check.array("controller.r", &r, Range::Positive)?,
            ..settings
        };
        self.with_hybrid_lqr(settings)
    }

    /// The same scenario with other hybrid-LQR settings (weights, K_p, feed-forward, design).
    /// The design is not tried (as with [`Scenario::with_weights`]).
    ///
    /// # Errors
    /// [`ScenarioError::InvalidValue`] naming the `controller.*` key the simulator refuses,
    /// `controller.design` for a discrete design whose period is not the controller's sample
    /// period or with the Dormand–Prince integrator, or `controller.kind` when the
    /// scenario's controller is not the hybrid LQR.
    pub fn with_hybrid_lqr(&self, settings: HybridLqrSettings) -> Result<Scenario, ScenarioError> {
        self.hybrid_or_refuse("only its settings can be changed")?;
        let settings = controller::checked_settings(settings, self.checker())?;
        self.changed(|s| s.controller = ControllerSpec::HybridLqr(settings))
    }

    /// The same scenario on another robot (the design model, and the plant of
    /// [`Scenario::run`]).
    ///
    /// # Errors
    /// [`ScenarioError::InvalidValue`] naming `robot.<key>` when the model refuses the
    /// parameters.
    pub fn with_robot(&self, robot: RobotParams) -> Result<Scenario, ScenarioError> {
        Robot::new(robot).map_err(|error| match error {
            ModelError::InvalidParameter {
                name,
                value,
                expected,
            } => self
                .checker()
                .invalid(&format!("robot.{name}"), toml_number(value), expected),
            other => self.checker().invalid(
                "robot",
                "(the given parameters)",
                format!("parameters for which the mass matrix is positive definite: {other}"),
            ),
        })?;
        self.changed(|s| s.robot = robot)
    }

    /// The same scenario with another desired motion.
    ///
    /// # Errors
    /// [`ScenarioError::InvalidValue`] naming `trajectory` when its desired state at t = 0 is
    /// not finite, or `initial.pose` when the initial state is too far from it.
    pub fn with_trajectory(&self, trajectory: TrajectorySpec) -> Result<Scenario, ScenarioError> {
        self.changed(|s| s.trajectory = trajectory)
    }

    /// The same scenario from another initial state.
    ///
    /// # Errors
    /// [`ScenarioError::InvalidValue`] naming `initial.pose` or `initial.velocity` when the
    /// state is not finite or beyond the simulator's divergence bounds.
    pub fn with_initial(&self, initial: PlantState) -> Result<Scenario, ScenarioError> {
        self.changed(|s| s.initial = initial)
    }

    /// The same scenario with other simulation settings (actuator limits included); a
    /// discrete design moves to the new sample period (the control period, or the step), as
    /// a file's `design = "discrete"` would.
    ///
    /// # Errors
    /// [`ScenarioError::InvalidValue`] naming the `simulation.*` or `actuator.*` key the
    /// simulator refuses, `simulation.settling_time` when it is not below the duration, or
    /// `controller.design` for a discrete design with the Dormand–Prince integrator.
    pub fn with_simulation(
        &self,
        simulation: SimulationSettings,
    ) -> Result<Scenario, ScenarioError> {
        let period = simulation.control_period.unwrap_or(simulation.step);
        self.changed(|s| {
            s.simulation = simulation;
            if let ControllerSpec::HybridLqr(settings) = &mut s.controller
                && let LqrDesign::Discrete { .. } = settings.design
            {
                settings.design = LqrDesign::Discrete { period };
            }
        })
    }

    /// The same scenario with other `[sensors]` (`None`: the controller reads the true state).
    ///
    /// # Errors
    /// A [`ScenarioError`] naming the key: latency above 0 without a control period, or
    /// sensors under Dormand–Prince.
    pub fn with_sensors(
        &self,
        sensors: Option<crate::sensors::SensorConfig>,
    ) -> Result<Scenario, ScenarioError> {
        let check = self.checker();
        if let Some(config) = &sensors
            && config.latency > 0
            && self.simulation.control_period.is_none()
        {
            return Err(check.invalid(
                "sensors.latency",
                config.latency.to_string(),
                "a latency in control periods, which needs simulation.control_period",
            ));
        }
        self.changed(|s| s.sensors = sensors)
    }

    /// The same scenario over another duration, with another start of the settled-metrics
    /// window (everything else unchanged).
    ///
    /// # Errors
    /// As [`Scenario::with_simulation`].
    pub fn with_duration(
        &self,
        duration: f64,
        settling_time: f64,
    ) -> Result<Scenario, ScenarioError> {
        self.with_simulation(SimulationSettings {
            duration,
            settling_time,
            ..self.simulation
        })
    }

    /// The checker that names this scenario's file.
    fn checker(&self) -> Checker<'_> {
        Checker { file: &self.source }
    }

    /// The hybrid LQR settings, or an error naming `controller.kind` (`why`: what the caller
    /// wanted to change).
    fn hybrid_or_refuse(&self, why: &str) -> Result<HybridLqrSettings, ScenarioError> {
        self.hybrid_lqr().copied().ok_or_else(|| {
            self.checker().invalid(
                "controller.kind",
                format!("{:?}", self.controller.kind()),
                format!("\"hybrid-lqr\" ({why})"),
            )
        })
    }

    /// A copy with `edit` applied, validated.
    fn changed(&self, edit: impl FnOnce(&mut Scenario)) -> Result<Scenario, ScenarioError> {
        let mut scenario = self.clone();
        edit(&mut scenario);
        scenario.revalidate()?;
        Ok(scenario)
    }

    /// The rules of a file that a modification can break: the trajectory and the initial
    /// state, the simulation settings and their consistency with the controller.
    fn revalidate(&self) -> Result<(), ScenarioError> {
        let check = self.checker();
        let desired = consistency::check_reference(check, &self.trajectory)?;
        consistency::check_initial_state(check, &self.initial, &desired.pose)?;
        let sim = &self.simulation;
        sim.validate()
            .map_err(|e| super::simulation::sim_setting_error(check, e))?;
        if self.sensors.is_some()
            && matches!(sim.integrator, mecanum_sim::Integrator::DormandPrince(_))
        {
            return Err(check.invalid(
                "simulation.integrator",
                "\"dormand-prince\"",
                "\"rk4\": the scenario's [sensors] are read once per control period",
            ));
        }
        if sim.settling_time >= sim.duration {
            return Err(check.invalid(
                "simulation.settling_time",
                toml_number(sim.settling_time),
                format!(
                    "a time in [0, simulation.duration = {}) s",
                    toml_number(sim.duration)
                ),
            ));
        }
        consistency::check_integrator_design(check, sim, &self.controller)?;
        consistency::check_design_period(check, sim, &self.controller)
    }
}
