//! Scenario files: a TOML description of a robot, a desired trajectory, an initial state, a
//! controller, optional actuator limits and simulation settings, validated once into a [`Scenario`] that can be run.
//!
//! Every key, kind and default is listed in `docs/interfaces.md`. A scenario must name its robot
//! (`[robot] preset = "paper"`, or every parameter) and have a `[trajectory]`: no robot is
//! assumed. Other omitted keys take the paper's values where the paper gives one (circle of
//! equations 37–38, figure-eight of equations 39–40, Q and R of equations 35–36) and documented
//! defaults otherwise. Every malformed file gives a [`ScenarioError`] naming the file, the key
//! path and what was expected.
//!
//! ```
//! use std::path::Path;
//! use mecanum::scenario::{ControllerSpec, Scenario};
//! use mecanum_sim::Recording;
//!
//! let text = r#"
//!     name = "short-circle"
//!     [robot]
//!     preset = "paper"              # the paper's robot; other [robot] keys override it
//!     [trajectory]
//!     kind = "circle"               # the paper's circle
//!     [initial]
//!     pose = [1.0, 0.0, 1.5707963267948966]
//!     [simulation]
//!     duration = 0.5                # settled metrics over its second half (the default)
//! "#;
//! let scenario = Scenario::from_toml_str(text, "short.toml", Path::new("."))?;
//! assert!(matches!(scenario.controller, ControllerSpec::HybridLqr(_)));
//! let output = scenario.run(Recording::MetricsOnly)?;
//! assert_eq!(output.metrics.steps, 500);
//! assert!(output.metrics.max_abs_error[0] < 0.01);
//!
//! let bad = "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nstep = -0.001\n";
//! let error = Scenario::from_toml_str(bad, "bad.toml", Path::new(".")).unwrap_err();
//! assert_eq!(
//!     error.to_string(),
//!     "bad.toml: key `simulation.step` = -0.001: expected a finite number > 0"
//! );
//! // No robot is assumed.
//! let error = Scenario::from_toml_str("", "empty.toml", Path::new(".")).unwrap_err();
//! assert!(error.to_string().contains("tables `[robot]` and `[trajectory]` are missing"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod actuator;
mod blame;
mod check;
mod controller;
mod error;
mod locate;
mod raw;
pub mod report;
mod robot;
mod simulation;
#[cfg(test)]
pub(crate) mod test_support;
mod trajectory;

use std::path::Path;

use mecanum_model::{Robot, RobotParams};
use mecanum_sim::{
    HybridLqr, OpenLoop, PlantState, Recording, SimulationOutput, SimulationSettings, simulate,
};
use nalgebra::{Vector3, Vector4};

pub use controller::{CONTROLLER_KINDS, ControllerSpec, DESIGN_KINDS};
pub use error::{ScenarioError, ScenarioRunError};
pub use robot::{MODEL_VARIANTS, ROBOT_PRESETS};
pub use simulation::{DEFAULT_SETTLING_TIME, INTEGRATORS, default_settling_time};
pub use trajectory::{TRAJECTORY_KINDS, TrajectorySpec};

use crate::source_text;
use check::{Checker, Range};
use raw::RawScenario;

/// A validated scenario, ready to run: the plant and the controller's design model are the
/// same robot.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// `name`, or the file name without its extension.
    pub name: String,
    /// The file (or source name) the scenario was read from, used in messages.
    pub source: String,
    /// `[robot]`: the physical parameters (validated by `Robot::new`).
    pub robot: RobotParams,
    /// `[trajectory]`: the desired motion q_d(t).
    pub trajectory: TrajectorySpec,
    /// `[initial]`: the plant's state at t = 0.
    pub initial: PlantState,
    /// `[controller]`.
    pub controller: ControllerSpec,
    /// `[simulation]`, with `[actuator]` as its actuator limits.
    pub simulation: SimulationSettings,
}

impl Scenario {
    /// Reads and validates a scenario file; a waypoint file is resolved relative to its
    /// directory. `-` reads the scenario from standard input (named `<stdin>` in messages and,
    /// without a `name` key, named `stdin`); its waypoint file is then resolved relative to the
    /// current directory.
    ///
    /// # Errors
    /// [`ScenarioError::Read`] when the file cannot be read (or standard input is empty or a
    /// terminal), otherwise as [`Scenario::from_toml_str`].
    pub fn from_toml_path(path: &Path) -> Result<Scenario, ScenarioError> {
        let source = source_text::source_name(path);
        let text =
            source_text::read(path, "a TOML scenario").map_err(|message| ScenarioError::Read {
                file: source.clone(),
                message,
            })?;
        // `x.toml` (and `-`) have the empty parent: relative waypoint files then stay relative
        // to the working directory, and messages show them as written.
        let base_dir = if source_text::is_stdin(path) {
            Path::new("")
        } else {
            path.parent().unwrap_or(Path::new(""))
        };
        Scenario::from_toml_str(&text, &source, base_dir)
    }

    /// Parses and validates scenario text. `source` names the file in messages (and gives the
    /// default name); `base_dir` resolves a relative `trajectory.file`.
    ///
    /// # Errors
    /// A [`ScenarioError`] naming `source`, the key path and what was expected: invalid TOML,
    /// an unknown key, a wrong type or length, a non-finite or out-of-range value, a step longer
    /// than the duration, a key given for the wrong kind, or a waypoint file that cannot be read.
    pub fn from_toml_str(
        text: &str,
        source: &str,
        base_dir: &Path,
    ) -> Result<Scenario, ScenarioError> {
        let check = Checker { file: source };
        let raw: RawScenario =
            toml::from_str(text).map_err(|e| locate::toml_error(source, text, &e))?;
        let (raw_robot, raw_trajectory) = required_tables(&raw, check)?;
        let name = match raw.name.clone() {
            Some(name) if name.trim().is_empty() => {
                return Err(check.invalid("name", format!("{name:?}"), "a non-empty string"));
            }
            Some(name) => name,
            None => default_name(source),
        };
        let robot = robot::build(raw_robot, check)?;
        let trajectory = trajectory::build(raw_trajectory, check, base_dir)?;
        let desired = trajectory.trajectory().reference(0.0);
        // Extreme but finite parameters (a rate of 1e300, say) can overflow the closed form:
        // that is bad input, to be refused here, not a run that "diverges" at step 0.
        let finite = |v: &nalgebra::Vector3<f64>| v.iter().all(|x| x.is_finite());
        if !(finite(&desired.pose) && finite(&desired.velocity) && finite(&desired.acceleration)) {
            return Err(check.invalid(
                "trajectory",
                format!("kind = {:?}", trajectory.kind()),
                "parameters whose desired pose, velocity and acceleration are finite \
                 (they overflow at t = 0)",
            ));
        }
        let pose = check.array_or(
            "initial.pose",
            raw.initial.pose.as_deref(),
            desired.pose.into(),
            Range::Finite,
        )?;
        let velocity = check.array_or(
            "initial.velocity",
            raw.initial.velocity.as_deref(),
            [0.0; 3],
            Range::Finite,
        )?;
        let initial = PlantState {
            q: Vector3::from(pose),
            q_dot: Vector3::from(velocity),
        };
        check_initial_state(check, &initial, &desired.pose)?;
        // The controller needs the sample period (for a discrete design); `[actuator]` gives the
        // torque limits to the simulation settings: check the simulation table without them
        // first, then attach them and check again.
        let unlimited = simulation::build(&raw.simulation, None, check)?;
        let sample_period = unlimited.control_period.unwrap_or(unlimited.step);
        let controller = controller::build(&raw.controller, sample_period, check)?;
        let actuator = actuator::build(raw.actuator.as_ref(), check)?;
        // A discrete design assumes the zero-order hold that the continuous-time control of the
        // Dormand–Prince integrator does not have.
        if let (
            mecanum_sim::Integrator::DormandPrince(_),
            ControllerSpec::HybridLqr(mecanum_sim::HybridLqrSettings {
                design: mecanum_sim::LqrDesign::Discrete { .. },
                ..
            }),
        ) = (unlimited.integrator, controller)
        {
            return Err(check.invalid(
                "controller.design",
                "\"discrete\"",
                "\"continuous\" with simulation.integrator = \"dormand-prince\" (its controller \
                 is evaluated in continuous time, without the zero-order hold a discrete design \
                 assumes)",
            ));
        }
        let simulation = SimulationSettings {
            actuator,
            ..unlimited
        };
        simulation
            .validate()
            .map_err(|e| simulation::sim_setting_error(check, e))?;
        if let ControllerSpec::HybridLqr(settings) = &controller {
            controller::check_design(check, raw_robot, &robot, settings)?;
        }
        Ok(Scenario {
            name,
            source: source.to_owned(),
            robot,
            trajectory,
            initial,
            controller,
            simulation,
        })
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
        let check = Checker { file: &self.source };
        let ControllerSpec::HybridLqr(settings) = self.controller else {
            return Err(check.invalid(
                "controller.kind",
                format!("{:?}", self.controller.kind()),
                "\"hybrid-lqr\" (only its Q and R can be changed)",
            ));
        };
        let settings = mecanum_sim::HybridLqrSettings {
            q: check.array("controller.q", &q, Range::NonNegative)?,
            r: check.array("controller.r", &r, Range::Positive)?,
            ..settings
        };
        Ok(Scenario {
            controller: ControllerSpec::HybridLqr(controller::checked_settings(settings, check)?),
            ..self.clone()
        })
    }

    /// Builds the plant, designs the controller on the same robot and simulates.
    ///
    /// # Errors
    /// A [`ScenarioRunError`] wrapping the simulator's error: a failed LQR design, a rejected
    /// setting, or a divergence ([`ScenarioRunError::is_divergence`]).
    pub fn run(&self, recording: Recording) -> Result<SimulationOutput, ScenarioRunError> {
        let wrap = |error| ScenarioRunError {
            file: self.source.clone(),
            error,
        };
        let plant = Robot::new(self.robot).map_err(|e| wrap(e.into()))?;
        let trajectory = self.trajectory.trajectory();
        match &self.controller {
            ControllerSpec::HybridLqr(settings) => {
                let mut controller = HybridLqr::design(&plant, settings).map_err(wrap)?;
                simulate(
                    &plant,
                    &mut controller,
                    trajectory,
                    self.initial,
                    &self.simulation,
                    recording,
                )
            }
            ControllerSpec::OpenLoop(torques) => {
                let mut controller = OpenLoop {
                    torques: Vector4::from(*torques),
                };
                simulate(
                    &plant,
                    &mut controller,
                    trajectory,
                    self.initial,
                    &self.simulation,
                    recording,
                )
            }
        }
        .map_err(wrap)
    }
}

/// `[robot]` and `[trajectory]`, which every scenario must have: a missing one is an error that
/// says how to write it (an empty file gets one message naming both).
fn required_tables<'a>(
    raw: &'a RawScenario,
    check: Checker<'_>,
) -> Result<(&'a raw::RawRobot, &'a raw::RawTrajectory), ScenarioError> {
    const ROBOT: &str = "add `[robot]` with `preset = \"paper\"` for the paper's robot";
    const TRAJECTORY: &str =
        "add `[trajectory]` with its `kind` (`kind = \"circle\"` is the paper's circle)";
    let missing = |missing: &str, how: String| ScenarioError::MissingTable {
        file: check.file.to_owned(),
        missing: missing.to_owned(),
        how,
    };
    match (&raw.robot, &raw.trajectory) {
        (Some(robot), Some(trajectory)) => Ok((robot, trajectory)),
        (None, Some(_)) => Err(missing(
            "table `[robot]` is",
            format!(
                "a scenario names its robot: {ROBOT} (the other [robot] keys then override \
                 it), or give its parameters {}",
                robot::ROBOT_PARAMETERS
            ),
        )),
        (Some(_), None) => Err(missing("table `[trajectory]` is", TRAJECTORY.to_owned())),
        (None, None) => Err(missing(
            "tables `[robot]` and `[trajectory]` are",
            format!(
                "a scenario names its robot and its path: {ROBOT} and {TRAJECTORY} (the other \
                 keys have documented defaults; docs/interfaces.md)"
            ),
        )),
    }
}

/// The file name without directories and extension (`fixtures/x/paper-circle.toml` →
/// `paper-circle`), `stdin` for standard input, or the whole source when it has no file name.
fn default_name(source: &str) -> String {
    if source == source_text::STDIN_NAME {
        return "stdin".to_owned();
    }
    Path::new(source)
        .file_stem()
        .map(|stem| stem.to_string_lossy().into_owned())
        .filter(|stem| !stem.is_empty())
        .unwrap_or_else(|| source.to_owned())
}

/// The initial state must be one the simulator can start from: a pose error or a speed beyond
/// the divergence bounds (`mecanum_sim::divergence`) would be reported as a divergence at step
/// 0, but it is the file's value that is out of range.
fn check_initial_state(
    check: Checker<'_>,
    initial: &PlantState,
    desired_pose: &Vector3<f64>,
) -> Result<(), ScenarioError> {
    use mecanum_sim::divergence::{MAX_POSITION_ERROR, MAX_SPEED};
    let error = (desired_pose.xy() - initial.q.xy()).amax();
    if error > MAX_POSITION_ERROR {
        return Err(check.invalid(
            "initial.pose",
            check::toml_array(&<[f64; 3]>::from(initial.q)),
            format!(
                "a start within {MAX_POSITION_ERROR:e} m of the desired position at t = 0 \
                 ({}, {}) (the simulator stops a run whose position error exceeds that)",
                check::toml_number(desired_pose[0]),
                check::toml_number(desired_pose[1])
            ),
        ));
    }
    if initial.q_dot.amax() > MAX_SPEED {
        return Err(check.invalid(
            "initial.velocity",
            check::toml_array(&<[f64; 3]>::from(initial.q_dot)),
            format!(
                "speeds of at most {MAX_SPEED:e} m/s and rad/s (the simulator stops a run \
                 beyond that)"
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests;
