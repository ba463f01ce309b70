//! Reading timed waypoints from CSV text.
//!
//! Format: a header line `t,x,y` (exactly these names, in this order; spaces around them are
//! allowed), then one row `t,x,y` per waypoint (s, m, m). Blank lines and lines whose first
//! non-blank character is `#` are ignored anywhere. Every value must be a finite decimal
//! number, and times must increase strictly.

use std::path::Path;

use super::Waypoint;
use crate::TrajectoryError;

const COLUMNS: [&str; 3] = ["t", "x", "y"];

/// Parses waypoint CSV `text`; `path` only labels the errors.
pub(crate) fn parse(text: &str, path: Option<&Path>) -> Result<Vec<Waypoint>, TrajectoryError> {
    let table = crate::table::parse(text, path, COLUMNS)?;
    let points: Vec<Waypoint> = table
        .rows
        .iter()
        .map(|&(_, [t, x, y])| Waypoint { t, x, y })
        .collect();
    if points.len() < 2 {
        return Err(TrajectoryError::Csv {
            path: path.map(Path::to_path_buf),
            line: table.last_line,
            message: format!(
                "found {} waypoint row(s), at least 2 are needed",
                points.len()
            ),
        });
    }
    Ok(points)
}
