//! The crate's error type.

use std::path::PathBuf;

/// Everything that can go wrong when a trajectory is built.
///
/// Evaluating a validated trajectory ([`crate::Trajectory::reference`]) cannot fail; all checks
/// happen once, at construction.
#[derive(Debug, thiserror::Error)]
pub enum TrajectoryError {
    /// A numeric parameter is out of its domain (non-finite, zero, negative, ...).
    #[error("invalid parameter `{name}` = {value}: expected {expected}")]
    InvalidParameter {
        /// The parameter's name, as spelled in the constructor or struct field.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What would have been accepted.
        expected: &'static str,
    },
    /// A waypoint coordinate or time is NaN or infinite.
    #[error("waypoint {index}: `{field}` = {value} is not a finite number")]
    NonFiniteWaypoint {
        /// Zero-based index of the waypoint.
        index: usize,
        /// `"t"`, `"x"` or `"y"`.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// Fewer waypoints than a spline needs.
    #[error("found {found} waypoint(s), at least {needed} are needed")]
    TooFewWaypoints {
        /// How many waypoints were given.
        found: usize,
        /// How many are needed (2).
        needed: usize,
    },
    /// A polyline's point is not finite, or repeats the previous point (a segment of zero
    /// length has no direction).
    #[error("point {index} = [{x}, {y}]: expected {expected}")]
    InvalidPoint {
        /// Zero-based index of the point.
        index: usize,
        /// Its x, m.
        x: f64,
        /// Its y, m.
        y: f64,
        /// What would have been accepted.
        expected: &'static str,
    },
    /// A polyline needs at least two points.
    #[error("found {found} point(s), a polyline needs at least 2")]
    TooFewPoints {
        /// How many points were given.
        found: usize,
    },
    /// The rows of a waypoint heading column do not match the waypoints.
    #[error("found {found} heading(s) for {waypoints} waypoints, expected one per waypoint")]
    HeadingCount {
        /// How many headings were given.
        found: usize,
        /// How many waypoints there are.
        waypoints: usize,
    },
    /// Waypoint times must increase strictly.
    #[error(
        "waypoint {index}: time {time} s is not greater than the previous time {previous} s \
         (times must increase strictly)"
    )]
    TimesNotIncreasing {
        /// Zero-based index of the offending waypoint.
        index: usize,
        /// Time of waypoint `index - 1`, s.
        previous: f64,
        /// Time of waypoint `index`, s.
        time: f64,
    },
    /// A malformed waypoint CSV text or file.
    #[error("{}line {line}: {message}", path_prefix(path.as_ref()))]
    Csv {
        /// The file, when the text was read from one.
        path: Option<PathBuf>,
        /// One-based line number of the fault.
        line: usize,
        /// What was found and what was expected.
        message: String,
    },
    /// A waypoint file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// A CSV file is larger than [`crate::MAX_CSV_BYTES`].
    #[error("{} is larger than {limit} bytes, the largest CSV file accepted", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The bound, bytes.
        limit: u64,
    },
    /// [`crate::Heading::Tangent`] was asked for a path that stops (zero speed) on its way, where
    /// the direction of motion, and so the tangent heading, is undefined.
    #[error(
        "the path stops at t = {time} s ({detail}): the tangent heading is undefined there; \
         use a fixed heading or change the path"
    )]
    TangentUndefined {
        /// Time of the stop, s.
        time: f64,
        /// Which condition detected it.
        detail: &'static str,
    },
}

fn path_prefix(path: Option<&PathBuf>) -> String {
    path.map(|p| format!("{} ", p.display()))
        .unwrap_or_default()
}

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, TrajectoryError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(TrajectoryError::InvalidParameter {
            name,
            value,
            expected: "a finite number",
        })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, TrajectoryError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(TrajectoryError::InvalidParameter {
            name,
            value,
            expected: "a finite number > 0",
        })
    }
}

/// Checks that `value` is finite and not zero.
pub(crate) fn nonzero(name: &'static str, value: f64) -> Result<f64, TrajectoryError> {
    if value.is_finite() && value != 0.0 {
        Ok(value)
    } else {
        Err(TrajectoryError::InvalidParameter {
            name,
            value,
            expected: "a finite, non-zero number",
        })
    }
}
