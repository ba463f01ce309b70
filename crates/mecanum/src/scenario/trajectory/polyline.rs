//! `kind = "polyline"`: the corners, the translation limits and, with a tangent heading, the
//! turn limits at the corners.

use mecanum_trajectories::{Heading, Polyline, PolylineHeading, PolylineLimits, TrajectoryError};

use super::super::ScenarioError;
use super::super::check::{Checker, Range, toml_array, toml_number};
use super::super::raw::RawTrajectory;
use super::trajectory_error;

/// Builds the polyline of `raw` with the heading rule `heading`.
pub(super) fn build(
    raw: &RawTrajectory,
    heading: Heading,
    check: Checker<'_>,
) -> Result<Polyline, ScenarioError> {
    let Some(given) = &raw.points else {
        return Err(check.missing(
            "trajectory.points",
            "an array of at least 2 points [x, y], m, e.g. [[0, 0], [1, 0]]",
        ));
    };
    if given.len() < 2 {
        let written: Vec<String> = given.iter().map(|p| toml_array(p)).collect();
        return Err(check.invalid(
            "trajectory.points",
            format!("[{}]", written.join(", ")),
            "at least 2 points [x, y], m",
        ));
    }
    let points = given
        .iter()
        .enumerate()
        .map(|(i, point)| check.array(&format!("trajectory.points[{i}]"), point, Range::Finite))
        .collect::<Result<Vec<[f64; 2]>, _>>()?;
    // A required key > 0; `unit` ends the message of a missing one.
    let required = |key: &str, value: Option<f64>, unit: &str| match value {
        Some(value) => check.number(&format!("trajectory.{key}"), value, Range::Positive),
        None => Err(check.missing(
            &format!("trajectory.{key}"),
            format!("a finite number > 0, {unit}"),
        )),
    };
    const TURNS: &str = "with heading = \"tangent\" (the default) the robot turns in place at \
                         each corner; or give a fixed heading";
    let limits = PolylineLimits {
        max_speed: required("max_speed", raw.max_speed, "m/s")?,
        max_acceleration: required("max_acceleration", raw.max_acceleration, "m/s^2")?,
    };
    let heading = match heading {
        Heading::Fixed(theta) => {
            let turn_keys = [
                ("max_turn_rate", raw.max_turn_rate),
                ("max_turn_acceleration", raw.max_turn_acceleration),
            ];
            if let Some((key, Some(value))) = turn_keys.iter().find(|(_, v)| v.is_some()) {
                return Err(check.invalid(
                    &format!("trajectory.{key}"),
                    toml_number(*value),
                    "no turn limit with a fixed heading (the robot does not turn; give \
                     heading = \"tangent\" to turn at the corners)",
                ));
            }
            PolylineHeading::Fixed(theta)
        }
        Heading::Tangent => PolylineHeading::Tangent {
            max_rate: required(
                "max_turn_rate",
                raw.max_turn_rate,
                &format!("rad/s: {TURNS}"),
            )?,
            max_acceleration: required(
                "max_turn_acceleration",
                raw.max_turn_acceleration,
                &format!("rad/s^2: {TURNS}"),
            )?,
        },
    };
    Polyline::new(&points, limits, heading).map_err(|error| match error {
        TrajectoryError::InvalidPoint {
            index,
            x,
            y,
            expected,
        } => check.invalid(
            &format!("trajectory.points[{index}]"),
            toml_array(&[x, y]),
            expected,
        ),
        other => trajectory_error(check, other),
    })
}
