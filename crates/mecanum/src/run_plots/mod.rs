//! The figures of one run, written by `mecanum simulate --plot` (see `docs/interfaces.md`):
//! `path.svg` (desired and actual path with the robot's outline at regular intervals, equal
//! axis scales), `errors.svg` (position and heading errors against time, linear and
//! logarithmic) and `wheels.svg` (wheel speeds and torques against time, with the actuator's
//! limits when the scenario has them). Drawn with the shared [`crate::figure`] pieces;
//! deterministic: the same run gives the same bytes.

mod errors;
mod figure_rows;
mod path;
mod wheels;

pub use errors::SETTLING_THRESHOLD;
pub use figure_rows::{FigureRows, MAX_FIGURE_ROWS};

use mecanum_sim::LogRow;

use crate::scenario::Scenario;

/// The largest magnitude a figure draws: positions, errors, wheel speeds and torques beyond
/// it (a trajectory centred at 1e308 m, say) cannot be told apart on an axis in f64 (their
/// spans round to nothing), so the figures are refused with a message instead.
pub const MAX_PLOTTED_MAGNITUDE: f64 = 1e12;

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
    check_drawable(log)?;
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

/// Refuses a log with a value the figures cannot draw (beyond [`MAX_PLOTTED_MAGNITUDE`], or
/// not finite), naming the quantity, its value and the time.
fn check_drawable(log: &[LogRow]) -> Result<(), String> {
    for row in log {
        let quantities = [
            ("x", row.state.q.x),
            ("y", row.state.q.y),
            ("desired x", row.reference.pose.x),
            ("desired y", row.reference.pose.y),
            ("error x", row.error.x),
            ("error y", row.error.y),
            ("error theta", row.error.z),
        ]
        .into_iter()
        .chain(row.wheel_speeds.iter().map(|&w| ("a wheel speed", w)))
        .chain(row.torques.iter().map(|&t| ("a wheel torque", t)));
        for (name, value) in quantities {
            if value.is_nan() || value.abs() > MAX_PLOTTED_MAGNITUDE {
                return Err(format!(
                    "cannot draw the run's figures: {name} = {value:e} at t = {} s; the figures \
                     draw values up to {MAX_PLOTTED_MAGNITUDE:e} in magnitude (run without \
                     --plot for the log and the summary)",
                    row.t
                ));
            }
        }
    }
    Ok(())
}
