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
use nalgebra::Vector3;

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
    run_figures_with_estimates(scenario, log, None)
}

/// [`run_figures`] of a run with `[sensors]`: `estimates` holds the pose estimate of each row
/// of `log` (the same length), drawn as its own path in `path.svg` and as a fourth panel of
/// `errors.svg`, the estimation error estimate − truth. `None`: the figures of
/// [`run_figures`], the same bytes.
///
/// # Errors
/// As [`run_figures`]; also when `estimates` and `log` differ in length.
pub fn run_figures_with_estimates(
    scenario: &Scenario,
    log: &[LogRow],
    estimates: Option<&[Vector3<f64>]>,
) -> Result<Vec<(&'static str, String)>, String> {
    if estimates.is_some_and(|e| e.len() != log.len()) {
        return Err("cannot draw the run's figures: one estimate per row expected".to_owned());
    }
    // The estimate as a log of its own (the same times, so thinned alike): its state the
    // estimate, its error the estimation error estimate − truth.
    let estimated: Option<Vec<LogRow>> = estimates.map(|estimates| {
        log.iter()
            .zip(estimates)
            .map(|(row, estimate)| {
                let mut error = estimate - row.state.q;
                error.z = mecanum_sim::wrap_angle(error.z);
                let mut state = row.state;
                state.q = *estimate;
                LogRow {
                    state,
                    error,
                    ..*row
                }
            })
            .collect()
    });
    if log.is_empty() {
        return Err("cannot draw the run's figures: the log is empty".to_owned());
    }
    check_drawable(log)?;
    if let Some(estimated) = &estimated {
        check_drawable(estimated)?;
    }
    let estimated = estimated.as_deref();
    let named = |file: &'static str, svg: Result<String, String>| {
        svg.map(|svg| (file, svg))
            .map_err(|e| format!("cannot draw {file}: {e}"))
    };
    Ok(vec![
        named(FIGURE_FILES[0], path::path_svg(scenario, log, estimated))?,
        named(
            FIGURE_FILES[1],
            errors::errors_svg(scenario, log, estimated),
        )?,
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
