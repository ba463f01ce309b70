//! How numbers and table cells are written in `report.md` and the README block: about four
//! significant digits, `|` escaped, and the comparison table's "value · ours/paper · verdict"
//! cells. One place, so that the report and the README show a number the same way.

use crate::paper::Band;
use crate::results::{ComparisonCell, ComparisonRow};

/// A number with about four significant digits: fixed notation between 0.01 and 10⁴,
/// scientific otherwise (`3.218e-5`).
pub(crate) fn sci(x: f64) -> String {
    if x == 0.0 {
        return "0".to_owned();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if (0.01..1e4).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.3e}")
    }
}

/// Text for a markdown table cell: `|` escaped.
pub(crate) fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// The cell for one of our values in the comparison table (markdown-escaped).
pub(crate) fn value_cell(row: &ComparisonRow, value: Option<f64>) -> String {
    let text = match value {
        None if row.unit == "s" => "does not settle".to_owned(),
        None => "—".to_owned(),
        Some(v) if row.trajectory == "weights" => format!("{v:.2}"),
        Some(v) if row.key.ends_with(".torque") => format!("peak |τ| {} N m", sci(v)),
        Some(v) if v == 0.0 && row.unit == "s" => "0 s (never above 1e-3)".to_owned(),
        Some(v) => format!("{} {}", sci(v), row.unit),
    };
    cell(&text)
}

/// ours / paper with two significant digits: `×0.52`, `×7.4e-3`, `×41`.
pub(crate) fn ratio_text(ratio: f64) -> String {
    let a = ratio.abs();
    if (0.1..10.0).contains(&a) {
        format!("×{ratio:.2}")
    } else if (10.0..1e4).contains(&a) {
        format!("×{ratio:.0}")
    } else {
        format!("×{ratio:.1e}")
    }
}

/// The words of a band.
pub(crate) fn band_words(band: Band) -> &'static str {
    match band {
        Band::Agrees => "agrees",
        Band::SameOrder => "same order",
        Band::Differs => "differs",
        Band::ByConstruction => "by construction (not counted)",
        Band::NotApplicable => "n/a",
    }
}

/// One cell of the comparison table: value · ours/paper · verdict (markdown-escaped).
pub(crate) fn comparison_cell(row: &ComparisonRow, c: &ComparisonCell) -> String {
    let value = value_cell(row, c.ours);
    if row.trajectory == "weights" {
        return value;
    }
    let verdict = if c.verdict.starts_with("differs (does not settle)")
        || c.verdict.starts_with("differs (never")
        || c.verdict.starts_with("differs (peak")
    {
        cell(&c.verdict)
    } else {
        band_words(c.band).to_owned()
    };
    match c.ratio {
        Some(r) => format!("{value} · {} · {verdict}", ratio_text(r)),
        None => format!("{value} · {verdict}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_well() {
        assert_eq!(sci(3.218e-5), "3.218e-5");
        assert_eq!(sci(12.59), "12.59");
        assert_eq!(sci(0.103), "0.1030");
        assert_eq!(sci(-29.159), "-29.16");
        assert_eq!(sci(0.0), "0");
    }

    /// Ratios keep two significant digits in every range.
    #[test]
    fn ratios_read_well() {
        assert_eq!(ratio_text(1.87), "×1.87");
        assert_eq!(ratio_text(0.1), "×0.10");
        assert_eq!(ratio_text(15.3), "×15");
        assert_eq!(ratio_text(7.3e-3), "×7.3e-3");
        assert_eq!(ratio_text(2.5e4), "×2.5e4");
    }

    fn row(key: &'static str, trajectory: &'static str, unit: &'static str) -> ComparisonRow {
        ComparisonRow {
            key,
            trajectory,
            quantity: "q",
            unit,
            source: "§4",
            paper: 1.0,
            cells: Vec::new(),
        }
    }

    fn cell_of(ours: Option<f64>, verdict: &str, band: Band) -> ComparisonCell {
        ComparisonCell {
            column: "paper-method",
            ours,
            ratio: ours,
            verdict: verdict.to_owned(),
            band,
        }
    }

    /// The cells of the headline table: torques as peaks, a zero settling time spelled out,
    /// the verdict's reason kept where it is one of the three special cases and `|` escaped.
    #[test]
    fn comparison_cells_say_value_ratio_and_verdict() {
        let torque = row("circle.torque", "circle", "N m");
        let c = cell_of(Some(23.21), "differs (peak above the bound)", Band::Differs);
        assert_eq!(
            comparison_cell(&torque, &c),
            "peak \\|τ\\| 23.21 N m · ×23 · differs (peak above the bound)"
        );
        let settle = row("circle.settle_x", "circle", "s");
        let never = ComparisonCell {
            ratio: None,
            ..cell_of(
                Some(0.0),
                "differs (never above the threshold)",
                Band::Differs,
            )
        };
        assert_eq!(
            comparison_cell(&settle, &never),
            "0 s (never above 1e-3) · differs (never above the threshold)"
        );
        let level = row("circle.ex_after_2s", "circle", "m");
        let same = cell_of(
            Some(0.13),
            "same order (ours smaller, ×0.13)",
            Band::SameOrder,
        );
        assert_eq!(
            comparison_cell(&level, &same),
            "0.1300 m · ×0.13 · same order"
        );
        let speed = cell_of(Some(1.0), "agrees", Band::ByConstruction);
        assert_eq!(
            comparison_cell(&level, &speed),
            "1.000 m · ×1.00 · by construction (not counted)"
        );
        let weights = row("weights.q1", "weights", "");
        assert_eq!(value_cell(&weights, Some(12.594)), "12.59");
        assert_eq!(value_cell(&settle, None), "does not settle");
        assert_eq!(value_cell(&level, None), "—");
    }
}
