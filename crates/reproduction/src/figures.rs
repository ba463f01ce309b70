//! The figures, as SVG (plotters): for each trajectory the counterparts of the paper's
//! figures 3–6 (path, errors, velocities, wheel torques), and the tuners' convergence.
//! Output is deterministic: the same logs give the same bytes.

use std::path::Path;

use anyhow::{Result, anyhow};
use mecanum_sim::LogRow;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::analysis::PAPER_TORQUE_BOUND;
use crate::runs::{Ablation, FixedRuns, RunOutcome};
use crate::tracks::Track;
use crate::tuning::{TunedMethod, TunedSet};

/// Size of every figure, px.
const SIZE: (u32, u32) = (800, 500);
/// Smallest |e| shown on the logarithmic panels (round-off floor).
const LOG_FLOOR: f64 = 1e-12;
/// Rows kept in full at the start of a run (the start-up transient lasts milliseconds for the
/// torques); later rows are thinned to about [`MAX_POINTS`].
const FULL_RESOLUTION_UNTIL: f64 = 0.25;
/// Points per series after thinning.
const MAX_POINTS: usize = 2000;

const COLORS: [RGBColor; 4] = [
    RGBColor(214, 39, 40),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A labelled time series: the legend text and the value of a log row.
type Series<'a> = (&'a str, &'a dyn Fn(&LogRow) -> f64);

/// A written figure: file name and what it shows.
#[derive(Debug, Clone)]
pub(crate) struct Figure {
    /// File name in the output directory.
    pub(crate) file: String,
    /// Caption.
    pub(crate) caption: String,
}

fn plot_error<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing a figure: {e:?}")
}
/// The legend every figure uses: upper right, on a translucent white box with a frame.
fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
) -> Result<()> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(plot_error)
}

/// The rows that are drawn: all of the first [`FULL_RESOLUTION_UNTIL`] s, then every k-th
/// row, and the last row.
fn thinned(log: &[LogRow]) -> Vec<&LogRow> {
    let every = log.len().div_ceil(MAX_POINTS).max(1);
    let last = log.len().saturating_sub(1);
    log.iter()
        .enumerate()
        .filter(|(i, row)| row.t < FULL_RESOLUTION_UNTIL || i % every == 0 || *i == last)
        .map(|(_, row)| row)
        .collect()
}

/// min and max of `values`, widened by 5 % (and to a unit interval around a constant).
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 };
    (lo - pad, hi + pad)
}

/// Draws time series `(label, values)` on `area` against t.
fn time_series(
    area: &Area<'_>,
    caption: &str,
    y_desc: &str,
    rows: &[&LogRow],
    series: &[Series<'_>],
    y_range: Option<(f64, f64)>,
    bounds: Option<f64>,
) -> Result<()> {
    let t_end = rows.last().map_or(1.0, |r| r.t);
    let (lo, hi) = y_range
        .unwrap_or_else(|| range(series.iter().flat_map(|(_, f)| rows.iter().map(|r| f(r)))));
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..t_end, lo..hi)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(y_desc)
        .max_light_lines(2)
        .draw()
        .map_err(plot_error)?;
    for (i, (label, f)) in series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        chart
            .draw_series(LineSeries::new(
                rows.iter().map(|r| (r.t, f(r).clamp(lo, hi))),
                color.stroke_width(1),
            ))
            .map_err(plot_error)?
            .label(*label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    if let Some(b) = bounds {
        for level in [-b, b] {
            chart
                .draw_series(DashedLineSeries::new(
                    [(0.0, level), (t_end, level)],
                    6,
                    4,
                    BLACK.stroke_width(1),
                ))
                .map_err(plot_error)?;
        }
    }
    draw_legend(&mut chart)
}

/// |e| of each axis on a logarithmic axis, floored at [`LOG_FLOOR`].
fn log_errors(area: &Area<'_>, caption: &str, rows: &[&LogRow]) -> Result<()> {
    let t_end = rows.last().map_or(1.0, |r| r.t);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..t_end, (LOG_FLOOR..1.0).log_scale())
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc("|e| (m, rad)")
        .max_light_lines(2)
        .y_labels(12)
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(plot_error)?;
    for (axis, label) in ["|e_x| (m)", "|e_y| (m)", "|e_θ| (rad)"].iter().enumerate() {
        let color = COLORS[axis];
        chart
            .draw_series(LineSeries::new(
                rows.iter()
                    .map(|r| (r.t, r.error[axis].abs().clamp(LOG_FLOOR, 1.0))),
                color.stroke_width(1),
            ))
            .map_err(plot_error)?
            .label(*label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    chart
        .draw_series(DashedLineSeries::new(
            [(0.0, 1e-3), (t_end, 1e-3)],
            6,
            4,
            BLACK.stroke_width(1),
        ))
        .map_err(plot_error)?
        .label("settling threshold 1e-3")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK));
    draw_legend(&mut chart)
}

/// Desired and actual paths in the plane (figures 3a, 5a).
fn path_figure(
    area: &Area<'_>,
    title: &str,
    rows: &[&LogRow],
    saturated: Option<&[&LogRow]>,
) -> Result<()> {
    let all = || rows.iter().chain(saturated.unwrap_or(&[]));
    let xs = all().flat_map(|r| [r.reference.pose[0], r.state.q[0]]);
    let ys = all().flat_map(|r| [r.reference.pose[1], r.state.q[1]]);
    let (x0, x1) = range(xs);
    let (y0, y1) = range(ys);
    // Room on the right for the legend, clear of the path.
    let x1 = x1 + 0.45 * (x1 - x0);
    // Equal scales on both axes: widen the narrower range to the plot's aspect ratio.
    let (w, h) = (SIZE.0 as f64 - 90.0, SIZE.1 as f64 - 80.0);
    let scale = ((x1 - x0) / w).max((y1 - y0) / h);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (hx, hy) = (scale * w / 2.0, scale * h / 2.0);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(56)
        .build_cartesian_2d(cx - hx..cx + hx, cy - hy..cy + hy)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .max_light_lines(2)
        .draw()
        .map_err(plot_error)?;
    chart
        .draw_series(LineSeries::new(
            rows.iter()
                .map(|r| (r.reference.pose[0], r.reference.pose[1])),
            BLACK.stroke_width(3),
        ))
        .map_err(plot_error)?
        .label("desired")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(3)));
    let actual = COLORS[0];
    chart
        .draw_series(LineSeries::new(
            rows.iter().map(|r| (r.state.q[0], r.state.q[1])),
            actual.stroke_width(1),
        ))
        .map_err(plot_error)?
        .label("actual, paper's Q/R")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], actual.stroke_width(2)));
    if let Some(sat) = saturated {
        let color = COLORS[3];
        chart
            .draw_series(LineSeries::new(
                sat.iter().map(|r| (r.state.q[0], r.state.q[1])),
                color.stroke_width(1),
            ))
            .map_err(plot_error)?
            .label("actual, tuned under ±1.5 N m")
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    if let Some(first) = rows.first() {
        chart
            .draw_series([Circle::new(
                (first.state.q[0], first.state.q[1]),
                4,
                actual.filled(),
            )])
            .map_err(plot_error)?
            .label("start")
            .legend(move |(x, y)| Circle::new((x + 9, y), 4, actual.filled()));
    }
    draw_legend(&mut chart)
}

/// Renders into a string and writes it atomically.
fn write_svg(out: &Path, file: &str, draw: impl FnOnce(&Area<'_>) -> Result<()>) -> Result<()> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        draw(&root)?;
        root.present().map_err(plot_error)?;
    }
    mecanum::output::write_atomically(&out.join(file), svg.as_bytes())?;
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
    write_svg(out, &file, |root| {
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
    write_svg(out, &file, |root| {
        let (upper, lower) = root.split_vertically(SIZE.1 / 2);
        time_series(
            &upper,
            &format!("{name}: tracking errors e = q_d − q (figures 3b/5b)"),
            "e (m, rad)",
            rows,
            &[
                ("e_x (m)", &|r: &LogRow| r.error[0]),
                ("e_y (m)", &|r: &LogRow| r.error[1]),
                ("e_θ (rad)", &|r: &LogRow| r.error[2]),
            ],
            None,
            None,
        )?;
        log_errors(&lower, "the same, |e| on a logarithmic axis", rows)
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
    write_svg(out, &file, |root| {
        time_series(
            root,
            &format!("{name}: global velocities (figures 4a/6a)"),
            "velocity (m/s, rad/s)",
            rows,
            &[
                ("ẋ (m/s)", &|r: &LogRow| r.state.q_dot[0]),
                ("ẏ (m/s)", &|r: &LogRow| r.state.q_dot[1]),
                ("θ̇ (rad/s)", &|r: &LogRow| r.state.q_dot[2]),
            ],
            None,
            None,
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
    write_svg(out, &file, |root| {
        let (upper, lower) = root.split_vertically(SIZE.1 / 2);
        time_series(
            &upper,
            &format!("{name}: wheel torques (figures 4b/6b)"),
            "τ (N m)",
            rows,
            &torque_series,
            None,
            Some(PAPER_TORQUE_BOUND),
        )?;
        time_series(
            &lower,
            "the same, clipped to ±2 N m (dashed: the paper's ±1.5 N m)",
            "τ (N m)",
            rows,
            &torque_series,
            Some((-2.0, 2.0)),
            Some(PAPER_TORQUE_BOUND),
        )
    })?;
    figures.push(Figure {
        file,
        caption: format!("{name}: wheel torques τ1..τ4, full range and clipped"),
    });
    Ok(())
}

/// One panel of the convergence figure: best cost against evaluations for `methods`, with the
/// paper's Q/R on the same cost as a dashed line.
fn convergence_panel(
    area: &Area<'_>,
    caption: &str,
    methods: &[(usize, &TunedMethod)],
    paper: Option<f64>,
) -> Result<()> {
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
    let builder = || {
        let mut b = ChartBuilder::on(area);
        b.caption(caption, ("sans-serif", 15))
            .margin(8)
            .x_label_area_size(32)
            .y_label_area_size(70);
        b
    };
    // A logarithmic axis when the costs span more than a decade, a linear one otherwise (a
    // log axis over a narrow range has a single label).
    if hi / lo > 10.0 {
        let mut chart = builder()
            .build_cartesian_2d(0.0..max_evals, (lo..hi).log_scale())
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc("cost evaluations")
            .y_desc("best mean objective")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.1e}"))
            .max_light_lines(2)
            .draw()
            .map_err(plot_error)?;
        convergence_series(&mut chart, methods, paper, max_evals)
    } else {
        let mut chart = builder()
            .build_cartesian_2d(0.0..max_evals, lo..hi)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc("cost evaluations")
            .y_desc("best mean objective")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.4}"))
            .max_light_lines(2)
            .draw()
            .map_err(plot_error)?;
        convergence_series(&mut chart, methods, paper, max_evals)
    }
}

/// The lines and the legend of a convergence panel, on either kind of y axis.
fn convergence_series<'a, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<RangedCoordf64, Y>>,
    methods: &[(usize, &TunedMethod)],
    paper: Option<f64>,
    max_evals: f64,
) -> Result<()>
where
    Y: Ranged<ValueType = f64>,
{
    for (i, m) in methods {
        let color = COLORS[i % COLORS.len()];
        chart
            .draw_series(LineSeries::new(
                m.history
                    .iter()
                    .filter(|h| h.1.is_finite())
                    .map(|h| (h.0 as f64, h.1)),
                color.stroke_width(2),
            ))
            .map_err(plot_error)?
            .label(m.title)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    if let Some(paper) = paper {
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, paper), (max_evals, paper)],
                6,
                4,
                BLACK.stroke_width(1),
            ))
            .map_err(plot_error)?
            .label("paper's Q/R (eqs. 35–36), same cost")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK));
    }
    draw_legend(chart)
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
    write_svg(out, &file, |root| {
        let (upper, lower) = root.split_vertically(SIZE.1 * 3 / 5);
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
    tuned_runs: &[(String, RunOutcome)],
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
