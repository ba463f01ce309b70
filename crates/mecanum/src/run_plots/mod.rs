//! The figures of one run, written by `mecanum simulate --plot` (see `docs/interfaces.md`):
//! `path.svg` (desired and actual path with the robot's outline at regular intervals, equal
//! axis scales), `errors.svg` (position and heading errors against time, linear and
//! logarithmic) and `wheels.svg` (wheel speeds and torques against time, with the actuator's
//! limits when the scenario has them). Drawn with the shared [`crate::figure`] pieces;
//! deterministic: the same run gives the same bytes.

mod errors;
mod path;
mod wheels;

use mecanum_sim::LogRow;

use crate::scenario::Scenario;

/// The file names, in the order [`run_figures`] returns them.
pub const FIGURE_FILES: [&str; 3] = ["path.svg", "errors.svg", "wheels.svg"];

/// The three figures of a run of `scenario` with the full log `log` (one row per integration
/// step, as [`mecanum_sim::Recording::FullLog`] records it): `(file name, SVG text)`.
///
/// # Errors
/// A message naming the figure when the log is empty or plotters fails.
pub fn run_figures(
    scenario: &Scenario,
    log: &[LogRow],
) -> Result<Vec<(&'static str, String)>, String> {
    if log.is_empty() {
        return Err("cannot draw the run's figures: the log is empty".to_owned());
    }
    let named = |file: &'static str, svg: Result<String, String>| {
        svg.map(|svg| (file, svg))
            .map_err(|e| format!("cannot draw {file}: {e}"))
    };
    Ok(vec![
        named(FIGURE_FILES[0], path::path_svg(scenario, log))?,
        named(FIGURE_FILES[1], errors::errors_svg(scenario, log))?,
        named(FIGURE_FILES[2], wheels::wheels_svg(scenario, log))?,
    ])
}
