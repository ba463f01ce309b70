//! `[robot]`: a named preset (`preset = "paper"`, whose values the other keys override) or the
//! physical parameters themselves, checked by the model crate itself (so the scenario layer
//! cannot drift from the model's own rules). No robot is assumed: a scenario that names none is
//! refused, so that nobody simulates the paper's robot (mass centre outside the wheel rectangle,
//! 0.1 kg m² wheels) without asking for it.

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

/// The accepted values of `robot.preset`.
pub const ROBOT_PRESETS: [&str; 1] = ["paper"];

/// The `[robot]` parameters that keep a default without a preset: g on Earth and the
/// numerical smoothing of the friction's sign (`model`, not a parameter, defaults too: to the
/// physically correct dynamics).
const DEFAULTED_WITHOUT_PRESET: [&str; 2] = ["gravity", "friction_smoothing"];

/// The parameters a `[robot]` without a preset must give, as a sentence ("platform_mass, …
/// and friction_coefficient (model, gravity and friction_smoothing have defaults)"), for the
/// message of a missing table: the `[robot]` keys less the defaulted ones.
pub(crate) fn required_parameters() -> String {
    let keys: Vec<&str> = blame::robot_keys()
        .filter(|key| !DEFAULTED_WITHOUT_PRESET.contains(key))
        .collect();
    let list = match keys.split_last() {
        Some((last, [])) => (*last).to_owned(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
        None => String::new(),
    };
    format!(
        "{list} (model, {} have defaults)",
        DEFAULTED_WITHOUT_PRESET.join(" and ")
    )
}

/// Validates `[robot]`: the preset's values (or, without one, checks that every parameter is
/// given) with the given keys over them, then `Robot::new` (which calls
/// `RobotParams::validate` and checks that M(θ) is positive definite).
pub(crate) fn build(raw: &RawRobot, check: Checker<'_>) -> Result<RobotParams, ScenarioError> {
    match raw.preset.as_deref() {
        Some("paper") => {}
        Some(other) => {
            return Err(check.invalid(
                "robot.preset",
                format!("{other:?}"),
                format!("one of {}", quoted_list(&ROBOT_PRESETS)),
            ));
        }
        None => {
            let missing: Vec<&str> = blame::robot_keys_not_given(raw)
                .filter(|key| !DEFAULTED_WITHOUT_PRESET.contains(key))
                .collect();
            if let Some(first) = missing.first() {
                return Err(check.missing(
                    &format!("robot.{first}"),
                    format!(
                        "every parameter in a [robot] without a preset (missing: {}); or \
                         `preset = \"paper\"` in [robot], to start from the paper's robot and \
                         override only the keys given",
                        missing.join(", ")
                    ),
                ));
            }
        }
    }
    // Without a preset every value the paper's set supplies below is given in the file, except
    // the defaulted ones, which are the same for every robot.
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
                     precision (with {key} at the paper's value it is): {other}"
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
