//! `errors.svg`: the position errors e_x, e_y and the heading error e_θ against time, and
//! their magnitudes on a logarithmic axis (the settled errors are orders of magnitude below
//! the start-up transient).

use mecanum_sim::LogRow;

use crate::figure::{Limit, TimePanel, log_label, log_time_panel, render_svg, thinned, time_panel};
use crate::scenario::Scenario;

/// Size of the figure, nominal pixels.
const SIZE: (u32, u32) = (800, 780);

/// Smallest |e| drawn on the logarithmic panel: round-off of a double-precision pose.
const LOG_FLOOR: f64 = 1e-12;

/// The settling threshold, m for e_x and e_y, rad for e_θ, drawn on the logarithmic panel:
/// the paper's "less than 10⁻³ m" (section 4, last paragraph), its own yardstick of a small
/// tracking error. The reproduction's settling times are the last time an error exceeds it.
pub const SETTLING_THRESHOLD: f64 = 1e-3;

/// The SVG text of `errors.svg`. `log` is not empty.
pub(super) fn errors_svg(
    scenario: &Scenario,
    log: &[LogRow],
    estimated: Option<&[LogRow]>,
) -> Result<String, String> {
    let rows = thinned(log);
    let estimation_rows = estimated.map(thinned);
    let name = &scenario.name();
    let threshold = Limit {
        label: format!("settling threshold {}", log_label(&SETTLING_THRESHOLD)),
        level: SETTLING_THRESHOLD,
    };
    let size = if estimated.is_some() {
        (SIZE.0, SIZE.1 + SIZE.1 / 3)
    } else {
        SIZE
    };
    render_svg(size, |root| {
        let panels = root.split_evenly((if estimated.is_some() { 4 } else { 3 }, 1));
        if let Some(estimation_rows) = &estimation_rows {
            time_panel(
                &panels[3],
                estimation_rows,
                TimePanel {
                    title: &format!("{name}: estimation error (estimate − truth)"),
                    y_desc: "m, rad",
                    series: &[
                        ("x̂ − x (m)", &|r: &LogRow| r.error[0]),
                        ("ŷ − y (m)", &|r: &LogRow| r.error[1]),
                        ("θ̂ − θ (rad)", &|r: &LogRow| r.error[2]),
                    ],
                    y_range: None,
                    limit: None,
                },
            )?;
        }
        time_panel(
            &panels[0],
            &rows,
            TimePanel {
                title: &format!("{name}: position errors e = q_d − q"),
                y_desc: "e (m)",
                series: &[
                    ("e_x (m)", &|r: &LogRow| r.error[0]),
                    ("e_y (m)", &|r: &LogRow| r.error[1]),
                ],
                y_range: None,
                limit: None,
            },
        )?;
        time_panel(
            &panels[1],
            &rows,
            TimePanel {
                title: &format!("{name}: heading error"),
                y_desc: "e_θ (rad)",
                series: &[("e_θ (rad)", &|r: &LogRow| r.error[2])],
                y_range: None,
                limit: None,
            },
        )?;
        log_time_panel(
            &panels[2],
            &rows,
            "the same, |e| on a logarithmic axis",
            "|e| (m, rad)",
            &[
                ("|e_x| (m)", &|r: &LogRow| r.error[0]),
                ("|e_y| (m)", &|r: &LogRow| r.error[1]),
                ("|e_θ| (rad)", &|r: &LogRow| r.error[2]),
            ],
            LOG_FLOOR,
            Some(&threshold),
        )
    })
}
