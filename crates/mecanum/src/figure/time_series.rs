//! Panels of time series (linear or logarithmic y axis) with optional ± limit lines: the
//! errors, velocities, wheel speeds and torques of a run, for `mecanum simulate --plot` and
//! `cargo xtask reproduce` alike.

use mecanum_sim::LogRow;
use plotters::prelude::*;

use super::axes::{ChartLayout, linear_labels, padded_range};
use super::canvas::{Area, PALETTE, font, px, stroke};
use super::legend::{LegendEntry, LegendMark, with_legend};
use super::log_axis::{log_axis, log_label};

/// Rows drawn at full resolution from the start of a run: the start-up transient of the
/// torques lasts milliseconds.
const FULL_RESOLUTION_UNTIL: f64 = 0.25;

/// Points per series after thinning: about two per drawn pixel of an 800-pixel-wide figure,
/// more than a printer resolves, at a fraction of a full lap's 15,711 rows.
const MAX_POINTS: usize = 2000;

/// The rows of `log` that are drawn: all of the first [`FULL_RESOLUTION_UNTIL`] s, then every
/// k-th row (about [`MAX_POINTS`] in all), and always the last row.
pub fn thinned(log: &[LogRow]) -> Vec<&LogRow> {
    let every = log.len().div_ceil(MAX_POINTS).max(1);
    let last = log.len().saturating_sub(1);
    log.iter()
        .enumerate()
        .filter(|(i, row)| row.t < FULL_RESOLUTION_UNTIL || i % every == 0 || *i == last)
        .map(|(_, row)| row)
        .collect()
}

/// A labelled series: the legend text and the value of a log row.
pub type Series<'a> = (&'a str, &'a dyn Fn(&LogRow) -> f64);

/// A horizontal limit drawn dashed at ±`level` (e.g. an actuator's torque limit).
#[derive(Debug, Clone)]
pub struct Limit {
    /// The legend text.
    pub label: String,
    /// The level; the lines are at −level and +level.
    pub level: f64,
}

/// One panel of series against time with a linear y axis.
#[derive(Clone, Copy)]
pub struct TimePanel<'a> {
    /// The title above the legend.
    pub title: &'a str,
    /// The y axis' description.
    pub y_desc: &'a str,
    /// The series, coloured in [`PALETTE`] order.
    pub series: &'a [Series<'a>],
    /// The y range; `None` for the data's range (and the limits), padded.
    pub y_range: Option<(f64, f64)>,
    /// A limit to draw, if any.
    pub limit: Option<&'a Limit>,
}

fn legend(series: &[Series<'_>], limit: Option<&Limit>) -> Vec<LegendEntry> {
    let mut entries: Vec<LegendEntry> = series
        .iter()
        .enumerate()
        .map(|(i, (label, _))| LegendEntry::line(*label, PALETTE[i % PALETTE.len()], 2.0))
        .collect();
    if let Some(limit) = limit {
        entries.push(LegendEntry::new(
            limit.label.clone(),
            BLACK,
            LegendMark::Dashed,
        ));
    }
    entries
}

/// A dashed horizontal line at `level` from t = 0 to `t_end`.
fn dashed<'a, C: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, C>,
    t_end: f64,
    level: f64,
) -> Result<(), String> {
    chart
        .draw_series(DashedLineSeries::new(
            [(0.0, level), (t_end, level)],
            px(6),
            px(4),
            stroke(BLACK, 1.2),
        ))
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// Draws `panel` on `area` from `rows`.
///
/// # Errors
/// plotters' message when drawing fails.
pub fn time_panel(area: &Area<'_>, rows: &[&LogRow], panel: TimePanel<'_>) -> Result<(), String> {
    let body = with_legend(area, panel.title, &legend(panel.series, panel.limit))?;
    let t_end = rows.last().map_or(1.0, |r| r.t).max(1e-9);
    let limit_levels = panel.limit.map(|l| [-l.level, l.level]);
    let (lo, hi) = panel.y_range.unwrap_or_else(|| {
        padded_range(
            panel
                .series
                .iter()
                .flat_map(|(_, f)| rows.iter().map(|r| f(r)))
                .chain(limit_levels.into_iter().flatten()),
        )
    });
    let mut chart = ChartLayout::STANDARD
        .builder(&body)
        .build_cartesian_2d(0.0..t_end, lo..hi)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(panel.y_desc)
        .x_label_formatter(&linear_labels(0.0, t_end))
        .y_label_formatter(&linear_labels(lo, hi))
        .label_style(font(12.0))
        .axis_desc_style(font(13.0))
        .max_light_lines(2)
        .light_line_style(stroke(RGBColor(235, 235, 235), 0.5))
        .bold_line_style(stroke(RGBColor(205, 205, 205), 0.6))
        .draw()
        .map_err(|e| e.to_string())?;
    for (i, (_, f)) in panel.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(
                rows.iter().map(|r| (r.t, f(r).clamp(lo, hi))),
                stroke(color, 1.2),
            ))
            .map_err(|e| e.to_string())?;
    }
    if let Some(levels) = limit_levels {
        for level in levels.into_iter().filter(|l| *l >= lo && *l <= hi) {
            dashed(&mut chart, t_end, level)?;
        }
    }
    Ok(())
}

/// Draws |value| of `series` against time on a logarithmic axis from `floor` to 1, with a
/// dashed threshold (label, level) if given.
///
/// # Errors
/// plotters' message when drawing fails.
pub fn log_time_panel(
    area: &Area<'_>,
    rows: &[&LogRow],
    title: &str,
    y_desc: &str,
    series: &[Series<'_>],
    floor: f64,
    threshold: Option<&Limit>,
) -> Result<(), String> {
    let body = with_legend(area, title, &legend(series, threshold))?;
    let t_end = rows.last().map_or(1.0, |r| r.t).max(1e-9);
    let (_, height) = ChartLayout::STANDARD.plot_size(&body);
    // One label per 22 nominal pixels at most: 12-pixel labels never touch.
    let max_labels = (height / f64::from(px(22))).floor().max(2.0) as usize;
    let mut chart = ChartLayout::STANDARD
        .builder(&body)
        .build_cartesian_2d(0.0..t_end, log_axis(floor, 1.0, max_labels))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(y_desc)
        .x_label_formatter(&linear_labels(0.0, t_end))
        .label_style(font(12.0))
        .axis_desc_style(font(13.0))
        .y_label_formatter(&log_label)
        .max_light_lines(2)
        .light_line_style(stroke(RGBColor(235, 235, 235), 0.5))
        .bold_line_style(stroke(RGBColor(205, 205, 205), 0.6))
        .draw()
        .map_err(|e| e.to_string())?;
    for (i, (_, f)) in series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(
                rows.iter().map(|r| (r.t, f(r).abs().clamp(floor, 1.0))),
                stroke(color, 1.2),
            ))
            .map_err(|e| e.to_string())?;
    }
    if let Some(threshold) = threshold {
        dashed(&mut chart, t_end, threshold.level)?;
    }
    Ok(())
}
