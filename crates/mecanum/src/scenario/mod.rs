//! Scenario files: a TOML description of a robot, a desired trajectory, an initial state, a
//! controller, optional actuator limits and simulation settings, validated once into a [`Scenario`] that can be run.
//!
//! Every key, kind and default is listed in `docs/interfaces.md`; omitted keys take the paper's
//! values where the paper gives one (robot of section 4, circle of equations 37–38, figure-eight
//! of equations 39–40, Q and R of equations 35–36) and documented defaults otherwise. Every
//! malformed file gives a [`ScenarioError`] naming the file, the key path and what was expected.
//!
//! ```
//! use std::path::Path;
//! use mecanum::scenario::{ControllerSpec, Scenario};
//! use mecanum_sim::Recording;
//!
//! let text = r#"
//!     name = "short-circle"
//!     [initial]
//!     pose = [1.0, 0.0, 1.5707963267948966]
//!     [simulation]
//!     duration = 0.5
//!     settling_time = 0.25
//! "#;
//! let scenario = Scenario::from_toml_str(text, "short.toml", Path::new("."))?;
//! assert!(matches!(scenario.controller(), ControllerSpec::HybridLqr(_)));
//! let output = scenario.run(Recording::MetricsOnly)?;
//! assert_eq!(output.metrics.steps, 500);
//! assert!(output.metrics.max_abs_error[0] < 0.01);
//!
//! let error = Scenario::from_toml_str("[simulation]\nstep = -0.001\n", "bad.toml", Path::new("."))
//!     .unwrap_err();
//! assert_eq!(
//!     error.to_string(),
//!     "bad.toml: key `simulation.step` = -0.001: expected a finite number > 0"
//! );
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
mod raw;
pub mod report;
mod robot;
mod run;
mod simulation;
mod trajectory;

use std::path::Path;

use mecanum_model::RobotParams;
use mecanum_sim::{PlantState, SimulationSettings};
use nalgebra::Vector3;

pub use controller::{CONTROLLER_KINDS, ControllerSpec, DESIGN_KINDS};
pub use error::{ScenarioError, ScenarioRunError};
pub use robot::MODEL_VARIANTS;
pub use simulation::{DEFAULT_SETTLING_TIME, INTEGRATORS};
pub use trajectory::{TRAJECTORY_KINDS, TrajectorySpec};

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
}

impl Scenario {
    /// Reads and validates a scenario file; a waypoint file is resolved relative to its
    /// directory.
    ///
    /// # Errors
    /// [`ScenarioError::Read`] when the file cannot be read, otherwise as
    /// [`Scenario::from_toml_str`].
    pub fn from_toml_path(path: &Path) -> Result<Scenario, ScenarioError> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Read {
            file: source.clone(),
            kind: e.kind(),
            message: e.to_string(),
        })?;
        // `x.toml` has the empty parent: relative waypoint files then stay relative to the
        // working directory, and messages show them as written.
        let base_dir = path.parent().unwrap_or(Path::new(""));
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
        let name = match raw.name {
            Some(name) if name.trim().is_empty() => {
                return Err(check.invalid("name", format!("{name:?}"), "a non-empty string"));
            }
            Some(name) => name,
            None => default_name(source),
        };
        let robot = robot::build(&raw.robot, check)?;
        let trajectory = trajectory::build(&raw.trajectory, check, base_dir)?;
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
        let initial = PlantState {
            q: Vector3::from(pose),
            q_dot: Vector3::from(velocity),
        };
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
            controller::check_design(check, &raw.robot, &robot, settings)?;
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
}

/// The file name without directories and extension (`fixtures/x/paper-circle.toml` →
/// `paper-circle`), or the whole source when it has no file name.
fn default_name(source: &str) -> String {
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
