//! Per-configuration statistics of a study: distributions of the figures of merit over the
//! completed runs, the shares of diverged and out-of-bound runs, and the error envelope (over
//! the first [`MAX_ENVELOPE_RUNS`] runs, so that its memory is bounded whatever the run
//! count).

use super::outcome::{Divergence, MonteCarloRun, RunMetrics};
use super::quantile::{Percentiles, nearest_rank, sorted};
use super::study::Configuration;

/// The most runs per configuration whose error over time is kept for the envelope: the first
/// ones in run order (a study's runs are exchangeable draws, so these are a sample of the
/// same distribution). 1,000 runs of the default 20 s grid at 10 ms are 16 MB; every run's
/// figures of merit are kept all the same, so their percentiles are over all runs.
pub const MAX_ENVELOPE_RUNS: usize = 1000;

/// The error envelope of a configuration: nearest-rank percentiles over its first
/// min(runs, [`MAX_ENVELOPE_RUNS`]) runs of the position error |(e_x, e_y)| (m) at each time
/// of the envelope grid. A diverged run counts as +∞ from its divergence on, so a band that
/// reaches a diverged run is infinite (written as `null` in JSON and `inf` in CSV).
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// 5th percentile per grid time.
    pub p5: Vec<f64>,
    /// Median per grid time.
    pub median: Vec<f64>,
    /// 95th percentile per grid time.
    pub p95: Vec<f64>,
}

/// The statistics of one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigurationResult {
    /// The configuration.
    pub configuration: Configuration,
    /// Number of runs.
    pub runs: usize,
    /// Runs that diverged ([`mecanum_sim::SimError::Diverged`]).
    pub diverged: usize,
    /// Runs whose settled max |e_x| or |e_y| exceeds the study's error bound, diverged runs
    /// included.
    pub exceeded: usize,
    /// The earliest divergence (run index within the configuration, where and why), if any.
    pub first_divergence: Option<(usize, Divergence)>,
    /// The paper's objective over the completed runs.
    pub objective: Option<Percentiles>,
    /// max |e_x| (m), |e_y| (m), |e_θ| (rad) over each whole run.
    pub max_abs_error: [Option<Percentiles>; 3],
    /// max |e_x|, |e_y|, |e_θ| after the settling time.
    pub settled_max_abs_error: [Option<Percentiles>; 3],
    /// max(settled max |e_x|, settled max |e_y|), m: the quantity compared with the error bound.
    pub settled_max_position_error: Option<Percentiles>,
    /// Peak |τ_i| over wheels and steps, N m (after saturation).
    pub peak_torque: Option<Percentiles>,
    /// The error envelope over time.
    pub envelope: Envelope,
}

impl ConfigurationResult {
    /// The statistics of `runs` (in run order) and of `envelopes`, the error over time of the
    /// first runs (at most [`MAX_ENVELOPE_RUNS`] are used; each up to its divergence, if
    /// any); `grid_len` is the length of the envelope grid.
    pub fn new(
        configuration: Configuration,
        runs: &[MonteCarloRun],
        envelopes: &[Vec<f64>],
        error_bound: f64,
        grid_len: usize,
    ) -> Self {
        // One column of values at a time: no copy of the runs.
        let completed = || runs.iter().filter_map(MonteCarloRun::completed);
        let summary =
            |f: &dyn Fn(&RunMetrics) -> f64| Percentiles::of(completed().map(f).collect());
        let position = |m: &RunMetrics| m.settled_max_abs_error[0].max(m.settled_max_abs_error[1]);
        let diverged = runs.len() - completed().count();
        let exceeded = diverged + completed().filter(|m| position(m) > error_bound).count();
        let first_divergence = runs
            .iter()
            .enumerate()
            .filter_map(|(i, r)| r.divergence().map(|d| (i, d)))
            .min_by(|a, b| a.1.time.total_cmp(&b.1.time));
        Self {
            configuration,
            runs: runs.len(),
            diverged,
            exceeded,
            first_divergence,
            objective: summary(&|m| m.objective),
            max_abs_error: [0, 1, 2].map(|axis| summary(&|m| m.max_abs_error[axis])),
            settled_max_abs_error: [0, 1, 2]
                .map(|axis| summary(&|m| m.settled_max_abs_error[axis])),
            settled_max_position_error: summary(&position),
            peak_torque: summary(&|m| m.peak_torque),
            envelope: envelope(
                &envelopes[..envelopes.len().min(MAX_ENVELOPE_RUNS)],
                grid_len,
            ),
        }
    }

    /// Share of runs that diverged, in [0, 1].
    pub fn diverged_share(&self) -> f64 {
        share(self.diverged, self.runs)
    }

    /// Share of runs that exceeded the error bound (diverged ones included), in [0, 1].
    pub fn exceeded_share(&self) -> f64 {
        share(self.exceeded, self.runs)
    }
}

fn share(count: usize, total: usize) -> f64 {
    if total == 0 {
        0.0
    } else {
        count as f64 / total as f64
    }
}

/// Percentiles over runs at each grid index, missing samples (after a divergence) as +∞.
fn envelope(runs: &[Vec<f64>], grid_len: usize) -> Envelope {
    let mut out = Envelope {
        p5: Vec::with_capacity(grid_len),
        median: Vec::with_capacity(grid_len),
        p95: Vec::with_capacity(grid_len),
    };
    for j in 0..grid_len {
        let column = sorted(
            runs.iter()
                .map(|r| r.get(j).copied().unwrap_or(f64::INFINITY))
                .collect(),
        );
        out.p5.push(nearest_rank(&column, 5).unwrap_or(f64::NAN));
        out.median
            .push(nearest_rank(&column, 50).unwrap_or(f64::NAN));
        out.p95.push(nearest_rank(&column, 95).unwrap_or(f64::NAN));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robustness::outcome::RunMetrics;

    fn completed(objective: f64, settled_y: f64) -> MonteCarloRun {
        MonteCarloRun::Completed(RunMetrics {
            objective,
            max_abs_error: [0.1, 0.2, 0.3],
            settled_max_abs_error: [0.001, settled_y, 0.0],
            peak_torque: objective * 10.0,
        })
    }

    #[test]
    fn shares_summaries_and_envelope() {
        let mut runs: Vec<MonteCarloRun> = (1..=19)
            .map(|i| completed(f64::from(i), 0.01 * f64::from(i)))
            .collect();
        let mut envelopes: Vec<Vec<f64>> = (1..=19).map(|i| vec![f64::from(i); 3]).collect();
        runs.push(MonteCarloRun::Diverged(Divergence {
            time: 0.5,
            quantity: "x_dot",
        }));
        envelopes.push(vec![100.0]);
        let result =
            ConfigurationResult::new(Configuration::nominal("t"), &runs, &envelopes, 0.155, 3);
        assert_eq!((result.runs, result.diverged), (20, 1));
        // Settled |e_y| = 0.16 .. 0.19 exceed 0.155 (4 runs), plus the diverged run.
        assert_eq!(result.exceeded, 5);
        assert_eq!(result.exceeded_share(), 0.25);
        assert_eq!(result.diverged_share(), 0.05);
        let objective = result.objective.expect("completed runs");
        // 19 completed objectives 1..=19: median k = ⌈9.5⌉ = 10, p95 k = ⌈18.05⌉ = 19.
        assert_eq!(
            (
                objective.count,
                objective.median,
                objective.p95,
                objective.worst
            ),
            (19, 10.0, 19.0, 19.0)
        );
        assert_eq!(result.peak_torque.expect("completed").worst, 190.0);
        assert_eq!(result.first_divergence.map(|d| d.0), Some(19));
        // Grid index 0: values 1..=19 and 100 → p95 (k = 19) = 19; later: the diverged run is +∞.
        assert_eq!(result.envelope.p95[0], 19.0);
        assert_eq!(result.envelope.median[1], 10.0);
        assert_eq!(result.envelope.p95[2], 19.0);
        assert_eq!(result.envelope.p5[2], 1.0);
    }

    #[test]
    fn all_diverged_has_no_summaries() {
        let runs = vec![MonteCarloRun::Diverged(Divergence {
            time: 1.0,
            quantity: "y_dot",
        })];
        let result =
            ConfigurationResult::new(Configuration::nominal("d"), &runs, &[Vec::new()], 0.05, 2);
        assert!(result.objective.is_none());
        assert_eq!(result.exceeded, 1);
        assert_eq!(result.envelope.median, vec![f64::INFINITY; 2]);
    }

    #[test]
    fn the_envelope_is_over_the_first_runs_and_the_summaries_over_all() {
        // 1,000 runs at 1 m, then 500 at 10 m: the envelope sees the first 1,000 only.
        let runs: Vec<MonteCarloRun> = (0..MAX_ENVELOPE_RUNS + 500)
            .map(|i| completed(if i < MAX_ENVELOPE_RUNS { 1.0 } else { 10.0 }, 0.0))
            .collect();
        let envelopes: Vec<Vec<f64>> = (0..MAX_ENVELOPE_RUNS + 500)
            .map(|i| vec![if i < MAX_ENVELOPE_RUNS { 1.0 } else { 10.0 }])
            .collect();
        let result =
            ConfigurationResult::new(Configuration::nominal("n"), &runs, &envelopes, 0.1, 1);
        assert_eq!(result.envelope.p95, [1.0]);
        let objective = result.objective.expect("completed");
        assert_eq!((objective.count, objective.p95), (1500, 10.0));
    }
}
