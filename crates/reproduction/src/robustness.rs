//! The robustness study and the sampled-data comparison on the paper's circle: the
//! built-in Monte Carlo study of `mecanum::robustness` (`fixtures/robustness/default.toml`) and
//! the continuous-versus-discrete design comparison at the study's default periods. The files
//! are rendered by the library (`study_files`, `sampled_data_files`, the same as
//! `mecanum robustness --sampled-data`) and written unchanged under `robustness/`; the headline
//! numbers go into `results.json`, the report and the golden file.

use std::path::Path;

use anyhow::{Context, Result};
use mecanum::robustness::{
    ConfigurationResult, OutputFile, Percentiles, SampledDataComparison, SampledDataRow, Study,
    StudyResult, describe, run_study, sampled_data_comparison, sampled_data_files, study_files,
};
use mecanum::scenario::Scenario;
use serde::Serialize;

use crate::timings::Timings;

/// The subdirectory of the output directory that holds the study's files.
pub(crate) const DIRECTORY: &str = "robustness";

/// What the study and the comparison computed, before it is written.
pub(crate) struct RobustnessRun {
    /// The Monte Carlo study.
    pub(crate) study: StudyResult,
    /// The sampled-data comparison.
    pub(crate) sampled: SampledDataComparison,
}

/// Runs the built-in study and the sampled-data comparison on `circle`, each timed as its own
/// part.
pub(crate) fn run(circle: &Scenario, timings: &mut Timings) -> Result<RobustnessRun> {
    let study = Study::builtin().context("reading the built-in robustness study")?;
    let name = format!(
        "robustness study ({} configurations × {} closed-loop runs)",
        study.configurations.len(),
        study.runs
    );
    let result = timings.time(&name, || {
        run_study(circle, &study, &|| {}).context("running the robustness study")
    })?;
    let sampled = timings.time(
        "sampled-data comparison (continuous vs discrete LQR design)",
        || {
            sampled_data_comparison(circle, &study.sampled_data_periods)
                .context("running the sampled-data comparison")
        },
    )?;
    Ok(RobustnessRun {
        study: result,
        sampled,
    })
}

/// Writes the library's files of the study and the comparison into `out/robustness/` and
/// returns their names (in the library's order).
pub(crate) fn write_files(out: &Path, run: &RobustnessRun) -> Result<Vec<String>> {
    let mut files: Vec<OutputFile> =
        study_files(&run.study).context("rendering the robustness study's files")?;
    files
        .extend(sampled_data_files(&run.sampled).context("rendering the sampled-data comparison")?);
    let directory = out.join(DIRECTORY);
    for file in &files {
        let path = directory.join(&file.name);
        mecanum::output::write_atomically(&path, file.contents.as_bytes())
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(files.into_iter().map(|f| f.name).collect())
}

/// One configuration of the study, as `results.json` holds it.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct ConfigurationRecord {
    /// The configuration's name (`nominal`, `parameters-10`, ...).
    pub(crate) name: String,
    /// Its perturbations, for people.
    pub(crate) description: String,
    /// Closed-loop runs.
    pub(crate) runs: usize,
    /// Runs that diverged.
    pub(crate) diverged: usize,
    /// Share of diverged runs, in [0, 1].
    pub(crate) diverged_share: f64,
    /// Share of runs whose settled max |e_x| or |e_y| exceeds the error bound (diverged runs
    /// included), in [0, 1].
    pub(crate) exceeded_share: f64,
    /// The paper's objective over the completed runs.
    pub(crate) objective: Option<Percentiles>,
    /// max(settled max |e_x|, settled max |e_y|), m, over the completed runs.
    pub(crate) settled_max_position_error: Option<Percentiles>,
    /// Settled max |e_θ|, rad, over the completed runs.
    pub(crate) settled_max_heading_error: Option<Percentiles>,
    /// Peak |τ_i| (after saturation), N m, over the completed runs.
    pub(crate) peak_torque: Option<Percentiles>,
}

impl ConfigurationRecord {
    fn new(c: &ConfigurationResult) -> Self {
        Self {
            name: c.configuration.name.clone(),
            description: describe(&c.configuration),
            runs: c.runs,
            diverged: c.diverged,
            diverged_share: c.diverged_share(),
            exceeded_share: c.exceeded_share(),
            objective: c.objective,
            settled_max_position_error: c.settled_max_position_error,
            settled_max_heading_error: c.settled_max_abs_error[2],
            peak_torque: c.peak_torque,
        }
    }
}

/// The study and the comparison, as `results.json` holds them.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct RobustnessRecord {
    /// The scenario both ran on.
    pub(crate) scenario: String,
    /// The study's seed.
    pub(crate) seed: u64,
    /// Runs per configuration.
    pub(crate) runs_per_configuration: usize,
    /// The error bound of the "exceeded" share, m.
    pub(crate) error_bound: f64,
    /// The controller's sample period in the study, s.
    pub(crate) control_period: Option<f64>,
    /// Settled metrics are taken over [settling_time, duration], s.
    pub(crate) settling_time: f64,
    /// One record per configuration, in study order.
    pub(crate) configurations: Vec<ConfigurationRecord>,
    /// The continuous design's breakdown period T*, s (`None`: stable up to the search limit).
    pub(crate) continuous_breakdown_period: Option<f64>,
    /// The sampled-data comparison, one row per period (ascending).
    pub(crate) sampled_data: Vec<SampledDataRow>,
    /// The files written under `robustness/`.
    pub(crate) files: Vec<String>,
}

impl RobustnessRecord {
    /// The record of `run`, whose files are `files`.
    pub(crate) fn new(run: &RobustnessRun, files: Vec<String>) -> Self {
        let s = &run.study;
        Self {
            scenario: s.scenario.clone(),
            seed: s.study.seed,
            runs_per_configuration: s.study.runs,
            error_bound: s.study.error_bound,
            control_period: s.simulation.control_period,
            settling_time: s.simulation.settling_time,
            configurations: s
                .configurations
                .iter()
                .map(ConfigurationRecord::new)
                .collect(),
            continuous_breakdown_period: run.sampled.breakdown,
            sampled_data: run.sampled.rows.clone(),
            files,
        }
    }
}

/// The golden key of a sample period: milliseconds, without trailing zeros (`10ms`, `0.5ms`).
pub(crate) fn period_key(period: f64) -> String {
    let ms = (period * 1e6).round() / 1e3;
    format!("{ms}ms")
}

/// A small hand-made record for the tests of the report and the golden keys: two
/// configurations (one with every run diverged) and two periods (the continuous design diverged
/// at the second).
#[cfg(test)]
pub(crate) fn sample_record() -> RobustnessRecord {
    use mecanum::robustness::DesignOutcome;
    let summary = |median: f64, worst: f64| Percentiles {
        count: 10,
        p5: median / 2.0,
        p25: median,
        median,
        p75: median,
        p95: worst,
        worst,
    };
    let configuration =
        |name: &str, diverged: usize, objective: Option<Percentiles>| ConfigurationRecord {
            name: name.to_owned(),
            description: "none".to_owned(),
            runs: 10,
            diverged,
            diverged_share: diverged as f64 / 10.0,
            exceeded_share: diverged as f64 / 10.0,
            objective,
            settled_max_position_error: objective,
            settled_max_heading_error: objective,
            peak_torque: objective,
        };
    let completed = |rho: f64, objective: f64| DesignOutcome {
        spectral_radius: rho,
        objective: Some(objective),
        settled_max_position_error: Some(1e-8),
        settled_max_heading_error: Some(1e-8),
        peak_torque: Some(29.0),
        diverged_at: None,
        diverged_quantity: None,
    };
    RobustnessRecord {
        scenario: "paper-circle".to_owned(),
        seed: 1,
        runs_per_configuration: 10,
        error_bound: 0.05,
        control_period: Some(0.01),
        settling_time: 3.0,
        configurations: vec![
            configuration("nominal", 0, Some(summary(2e-3, 2e-3))),
            configuration("wild", 10, None),
        ],
        continuous_breakdown_period: Some(0.0968),
        sampled_data: vec![
            SampledDataRow {
                period: 0.01,
                continuous: completed(0.86, 2e-3),
                discrete: completed(0.87, 2.2e-3),
            },
            SampledDataRow {
                period: 0.097,
                continuous: DesignOutcome {
                    spectral_radius: 1.003,
                    objective: None,
                    settled_max_position_error: None,
                    settled_max_heading_error: None,
                    peak_torque: None,
                    diverged_at: Some(2.261),
                    diverged_quantity: Some("x_dot"),
                },
                discrete: completed(0.28, 2.03e-3),
            },
        ],
        files: vec![
            "envelope-nominal.svg".to_owned(),
            "boxplot-objective.svg".to_owned(),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn period_keys_are_readable_milliseconds() {
        assert_eq!(period_key(0.01), "10ms");
        assert_eq!(period_key(0.001), "1ms");
        assert_eq!(period_key(0.0005), "0.5ms");
        // 0.1 − 0.004 is not exactly 0.096 in binary; the key still is.
        assert_eq!(period_key(0.1 - 0.004), "96ms");
    }
}
