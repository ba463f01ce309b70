//! `[actuator]`: per-wheel torque limits of the motors and their largest wheel speed.

use mecanum_sim::{ActuatorLimits, Desaturate, TorqueSpeedLine};

use super::ScenarioError;
use super::check::{Checker, Range};
use super::raw::RawActuator;
use super::trajectory::quoted_list;

/// The values of `actuator.desaturate`.
pub(crate) const DESATURATE_KINDS: [&str; 2] = ["clamp", "scale"];

/// Validates `[actuator]`: `max_torque` (> 0), `stall_torque` and `free_speed` (both or
/// neither, > 0), `max_wheel_speed` (> 0), at least one of the three limits, `desaturate`
/// ("clamp", the default, or "scale"). No table: no limits.
pub(crate) fn build(
    raw: Option<&RawActuator>,
    check: Checker<'_>,
) -> Result<Option<ActuatorLimits>, ScenarioError> {
    let Some(raw) = raw else {
        return Ok(None);
    };
    if raw.max_torque.is_none()
        && raw.stall_torque.is_none()
        && raw.free_speed.is_none()
        && raw.max_wheel_speed.is_none()
    {
        return Err(check.missing(
            "actuator.max_torque",
            "the largest torque per wheel, N m (> 0), or a torque-speed line (stall_torque and \
             free_speed) or max_wheel_speed: an [actuator] table limits something",
        ));
    }
    let max_torque = match raw.max_torque {
        None => None,
        Some(torque) => Some(check.number("actuator.max_torque", torque, Range::Positive)?),
    };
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
