//! `convergence.svg`: the best objective so far against evaluations, per method the mean over
//! the seeds as a line and the min–max range as a shaded band, on a logarithmic objective
//! axis labelled at decades or round values (the methods differ by factors, and a linear axis
//! hides the late progress). Drawn on the shared [`crate::figure`] pieces.

use plotters::prelude::*;

use mecanum_aco::Method;

use crate::figure::{
    ChartLayout, LegendEntry, font, log_axis, log_label, render_svg, stroke, with_legend,
};

use super::Comparison;

/// Nominal size of the figure, pixels.
const SIZE: (u32, u32) = (900, 560);

/// The objective axis, in log10 units: `(bottom, top, most labels)`. A range spanning a decade or more is widened to whole
/// decades, two labels per decade (10^k and 10^(k+½) ≈ 3.2 · 10^k); a narrower one (methods
/// that all end within a factor of a few) gets a margin of 5 % of its span and 8 labels, so
/// that the curves are not squeezed into a sliver of an empty decade.
pub(crate) fn objective_axis(lowest: f64, highest: f64) -> (f64, f64, usize) {
    let (lo, hi) = (lowest.log10(), highest.log10());
    if hi - lo >= 1.0 {
        let (bottom, top) = (lo.floor(), hi.ceil());
        (bottom, top, 2 * (top - bottom) as usize + 1)
    } else {
        let margin = (0.05 * (hi - lo)).max(1e-3);
        (lo - margin, hi + margin, 8)
    }
}

/// A fixed colour per method (the first four of the usual "tab10" palette), so a method keeps
/// its colour whichever subset is compared.
fn colour(method: Method) -> RGBColor {
    match method {
        Method::Graph => RGBColor(31, 119, 180),
        Method::AcoR => RGBColor(255, 127, 14),
        Method::Random => RGBColor(127, 127, 127),
        Method::ParticleSwarm => RGBColor(44, 160, 44),
    }
}

/// The SVG text of the convergence figure.
///
/// # Errors
/// A message when there is nothing to draw (no curve point where every run of some method
/// has a value) or plotters fails.
pub fn convergence_svg(comparison: &Comparison) -> Result<String, String> {
    let points = || {
        comparison.methods.iter().flat_map(|m| {
            m.curve
                .iter()
                .filter_map(|p| p.summary.map(|s| (p.evaluations, s)))
        })
    };
    let lowest = points().map(|(_, s)| s.min).fold(f64::INFINITY, f64::min);
    let highest = points()
        .map(|(_, s)| s.max)
        .fold(f64::NEG_INFINITY, f64::max);
    if !(lowest.is_finite() && highest.is_finite() && lowest > 0.0) {
        return Err(format!(
            "cannot draw the convergence figure: best objectives from {lowest} to {highest} \
             (a logarithmic axis needs positive values)"
        ));
    }
    let (y_min, y_max, labels) = objective_axis(lowest, highest);
    let title = format!(
        "Best objective so far: mean (line) and min–max (band) over {} seeds",
        comparison.seeds.len()
    );
    let entries: Vec<LegendEntry> = comparison
        .methods
        .iter()
        .map(|m| LegendEntry::line(m.label, colour(m.method), 2.5))
        .collect();
    render_svg(SIZE, |root| {
        // The legend gets its own row above the chart, so it never hides a curve.
        let body = with_legend(root, &title, &entries)?;
        let mut chart = ChartLayout::STANDARD
            .builder(&body)
            .build_cartesian_2d(
                0f64..comparison.budget as f64,
                log_axis(10f64.powf(y_min), 10f64.powf(y_max), labels),
            )
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("cost evaluations")
            .y_desc("best objective so far (log scale)")
            .label_style(font(12.0))
            .axis_desc_style(font(13.0))
            .y_label_formatter(&log_label)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .light_line_style(stroke(RGBColor(235, 235, 235), 0.5))
            .bold_line_style(stroke(RGBColor(205, 205, 205), 0.6))
            .draw()
            .map_err(|e| e.to_string())?;
        for method in &comparison.methods {
            let c = colour(method.method);
            // (evaluations, mean, min, max).
            let curve: Vec<(f64, f64, f64, f64)> = method
                .curve
                .iter()
                .filter_map(|p| {
                    let e = p.evaluations as f64;
                    p.summary.map(|s| (e, s.mean, s.min, s.max))
                })
                .collect();
            let band: Vec<(f64, f64)> = curve
                .iter()
                .map(|&(e, _, lo, _)| (e, lo))
                .chain(curve.iter().rev().map(|&(e, _, _, hi)| (e, hi)))
                .collect();
            chart
                .draw_series(std::iter::once(Polygon::new(band, c.mix(0.15).filled())))
                .map_err(|e| e.to_string())?;
            chart
                .draw_series(LineSeries::new(
                    curve.iter().map(|&(e, mean, _, _)| (e, mean)),
                    stroke(c, 2.0),
                ))
                .map_err(|e| e.to_string())?;
        }
        Ok(())
    })
    .map_err(|e| format!("cannot draw the convergence figure: {e}"))
}
