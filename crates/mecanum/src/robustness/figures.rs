//! SVG figures of a study (plotters, SVG backend, on the shared [`crate::figure`] pieces):
//! the error envelope of each configuration over time, and box plots of a figure of merit
//! across configurations. Both use a logarithmic error axis labelled at decades, because the
//! errors span from round-off (nominal plant) to centimetres.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::figure::{
    Area, ChartLayout, LegendEntry, LegendMark, PALETTE, font, linear_labels, log_axis, log_label,
    px, render_svg, stroke, with_legend,
};

use super::monte_carlo::StudyResult;
use super::quantile::Percentiles;
use super::statistics::ConfigurationResult;

/// A figure that plotters failed to draw.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("cannot draw {figure}: {message}")]
pub struct FigureError {
    /// Which figure.
    pub figure: String,
    /// plotters' message.
    pub message: String,
}

/// Which figure of merit a box plot shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoxPlotMetric {
    /// The paper's objective.
    Objective,
    /// max(settled max |e_x|, settled max |e_y|), m.
    SettledPositionError,
    /// Peak |τ_i|, N m.
    PeakTorque,
}

impl BoxPlotMetric {
    /// Every metric, in file order.
    pub const ALL: [BoxPlotMetric; 3] = [
        BoxPlotMetric::Objective,
        BoxPlotMetric::SettledPositionError,
        BoxPlotMetric::PeakTorque,
    ];

    /// The file stem: `boxplot-<this>.svg`.
    pub fn slug(self) -> &'static str {
        match self {
            BoxPlotMetric::Objective => "objective",
            BoxPlotMetric::SettledPositionError => "settled-position-error",
            BoxPlotMetric::PeakTorque => "peak-torque",
        }
    }

    fn label(self) -> &'static str {
        match self {
            BoxPlotMetric::Objective => "objective (RMS of e, m and rad)",
            BoxPlotMetric::SettledPositionError => "settled max position error (m)",
            BoxPlotMetric::PeakTorque => "peak |torque| (N m)",
        }
    }

    fn of(self, r: &ConfigurationResult) -> Option<Percentiles> {
        match self {
            BoxPlotMetric::Objective => r.objective,
            BoxPlotMetric::SettledPositionError => r.settled_max_position_error,
            BoxPlotMetric::PeakTorque => r.peak_torque,
        }
    }
}

/// Nominal size of both figures, pixels.
const SIZE: (u32, u32) = (900, 520);

/// Decade bounds [10^⌊log₁₀ lo⌋, 10^⌈log₁₀ hi⌉] of the positive finite values, with a floor of
/// 1e-12 (errors below it are round-off) and at least one decade.
fn decades(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for v in values.filter(|v| v.is_finite() && *v > 0.0) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if hi == 0.0 {
        return (1e-3, 1.0);
    }
    let lo = 10f64.powf(lo.max(1e-12).log10().floor());
    let hi = 10f64.powf(hi.log10().ceil()).max(lo * 10.0);
    (lo, hi)
}

/// Labels on a logarithmic axis of a chart of `height` drawing units: one per 22 nominal
/// pixels at most, so that 12-pixel labels never touch.
fn max_log_labels(height: f64) -> usize {
    (height / f64::from(px(22))).max(2.0) as usize
}

fn draw_error(figure: &str) -> impl Fn(String) -> FigureError + '_ {
    move |message| FigureError {
        figure: figure.to_owned(),
        message,
    }
}

/// The error envelope of configuration `index` of `result`: median and 5–95 % band of the
/// position error |(e_x, e_y)| over all runs against time. Values beyond the axis (infinite
/// after a divergence, or below 1e-12) are clipped to its ends.
///
/// # Errors
/// [`FigureError`] if plotters fails (it does not for finite axes).
pub fn envelope_svg(result: &StudyResult, index: usize) -> Result<String, FigureError> {
    let Some(r) = result.configurations.get(index) else {
        return Err(FigureError {
            figure: "envelope".to_owned(),
            message: format!("no configuration {index}"),
        });
    };
    let name = format!("envelope-{}.svg", r.configuration.name);
    render_svg(SIZE, |root| draw_envelope(root, result, r)).map_err(draw_error(&name))
}

fn draw_envelope(
    root: &Area<'_>,
    result: &StudyResult,
    r: &ConfigurationResult,
) -> Result<(), String> {
    let times = &result.envelope_times;
    let e = &r.envelope;
    let (lo, hi) = decades(e.p5.iter().chain(&e.median).chain(&e.p95).copied());
    let clip = |v: f64| if v.is_nan() { hi } else { v.clamp(lo, hi) };
    let t_end = times.last().copied().unwrap_or(1.0).max(1e-9);
    let blue = PALETTE[1];
    let title = format!(
        "{}: position error over {} runs (median, 5–95 % band)",
        r.configuration.name, r.runs
    );
    let body = with_legend(
        root,
        &title,
        &[
            LegendEntry::line("median", blue, 2.0),
            LegendEntry::new("5–95 % band", blue, LegendMark::Band),
        ],
    )?;
    // The (possibly long) perturbation description on its own line below the legend.
    let (description, body) = body.split_vertically(px(20));
    let middle = i32::try_from(description.dim_in_pixel().0 / 2).map_err(|e| e.to_string())?;
    description
        .draw(&Text::new(
            super::report::describe(&r.configuration),
            (middle, px(2) as i32),
            font(11.0).pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(|e| e.to_string())?;
    let layout = ChartLayout::STANDARD;
    let labels = max_log_labels(layout.plot_size(&body).1);
    let mut chart = layout
        .builder(&body)
        .build_cartesian_2d(0.0..t_end, log_axis(lo, hi, labels))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc("|(e_x, e_y)| (m)")
        .x_label_formatter(&linear_labels(0.0, t_end))
        .label_style(font(12.0))
        .axis_desc_style(font(13.0))
        .y_label_formatter(&log_label)
        .light_line_style(stroke(RGBColor(235, 235, 235), 0.5))
        .bold_line_style(stroke(RGBColor(205, 205, 205), 0.6))
        .draw()
        .map_err(|e| e.to_string())?;
    let band: Vec<(f64, f64)> = times
        .iter()
        .zip(&e.p5)
        .map(|(t, v)| (*t, clip(*v)))
        .chain(times.iter().zip(&e.p95).rev().map(|(t, v)| (*t, clip(*v))))
        .collect();
    chart
        .draw_series(std::iter::once(Polygon::new(band, blue.mix(0.25).filled())))
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(LineSeries::new(
            times.iter().zip(&e.median).map(|(t, v)| (*t, clip(*v))),
            stroke(blue, 2.0),
        ))
        .map_err(|e| e.to_string())?;
    Ok(())
}

/// Box plots of `metric` per configuration over the completed runs: box = quartiles, line =
/// median, whiskers = 5th and 95th percentiles, cross = worst run (all nearest-rank).
///
/// # Errors
/// [`FigureError`] if plotters fails (it does not for finite axes).
pub fn box_plot_svg(result: &StudyResult, metric: BoxPlotMetric) -> Result<String, FigureError> {
    let name = format!("boxplot-{}.svg", metric.slug());
    render_svg(SIZE, |root| draw_boxes(root, result, metric)).map_err(draw_error(&name))
}

fn draw_boxes(root: &Area<'_>, result: &StudyResult, metric: BoxPlotMetric) -> Result<(), String> {
    let summaries: Vec<Option<Percentiles>> =
        result.configurations.iter().map(|r| metric.of(r)).collect();
    let (lo, hi) = decades(summaries.iter().flatten().flat_map(|s| [s.p5, s.worst]));
    let clip = |v: f64| v.clamp(lo, hi);
    let n = summaries.len().max(1) as f64;
    let blue = PALETTE[1];
    let title = format!(
        "{} per configuration ({} runs each)",
        metric.label(),
        result.study.runs
    );
    let body = with_legend(
        root,
        &title,
        &[
            LegendEntry::new("quartiles", blue, LegendMark::Band),
            LegendEntry::line("median; whiskers 5th–95th percentile", BLACK, 1.0),
            LegendEntry::new("worst run", RED, LegendMark::Cross),
        ],
    )?;
    let layout = ChartLayout::STANDARD;
    let labels = max_log_labels(layout.plot_size(&body).1);
    let mut chart = layout
        .builder(&body)
        .build_cartesian_2d(-0.5..n - 0.5, log_axis(lo, hi, labels))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_desc(metric.label())
        .label_style(font(12.0))
        .axis_desc_style(font(13.0))
        .y_label_formatter(&log_label)
        .light_line_style(stroke(RGBColor(235, 235, 235), 0.5))
        .bold_line_style(stroke(RGBColor(205, 205, 205), 0.6))
        .draw()
        .map_err(|e| e.to_string())?;
    for (i, summary) in summaries.iter().enumerate() {
        let x = i as f64;
        let Some(s) = summary else { continue };
        let w = 0.3;
        chart
            .draw_series([
                Rectangle::new(
                    [(x - w, clip(s.p25)), (x + w, clip(s.p75))],
                    blue.mix(0.3).filled(),
                ),
                Rectangle::new(
                    [(x - w, clip(s.p25)), (x + w, clip(s.p75))],
                    stroke(blue, 1.0),
                ),
            ])
            .map_err(|e| e.to_string())?;
        let lines = [
            vec![(x - w, clip(s.median)), (x + w, clip(s.median))],
            vec![(x, clip(s.p75)), (x, clip(s.p95))],
            vec![(x, clip(s.p25)), (x, clip(s.p5))],
            vec![(x - w / 2.0, clip(s.p95)), (x + w / 2.0, clip(s.p95))],
            vec![(x - w / 2.0, clip(s.p5)), (x + w / 2.0, clip(s.p5))],
        ];
        chart
            .draw_series(
                lines
                    .into_iter()
                    .map(|points| PathElement::new(points, stroke(BLACK, 1.0))),
            )
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(std::iter::once(Cross::new(
                (x, clip(s.worst)),
                px(5),
                stroke(RED, 2.0),
            )))
            .map_err(|e| e.to_string())?;
    }
    // Configuration names under the axis, at the boxes' positions.
    let style = font(12.0).pos(Pos::new(HPos::Center, VPos::Top));
    for (i, r) in result.configurations.iter().enumerate() {
        let (x, y) = chart.backend_coord(&(i as f64, lo));
        let label = if summaries[i].is_none() {
            format!("{} (all diverged)", r.configuration.name)
        } else {
            r.configuration.name.clone()
        };
        root.draw(&Text::new(label, (x, y + px(8) as i32), style.clone()))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}
