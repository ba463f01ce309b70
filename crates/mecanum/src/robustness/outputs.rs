//! The complete set of output files of a study and of the sampled-data comparison, as
//! (file name, contents) pairs, so that the command line and the reproduction report write the
//! same files. Everything is rendered in memory; nothing here touches the file system.

use super::error::RobustnessError;
use super::figures::{BoxPlotMetric, FigureError, box_plot_svg, envelope_svg};
use super::monte_carlo::StudyResult;
use super::report::{envelope_csv, study_json, study_markdown};
use super::sampled::{SampledDataRow, continuous_breakdown_period, sampled_data_study};
use super::sampled_report::{sampled_data_json, sampled_data_markdown};
use crate::scenario::Scenario;
use mecanum_output::OutputFile;

/// A study's file that cannot be rendered (a document or a figure, in memory: nothing is
/// written here).
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// serde_json failed to encode a document.
    #[error("cannot encode JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// plotters failed to draw a figure.
    #[error(transparent)]
    Figure(#[from] FigureError),
}

/// The study's files: `robustness.json`, `robustness.md`, `envelope.csv`, one
/// `envelope-<configuration>.svg` per configuration and `boxplot-<metric>.svg` per
/// [`BoxPlotMetric`].
///
/// # Errors
/// [`RenderError`] when a document cannot be encoded or a figure drawn.
pub fn study_files(result: &StudyResult) -> Result<Vec<OutputFile>, RenderError> {
    let mut files = vec![
        OutputFile::new("robustness.json", study_json(result)?),
        OutputFile::new("robustness.md", study_markdown(result)),
        OutputFile::new("envelope.csv", envelope_csv(result)),
    ];
    for (i, r) in result.configurations.iter().enumerate() {
        files.push(OutputFile::new(
            format!("envelope-{}.svg", r.configuration.name),
            envelope_svg(result, i)?,
        ));
    }
    for metric in BoxPlotMetric::ALL {
        files.push(OutputFile::new(
            format!("boxplot-{}.svg", metric.slug()),
            box_plot_svg(result, metric)?,
        ));
    }
    Ok(files)
}

/// The sampled-data comparison of a scenario: one row per period and the continuous design's
/// breakdown period.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledDataComparison {
    /// The scenario's name.
    pub scenario: String,
    /// One row per period, ascending.
    pub rows: Vec<SampledDataRow>,
    /// T*, s, where the continuous design's sampled inner loop reaches ρ = 1 (`None` if it
    /// stays stable up to the search limit).
    pub breakdown: Option<f64>,
}

/// Runs [`sampled_data_study`] at `periods` plus the two whole multiples of the scenario's
/// step that bracket the continuous design's breakdown period T* (when T* ≤ 1 s), so that the
/// table shows the continuous design on both sides of its stability limit. The periods are
/// sorted, and periods equal within the simulator's tolerance are merged.
///
/// # Errors
/// As [`sampled_data_study`] and [`continuous_breakdown_period`].
pub fn sampled_data_comparison(
    scenario: &Scenario,
    periods: &[f64],
) -> Result<SampledDataComparison, RobustnessError> {
    let breakdown = continuous_breakdown_period(scenario)?;
    let periods = bracketed_periods(periods, breakdown, scenario.simulation().step);
    Ok(SampledDataComparison {
        scenario: scenario.name().to_owned(),
        rows: sampled_data_study(scenario, &periods)?,
        breakdown,
    })
}

/// `periods` plus the step multiples just below and above `breakdown` (if ≤ 1 s), sorted and
/// without duplicates.
fn bracketed_periods(periods: &[f64], breakdown: Option<f64>, step: f64) -> Vec<f64> {
    let mut out = periods.to_vec();
    if let Some(t) = breakdown.filter(|t| *t <= 1.0) {
        let below = (t / step).floor();
        for multiple in [below, below + 1.0] {
            if multiple >= 1.0 {
                out.push(multiple * step);
            }
        }
    }
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() <= mecanum_sim::MULTIPLE_TOLERANCE * b.abs());
    out
}

/// The comparison's files: `sampled_data.json` and `sampled_data.md`.
///
/// # Errors
/// [`RenderError::Json`] when the document cannot be encoded.
pub fn sampled_data_files(
    comparison: &SampledDataComparison,
) -> Result<Vec<OutputFile>, RenderError> {
    let c = comparison;
    Ok(vec![
        OutputFile::new(
            "sampled_data.json",
            sampled_data_json(&c.scenario, &c.rows, c.breakdown)?,
        ),
        OutputFile::new(
            "sampled_data.md",
            sampled_data_markdown(&c.scenario, &c.rows, c.breakdown),
        ),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bracketing_adds_the_neighbouring_step_multiples_once() {
        let periods = bracketed_periods(&[0.05, 0.01, 0.097], Some(0.09686), 0.001);
        assert_eq!(periods.len(), 4);
        assert_eq!(periods[0], 0.01);
        assert_eq!(periods[1], 0.05);
        assert!((periods[2] - 0.096).abs() < 1e-15);
        assert!((periods[3] - 0.097).abs() < 1e-15);
        assert_eq!(bracketed_periods(&[0.02], Some(5.0), 0.001), vec![0.02]);
        assert_eq!(bracketed_periods(&[0.02], None, 0.001), vec![0.02]);
    }
}
