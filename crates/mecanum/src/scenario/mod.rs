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
//! assert!(matches!(scenario.controller(), ControllerSpec::HybridLqr(_)));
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
pub(crate) mod check;
mod consistency;
mod controller;
mod error;
pub(crate) mod locate;
mod modify;
pub(crate) mod raw;
pub mod report;
mod robot;
pub mod robot_file;
mod run;
pub(crate) mod sensors;
mod simulation;
#[cfg(test)]
pub(crate) mod test_support;
mod trajectory;

use std::path::Path;

use mecanum_model::RobotParams;
use mecanum_sim::{PlantState, SimulationSettings};
use nalgebra::Vector3;

pub use controller::{CONTROLLER_KINDS, ControllerSpec, DESIGN_KINDS};
pub use error::{ScenarioError, ScenarioRunError};
pub use robot::{MODEL_VARIANTS, ROBOT_PRESETS};
pub use run::{ScenarioController, SensedRowSink, SensedRun};
pub use sensors::WHEEL_SPEED_ESTIMATES;
pub use simulation::{DEFAULT_SETTLING_TIME, INTEGRATORS, default_settling_time};
pub use trajectory::{TRAJECTORY_KINDS, TrajectorySpec};

use crate::source_text;
use check::{Checker, Range};
use raw::RawScenario;

/// A validated scenario, ready to run: a robot (the controller's design model, and the plant
/// unless [`Scenario::run_on`] names another), a desired trajectory, an initial state, a
/// controller and simulation settings.
///
/// The fields are private: a `Scenario` is validated once, when it is read, and every change
/// goes through a modifier (`with_*`) that validates the result the same way, so a held
/// `Scenario` is always one a file could have described.
#[derive(Debug, Clone)]
pub struct Scenario {
    name: String,
    source: String,
    robot: RobotParams,
    trajectory: TrajectorySpec,
    initial: PlantState,
    controller: ControllerSpec,
    simulation: SimulationSettings,
    sensors: Option<crate::sensors::SensorConfig>,
}

/// A scenario file's text as read, with the name messages give it and the directory a relative
/// trajectory file is resolved against.
#[derive(Debug)]
pub(crate) struct ScenarioText<'p> {
    /// The whole text.
    pub(crate) text: String,
    /// The path as given, or `<stdin>`.
    pub(crate) source: String,
    /// The file's directory; empty for `x.toml` and for standard input, so that relative
    /// waypoint files stay relative to the working directory and messages show them as
    /// written.
    pub(crate) base_dir: &'p Path,
}

impl<'p> ScenarioText<'p> {
    /// Reads the file at `path` (`-`: standard input); `expected` completes the message for
    /// an empty or interactive standard input (`"a TOML scenario"`).
    ///
    /// # Errors
    /// [`ScenarioError::Read`] naming the file when it cannot be read (or standard input is
    /// empty or a terminal).
    pub(crate) fn read(path: &'p Path, expected: &str) -> Result<Self, ScenarioError> {
        let source = source_text::source_name(path);
        let text = source_text::read(path, expected).map_err(|e| ScenarioError::Read {
            file: source.clone(),
            kind: e.kind(),
            message: e.to_string(),
        })?;
        let base_dir = if source_text::is_stdin(path) {
            Path::new("")
        } else {
            path.parent().unwrap_or(Path::new(""))
        };
        Ok(Self {
            text,
            source,
            base_dir,
        })
    }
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
        Scenario::from_toml_path_with_text(path).map(|(scenario, _)| scenario)
    }

    /// [`Scenario::from_toml_path`], and the text it was read from (standard input can be
    /// read only once; `mecanum tune --write-scenarios` edits the text).
    ///
    /// # Errors
    /// As [`Scenario::from_toml_path`].
    pub fn from_toml_path_with_text(path: &Path) -> Result<(Scenario, String), ScenarioError> {
        let read = ScenarioText::read(path, "a TOML scenario")?;
        let scenario = Scenario::from_toml_str(&read.text, &read.source, read.base_dir)?;
        Ok((scenario, read.text))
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
        let desired = consistency::check_reference(check, &trajectory)?;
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
        let initial = PlantState::new(Vector3::from(pose), Vector3::from(velocity));
        consistency::check_initial_state(check, &initial, &desired.pose)?;
        // The controller needs the sample period (for a discrete design); `[actuator]` gives the
        // torque limits to the simulation settings: check the simulation table without them
        // first, then attach them and check again.
        let unlimited = simulation::build(&raw.simulation, None, check)?;
        let sample_period = unlimited.control_period.unwrap_or(unlimited.step);
        let controller = controller::build(&raw.controller, sample_period, check)?;
        let actuator = actuator::build(raw.actuator.as_ref(), check)?;
        consistency::check_integrator_design(check, &unlimited, &controller)?;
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
        let sensors = raw
            .sensors
            .as_ref()
            .map(|table| sensors::build(table, &raw.simulation, &simulation, check))
            .transpose()?;
        Ok(Scenario {
            name,
            source: source.to_owned(),
            robot,
            trajectory,
            initial,
            controller,
            simulation,
            sensors,
        })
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
                robot::required_parameters()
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

#[cfg(test)]
mod tests;

#[cfg(test)]
mod modify_tests;
