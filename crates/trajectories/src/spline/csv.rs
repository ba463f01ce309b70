//! Reading timed waypoints from CSV text.
//!
//! Format: a header line `t,x,y` or `t,x,y,theta` (exactly these names, in this order; spaces
//! around them are allowed), then one row per waypoint (s, m, m, and rad for `theta`). Blank
//! lines and lines whose first non-blank character is `#` are ignored anywhere. Every value
//! must be a finite decimal number, and times must increase strictly.

use std::path::Path;

use super::Waypoint;
use crate::TrajectoryError;
use crate::table::{self, Table};

const COLUMNS: [&str; 3] = ["t", "x", "y"];
const COLUMNS_WITH_HEADING: [&str; 4] = ["t", "x", "y", "theta"];

/// The rows of a waypoint CSV.
#[derive(Debug, Clone, PartialEq)]
pub struct WaypointRows {
    /// The waypoints, in the file's order.
    pub points: Vec<Waypoint>,
    /// The `theta` column (rad, one per waypoint, as written: not yet unwrapped), when the
    /// file has one.
    pub theta: Option<Vec<f64>>,
}

/// Parses waypoint CSV `text`; `path` only labels the errors.
pub(crate) fn parse(text: &str, path: Option<&Path>) -> Result<WaypointRows, TrajectoryError> {
    let error = |line: usize, message: String| TrajectoryError::Csv {
        path: path.map(Path::to_path_buf),
        line,
        message,
    };
    let header = table::content_lines(text).next();
    let names = header.map(|(_, found)| table::column_names(found));
    let (rows, last_line) = match (header, names) {
        (Some(_), Some(names)) if names == COLUMNS_WITH_HEADING => {
            let Table { rows, last_line } = table::parse(text, path, COLUMNS_WITH_HEADING)?;
            let points = rows
                .iter()
                .map(|&(_, [t, x, y, _])| Waypoint { t, x, y })
                .collect();
            let theta = rows.iter().map(|&(_, [.., theta])| theta).collect();
            (
                WaypointRows {
                    points,
                    theta: Some(theta),
                },
                last_line,
            )
        }
        (Some((line, found)), Some(names)) if names != COLUMNS => {
            return Err(error(
                line,
                format!("expected the header `t,x,y` or `t,x,y,theta`, found `{found}`"),
            ));
        }
        // The header `t,x,y`, or no content (reported by the table's parser).
        _ => {
            let Table { rows, last_line } = table::parse(text, path, COLUMNS)?;
            let points = rows
                .iter()
                .map(|&(_, [t, x, y])| Waypoint { t, x, y })
                .collect();
            (
                WaypointRows {
                    points,
                    theta: None,
                },
                last_line,
            )
        }
    };
    if rows.points.len() < 2 {
        return Err(error(
            last_line,
            format!(
                "found {} waypoint row(s), at least 2 are needed",
                rows.points.len()
            ),
        ));
    }
    Ok(rows)
}
