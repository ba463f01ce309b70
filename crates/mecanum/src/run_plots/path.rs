//! `path.svg`: the desired and the actual path in the plane, to equal scales, with the
//! robot's outline (the rectangle of its half-length a and half-width b about the geometric
//! centre C, at the actual pose, with a line from C to its front) at regular intervals.

use mecanum_model::RobotParams;
use mecanum_sim::LogRow;
use plotters::prelude::*;

use crate::figure::{PALETTE, PathPanel, PlanePath, path_panel, render_svg, thinned};
use crate::scenario::Scenario;

/// Size of the figure, nominal pixels.
const SIZE: (u32, u32) = (800, 640);

/// Outlines drawn: at t = 0 and at the ends of this many equal intervals of the run.
const OUTLINE_INTERVALS: usize = 12;

/// The robot's outline at `pose` (x, y, θ of C): the corners (±a, ±b) of the body frame in
/// the plane, closed, then back to C through the middle of the front edge (the heading).
fn outline(robot: &RobotParams, pose: [f64; 3]) -> Vec<(f64, f64)> {
    let [x, y, theta] = pose;
    let (s, c) = theta.sin_cos();
    let at = |bx: f64, by: f64| (x + c * bx - s * by, y + s * bx + c * by);
    let (a, b) = (robot.half_length, robot.half_width);
    vec![
        at(a, 0.0),
        at(a, b),
        at(-a, b),
        at(-a, -b),
        at(a, -b),
        at(a, 0.0),
        at(0.0, 0.0),
    ]
}

/// The rows at which an outline is drawn: the first, the last and evenly between.
fn outline_rows(log: &[LogRow]) -> Vec<&LogRow> {
    let last = log.len().saturating_sub(1);
    let mut indices: Vec<usize> = (0..=OUTLINE_INTERVALS)
        .map(|k| (k * last + OUTLINE_INTERVALS / 2) / OUTLINE_INTERVALS)
        .collect();
    indices.dedup();
    indices.into_iter().filter_map(|i| log.get(i)).collect()
}

/// The SVG text of `path.svg`; with `estimated` (the estimate as a log), its path too.
pub(super) fn path_svg(
    scenario: &Scenario,
    log: &[LogRow],
    estimated: Option<&[LogRow]>,
) -> Result<String, String> {
    let rows = thinned(log);
    let robot = &scenario.robot();
    let outlines: Vec<_> = outline_rows(log)
        .into_iter()
        .map(|r| outline(robot, [r.state.q[0], r.state.q[1], r.state.q[2]]))
        .collect();
    let duration = log.last().map_or(0.0, |r| r.t);
    let actual = PALETTE[0];
    let mut panel = PathPanel {
        title: format!(
            "{}: desired and actual path ({} trajectory)",
            scenario.name(),
            scenario.trajectory().kind()
        ),
        paths: vec![
            PlanePath {
                label: "desired (q_d)".to_owned(),
                color: BLACK,
                width: 2.0,
                points: rows
                    .iter()
                    .map(|r| (r.reference.pose[0], r.reference.pose[1]))
                    .collect(),
            },
            PlanePath {
                label: "actual (q of C)".to_owned(),
                color: actual,
                width: 1.4,
                points: rows.iter().map(|r| (r.state.q[0], r.state.q[1])).collect(),
            },
        ],
        outlines: Some((
            format!(
                "robot ({} m × {} m, line to its front) every {:.3} s",
                2.0 * robot.half_length,
                2.0 * robot.half_width,
                duration / OUTLINE_INTERVALS as f64
            ),
            outlines,
        )),
        start: log.first().map(|r| ((r.state.q[0], r.state.q[1]), actual)),
    };
    if let Some(estimated) = estimated {
        panel.paths.push(PlanePath {
            label: "estimate (x̂, ŷ the controller read)".to_owned(),
            color: PALETTE[1],
            width: 1.0,
            points: thinned(estimated)
                .iter()
                .map(|r| (r.state.q[0], r.state.q[1]))
                .collect(),
        });
    }
    render_svg(SIZE, |root| path_panel(root, &panel))
}
