//! Logarithmic axes with readable labels: at decades (every k-th decade when there are many),
//! at 1-2-5 or 1…9 mantissas on a range of about a decade, and at round values on a range
//! narrower than that. plotters' own logarithmic axis labels every minor tick, which prints
//! `1.0e-3` over `9.0e-4` over `8.0e-4` …

use plotters::coord::combinators::{BindKeyPoints, IntoLogRange, LogCoord, WithKeyPoints};

/// Most decades on an axis that still gets minor grid lines.
const MINOR_LINES_UP_TO: f64 = 6.0;

/// The logarithmic coordinate of [`log_axis`].
pub type LogAxis = WithKeyPoints<LogCoord<f64>>;

/// A logarithmic axis over [`lo`, `hi`] (both positive, `lo` < `hi`) with at most
/// `max_labels` labels at round values (see the module) and, over a few decades, light grid
/// lines at the other mantissas 2…9 of each decade.
pub fn log_axis(lo: f64, hi: f64, max_labels: usize) -> LogAxis {
    let labels = label_values(lo, hi, max_labels.max(2));
    // Minor lines at 2…9 only when they are far enough apart to read as a scale (up to
    // MINOR_LINES_UP_TO decades); over more decades they would fill the panel with grey.
    let decades = (hi / lo).log10();
    let light: Vec<f64> = decade_range(lo, hi)
        .filter(|_| decades <= MINOR_LINES_UP_TO)
        .flat_map(|k| (2..10).map(move |m| f64::from(m) * 10f64.powi(k)))
        .filter(|v| *v >= lo && *v <= hi && !labels.iter().any(|l| same(*l, *v)))
        .collect();
    (lo..hi)
        .log_scale()
        .with_key_points(labels)
        .with_light_points(light)
}

/// The exponents k of the decades 10^k that overlap [lo, hi].
fn decade_range(lo: f64, hi: f64) -> std::ops::RangeInclusive<i32> {
    // Finite positive bounds of a figure lie well within i32 exponents.
    (lo.log10().floor() as i32)..=(hi.log10().ceil() as i32)
}

/// Equal to within round-off.
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// The labelled values: decades when three or more are in range (every k-th to stay within
/// `max_labels`), else the sparsest set of round mantissas that gives at least two labels
/// within `max_labels`.
pub(crate) fn label_values(lo: f64, hi: f64, max_labels: usize) -> Vec<f64> {
    let inside = |v: &f64| *v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9);
    let decades: Vec<i32> = decade_range(lo, hi).collect();
    let powers: Vec<f64> = decades
        .iter()
        .map(|k| 10f64.powi(*k))
        .filter(inside)
        .collect();
    // Three or more decades: label decades. Fewer: round mantissas when they fit (two labels
    // alone leave most of the axis unlabelled), else the powers, else linear steps.
    if powers.len() >= 3 {
        // Every `step`-th decade, from a multiple of `step`, so that the labels are evenly
        // spaced and 10⁰ is among them when it is in range.
        let step = powers.len().div_ceil(max_labels).max(1) as i32;
        return decades
            .iter()
            .filter(|k| k.rem_euclid(step) == 0)
            .map(|k| 10f64.powi(*k))
            .filter(inside)
            .collect();
    }
    for mantissas in [
        &[1.0, 2.0, 5.0][..],
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
    ] {
        let values: Vec<f64> = decades
            .iter()
            .flat_map(|k| mantissas.iter().map(move |m| m * 10f64.powi(*k)))
            .filter(inside)
            .collect();
        if values.len() >= 2 && values.len() <= max_labels {
            return values;
        }
    }
    if powers.len() == 2 {
        return powers;
    }
    linear_labels(lo, hi, max_labels)
}

/// Round values at a 1-2-5 step in a narrow range (less than a factor 2 or so).
fn linear_labels(lo: f64, hi: f64, max_labels: usize) -> Vec<f64> {
    let span = hi - lo;
    let magnitude = 10f64.powf(span.log10().floor());
    let step = [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|step| ((span / step).floor() as usize) < max_labels)
        .unwrap_or(span);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

/// Superscript digits, for exponents.
fn superscript(exponent: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut text = String::new();
    if exponent < 0 {
        text.push('⁻');
    }
    for digit in exponent.unsigned_abs().to_string().bytes() {
        text.push(DIGITS[usize::from(digit - b'0')]);
    }
    text
}

/// The label of a value on a logarithmic axis: `10⁻³` for a power of ten, `2·10⁻³` or
/// `2.5·10⁻³` otherwise (at most three significant digits, trailing zeros dropped).
pub fn log_label(value: &f64) -> String {
    if !(value.is_finite() && *value > 0.0) {
        return format!("{value}");
    }
    let mut exponent = value.log10().floor() as i32;
    let mut mantissa = value / 10f64.powi(exponent);
    // Round-off can put 1000 at 9.999…·10²: renormalise after rounding the mantissa.
    mantissa = (mantissa * 100.0).round() / 100.0;
    if mantissa >= 10.0 {
        mantissa /= 10.0;
        exponent += 1;
    }
    let power = format!("10{}", superscript(exponent));
    if same(mantissa, 1.0) {
        return power;
    }
    let digits = format!("{mantissa:.2}");
    let digits = digits.trim_end_matches('0').trim_end_matches('.');
    format!("{digits}·{power}")
}
