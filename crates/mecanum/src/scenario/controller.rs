//! `[controller]`: the paper's hybrid LQR controller or constant open-loop torques.

use mecanum_sim::{HybridLqrSettings, LqrDesign};

use super::ScenarioError;
use super::check::{Checker, Range};
use super::raw::RawController;
use super::trajectory::quoted_list;

/// The accepted values of `controller.kind`.
pub const CONTROLLER_KINDS: [&str; 2] = ["hybrid-lqr", "open-loop"];

/// The accepted values of `controller.design`.
pub const DESIGN_KINDS: [&str; 2] = ["continuous", "discrete"];

/// The controller a scenario runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControllerSpec {
    /// `kind = "hybrid-lqr"`: kinematic outer loop, LQR inner loop (equations 24–28) with
    /// optional dynamic-model feed-forward, designed on the scenario's robot.
    HybridLqr(HybridLqrSettings),
    /// `kind = "open-loop"`: constant wheel torques τ₁..τ₄, N m.
    OpenLoop([f64; 4]),
}

impl ControllerSpec {
    /// The value of `controller.kind` this was built from.
    pub fn kind(&self) -> &'static str {
        match self {
            ControllerSpec::HybridLqr(_) => "hybrid-lqr",
            ControllerSpec::OpenLoop(_) => "open-loop",
        }
    }
}

/// Keys each kind accepts besides `kind`.
fn kind_keys(kind: &str) -> &'static [&'static str] {
    match kind {
        "hybrid-lqr" => &["q", "r", "kinematic_gain", "feedforward", "design"],
        _ => &["torque"],
    }
}

/// Validates `[controller]`. `sample_period` is the controller's sample period (the control
/// period, or the step when none is given), the period of a discrete design. Returns the
/// controller. The old `torque_limit` key is refused with a message naming
/// `actuator.max_torque`.
pub(crate) fn build(
    raw: &RawController,
    sample_period: f64,
    check: Checker<'_>,
) -> Result<ControllerSpec, ScenarioError> {
    let kind = raw.kind.as_deref().unwrap_or("hybrid-lqr");
    if !CONTROLLER_KINDS.contains(&kind) {
        return Err(check.invalid(
            "controller.kind",
            format!("{kind:?}"),
            format!("one of {}", quoted_list(&CONTROLLER_KINDS)),
        ));
    }
    let given = [
        ("q", raw.q.is_some()),
        ("r", raw.r.is_some()),
        ("kinematic_gain", raw.kinematic_gain.is_some()),
        ("feedforward", raw.feedforward.is_some()),
        ("design", raw.design.is_some()),
        ("torque", raw.torque.is_some()),
    ];
    let accepted = kind_keys(kind);
    if let Some((key, _)) = given
        .into_iter()
        .find(|&(key, given)| given && !accepted.contains(&key))
    {
        return Err(ScenarioError::KeyNotForKind {
            file: check.file.to_owned(),
            key: format!("controller.{key}"),
            table: "controller",
            kind: kind.to_owned(),
            accepted: ["kind"]
                .iter()
                .chain(accepted)
                .copied()
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    if let Some(value) = &raw.torque_limit {
        return Err(ScenarioError::Moved {
            file: check.file.to_owned(),
            key: "controller.torque_limit".to_owned(),
            replacement: "actuator.max_torque".to_owned(),
            hint: format!(
                "an [actuator] table with max_torque = {value}, optional stall_torque and \
                 free_speed, desaturate = \"clamp\" (the old behaviour) or \"scale\""
            ),
        });
    }
    let spec = if kind == "hybrid-lqr" {
        let paper = HybridLqrSettings::paper();
        let design = match raw.design.as_deref() {
            None | Some("continuous") => LqrDesign::Continuous,
            Some("discrete") => LqrDesign::Discrete {
                period: sample_period,
            },
            Some(other) => {
                return Err(check.invalid(
                    "controller.design",
                    format!("{other:?}"),
                    format!("one of {}", quoted_list(&DESIGN_KINDS)),
                ));
            }
        };
        let settings = HybridLqrSettings {
            q: check.array_or(
                "controller.q",
                raw.q.as_deref(),
                paper.q,
                Range::NonNegative,
            )?,
            r: check.array_or("controller.r", raw.r.as_deref(), paper.r, Range::Positive)?,
            kinematic_gain: check.array_or(
                "controller.kinematic_gain",
                raw.kinematic_gain.as_deref(),
                paper.kinematic_gain,
                Range::NonNegative,
            )?,
            feedforward: raw.feedforward.unwrap_or(paper.feedforward),
            design,
        };
        ControllerSpec::HybridLqr(checked_settings(settings, check)?)
    } else {
        let Some(torque) = &raw.torque else {
            return Err(check.missing(
                "controller.torque",
                "an array of 4 constant wheel torques, N m",
            ));
        };
        ControllerSpec::OpenLoop(check.array("controller.torque", torque, Range::Finite)?)
    };
    Ok(spec)
}

/// The hybrid controller's settings after the simulator's own check.
pub(crate) fn checked_settings(
    settings: HybridLqrSettings,
    check: Checker<'_>,
) -> Result<HybridLqrSettings, ScenarioError> {
    settings
        .validate()
        .map_err(|e| super::simulation::sim_setting_error(check, e))?;
    Ok(settings)
}

/// Designs the controller once at load time, so that a robot whose derived quantities the
/// design cannot use (an overflowing inertia, a wheel-space model singular to working
/// precision) is refused here, naming the `[robot]` key the file gave that causes it, instead
/// of failing later with a message about the weights. When no single robot key explains the
/// failure, the weights are named (as the run would).
pub(crate) fn check_design(
    check: Checker<'_>,
    raw_robot: &super::raw::RawRobot,
    robot: &mecanum_model::RobotParams,
    settings: &HybridLqrSettings,
) -> Result<(), ScenarioError> {
    let design = |params: &mecanum_model::RobotParams, settings: &HybridLqrSettings| {
        mecanum_model::Robot::new(*params)
            .map_err(mecanum_sim::SimError::from)
            .and_then(|plant| mecanum_sim::HybridLqr::design(&plant, settings))
            .map(|_| ())
    };
    let Err(error) = design(robot, settings) else {
        return Ok(());
    };
    // The weights first: when the paper's weights design on this robot, the robot is not at
    // fault (a zero Q entry on an undamped wheel is not detectable, whatever the robot).
    let paper = HybridLqrSettings::paper();
    let with = |q, r| HybridLqrSettings { q, r, ..*settings };
    if design(robot, &with(paper.q, paper.r)).is_ok() {
        let (key, value, other) = if design(robot, &with(paper.q, settings.r)).is_ok() {
            ("controller.q", settings.q, String::new())
        } else if design(robot, &with(settings.q, paper.r)).is_ok() {
            ("controller.r", settings.r, String::new())
        } else {
            (
                "controller.q",
                settings.q,
                format!(
                    " (with controller.r = {})",
                    super::check::toml_array(&settings.r)
                ),
            )
        };
        return Err(check.invalid(
            key,
            super::check::toml_array(&value),
            format!(
                "weights{other} for which the LQR design succeeds on this robot (it does with \
                 the paper's weights): {error}"
            ),
        ));
    }
    match super::blame::robot_key_at_fault(raw_robot, robot, |p| design(p, settings).is_err()) {
        Some((key, value)) => Err(check.invalid(
            &key,
            value,
            format!(
                "a value the controller design can work with (with {key} at the paper's value the \
                 LQR design succeeds): {error}"
            ),
        )),
        None => Err(check.invalid(
            "controller.q",
            super::check::toml_array(&settings.q),
            format!(
                "weights (with controller.r = {}) for which the LQR design succeeds on this \
                 robot: {error}",
                super::check::toml_array(&settings.r)
            ),
        )),
    }
}
