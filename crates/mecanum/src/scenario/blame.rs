//! Which key the user wrote is at fault when the robot's derived quantities fail (an
//! overflowing inertia, a mass matrix singular to working precision, a wheel-space design model
//! the LQR cannot use): the error names the first key given in the file whose reset to the
//! paper's default makes the failure go away, with the value that was written.
//!
//! This is a search over the inputs, not a guess from the symptom: a failure such as
//! "wheel_space_inertia = NaN" has many possible causes (a huge wheel radius, a huge platform
//! inertia, …), and only the inputs tell which one the user wrote.

use mecanum_model::RobotParams;

use super::check::{toml_array, toml_number};
use super::raw::RawRobot;

/// One `[robot]` key: its name, whether the file gave it, how to copy it from another
/// parameter set, and how to print it as the file would.
struct Field {
    key: &'static str,
    given: fn(&RawRobot) -> bool,
    copy: fn(&mut RobotParams, &RobotParams),
    value: fn(&RobotParams) -> String,
}

/// The `[robot]` keys in field order (`model` is left out: a variant name cannot overflow).
const FIELDS: [Field; 11] = [
    Field {
        key: "platform_mass",
        given: |r| r.platform_mass.is_some(),
        copy: |p, from| p.platform_mass = from.platform_mass,
        value: |p| toml_number(p.platform_mass),
    },
    Field {
        key: "wheel_mass",
        given: |r| r.wheel_mass.is_some(),
        copy: |p, from| p.wheel_mass = from.wheel_mass,
        value: |p| toml_number(p.wheel_mass),
    },
    Field {
        key: "platform_inertia",
        given: |r| r.platform_inertia.is_some(),
        copy: |p, from| p.platform_inertia = from.platform_inertia,
        value: |p| toml_number(p.platform_inertia),
    },
    Field {
        key: "wheel_inertia",
        given: |r| r.wheel_inertia.is_some(),
        copy: |p, from| p.wheel_inertia = from.wheel_inertia,
        value: |p| toml_number(p.wheel_inertia),
    },
    Field {
        key: "wheel_radius",
        given: |r| r.wheel_radius.is_some(),
        copy: |p, from| p.wheel_radius = from.wheel_radius,
        value: |p| toml_number(p.wheel_radius),
    },
    Field {
        key: "half_length",
        given: |r| r.half_length.is_some(),
        copy: |p, from| p.half_length = from.half_length,
        value: |p| toml_number(p.half_length),
    },
    Field {
        key: "half_width",
        given: |r| r.half_width.is_some(),
        copy: |p, from| p.half_width = from.half_width,
        value: |p| toml_number(p.half_width),
    },
    Field {
        key: "mass_center_offset",
        given: |r| r.mass_center_offset.is_some(),
        copy: |p, from| p.mass_center_offset = from.mass_center_offset,
        value: |p| toml_array(&p.mass_center_offset),
    },
    Field {
        key: "friction_coefficient",
        given: |r| r.friction_coefficient.is_some(),
        copy: |p, from| p.friction_coefficient = from.friction_coefficient,
        value: |p| toml_number(p.friction_coefficient),
    },
    Field {
        key: "gravity",
        given: |r| r.gravity.is_some(),
        copy: |p, from| p.gravity = from.gravity,
        value: |p| toml_number(p.gravity),
    },
    Field {
        key: "friction_smoothing",
        given: |r| r.friction_smoothing.is_some(),
        copy: |p, from| p.friction_smoothing = from.friction_smoothing,
        value: |p| toml_number(p.friction_smoothing),
    },
];

/// Every `[robot]` parameter key, in field order.
pub(crate) fn robot_keys() -> impl Iterator<Item = &'static str> {
    FIELDS.iter().map(|f| f.key)
}

/// The `[robot]` parameter keys (not `model`) that the file does not give, in field order.
pub(crate) fn robot_keys_not_given(raw: &RawRobot) -> impl Iterator<Item = &'static str> + '_ {
    FIELDS.iter().filter(|f| !(f.given)(raw)).map(|f| f.key)
}

/// The first given `[robot]` key (as `robot.<name>`, with its value) whose reset to the paper's
/// value makes `fails` false, or `None` when no single key does (then the failure comes from a
/// combination, or from outside `[robot]`).
pub(crate) fn robot_key_at_fault(
    raw: &RawRobot,
    params: &RobotParams,
    fails: impl Fn(&RobotParams) -> bool,
) -> Option<(String, String)> {
    let paper = RobotParams::paper();
    FIELDS
        .iter()
        .filter(|f| (f.given)(raw))
        .find(|f| {
            let mut reset = *params;
            (f.copy)(&mut reset, &paper);
            !fails(&reset)
        })
        .map(|f| (format!("robot.{}", f.key), (f.value)(params)))
}
