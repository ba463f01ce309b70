//! `wheels.svg`: the four wheel speeds and torques against time, with the actuator's limits
//! dashed when the scenario has an `[actuator]` table (the torque limit, and the tighter of
//! `max_wheel_speed` and the free speed of a DC-motor torque–speed line).

use mecanum_sim::LogRow;

use crate::figure::{Limit, TimePanel, render_svg, thinned, time_panel};
use crate::scenario::Scenario;

/// Size of the figure, nominal pixels.
const SIZE: (u32, u32) = (800, 560);

/// The SVG text of `wheels.svg`. `log` is not empty.
pub(super) fn wheels_svg(scenario: &Scenario, log: &[LogRow]) -> Result<String, String> {
    let rows = thinned(log);
    let name = &scenario.name();
    let actuator = scenario.simulation().actuator;
    let torque_limit = actuator.and_then(|a| a.max_torque).map(|max_torque| Limit {
        label: format!("±max_torque = {max_torque} N m"),
        level: max_torque,
    });
    // One dashed bound per panel: the tighter of the speed cap and the motor's free speed
    // (the wheel cannot pass either), named by its key.
    let speed_limit = actuator
        .and_then(|a| {
            let bounds = [
                a.max_wheel_speed.map(|level| ("max_wheel_speed", level)),
                a.torque_speed.map(|line| ("free_speed", line.free_speed)),
            ];
            bounds
                .into_iter()
                .flatten()
                .min_by(|a, b| a.1.total_cmp(&b.1))
        })
        .map(|(key, level)| Limit {
            label: format!("±{key} = {level} rad/s"),
            level,
        });
    render_svg(SIZE, |root| {
        let (upper, lower) = root.split_vertically(root.dim_in_pixel().1 / 2);
        time_panel(
            &upper,
            &rows,
            TimePanel {
                title: &format!("{name}: wheel speeds"),
                y_desc: "φ̇ (rad/s)",
                series: &[
                    ("φ̇1 front-left", &|r: &LogRow| r.wheel_speeds[0]),
                    ("φ̇2 front-right", &|r: &LogRow| r.wheel_speeds[1]),
                    ("φ̇3 rear-left", &|r: &LogRow| r.wheel_speeds[2]),
                    ("φ̇4 rear-right", &|r: &LogRow| r.wheel_speeds[3]),
                ],
                y_range: None,
                limit: speed_limit.as_ref(),
            },
        )?;
        time_panel(
            &lower,
            &rows,
            TimePanel {
                title: &format!("{name}: wheel torques (after the actuator's limits)"),
                y_desc: "τ (N m)",
                series: &[
                    ("τ1 front-left", &|r: &LogRow| r.torques[0]),
                    ("τ2 front-right", &|r: &LogRow| r.torques[1]),
                    ("τ3 rear-left", &|r: &LogRow| r.torques[2]),
                    ("τ4 rear-right", &|r: &LogRow| r.torques[3]),
                ],
                y_range: None,
                limit: torque_limit.as_ref(),
            },
        )
    })
}
