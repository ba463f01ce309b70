//! Drawing at [`SCALE`] times the nominal size (sub-pixel coordinates in the SVG).

use plotters::coord::Shift;
use plotters::prelude::*;

/// Drawing units per nominal pixel. plotters' SVG backend rounds every coordinate to an
/// integer; at 4 drawing units per pixel the rounding is a quarter pixel, below what a printer
/// or a screen at 2× shows.
pub const SCALE: u32 = 4;

/// The drawing area a figure is drawn on (its coordinates are in drawing units).
pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// The colours of data series, in order: the "tab10" palette's red, blue, green, purple,
/// orange, brown, pink and grey (the first four stay distinct in greyscale print by
/// lightness); a figure with more series than this reuses them.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(214, 39, 40),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// `nominal` pixels in drawing units.
pub const fn px(nominal: u32) -> u32 {
    nominal * SCALE
}

/// A sans-serif font of `size` nominal pixels.
pub fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from(("sans-serif", size * f64::from(SCALE)))
}

/// A line of `color`, `width` nominal pixels wide (rounded to a drawing unit).
pub fn stroke(color: impl Color, width: f64) -> ShapeStyle {
    // The width in drawing units is small and positive: the cast cannot truncate.
    let units = (width * f64::from(SCALE)).round().max(1.0) as u32;
    color.stroke_width(units)
}

/// Renders a figure of `size` nominal pixels: `draw` paints on a white area of
/// [`SCALE`]·`size` drawing units, and the SVG states `width`/`height` = `size` with a
/// `viewBox` of the drawing units.
///
/// # Errors
/// `draw`'s message, or plotters' when it fails to finish the document.
pub fn render_svg(
    size: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> Result<(), String>,
) -> Result<String, String> {
    let drawn = (px(size.0), px(size.1));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, drawn).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        draw(&root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    // plotters writes width = height = the drawn size; the nominal size goes there instead,
    // so that viewers show the figure at its nominal size with the drawn detail.
    let drawn_header = format!(
        "width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\"",
        drawn.0, drawn.1, drawn.0, drawn.1
    );
    let nominal_header = format!(
        "width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\"",
        size.0, size.1, drawn.0, drawn.1
    );
    if !svg.contains(&drawn_header) {
        return Err(format!(
            "the SVG backend wrote an unexpected header (expected `{drawn_header}`)"
        ));
    }
    Ok(svg.replacen(&drawn_header, &nominal_header, 1))
}
