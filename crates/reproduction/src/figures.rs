//! The figures, as SVG (plotters): for each trajectory the counterparts of the paper's
//! figures 3–6 (path, errors, velocities, wheel torques), and the tuners' convergence.
//! Drawn with the shared pieces of `mecanum::figure` (4× drawing resolution, legends above
//! the data, decade-labelled log axes, equal scales for paths). Output is deterministic: the
//! same logs give the same bytes.

use std::path::Path;

use anyhow::{Result, anyhow};
use mecanum::figure::{
    Area, ChartLayout, LegendEntry, LegendMark, Limit, PALETTE, PathPanel, PlanePath, Series,
    TimePanel, font, log_axis, log_label, log_time_panel, path_panel, px, render_svg, stroke,
    thinned, time_panel, with_legend,
};
use mecanum_sim::LogRow;
use plotters::prelude::*;

use crate::analysis::PAPER_TORQUE_BOUND;
use crate::runs::{Ablation, ClosedLoopRun, FixedRuns};
use crate::tracks::Track;
use crate::tuning::{TunedMethod, TunedSet};

/// Nominal size of the one-panel figures, px; the two-panel ones are taller.
const SIZE: (u32, u32) = (800, 500);
/// Nominal size of the two-panel figures (errors, torques, convergence), px.
const TALL: (u32, u32) = (800, 720);
/// Smallest |e| shown on the logarithmic panels (round-off floor).
const LOG_FLOOR: f64 = 1e-12;
/// The settling threshold drawn on the logarithmic error panels.
const SETTLING_THRESHOLD: f64 = 1e-3;

/// A written figure: file name and what it shows.
#[derive(Debug, Clone)]
pub(crate) struct Figure {
    /// File name in the output directory.
    pub(crate) file: String,
    /// Caption.
    pub(crate) caption: String,
}

/// Desired and actual paths in the plane (figures 3a, 5a), to equal scales.
fn path_figure(
    area: &Area<'_>,
    title: &str,
    rows: &[&LogRow],
    saturated: Option<&[&LogRow]>,
) -> Result<(), String> {
    let actual = |label: &str, color, rows: &[&LogRow]| PlanePath {
        label: label.to_owned(),
        color,
        width: 1.2,
        points: rows.iter().map(|r| (r.state.q[0], r.state.q[1])).collect(),
    };
    let mut paths = vec![
        PlanePath {
            label: "desired".to_owned(),
            color: BLACK,
            width: 2.5,
            points: rows
                .iter()
                .map(|r| (r.reference.pose[0], r.reference.pose[1]))
                .collect(),
        },
        actual("actual, paper's Q/R", PALETTE[0], rows),
    ];
    if let Some(sat) = saturated {
        paths.push(actual("actual, tuned under ±1.5 N m", PALETTE[3], sat));
    }
    let panel = PathPanel {
        title: title.to_owned(),
        paths,
        outlines: None,
        start: rows
            .first()
            .map(|r| ((r.state.q[0], r.state.q[1]), PALETTE[0])),
    };
    path_panel(area, &panel)
}

/// Renders a figure of `size` nominal pixels and writes it atomically.
fn write_svg(
    out: &Path,
    file: &str,
    size: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> Result<(), String>,
) -> Result<()> {
    let svg = render_svg(size, draw).map_err(|e| anyhow!("drawing {file}: {e}"))?;
    mecanum_output::write_atomically(&out.join(file), svg.as_bytes())?;
    Ok(())
}

/// The four figures of one trajectory.
fn track_figures(
    out: &Path,
    track: Track,
    log: &[LogRow],
    saturated_log: Option<&[LogRow]>,
    figures: &mut Vec<Figure>,
) -> Result<()> {
    let rows = thinned(log);
    let saturated_rows = saturated_log.map(thinned);
    let name = track.title();
    let key = track.key();
    let file = format!("{key}-path.svg");
    write_svg(out, &file, SIZE, |root| {
        path_figure(
            root,
            &format!("{name}: desired and actual path (figures 3a/5a)"),
            &rows,
            saturated_rows.as_deref(),
        )
    })?;
    figures.push(Figure {
        file,
        caption: format!(
            "{name}: desired and actual path (paper's Q/R; ACO-tuned with torques saturated at ±1.5 N m)"
        ),
    });

    time_figures(out, key, &format!("{name}, paper's Q/R"), &rows, figures)?;
    if let Some(sat) = &saturated_rows {
        time_figures(
            out,
            &format!("{key}-tuned-saturated"),
            &format!("{name}, ACO-tuned under ±1.5 N m"),
            sat,
            figures,
        )?;
    }
    Ok(())
}

/// Errors, velocities and torques against time of one run: `{key}-errors.svg`,
/// `{key}-velocities.svg`, `{key}-torques.svg`; `name` heads the captions.
fn time_figures(
    out: &Path,
    key: &str,
    name: &str,
    rows: &[&LogRow],
    figures: &mut Vec<Figure>,
) -> Result<()> {
    errors_figure(out, key, name, rows, figures)?;
    other_time_figures(out, key, name, rows, figures)
}

/// `{key}-errors.svg`: e_x, e_y, e_θ against time, linear and logarithmic.
fn errors_figure(
    out: &Path,
    key: &str,
    name: &str,
    rows: &[&LogRow],
    figures: &mut Vec<Figure>,
) -> Result<()> {
    let file = format!("{key}-errors.svg");
    let threshold = Limit {
        label: format!("settling threshold {}", log_label(&SETTLING_THRESHOLD)),
        level: SETTLING_THRESHOLD,
    };
    write_svg(out, &file, TALL, |root| {
        let (upper, lower) = root.split_vertically(root.dim_in_pixel().1 / 2);
        time_panel(
            &upper,
            rows,
            TimePanel {
                title: &format!("{name}: tracking errors e = q_d − q (figures 3b/5b)"),
                y_desc: "e (m, rad)",
                series: &[
                    ("e_x (m)", &|r: &LogRow| r.error[0]),
                    ("e_y (m)", &|r: &LogRow| r.error[1]),
                    ("e_θ (rad)", &|r: &LogRow| r.error[2]),
                ],
                y_range: None,
                limit: None,
            },
        )?;
        log_time_panel(
            &lower,
            rows,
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
    })?;
    figures.push(Figure {
        file,
        caption: format!("{name}: tracking errors, linear and logarithmic"),
    });
    Ok(())
}

/// `{key}-velocities.svg` and `{key}-torques.svg`.
fn other_time_figures(
    out: &Path,
    key: &str,
    name: &str,
    rows: &[&LogRow],
    figures: &mut Vec<Figure>,
) -> Result<()> {
    let file = format!("{key}-velocities.svg");
    write_svg(out, &file, SIZE, |root| {
        time_panel(
            root,
            rows,
            TimePanel {
                title: &format!("{name}: global velocities (figures 4a/6a)"),
                y_desc: "velocity (m/s, rad/s)",
                series: &[
                    ("ẋ (m/s)", &|r: &LogRow| r.state.q_dot[0]),
                    ("ẏ (m/s)", &|r: &LogRow| r.state.q_dot[1]),
                    ("θ̇ (rad/s)", &|r: &LogRow| r.state.q_dot[2]),
                ],
                y_range: None,
                limit: None,
            },
        )
    })?;
    figures.push(Figure {
        file,
        caption: format!("{name}: global velocities ẋ, ẏ, θ̇"),
    });

    let file = format!("{key}-torques.svg");
    let torque_series: [Series<'_>; 4] = [
        ("τ1 (N m)", &|r: &LogRow| r.torques[0]),
        ("τ2 (N m)", &|r: &LogRow| r.torques[1]),
        ("τ3 (N m)", &|r: &LogRow| r.torques[2]),
        ("τ4 (N m)", &|r: &LogRow| r.torques[3]),
    ];
    let bound = Limit {
        label: "the paper's ±1.5 N m".to_owned(),
        level: PAPER_TORQUE_BOUND,
    };
    write_svg(out, &file, TALL, |root| {
        let (upper, lower) = root.split_vertically(root.dim_in_pixel().1 / 2);
        time_panel(
            &upper,
            rows,
            TimePanel {
                title: &format!("{name}: wheel torques (figures 4b/6b)"),
                y_desc: "τ (N m)",
                series: &torque_series,
                y_range: None,
                limit: Some(&bound),
            },
        )?;
        time_panel(
            &lower,
            rows,
            TimePanel {
                title: "the same, clipped to ±2 N m",
                y_desc: "τ (N m)",
                series: &torque_series,
                y_range: Some((-2.0, 2.0)),
                limit: Some(&bound),
            },
        )
    })?;
    figures.push(Figure {
        file,
        caption: format!("{name}: wheel torques τ1..τ4, full range and clipped"),
    });
    Ok(())
}

/// One panel of the convergence figure: best cost against evaluations for `methods` on a
/// logarithmic axis, with the paper's Q/R on the same cost as a dashed line.
fn convergence_panel(
    area: &Area<'_>,
    caption: &str,
    methods: &[(usize, &TunedMethod)],
    paper: Option<f64>,
) -> Result<(), String> {
    let costs = methods
        .iter()
        .flat_map(|(_, m)| m.history.iter().map(|h| h.1))
        .chain(paper)
        .filter(|c| c.is_finite() && *c > 0.0);
    let (lo, hi) = costs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
        (lo.min(c), hi.max(c))
    });
    let (lo, hi) = if lo.is_finite() {
        (lo / 1.3, hi * 1.3)
    } else {
        (1e-3, 1.0)
    };
    let max_evals = methods
        .iter()
        .flat_map(|(_, m)| m.history.last().map(|h| h.0))
        .max()
        .unwrap_or(1) as f64;
    let mut entries: Vec<LegendEntry> = methods
        .iter()
        .map(|(i, m)| LegendEntry::line(m.title, PALETTE[i % PALETTE.len()], 2.0))
        .collect();
    if paper.is_some() {
        entries.push(LegendEntry::new(
            "paper's Q/R (eqs. 35–36), same cost",
            BLACK,
            LegendMark::Dashed,
        ));
    }
    let body = with_legend(area, caption, &entries)?;
    let layout = ChartLayout::STANDARD;
    let max_labels = (layout.plot_size(&body).1 / f64::from(px(22))).max(2.0) as usize;
    let mut chart = layout
        .builder(&body)
        .build_cartesian_2d(0.0..max_evals, log_axis(lo, hi, max_labels))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("cost evaluations")
        .y_desc("best mean objective")
        .label_style(font(12.0))
        .axis_desc_style(font(13.0))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&log_label)
        .max_light_lines(2)
        .light_line_style(stroke(RGBColor(235, 235, 235), 0.5))
        .bold_line_style(stroke(RGBColor(205, 205, 205), 0.6))
        .draw()
        .map_err(|e| e.to_string())?;
    for (i, m) in methods {
        chart
            .draw_series(LineSeries::new(
                m.history
                    .iter()
                    .filter(|h| h.1.is_finite())
                    .map(|h| (h.0 as f64, h.1)),
                stroke(PALETTE[i % PALETTE.len()], 2.0),
            ))
            .map_err(|e| e.to_string())?;
    }
    if let Some(paper) = paper {
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, paper), (max_evals, paper)],
                px(6),
                px(4),
                stroke(BLACK, 1.2),
            ))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The tuners' best cost against evaluations: the unsaturated tuners above, the tuning with
/// saturated torques (a different cost) below.
fn convergence(out: &Path, tuned: &TunedSet, figures: &mut Vec<Figure>) -> Result<()> {
    let file = "convergence.svg".to_owned();
    let (free, saturated): (Vec<_>, Vec<_>) = tuned
        .methods
        .iter()
        .enumerate()
        .partition(|(_, m)| m.torque_limit.is_none());
    let paper = |set: &[(usize, &TunedMethod)]| set.first().and_then(|(_, m)| m.paper_objective);
    write_svg(out, &file, TALL, |root| {
        let (upper, lower) = root.split_vertically(root.dim_in_pixel().1 * 3 / 5);
        convergence_panel(
            &upper,
            "tuners: best objective (5 s horizon) against evaluations, same seed and budget",
            &free,
            paper(&free),
        )?;
        convergence_panel(
            &lower,
            "the paper's ACO with the torques saturated at ±1.5 N m",
            &saturated,
            paper(&saturated),
        )
    })?;
    figures.push(Figure {
        file,
        caption: "tuners' convergence: best objective against evaluations".to_owned(),
    });
    Ok(())
}

/// Writes every figure into `out`; returns them in report order.
pub(crate) fn write_all(
    out: &Path,
    fixed: &FixedRuns,
    tuned_runs: &[(String, ClosedLoopRun)],
    tuned: &TunedSet,
) -> Result<Vec<Figure>> {
    let mut figures = Vec::new();
    for track in Track::BOTH {
        let log = fixed
            .ablation(Ablation::Baseline, track)
            .and_then(|o| o.log.as_deref())
            .ok_or_else(|| anyhow!("no log of the baseline {} run", track.key()))?;
        let saturated = tuned_runs
            .iter()
            .find(|(method, o)| method == "graph-saturated" && o.track == track)
            .and_then(|(_, o)| o.log.as_deref());
        track_figures(out, track, log, saturated, &mut figures)?;
    }
    for track in Track::BOTH {
        if let Some(log) = fixed
            .ablation(Ablation::WithFeedforward, track)
            .and_then(|o| o.log.as_deref())
        {
            errors_figure(
                out,
                &format!("{}-feedforward", track.key()),
                &format!(
                    "{}, the paper's Q/R with our feed-forward (extension)",
                    track.title()
                ),
                &thinned(log),
                &mut figures,
            )?;
        }
    }
    convergence(out, tuned, &mut figures)?;
    Ok(figures)
}
