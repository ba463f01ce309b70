//! `kind = "waypoints"`: a spline through the timed waypoints of a CSV file, with its end
//! conditions (`ends`) and, when the file has a `theta` column, the headings it gives.

use std::path::Path;
use std::sync::Arc;

use mecanum_trajectories::{Heading, Spline, SplineEnds};

use super::super::ScenarioError;
use super::super::check::Checker;
use super::super::raw::RawTrajectory;
use super::{CsvFile, TrajectorySpec, quoted_list};

/// The accepted values of `trajectory.ends`.
const SPLINE_ENDS: [&str; 2] = ["natural", "rest"];

/// Builds the spline of `raw.file` (resolved against `base_dir`) with the heading rule
/// `heading`, unless the file has a `theta` column.
pub(super) fn build(
    raw: &RawTrajectory,
    heading: Heading,
    check: Checker<'_>,
    base_dir: &Path,
) -> Result<TrajectorySpec, ScenarioError> {
    let Some(file) = &raw.file else {
        return Err(check.missing(
            "trajectory.file",
            "the path of a waypoint CSV file (t,x,y or t,x,y,theta), relative to the scenario \
             file",
        ));
    };
    let ends = match raw.ends.as_deref() {
        None | Some("natural") => SplineEnds::Natural,
        Some("rest") => SplineEnds::rest(),
        Some(other) => {
            return Err(check.invalid(
                "trajectory.ends",
                format!("{other:?}"),
                format!(
                    "one of {} (natural: zero acceleration at the ends; rest: zero velocity)",
                    quoted_list(&SPLINE_ENDS)
                ),
            ));
        }
    };
    let csv = CsvFile::read(check, base_dir, file, "waypoint")?;
    let rows = Spline::parse_csv(&csv.text).map_err(|e| csv.error(e.to_string()))?;
    if rows.theta.is_some()
        && let Some(given) = &raw.heading
    {
        return Err(check.invalid(
            "trajectory.heading",
            given.to_string(),
            format!(
                "no heading: the waypoint file {} has a theta column, which the heading follows",
                csv.path.display()
            ),
        ));
    }
    let spline = Spline::from_rows(&rows, heading, ends).map_err(|e| csv.error(e.to_string()))?;
    Ok(TrajectorySpec::Waypoints {
        file: csv.path,
        spline: Arc::new(spline),
    })
}
