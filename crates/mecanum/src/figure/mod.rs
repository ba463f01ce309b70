//! The pieces every SVG figure of the project shares, so that they all look alike and meet one
//! standard of print quality:
//!
//! - [`canvas`]: figures are drawn at [`canvas::SCALE`] times their nominal size and the SVG's
//!   `width`/`height` state the nominal size (its `viewBox` the drawn one). plotters' SVG
//!   backend writes integer coordinates only; at 4× they are quarter pixels, so smooth curves
//!   stay smooth instead of turning into pixel staircases. Sizes are given in nominal pixels and
//!   scaled by [`canvas::px`], [`canvas::font`] and [`canvas::stroke`].
//! - [`axes`]: padded data ranges, ranges with equal scales on both axes (paths in the plane)
//!   and the fixed layout of a chart (margins and label areas) that makes equal scales exact.
//! - [`log_axis`]: logarithmic axes labelled at decades (or at round mantissas on a range
//!   narrower than a decade), never at every minor tick.
//! - [`plane`]: paths in the plane to equal scales, with the robot's outline.
//! - [`legend`]: a legend drawn in its own row above the chart, outside the data.
//! - [`time_series`]: panels of a run's values against time (linear or logarithmic), with
//!   ± limit lines, and the thinning of a log to the points worth drawing.
//!
//! Rendering is deterministic: the same data give the same bytes.

pub mod axes;
pub mod canvas;
pub mod legend;
pub mod log_axis;
pub mod plane;
pub mod time_series;

pub use axes::{ChartLayout, equal_scale, linear_labels, padded_range};
pub use canvas::{Area, PALETTE, SCALE, font, px, render_svg, stroke};
pub use legend::{LegendEntry, LegendMark, with_legend};
pub use log_axis::{LogAxis, log_axis, log_label};
pub use plane::{PathPanel, PlanePath, path_panel};
pub use time_series::{Limit, Series, TimePanel, log_time_panel, thinned, time_panel};

#[cfg(test)]
mod tests;
