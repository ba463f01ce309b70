//! `fit.svg`: the fit's measured and predicted generalized forces over time (three panels),
//! and the held-out validation's measured and simulated wheel speeds (a fourth).

use plotters::prelude::*;

use super::Identification;
use crate::figure::{
    Area, ChartLayout, LegendEntry, PALETTE, font, linear_labels, padded_range, render_svg, stroke,
    with_legend,
};

const SIZE: (u32, u32) = (900, 1100);

/// Points drawn per series at most.
const MAX_POINTS: usize = 2000;

type Points = Vec<(f64, f64)>;

fn panel(
    area: &Area<'_>,
    title: &str,
    y_desc: &str,
    series: &[(&str, Points)],
) -> Result<(), String> {
    let entries: Vec<LegendEntry> = series
        .iter()
        .enumerate()
        .map(|(i, (label, _))| LegendEntry::line(*label, PALETTE[i % PALETTE.len()], 2.0))
        .collect();
    let body = with_legend(area, title, &entries)?;
    let t_lo = series
        .iter()
        .flat_map(|(_, p)| p.first().map(|q| q.0))
        .fold(f64::INFINITY, f64::min);
    let t_hi = series
        .iter()
        .flat_map(|(_, p)| p.last().map(|q| q.0))
        .fold(f64::NEG_INFINITY, f64::max);
    let (t_lo, t_hi) = if t_lo < t_hi {
        (t_lo, t_hi)
    } else {
        (0.0, 1.0)
    };
    let (lo, hi) = padded_range(series.iter().flat_map(|(_, p)| p.iter().map(|q| q.1)));
    let mut chart = ChartLayout::STANDARD
        .builder(&body)
        .build_cartesian_2d(t_lo..t_hi, lo..hi)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(y_desc)
        .x_label_formatter(&linear_labels(t_lo, t_hi))
        .y_label_formatter(&linear_labels(lo, hi))
        .label_style(font(12.0))
        .axis_desc_style(font(13.0))
        .max_light_lines(2)
        .light_line_style(stroke(RGBColor(235, 235, 235), 0.5))
        .bold_line_style(stroke(RGBColor(205, 205, 205), 0.6))
        .draw()
        .map_err(|e| e.to_string())?;
    for (i, (_, points)) in series.iter().enumerate() {
        chart
            .draw_series(LineSeries::new(
                points.iter().map(|&(t, v)| (t, v.clamp(lo, hi))),
                stroke(PALETTE[i % PALETTE.len()], 1.0),
            ))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn thin<T: Copy>(values: &[T]) -> impl Iterator<Item = T> + '_ {
    let every = values.len().div_ceil(MAX_POINTS).max(1);
    values.iter().step_by(every).copied()
}

/// The SVG text of `fit.svg`.
///
/// # Errors
/// plotters' message when drawing fails.
pub fn fit_svg(result: &Identification) -> Result<String, String> {
    let rows = &result.fit_series;
    let titles = [
        ("Σ τ / r: force along x", "N"),
        ("(−τ1 + τ2 + τ3 − τ4) / r: force along y", "N"),
        ("(−τ1 + τ2 − τ3 + τ4) / r: yaw torque / L", "N"),
    ];
    render_svg(SIZE, |root| {
        let areas = root.split_evenly((4, 1));
        for (k, (title, unit)) in titles.iter().enumerate() {
            let measured: Points = thin(rows).map(|s| (s.t, s.measured[k])).collect();
            let predicted: Points = thin(rows).map(|s| (s.t, s.predicted[k])).collect();
            panel(
                &areas[k],
                &format!("{title} (first log, fitted part)"),
                unit,
                &[
                    ("logged (smoothed)", measured),
                    ("identified model", predicted),
                ],
            )?;
        }
        match result.validation.first().and_then(Option::as_ref) {
            Some(v) => {
                let measured: Points = thin(&v.series).map(|(t, m, _)| (t, m[0])).collect();
                let simulated: Points = thin(&v.series).map(|(t, _, s)| (t, s[0])).collect();
                panel(
                    &areas[3],
                    "held-out last fifth, wheel 1 (FL): open loop from its first sample",
                    "rad/s",
                    &[("measured φ̇₁", measured), ("simulated φ̇₁", simulated)],
                )
            }
            None => Ok(()),
        }
    })
}
