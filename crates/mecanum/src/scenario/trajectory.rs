//! `[trajectory]`: which kinds exist, which keys each accepts, and how a table becomes a
//! validated trajectory of `mecanum-trajectories`.

mod polyline;
mod waypoints;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use mecanum_trajectories::{
    Circle, Heading, Line, Lissajous, Polyline, Spline, Trajectory, TrajectoryError,
    TwistTrajectory,
};

use super::ScenarioError;
use super::check::{Checker, Range};
use super::raw::RawTrajectory;

/// The accepted values of `trajectory.kind`.
pub const TRAJECTORY_KINDS: [&str; 7] = [
    "circle",
    "infinity",
    "lissajous",
    "line",
    "waypoints",
    "twist",
    "polyline",
];

/// A validated desired motion, as chosen by `trajectory.kind`.
#[derive(Debug, Clone)]
pub enum TrajectorySpec {
    /// `kind = "circle"`: equations 37–38 by default.
    Circle(Circle),
    /// `kind = "infinity"`: the paper's figure-eight (equations 39–40) by default.
    Infinity(Lissajous),
    /// `kind = "lissajous"`: a general Lissajous curve (amplitude and rate required).
    Lissajous(Lissajous),
    /// `kind = "line"`: constant velocity from a start point.
    Line(Line),
    /// `kind = "polyline"`: straight segments between points, driven rest to rest under speed
    /// and acceleration limits.
    Polyline(Polyline),
    /// `kind = "waypoints"`: a spline through timed waypoints read from a CSV file.
    Waypoints {
        /// The CSV file, resolved against the scenario file's directory.
        file: PathBuf,
        /// The spline through its waypoints (shared: scenarios are cloned by the tuner).
        spline: Arc<Spline>,
    },
    /// `kind = "twist"`: body twists `t,v_x,v_y,omega` read from a CSV file (as `cmd_vel`
    /// carries them), held between samples and integrated into a pose reference.
    Twist {
        /// The CSV file, resolved against the scenario file's directory.
        file: PathBuf,
        /// The integrated reference (shared: scenarios are cloned by the tuner).
        twist: Arc<TwistTrajectory>,
    },
}

impl TrajectorySpec {
    /// The value of `trajectory.kind` this was built from.
    pub fn kind(&self) -> &'static str {
        match self {
            TrajectorySpec::Circle(_) => "circle",
            TrajectorySpec::Infinity(_) => "infinity",
            TrajectorySpec::Lissajous(_) => "lissajous",
            TrajectorySpec::Line(_) => "line",
            TrajectorySpec::Polyline(_) => "polyline",
            TrajectorySpec::Waypoints { .. } => "waypoints",
            TrajectorySpec::Twist { .. } => "twist",
        }
    }

    /// The trajectory to track.
    pub fn trajectory(&self) -> &dyn Trajectory {
        match self {
            TrajectorySpec::Circle(circle) => circle,
            TrajectorySpec::Infinity(curve) | TrajectorySpec::Lissajous(curve) => curve,
            TrajectorySpec::Line(line) => line,
            TrajectorySpec::Polyline(path) => path,
            TrajectorySpec::Waypoints { spline, .. } => spline.as_ref(),
            TrajectorySpec::Twist { twist, .. } => twist.as_ref(),
        }
    }
}

/// The keys each kind accepts besides `kind` and `heading`.
fn kind_keys(kind: &str) -> &'static [&'static str] {
    match kind {
        "circle" => &["center", "radius", "angular_rate", "phase"],
        "infinity" | "lissajous" => &["center", "amplitude", "rate", "phase"],
        "line" => &["start", "velocity"],
        "waypoints" => &["file", "ends"],
        "twist" => &["file", "start"],
        "polyline" => &[
            "points",
            "max_speed",
            "max_acceleration",
            "max_turn_rate",
            "max_turn_acceleration",
        ],
        _ => &[],
    }
}

/// Every kind-specific key of the raw table with whether the file gives it, in a fixed order
/// (so the first offending key reported does not depend on anything but the file).
fn given_keys(raw: &RawTrajectory) -> [(&'static str, bool); 15] {
    [
        ("center", raw.center.is_some()),
        ("radius", raw.radius.is_some()),
        ("angular_rate", raw.angular_rate.is_some()),
        ("phase", raw.phase.is_some()),
        ("amplitude", raw.amplitude.is_some()),
        ("rate", raw.rate.is_some()),
        ("start", raw.start.is_some()),
        ("velocity", raw.velocity.is_some()),
        ("file", raw.file.is_some()),
        ("ends", raw.ends.is_some()),
        ("points", raw.points.is_some()),
        ("max_speed", raw.max_speed.is_some()),
        ("max_acceleration", raw.max_acceleration.is_some()),
        ("max_turn_rate", raw.max_turn_rate.is_some()),
        ("max_turn_acceleration", raw.max_turn_acceleration.is_some()),
    ]
}

/// Validates `[trajectory]` and builds the trajectory. `base_dir` resolves `file`.
pub(crate) fn build(
    raw: &RawTrajectory,
    check: Checker<'_>,
    base_dir: &Path,
) -> Result<TrajectorySpec, ScenarioError> {
    let kind = raw.kind.as_deref().unwrap_or("circle");
    if !TRAJECTORY_KINDS.contains(&kind) {
        return Err(check.invalid(
            "trajectory.kind",
            format!("{kind:?}"),
            format!("one of {}", quoted_list(&TRAJECTORY_KINDS)),
        ));
    }
    let accepted = kind_keys(kind);
    if let Some((key, _)) = given_keys(raw)
        .into_iter()
        .find(|&(key, given)| given && !accepted.contains(&key))
    {
        return Err(ScenarioError::KeyNotForKind {
            file: check.file.to_owned(),
            key: format!("trajectory.{key}"),
            table: "trajectory",
            kind: kind.to_owned(),
            accepted: ["kind", "heading"]
                .iter()
                .chain(accepted)
                .copied()
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    let heading = heading(raw.heading.as_ref(), check)?;
    let map = |e: TrajectoryError| trajectory_error(check, e);
    let spec = match kind {
        "circle" => {
            let paper = Circle::paper();
            let center = check.array_or(
                "trajectory.center",
                raw.center.as_deref(),
                paper.center,
                Range::Finite,
            )?;
            let radius = check.number_or(
                "trajectory.radius",
                raw.radius,
                paper.radius,
                Range::Positive,
            )?;
            let rate = check.number_or(
                "trajectory.angular_rate",
                raw.angular_rate,
                paper.angular_rate,
                Range::Finite,
            )?;
            if rate == 0.0 {
                return Err(check.invalid(
                    "trajectory.angular_rate",
                    "0.0",
                    "a finite, non-zero number (rad/s; negative runs clockwise)",
                ));
            }
            let phase = match &raw.phase {
                Some(value) => check.value_number("trajectory.phase", value, Range::Angle)?,
                None => paper.phase,
            };
            TrajectorySpec::Circle(Circle::new(center, radius, rate, phase, heading).map_err(map)?)
        }
        "infinity" | "lissajous" => {
            let paper = Lissajous::paper_infinity();
            let defaults = (kind == "infinity").then_some(&paper);
            let amplitude = match (&raw.amplitude, defaults) {
                (Some(v), _) => check.array("trajectory.amplitude", v, Range::Positive)?,
                (None, Some(p)) => p.amplitude,
                (None, None) => {
                    return Err(check.missing(
                        "trajectory.amplitude",
                        "an array of 2 numbers (A_x, A_y), m",
                    ));
                }
            };
            let rate = match (&raw.rate, defaults) {
                (Some(v), _) => check.array("trajectory.rate", v, Range::Positive)?,
                (None, Some(p)) => p.rate,
                (None, None) => {
                    return Err(check.missing(
                        "trajectory.rate",
                        "an array of 2 numbers (omega_x, omega_y), rad/s",
                    ));
                }
            };
            let center = check.array_or(
                "trajectory.center",
                raw.center.as_deref(),
                paper.center,
                Range::Finite,
            )?;
            let phase = match &raw.phase {
                Some(value) => check.value_array("trajectory.phase", value, Range::Angle)?,
                None if kind == "infinity" => paper.phase,
                None => [0.0, 0.0],
            };
            let curve = Lissajous::new(center, amplitude, rate, phase, heading).map_err(map)?;
            if kind == "infinity" {
                TrajectorySpec::Infinity(curve)
            } else {
                TrajectorySpec::Lissajous(curve)
            }
        }
        "line" => {
            let start = check.array_or(
                "trajectory.start",
                raw.start.as_deref(),
                [0.0, 0.0],
                Range::Finite,
            )?;
            let Some(velocity) = &raw.velocity else {
                return Err(check.missing(
                    "trajectory.velocity",
                    "an array of 2 numbers (v_x, v_y), m/s",
                ));
            };
            let velocity = check.array("trajectory.velocity", velocity, Range::Finite)?;
            TrajectorySpec::Line(Line::new(start, velocity, heading).map_err(map)?)
        }
        "twist" => {
            let Some(file) = &raw.file else {
                return Err(check.missing(
                    "trajectory.file",
                    "the path of a twist CSV file (t,v_x,v_y,omega), relative to the scenario \
                     file",
                ));
            };
            let start = check.array_or(
                "trajectory.start",
                raw.start.as_deref(),
                [0.0, 0.0],
                Range::Finite,
            )?;
            // The heading is integrated from the twists; `heading` gives its initial value.
            let theta = match (&raw.heading, heading) {
                (None, _) => 0.0,
                (Some(_), Heading::Fixed(angle)) => angle,
                (Some(_), Heading::Tangent) => {
                    return Err(check.invalid(
                        "trajectory.heading",
                        "\"tangent\"",
                        "the initial heading in rad (a finite number; a twist trajectory \
                         integrates its heading from omega)",
                    ));
                }
            };
            let csv = CsvFile::read(check, base_dir, file, "twist")?;
            let twist = TwistTrajectory::from_csv_str(&csv.text, [start[0], start[1], theta])
                .map_err(|e| csv.error(e.to_string()))?;
            TrajectorySpec::Twist {
                file: csv.path,
                twist: Arc::new(twist),
            }
        }
        "polyline" => TrajectorySpec::Polyline(polyline::build(raw, heading, check)?),
        // "waypoints", the last of the kinds checked above.
        _ => waypoints::build(raw, heading, check, base_dir)?,
    };
    Ok(spec)
}

/// The CSV file named by `trajectory.file`, read, and the file's name for its errors.
pub(super) struct CsvFile<'a> {
    /// The file, resolved against the scenario file's directory.
    pub(super) path: PathBuf,
    /// Its text.
    pub(super) text: String,
    check: Checker<'a>,
}

impl<'a> CsvFile<'a> {
    /// Reads `file` (relative to `base_dir`); `what` names the kind of file in the message of
    /// a failed read ("waypoint", "twist"). Read here rather than by the trajectory crate's
    /// `from_csv_path`, so that the CSV's path is named once (by [`CsvFile::error`]).
    pub(super) fn read(
        check: Checker<'a>,
        base_dir: &Path,
        file: &str,
        what: &str,
    ) -> Result<Self, ScenarioError> {
        let path = base_dir.join(file);
        let text = crate::source_text::read_file(&path).map_err(|e| ScenarioError::Waypoints {
            file: check.file.to_owned(),
            csv: path.display().to_string(),
            message: format!("cannot read the {what} file: {e}"),
        })?;
        Ok(Self { path, text, check })
    }

    /// An error about this file's content.
    pub(super) fn error(&self, message: String) -> ScenarioError {
        ScenarioError::Waypoints {
            file: self.check.file.to_owned(),
            csv: self.path.display().to_string(),
            message,
        }
    }
}

/// `heading`: "tangent" (the default) or a fixed angle in rad.
fn heading(value: Option<&toml::Value>, check: Checker<'_>) -> Result<Heading, ScenarioError> {
    const EXPECTED: &str = "\"tangent\" or a fixed angle in rad (a finite number)";
    match value {
        None => Ok(Heading::Tangent),
        Some(toml::Value::String(s)) if s == "tangent" => Ok(Heading::Tangent),
        Some(value @ (toml::Value::Float(_) | toml::Value::Integer(_))) => {
            let angle = check
                .value_number("trajectory.heading", value, Range::Finite)
                .map_err(|_| check.invalid("trajectory.heading", value.to_string(), EXPECTED))?;
            Ok(Heading::Fixed(angle))
        }
        Some(other) => Err(check.invalid("trajectory.heading", other.to_string(), EXPECTED)),
    }
}

/// A constructor's rejection (the values passed the range checks above, so this is a
/// combination the trajectory crate refuses, such as a tangent heading on a path that stops).
pub(super) fn trajectory_error(check: Checker<'_>, error: TrajectoryError) -> ScenarioError {
    match &error {
        TrajectoryError::InvalidParameter {
            name,
            value,
            expected,
        } => {
            // The crate names components `center.x`, `rate.y`, ...; the file has arrays.
            let key = match name.split_once('.') {
                Some((_, _)) if name.starts_with("heading") => "heading".to_owned(),
                Some((array, "x")) => format!("{array}[0]"),
                Some((array, "y")) => format!("{array}[1]"),
                _ if name.starts_with("heading") => "heading".to_owned(),
                _ => (*name).to_owned(),
            };
            check.invalid(
                &format!("trajectory.{key}"),
                super::check::toml_number(*value),
                *expected,
            )
        }
        TrajectoryError::TangentUndefined { .. } => check.invalid(
            "trajectory.heading",
            "\"tangent\"",
            format!("a fixed angle in rad for this path: {error}"),
        ),
        other => check.invalid(
            "trajectory.kind",
            "(this table)",
            format!("a trajectory that can be built: {other}"),
        ),
    }
}

/// `"a", "b", "c"` for messages.
pub(crate) fn quoted_list(items: &[&str]) -> String {
    items
        .iter()
        .map(|s| format!("\"{s}\""))
        .collect::<Vec<_>>()
        .join(", ")
}
