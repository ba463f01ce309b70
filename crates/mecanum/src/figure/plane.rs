//! Paths in the plane, drawn to equal scales on x and y (a circle is round): the desired path,
//! one or more actual paths, optional outlines (the robot's rectangle) and the start point.

use plotters::prelude::*;

use super::axes::{ChartLayout, equal_scale, linear_labels, padded_range};
use super::canvas::{Area, font, px, stroke};
use super::legend::{LegendEntry, LegendMark, with_legend};

/// The colour of outlines: grey, behind the paths.
const OUTLINE_COLOR: RGBColor = RGBColor(120, 120, 120);

/// A path drawn as a line.
#[derive(Debug, Clone)]
pub struct PlanePath {
    /// The legend text.
    pub label: String,
    /// The colour.
    pub color: RGBColor,
    /// The line width, nominal pixels.
    pub width: f64,
    /// The points (x, y), m.
    pub points: Vec<(f64, f64)>,
}

/// Closed polylines in the plane (the robot's outline at a few instants), m.
pub type Outlines = Vec<Vec<(f64, f64)>>;

/// What a path panel shows.
#[derive(Debug, Clone)]
pub struct PathPanel {
    /// The title above the legend.
    pub title: String,
    /// The paths, drawn in order (the desired one first, so the actual ones are on top).
    pub paths: Vec<PlanePath>,
    /// Closed polylines drawn in grey under the paths (the robot at intervals), and their
    /// legend text.
    pub outlines: Option<(String, Outlines)>,
    /// The start point, marked with a dot in this colour.
    pub start: Option<((f64, f64), RGBColor)>,
}

/// Draws `panel` on `area`: legend above, then the chart with equal scales on both axes.
///
/// # Errors
/// plotters' message when drawing fails.
pub fn path_panel(area: &Area<'_>, panel: &PathPanel) -> Result<(), String> {
    let mut entries: Vec<LegendEntry> = panel
        .paths
        .iter()
        .map(|p| LegendEntry::line(p.label.clone(), p.color, p.width.max(1.5)))
        .collect();
    if let Some((label, _)) = &panel.outlines {
        entries.push(LegendEntry::new(
            label.clone(),
            OUTLINE_COLOR,
            LegendMark::Outline,
        ));
    }
    if let Some((_, color)) = panel.start {
        entries.push(LegendEntry::new("start", color, LegendMark::Dot));
    }
    let body = with_legend(area, &panel.title, &entries)?;
    let outline_points = || {
        panel
            .outlines
            .iter()
            .flat_map(|(_, o)| o.iter().flatten().copied())
    };
    let points = || {
        panel
            .paths
            .iter()
            .flat_map(|p| p.points.iter().copied())
            .chain(outline_points())
    };
    let layout = ChartLayout::STANDARD;
    let (x, y) = equal_scale(
        padded_range(points().map(|p| p.0)),
        padded_range(points().map(|p| p.1)),
        layout.plot_size(&body),
    );
    let (x_labels, y_labels) = (linear_labels(x.start, x.end), linear_labels(y.start, y.end));
    let mut chart = layout
        .builder(&body)
        .build_cartesian_2d(x, y)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .x_label_formatter(&x_labels)
        .y_label_formatter(&y_labels)
        .label_style(font(12.0))
        .axis_desc_style(font(13.0))
        .max_light_lines(4)
        .light_line_style(stroke(RGBColor(235, 235, 235), 0.5))
        .bold_line_style(stroke(RGBColor(205, 205, 205), 0.6))
        .draw()
        .map_err(|e| e.to_string())?;
    if let Some((_, outlines)) = &panel.outlines {
        chart
            .draw_series(
                outlines
                    .iter()
                    .map(|o| PathElement::new(o.clone(), stroke(OUTLINE_COLOR, 1.0))),
            )
            .map_err(|e| e.to_string())?;
    }
    for path in &panel.paths {
        chart
            .draw_series(LineSeries::new(
                path.points.iter().copied(),
                stroke(path.color, path.width),
            ))
            .map_err(|e| e.to_string())?;
    }
    if let Some((point, color)) = panel.start {
        chart
            .draw_series([Circle::new(point, px(4), color.filled())])
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}
