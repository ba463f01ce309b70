//! `[robot]`: the physical parameters, defaulting to `RobotParams::paper()`, checked by the
//! model crate itself (so the scenario layer cannot drift from the model's own rules).

use mecanum_model::{ModelError, ModelVariant, Robot, RobotParams};

use super::ScenarioError;
use super::blame;
use super::check::{Checker, Range, toml_array, toml_number};
use super::raw::RawRobot;
use super::trajectory::quoted_list;

/// The accepted values of `robot.model`: the names of `ModelVariant::ALL`, in its order.
pub const MODEL_VARIANTS: [&str; 3] = [
    ModelVariant::ALL[0].as_str(),
    ModelVariant::ALL[1].as_str(),
    ModelVariant::ALL[2].as_str(),
];

/// Validates `[robot]`: applies the paper's defaults, then `Robot::new` (which calls
/// `RobotParams::validate` and checks that M(θ) is positive definite).
pub(crate) fn build(raw: &RawRobot, check: Checker<'_>) -> Result<RobotParams, ScenarioError> {
    let paper = RobotParams::paper();
    let variant = match raw.model.as_deref() {
        None => paper.variant,
        Some(name) => ModelVariant::from_name(name).ok_or_else(|| {
            // The old default's name gets a pointer to what it became.
            let renamed = if name == "derived" {
                " (\"derived\" was renamed \"paper-lagrangian\"; the default is now the \
                 physically correct \"nonholonomic\")"
            } else {
                ""
            };
            check.invalid(
                "robot.model",
                format!("{name:?}"),
                format!("one of {}{renamed}", quoted_list(&MODEL_VARIANTS)),
            )
        })?,
    };
    let params = RobotParams {
        platform_mass: raw.platform_mass.unwrap_or(paper.platform_mass),
        wheel_mass: raw.wheel_mass.unwrap_or(paper.wheel_mass),
        platform_inertia: raw.platform_inertia.unwrap_or(paper.platform_inertia),
        wheel_inertia: raw.wheel_inertia.unwrap_or(paper.wheel_inertia),
        wheel_radius: raw.wheel_radius.unwrap_or(paper.wheel_radius),
        half_length: raw.half_length.unwrap_or(paper.half_length),
        half_width: raw.half_width.unwrap_or(paper.half_width),
        mass_center_offset: check.array_or(
            "robot.mass_center_offset",
            raw.mass_center_offset.as_deref(),
            paper.mass_center_offset,
            // Finiteness is the model's rule too; checked here so that the length error comes
            // first and names the key.
            Range::Finite,
        )?,
        friction_coefficient: raw
            .friction_coefficient
            .unwrap_or(paper.friction_coefficient),
        gravity: raw.gravity.unwrap_or(paper.gravity),
        friction_smoothing: raw.friction_smoothing.unwrap_or(paper.friction_smoothing),
        variant,
    };
    Robot::new(params).map_err(|e| model_error(check, raw, &params, e))?;
    Ok(params)
}

/// Maps the model's error to the scenario key(s) at fault.
fn model_error(
    check: Checker<'_>,
    raw: &RawRobot,
    params: &RobotParams,
    error: ModelError,
) -> ScenarioError {
    match error {
        ModelError::InvalidParameter {
            name,
            value,
            expected,
        } => {
            if name == "half_length + half_width" {
                check.invalid(
                    "robot.half_length",
                    format!(
                        "{} (with robot.half_width = {})",
                        toml_number(params.half_length),
                        toml_number(params.half_width)
                    ),
                    "half_length + half_width > 0 (both finite and >= 0)",
                )
            } else {
                check.invalid(
                    &format!("robot.{name}"),
                    toml_number(value),
                    expected.replace("value", "number"),
                )
            }
        }
        other => match blame::robot_key_at_fault(raw, params, |p| Robot::new(*p).is_err()) {
            // A derived inertia overflowed or cancelled: name the input that did it.
            Some((key, value)) => check.invalid(
                &key,
                value,
                format!(
                    "a value for which the mass matrix is positive definite to working \
                     precision (with {key} at its default it is): {other}"
                ),
            ),
            None => check.invalid(
                "robot.mass_center_offset",
                toml_array(&params.mass_center_offset),
                format!("an offset the platform's inertia can carry: {other}"),
            ),
        },
    }
}
