//! `convergence.svg`: the best objective so far against evaluations, per method the mean over
//! the seeds as a line and the min–max range as a shaded band, on a logarithmic objective
//! axis (the methods differ by factors, and a linear axis hides the late progress).

use plotters::prelude::*;

use mecanum_aco::Method;

use super::Comparison;

/// Size of the figure, pixels.
const SIZE: (u32, u32) = (1040, 600);

/// Width of the legend strip on the right, pixels.
const LEGEND_WIDTH: u32 = 170;

/// The objective axis, in log10 units (drawn on a linear axis and labelled with the values):
/// `(bottom, top, number of labels)`. A range spanning a decade or more is widened to whole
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
    let mut svg = String::new();
    let failure = |e: &dyn std::fmt::Display| format!("cannot draw the convergence figure: {e}");
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| failure(&e))?;
        // The legend gets its own strip on the right, so it never hides a curve.
        let (plot, legend) = root.split_horizontally(SIZE.0 - LEGEND_WIDTH);
        let title = format!(
            "Best objective so far: mean (line) and min–max (band) over {} seeds",
            comparison.seeds.len()
        );
        let mut chart = ChartBuilder::on(&plot)
            .caption(title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(84)
            .build_cartesian_2d(0f64..comparison.budget as f64, y_min..y_max)
            .map_err(|e| failure(&e))?;
        chart
            .configure_mesh()
            .x_desc("cost evaluations")
            .y_desc("best objective so far (log scale)")
            .y_labels(labels)
            .y_label_formatter(&|v| format!("{:.2e}", 10f64.powf(*v)))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .map_err(|e| failure(&e))?;
        for method in &comparison.methods {
            let c = colour(method.method);
            // (evaluations, log10 mean, log10 min, log10 max).
            let curve: Vec<(f64, f64, f64, f64)> = method
                .curve
                .iter()
                .filter_map(|p| {
                    let e = p.evaluations as f64;
                    p.summary
                        .map(|s| (e, s.mean.log10(), s.min.log10(), s.max.log10()))
                })
                .collect();
            let band: Vec<(f64, f64)> = curve
                .iter()
                .map(|&(e, _, lo, _)| (e, lo))
                .chain(curve.iter().rev().map(|&(e, _, _, hi)| (e, hi)))
                .collect();
            chart
                .draw_series(std::iter::once(Polygon::new(band, c.mix(0.15).filled())))
                .map_err(|e| failure(&e))?;
            chart
                .draw_series(LineSeries::new(
                    curve.iter().map(|&(e, mean, _, _)| (e, mean)),
                    c.stroke_width(2),
                ))
                .map_err(|e| failure(&e))?;
        }
        for (row, method) in comparison.methods.iter().enumerate() {
            let c = colour(method.method);
            let y = 80 + 24 * row as i32;
            legend
                .draw(&PathElement::new(vec![(8, y), (36, y)], c.stroke_width(3)))
                .map_err(|e| failure(&e))?;
            legend
                .draw(&Text::new(method.label, (44, y - 7), ("sans-serif", 14)))
                .map_err(|e| failure(&e))?;
        }
        root.present().map_err(|e| failure(&e))?;
    }
    Ok(svg)
}
