//! Data ranges and the layout of a chart.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::canvas::px;

/// min and max of the finite `values`, widened by 5 % of their span on each side (so that no
/// line runs along the frame), and to ±0.5 around a constant; (−1, 1) when there is no finite
/// value.
pub fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 };
    (lo - pad, hi + pad)
}

/// Ranges holding `x` and `y` with the same metres per pixel on both axes of a plotting area
/// of `plot` (width, height) drawing units: the range that needs fewer units per pixel is
/// widened about its centre, so that a circle is drawn round.
pub fn equal_scale(x: (f64, f64), y: (f64, f64), plot: (f64, f64)) -> (Range<f64>, Range<f64>) {
    let (w, h) = (plot.0.max(1.0), plot.1.max(1.0));
    let per_unit = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let (cx, cy) = ((x.0 + x.1) / 2.0, (y.0 + y.1) / 2.0);
    let (hx, hy) = (per_unit * w / 2.0, per_unit * h / 2.0);
    (cx - hx..cx + hx, cy - hy..cy + hy)
}

/// The fixed layout of a chart, in nominal pixels: the margin on every side and the label
/// areas left (y) and below (x). Knowing it gives the plotting area before the chart is built,
/// which [`equal_scale`] needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChartLayout {
    /// Margin on all four sides.
    pub margin: u32,
    /// Height of the x labels and description below the plot.
    pub x_label_area: u32,
    /// Width of the y labels and description left of the plot.
    pub y_label_area: u32,
    /// Margin on the right instead of `margin`: room for half of the last x label, which is
    /// centred on the plot's right edge.
    pub right_margin: u32,
}

impl ChartLayout {
    /// The layout of most charts: room for a y label such as `−1.5·10⁻³` and an axis title.
    pub const STANDARD: ChartLayout = ChartLayout {
        margin: 10,
        x_label_area: 36,
        y_label_area: 76,
        right_margin: 24,
    };

    /// A chart builder on `area` with this layout (no caption: titles and legends are drawn
    /// above the chart by [`super::with_legend`]).
    pub fn builder<'a, 'b, DB: DrawingBackend>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
    ) -> ChartBuilder<'a, 'b, DB> {
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(px(self.margin))
            .margin_right(px(self.right_margin))
            .x_label_area_size(px(self.x_label_area))
            .y_label_area_size(px(self.y_label_area));
        builder
    }

    /// The plotting area (width, height) a chart of this layout gets on `area`, drawing units.
    pub fn plot_size<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> (f64, f64) {
        let (w, h) = area.dim_in_pixel();
        let width =
            f64::from(w) - f64::from(px(self.margin + self.right_margin + self.y_label_area));
        let height = f64::from(h) - f64::from(px(2 * self.margin + self.x_label_area));
        (width, height)
    }
}

/// A formatter for the labels of a linear axis over `lo..hi`: as many decimals as plotters'
/// label step needs (it puts about ten labels on an axis, at a 1-2-5 step of at least a tenth
/// of the span), the same for every label (0.010 beside 0.016, not 0.01), and no `-0.0`.
pub fn linear_labels(lo: f64, hi: f64) -> impl Fn(&f64) -> String {
    let step = ((hi - lo).abs() / 10.0).max(f64::MIN_POSITIVE);
    // Decimals of a step between 1e-300 and 1e300: a small non-negative integer.
    let decimals = (-step.log10()).ceil().clamp(0.0, 12.0) as usize;
    move |v: &f64| {
        let text = format!("{v:.decimals$}");
        // A value that rounds to zero prints without its sign.
        if text
            .trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            text.trim_start_matches('-').to_owned()
        } else {
            text
        }
    }
}
