//! The shared figure pieces: log-axis labels, equal scales, the SVG header.

use super::axes::{ChartLayout, equal_scale, linear_labels, padded_range};
use super::canvas::{SCALE, px, render_svg};
use super::log_axis::{label_values, log_label};

#[test]
fn log_labels_are_decades_spaced_to_fit() {
    // Twelve decades, at most 7 labels: every second decade, from a multiple of two.
    let labels = label_values(1e-12, 1.0, 7);
    assert_eq!(labels.len(), 7, "{labels:?}");
    for (k, v) in (-12..=0).step_by(2).zip(&labels) {
        assert!((v / 10f64.powi(k) - 1.0).abs() < 1e-12, "{labels:?}");
    }
    // Two decades with room: every decade.
    let labels = label_values(1e-4, 1e-2, 10);
    assert_eq!(labels.len(), 3, "{labels:?}");
}

#[test]
fn log_labels_within_a_decade_are_round_mantissas_or_linear_steps() {
    // 1.3e-4 .. 1.3e-2: two powers of ten only; 1-2-5 labels the axis more evenly.
    let labels = label_values(1.3e-4, 1.3e-2, 8);
    assert_eq!(labels.len(), 6, "{labels:?}");
    // 2e-3 .. 9e-3: no power of ten inside; 1-2-5 gives 2e-3, 5e-3.
    let labels = label_values(2e-3, 9e-3, 8);
    assert_eq!(labels.len(), 2, "{labels:?}");
    assert!((labels[0] - 2e-3).abs() < 1e-15 && (labels[1] - 5e-3).abs() < 1e-15);
    // 7.3e-2 .. 8.7e-2: less than a factor 1.2, so evenly stepped round values, all inside.
    let labels = label_values(7.3e-2, 8.7e-2, 8);
    assert!(labels.len() >= 2 && labels.len() <= 8, "{labels:?}");
    assert!(
        labels.iter().all(|v| (7.3e-2..=8.7e-2).contains(v)),
        "{labels:?}"
    );
}

#[test]
fn log_label_writes_powers_and_mantissas() {
    assert_eq!(log_label(&1e-3), "10⁻³");
    assert_eq!(log_label(&1.0), "10⁰");
    assert_eq!(log_label(&1e12), "10¹²");
    assert_eq!(log_label(&2e-3), "2·10⁻³");
    assert_eq!(log_label(&2.5e-3), "2.5·10⁻³");
    // Round-off below a power of ten is still the power.
    assert_eq!(log_label(&(1e3 * (1.0 - 1e-15))), "10³");
}

#[test]
fn equal_scale_gives_both_axes_the_same_units_per_pixel() {
    let plot = (2400.0, 1600.0);
    // Data 2 m wide and 4 m tall on a wide plot: y decides, x is widened about its centre.
    let (x, y) = equal_scale((0.0, 2.0), (-1.0, 3.0), plot);
    let (per_x, per_y) = ((x.end - x.start) / plot.0, (y.end - y.start) / plot.1);
    assert!((per_x - per_y).abs() < 1e-15, "{per_x} vs {per_y}");
    assert!(((x.start + x.end) / 2.0 - 1.0).abs() < 1e-12);
    assert!(
        (y.end - y.start - 4.0).abs() < 1e-12,
        "the taller range is kept"
    );
    assert_eq!(padded_range([1.0, 3.0].into_iter()), (0.9, 3.1));
    assert_eq!(padded_range(std::iter::empty()), (-1.0, 1.0));
}

#[test]
fn plot_size_is_the_plotting_area_plotters_builds() {
    // The equal-scale ranges are computed from `plot_size` before the chart exists: it must be
    // the area plotters then gives the chart, to the pixel.
    let svg = render_svg((800, 500), |root| {
        let layout = ChartLayout::STANDARD;
        let expected = layout.plot_size(root);
        let chart = layout
            .builder(root)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(|e| e.to_string())?;
        let (w, h) = chart.plotting_area().dim_in_pixel();
        assert!(
            (f64::from(w) - expected.0).abs() <= 1.0,
            "{w} vs {}",
            expected.0
        );
        assert!(
            (f64::from(h) - expected.1).abs() <= 1.0,
            "{h} vs {}",
            expected.1
        );
        Ok(())
    })
    .expect("svg");
    assert!(svg.starts_with(&format!(
        "<svg width=\"800\" height=\"500\" viewBox=\"0 0 {} {}\"",
        px(800),
        px(500)
    )));
    assert_eq!(SCALE, 4);
}

#[test]
fn linear_labels_share_their_decimals_and_drop_the_sign_of_zero() {
    let label = linear_labels(-0.001, 0.018);
    assert_eq!(label(&0.01), "0.010");
    assert_eq!(label(&0.016), "0.016");
    assert_eq!(label(&-0.0), "0.000");
    let label = linear_labels(-1.1, 1.1);
    assert_eq!(label(&-0.0), "0.0");
    assert_eq!(label(&-1.0), "-1.0");
    assert_eq!(linear_labels(0.0, 15.7)(&2.0), "2");
}
