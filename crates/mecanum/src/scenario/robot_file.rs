//! Robot-only files: the `[robot]` table of a scenario file, for the commands that need a
//! robot and no motion (`mecanum identify`, `kinematics`, `design`). The file may have a
//! `[trajectory]` or not; the other tables are checked for unknown keys as in any scenario
//! file but not validated further.
//!
//! [`RobotKeys::Complete`] asks for a whole robot, as a scenario does (a preset, or every
//! parameter). [`RobotKeys::Measurable`] asks only for what a ruler and a scale give,
//! `wheel_radius`, `half_length`, `half_width` and `wheel_mass` (with `gravity`,
//! `friction_smoothing` and `model` defaulted): the robot to be identified. Its dynamic
//! parameters may then be absent; the ones given are checked, and the absent ones are the
//! paper's in the returned set, which [`crate::identify::identify`] does not read.

use std::path::Path;

use mecanum_model::RobotParams;
use mecanum_sim::ActuatorLimits;

use super::check::Checker;
use super::raw::{RawRobot, RawScenario};
use super::{Scenario, ScenarioError, ScenarioText};
use super::{actuator, locate, robot};

/// What a robot-only file must give.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RobotKeys {
    /// A whole robot: `preset = "paper"`, or every parameter.
    Complete,
    /// The measurable parameters: `wheel_radius`, `half_length`, `half_width`, `wheel_mass`
    /// (or a preset); the dynamic ones are optional.
    Measurable,
}

/// The `[robot]` keys a [`RobotKeys::Measurable`] file must give without a preset.
pub const MEASURABLE_KEYS: [&str; 4] = ["wheel_radius", "half_length", "half_width", "wheel_mass"];

/// Reads the `[robot]` of the file at `path` (`-`: standard input); returns it with the
/// file's name as messages show it.
///
/// # Errors
/// [`ScenarioError::Read`]; invalid TOML or an unknown key anywhere in the file; no `[robot]`;
/// a missing required key; a value out of its domain.
pub fn read_robot(path: &Path, keys: RobotKeys) -> Result<(RobotParams, String), ScenarioError> {
    let read = ScenarioText::read(path, "a TOML robot file")?;
    Ok((robot_from_str(&read.text, &read.source, keys)?, read.source))
}

/// The complete robot of the file at `path` and its `[actuator]` limits (`None` without the
/// table), with the file's name (`mecanum excite`).
///
/// # Errors
/// As [`read_robot`] with [`RobotKeys::Complete`]; a malformed `[actuator]`.
pub fn read_robot_and_actuator(
    path: &Path,
) -> Result<(RobotParams, Option<ActuatorLimits>, String), ScenarioError> {
    // Read once: standard input cannot be read twice.
    let ScenarioText { text, source, .. } = ScenarioText::read(path, "a TOML robot file")?;
    let robot = robot_from_str(&text, &source, RobotKeys::Complete)?;
    let raw: RawScenario =
        toml::from_str(&text).map_err(|e| locate::toml_error(&source, &text, &e))?;
    let actuator = actuator::build(raw.actuator.as_ref(), Checker { file: &source })?;
    Ok((robot, actuator, source))
}

/// The trajectory a scenario without `[trajectory]` is given by [`read_scenario_or_robot`]:
/// the robot at rest at the origin, heading 0. Appended after the file's own text, so that
/// the line numbers of its messages are those of the file.
const AT_REST: &str =
    "\n[trajectory]\nkind = \"line\"\nstart = [0.0, 0.0]\nvelocity = [0.0, 0.0]\nheading = 0.0\n";

/// The scenario of the file at `path` (`-`: standard input) for a command that needs a robot
/// and a controller but no motion (`mecanum design`): a whole scenario file, or a robot-only
/// file (no `[trajectory]`, e.g. the `robot.toml` of `mecanum identify`), which is read as a
/// scenario at rest at the origin. Its `[robot]` must be complete and every other table is
/// checked as in any scenario file.
///
/// # Errors
/// As [`Scenario::from_toml_path`], except that a missing `[trajectory]` is no error.
pub fn read_scenario_or_robot(path: &Path) -> Result<Scenario, ScenarioError> {
    let read = ScenarioText::read(path, "a TOML scenario")?;
    scenario_or_robot_from_str(&read.text, &read.source, read.base_dir)
}

/// As [`read_scenario_or_robot`], from text; `source` names it in messages and `base_dir`
/// resolves a relative `trajectory.file`.
///
/// # Errors
/// As [`read_scenario_or_robot`].
pub fn scenario_or_robot_from_str(
    text: &str,
    source: &str,
    base_dir: &Path,
) -> Result<Scenario, ScenarioError> {
    let raw: RawScenario =
        toml::from_str(text).map_err(|e| locate::toml_error(source, text, &e))?;
    if raw.trajectory.is_some() || raw.robot.is_none() {
        return Scenario::from_toml_str(text, source, base_dir);
    }
    Scenario::from_toml_str(&format!("{text}{AT_REST}"), source, base_dir)
}

/// As [`read_robot`], from text; `source` names it in messages.
///
/// # Errors
/// As [`read_robot`].
pub fn robot_from_str(
    text: &str,
    source: &str,
    keys: RobotKeys,
) -> Result<RobotParams, ScenarioError> {
    let check = Checker { file: source };
    let raw: RawScenario =
        toml::from_str(text).map_err(|e| locate::toml_error(source, text, &e))?;
    let Some(raw_robot) = raw.robot.as_ref() else {
        return Err(ScenarioError::MissingTable {
            file: source.to_owned(),
            missing: "table `[robot]` is".to_owned(),
            how: match keys {
                RobotKeys::Complete => format!(
                    "add `[robot]` with `preset = \"paper\"`, or with its parameters {}",
                    robot::required_parameters()
                ),
                RobotKeys::Measurable => format!(
                    "add `[robot]` with the robot's {} (measured; the dynamic parameters are \
                     what is identified)",
                    MEASURABLE_KEYS.join(", ")
                ),
            },
        });
    };
    match keys {
        RobotKeys::Complete => robot::build(raw_robot, check),
        RobotKeys::Measurable => {
            if raw_robot.preset.is_none() {
                let given = [
                    raw_robot.wheel_radius,
                    raw_robot.half_length,
                    raw_robot.half_width,
                    raw_robot.wheel_mass,
                ];
                if let Some(i) = given.iter().position(Option::is_none) {
                    return Err(check.missing(
                        &format!("robot.{}", MEASURABLE_KEYS[i]),
                        format!(
                            "the measurable parameters {} in [robot] (the dynamic ones may be \
                             left out: they are identified)",
                            MEASURABLE_KEYS.join(", ")
                        ),
                    ));
                }
            }
            let paper = RobotParams::paper();
            let filled = RawRobot {
                platform_mass: raw_robot.platform_mass.or(Some(paper.platform_mass)),
                platform_inertia: raw_robot.platform_inertia.or(Some(paper.platform_inertia)),
                wheel_inertia: raw_robot.wheel_inertia.or(Some(paper.wheel_inertia)),
                mass_center_offset: raw_robot
                    .mass_center_offset
                    .clone()
                    .or(Some(vec![0.0, 0.0])),
                friction_coefficient: raw_robot
                    .friction_coefficient
                    .or(Some(paper.friction_coefficient)),
                ..raw_robot.clone()
            };
            robot::build(&filled, check)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_robot_only_file_gives_its_robot() {
        let text = "[robot]\nwheel_radius = 0.06\nhalf_length = 0.2\nhalf_width = 0.18\n\
                    wheel_mass = 0.3\n";
        let robot = robot_from_str(text, "r.toml", RobotKeys::Measurable).expect("measurable");
        assert_eq!(robot.wheel_radius, 0.06);
        assert_eq!(robot.wheel_mass, 0.3);
        let error = robot_from_str(text, "r.toml", RobotKeys::Complete).expect_err("incomplete");
        assert!(error.to_string().contains("robot.platform_mass"), "{error}");
        let error = robot_from_str(
            "[robot]\nwheel_radius = 0.06\n",
            "r.toml",
            RobotKeys::Measurable,
        )
        .expect_err("no geometry");
        assert!(error.to_string().contains("robot.half_length"), "{error}");
        let error = robot_from_str(
            "[trajectory]\nkind = \"circle\"\n",
            "r.toml",
            RobotKeys::Complete,
        )
        .expect_err("no robot");
        assert!(error.to_string().contains("[robot]"), "{error}");
        let full = robot_from_str(
            "[robot]\npreset = \"paper\"\n",
            "p.toml",
            RobotKeys::Complete,
        )
        .expect("a preset");
        assert_eq!(full, RobotParams::paper());
        let error = robot_from_str(
            "[robot]\npreset = \"paper\"\nmass = 3\n",
            "p.toml",
            RobotKeys::Complete,
        )
        .expect_err("unknown key");
        assert!(error.to_string().contains("mass"), "{error}");
    }

    #[test]
    fn a_robot_only_file_is_a_scenario_at_rest_for_the_design() {
        let at_rest = scenario_or_robot_from_str(
            "[robot]\npreset = \"paper\"\n[controller]\nfeedforward = true\n",
            "r.toml",
            Path::new(""),
        )
        .expect("a robot-only file");
        assert_eq!(at_rest.trajectory().kind(), "line");
        let desired = at_rest.trajectory().trajectory().reference(3.0);
        assert_eq!(desired.pose, nalgebra::Vector3::zeros());
        assert_eq!(desired.velocity, nalgebra::Vector3::zeros());
        // The file's own faults keep their own line numbers.
        let error = scenario_or_robot_from_str(
            "[robot]\npreset = \"paper\"\n\n[simulation]\nstep = -1.0\n",
            "r.toml",
            Path::new(""),
        )
        .expect_err("a bad step");
        assert!(error.to_string().contains("simulation.step"), "{error}");
        let error = scenario_or_robot_from_str(
            "[controller]\nfeedforward = true\n",
            "r.toml",
            Path::new(""),
        )
        .expect_err("no robot");
        assert!(error.to_string().contains("[robot]"), "{error}");
    }
}
