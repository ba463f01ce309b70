//! `[actuator]`: per-wheel torque limits of the motors and their largest wheel speed.

use mecanum_sim::{ActuatorLimits, Desaturate, TorqueSpeedLine};

use super::ScenarioError;
use super::check::{Checker, Range};
use super::raw::RawActuator;
use super::trajectory::quoted_list;

/// The values of `actuator.desaturate`.
pub(crate) const DESATURATE_KINDS: [&str; 2] = ["clamp", "scale"];

/// Validates `[actuator]`: `max_torque` (required, > 0), `stall_torque` and `free_speed` (both
/// or neither, > 0), `max_wheel_speed` (optional, > 0), `desaturate` ("clamp", the default, or
/// "scale"). No table: no limits.
pub(crate) fn build(
    raw: Option<&RawActuator>,
    check: Checker<'_>,
) -> Result<Option<ActuatorLimits>, ScenarioError> {
    let Some(raw) = raw else {
        return Ok(None);
    };
    let Some(max_torque) = raw.max_torque else {
        return Err(check.missing(
            "actuator.max_torque",
            "the largest torque per wheel, N m (> 0)",
        ));
    };
    let max_torque = check.number("actuator.max_torque", max_torque, Range::Positive)?;
    let torque_speed = match (raw.stall_torque, raw.free_speed) {
        (None, None) => None,
        (Some(stall), Some(free)) => Some(TorqueSpeedLine {
            stall_torque: check.number("actuator.stall_torque", stall, Range::Positive)?,
            free_speed: check.number("actuator.free_speed", free, Range::Positive)?,
        }),
        (Some(_), None) => {
            return Err(check.missing(
                "actuator.free_speed",
                "the motor's free speed, rad/s (> 0): stall_torque and free_speed go together",
            ));
        }
        (None, Some(_)) => {
            return Err(check.missing(
                "actuator.stall_torque",
                "the motor's stall torque, N m (> 0): stall_torque and free_speed go together",
            ));
        }
    };
    let desaturate = match raw.desaturate.as_deref() {
        None | Some("clamp") => Desaturate::Clamp,
        Some("scale") => Desaturate::Scale,
        Some(other) => {
            return Err(check.invalid(
                "actuator.desaturate",
                format!("{other:?}"),
                format!("one of {}", quoted_list(&DESATURATE_KINDS)),
            ));
        }
    };
    let max_wheel_speed = match raw.max_wheel_speed {
        None => None,
        Some(speed) => Some(check.number("actuator.max_wheel_speed", speed, Range::Positive)?),
    };
    Ok(Some(ActuatorLimits {
        max_torque,
        torque_speed,
        desaturate,
        max_wheel_speed,
    }))
}
