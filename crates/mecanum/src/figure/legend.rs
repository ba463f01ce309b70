//! Titles and legends above the chart: a panel's title on the first line, its legend on the
//! row(s) below, and the chart under both, so that a legend never hides data.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::{Area, font, px, stroke};

/// How a legend entry shows its series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LegendMark {
    /// A solid line of this width (nominal pixels).
    Line(f64),
    /// A dashed line.
    Dashed,
    /// A translucent band (filled box).
    Band,
    /// A filled dot (a marker).
    Dot,
    /// An outline (a rectangle's frame).
    Outline,
    /// A cross (a marker).
    Cross,
}

/// One entry of a legend.
#[derive(Debug, Clone)]
pub struct LegendEntry {
    /// The text.
    pub label: String,
    /// The series' colour.
    pub color: RGBColor,
    /// Its mark.
    pub mark: LegendMark,
}

impl LegendEntry {
    /// A solid line of `width` nominal pixels.
    pub fn line(label: impl Into<String>, color: RGBColor, width: f64) -> Self {
        Self {
            label: label.into(),
            color,
            mark: LegendMark::Line(width),
        }
    }

    /// An entry with any mark.
    pub fn new(label: impl Into<String>, color: RGBColor, mark: LegendMark) -> Self {
        Self {
            label: label.into(),
            color,
            mark,
        }
    }
}

/// Font sizes and spacing of titles and legends, nominal pixels.
const TITLE_SIZE: f64 = 15.0;
const LEGEND_SIZE: f64 = 12.5;
const TITLE_HEIGHT: u32 = 24;
const ROW_HEIGHT: u32 = 18;
const MARK_WIDTH: u32 = 22;
const GAP: u32 = 18;
/// Left edge of the legend, nominal pixels (near the left of the y labels).
const LEFT: u32 = 12;

/// The estimated width of `text` at the legend's size, nominal pixels: 0.56 em per character,
/// the mean advance of a sans-serif font over this project's labels (an overestimate only
/// widens the gaps).
fn text_width(text: &str) -> u32 {
    (text.chars().count() as f64 * 0.56 * LEGEND_SIZE).ceil() as u32
}

/// Draws `title` and the legend `entries` at the top of `area` (entries laid out left to
/// right, wrapped onto further rows when they do not fit) and returns the area left below
/// them for the chart.
///
/// # Errors
/// plotters' message when drawing fails.
pub fn with_legend<'a>(
    area: &Area<'a>,
    title: &str,
    entries: &[LegendEntry],
) -> Result<Area<'a>, String> {
    let (width, _) = area.dim_in_pixel();
    let usable = (width / px(1)).saturating_sub(2 * LEFT);
    // Each entry's (row, x) in nominal pixels.
    let mut places = Vec::with_capacity(entries.len());
    let (mut row, mut x) = (0u32, LEFT);
    for entry in entries {
        let w = MARK_WIDTH + 6 + text_width(&entry.label);
        if x > LEFT && x + w > LEFT + usable {
            row += 1;
            x = LEFT;
        }
        places.push((row, x));
        x += w + GAP;
    }
    let rows = if entries.is_empty() { 0 } else { row + 1 };
    // 10 pixels below the legend: room for the top y label, centred on the frame.
    let header_height = px(TITLE_HEIGHT + rows * ROW_HEIGHT + 10);
    let (header, body) = area.split_vertically(header_height);
    let middle = i32::try_from(width / 2).map_err(|e| e.to_string())?;
    header
        .draw(&Text::new(
            title.to_owned(),
            (middle, px(6) as i32),
            font(TITLE_SIZE).pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(|e| e.to_string())?;
    for (entry, (row, x)) in entries.iter().zip(places) {
        let y = (px(TITLE_HEIGHT + row * ROW_HEIGHT + ROW_HEIGHT / 2)) as i32;
        let x0 = px(x) as i32;
        draw_mark(&header, entry, x0, y)?;
        header
            .draw(&Text::new(
                entry.label.clone(),
                (x0 + px(MARK_WIDTH + 6) as i32, y),
                font(LEGEND_SIZE).pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(|e| e.to_string())?;
    }
    Ok(body)
}

/// The mark of `entry`, `px(MARK_WIDTH)` wide, starting at `x0`, centred on `y`.
fn draw_mark(header: &Area<'_>, entry: &LegendEntry, x0: i32, y: i32) -> Result<(), String> {
    let x1 = x0 + px(MARK_WIDTH) as i32;
    let half = px(5) as i32;
    let c = entry.color;
    let result = match entry.mark {
        LegendMark::Line(w) => header.draw(&PathElement::new(vec![(x0, y), (x1, y)], stroke(c, w))),
        LegendMark::Dashed => {
            let third = (x1 - x0) / 3;
            header
                .draw(&PathElement::new(
                    vec![(x0, y), (x0 + third, y)],
                    stroke(c, 1.2),
                ))
                .and_then(|()| {
                    header.draw(&PathElement::new(
                        vec![(x1 - third, y), (x1, y)],
                        stroke(c, 1.2),
                    ))
                })
        }
        LegendMark::Band => header.draw(&Rectangle::new(
            [(x0, y - half), (x1, y + half)],
            c.mix(0.25).filled(),
        )),
        LegendMark::Dot => header.draw(&Circle::new(((x0 + x1) / 2, y), half, c.filled())),
        LegendMark::Cross => header.draw(&Cross::new(((x0 + x1) / 2, y), half, stroke(c, 2.0))),
        LegendMark::Outline => header.draw(&Rectangle::new(
            [(x0 + half, y - half), (x1 - half, y + half)],
            stroke(c, 1.0),
        )),
    };
    result.map_err(|e| e.to_string())
}
