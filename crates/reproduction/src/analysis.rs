//! Numbers taken from a run's full log beyond the simulator's own metrics: the error maxima
//! after the times the paper quotes, settling times, velocity ranges and how long the torques
//! exceed the paper's ±1.5 N m.

use mecanum_sim::{LogRow, Metrics};
use serde::Serialize;

/// Threshold of the settling time (the one `simulate --plot` draws).
pub(crate) use mecanum::run_plots::SETTLING_THRESHOLD;

/// Start times (s) of the windows over which the maxima of |e| are taken: the paper quotes
/// its circle errors "after two seconds", the figure-eight's e_y and e_θ "after three
/// seconds" and its e_x "after about 15 seconds".
pub(crate) const WINDOW_STARTS: [f64; 3] = [2.0, 3.0, 15.0];

/// The paper's torque bound (conclusion: "between (±1.5) N/m", read as N m).
pub(crate) const PAPER_TORQUE_BOUND: f64 = 1.5;

/// Start of the window (s) over which the "settled" velocity ranges are taken: after the
/// start-up transient, the counterpart of the paper's smooth velocities in figures 4a and 6a.
pub(crate) const VELOCITY_WINDOW_START: f64 = 2.0;

/// max |e| per axis over [start, T].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct ErrorWindow {
    /// Window start, s.
    pub(crate) from: f64,
    /// max |e_x| (m), |e_y| (m), |e_θ| (rad) over the window.
    pub(crate) max_abs_error: [f64; 3],
}

/// Everything the report says about one closed-loop run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct RunSummary {
    /// The paper's objective √(1/N Σ (e_x² + e_y² + e_θ²)) over the whole run.
    pub(crate) objective: f64,
    /// max |e| per axis over the whole run (m, m, rad).
    pub(crate) max_abs_error: [f64; 3],
    /// max |e| per axis over [settling_time, T] of the scenario (3 s).
    pub(crate) settled_max_abs_error: [f64; 3],
    /// |e| per axis at t = T.
    pub(crate) final_abs_error: [f64; 3],
    /// max |e| per axis after each of [`WINDOW_STARTS`].
    pub(crate) windows: Vec<ErrorWindow>,
    /// Per axis, the first time after which |e| < [`SETTLING_THRESHOLD`] until the end
    /// (s); `None` if it is above the threshold at the end.
    pub(crate) settling_time: [Option<f64>; 3],
    /// Smallest and largest applied wheel torque over all wheels, N m.
    pub(crate) torque_range: [f64; 2],
    /// Time during which some wheel torque exceeds [`PAPER_TORQUE_BOUND`] in magnitude, s.
    pub(crate) time_above_torque_bound: f64,
    /// max |τ| over all wheels after [`VELOCITY_WINDOW_START`], N m.
    pub(crate) settled_peak_torque: f64,
    /// Range of (ẋ, ẏ, θ̇) over the whole run: [[min, max]; 3], m/s, m/s, rad/s.
    pub(crate) velocity_range: [[f64; 2]; 3],
    /// Range of (ẋ, ẏ, θ̇) after [`VELOCITY_WINDOW_START`].
    pub(crate) settled_velocity_range: [[f64; 2]; 3],
    /// Smallest and largest wheel speed φ̇_i, rad/s.
    pub(crate) wheel_speed_range: [f64; 2],
    /// Integration steps.
    pub(crate) steps: usize,
}

impl RunSummary {
    /// Combines the simulator's metrics with what the log adds.
    pub(crate) fn new(metrics: &Metrics, log: &[LogRow]) -> Self {
        let windows = WINDOW_STARTS
            .iter()
            .map(|&from| ErrorWindow {
                from,
                max_abs_error: window_max_abs_error(log, from),
            })
            .collect();
        let settling_time = [0, 1, 2].map(|axis| settling_time(log, axis, SETTLING_THRESHOLD));
        Self {
            objective: metrics.objective,
            max_abs_error: metrics.max_abs_error,
            settled_max_abs_error: metrics.settled_max_abs_error,
            final_abs_error: metrics.final_abs_error,
            windows,
            settling_time,
            torque_range: [metrics.torque_min, metrics.torque_max],
            time_above_torque_bound: time_above(log, PAPER_TORQUE_BOUND),
            settled_peak_torque: log
                .iter()
                .filter(|row| row.t >= VELOCITY_WINDOW_START)
                .map(|row| row.torques.amax())
                .fold(0.0, f64::max),
            velocity_range: velocity_range(log, 0.0),
            settled_velocity_range: velocity_range(log, VELOCITY_WINDOW_START),
            wheel_speed_range: [metrics.wheel_speed_min, metrics.wheel_speed_max],
            steps: metrics.steps,
        }
    }

    /// max |e| per axis after `from` (one of [`WINDOW_STARTS`]).
    pub(crate) fn error_after(&self, from: f64) -> Option<[f64; 3]> {
        self.windows
            .iter()
            .find(|w| w.from == from)
            .map(|w| w.max_abs_error)
    }

    /// The larger of |min τ| and |max τ|, N m.
    pub(crate) fn peak_torque(&self) -> f64 {
        self.torque_range[0].abs().max(self.torque_range[1].abs())
    }
}

/// max |e| per axis over the rows with t ≥ `from`.
fn window_max_abs_error(log: &[LogRow], from: f64) -> [f64; 3] {
    let mut max = [0.0f64; 3];
    for row in log.iter().filter(|row| row.t >= from) {
        for (axis, m) in max.iter_mut().enumerate() {
            *m = m.max(row.error[axis].abs());
        }
    }
    max
}

/// The time of the first row after the last row at which |e_axis| ≥ `threshold`: 0 if it is
/// never reached, `None` if the last row is still at or above it.
pub(crate) fn settling_time(log: &[LogRow], axis: usize, threshold: f64) -> Option<f64> {
    match log
        .iter()
        .rposition(|row| row.error[axis].abs() >= threshold)
    {
        None => Some(0.0),
        Some(last) => log.get(last + 1).map(|row| row.t),
    }
}

/// Total duration of the steps during which some |τ_i| > `bound` (row k's torques act over
/// [t_k, t_k+1]).
fn time_above(log: &[LogRow], bound: f64) -> f64 {
    log.windows(2)
        .filter(|pair| pair[0].torques.amax() > bound)
        .map(|pair| pair[1].t - pair[0].t)
        .sum()
}

/// [[min, max]; 3] of q̇ over the rows with t ≥ `from`.
fn velocity_range(log: &[LogRow], from: f64) -> [[f64; 2]; 3] {
    let mut range = [[f64::INFINITY, f64::NEG_INFINITY]; 3];
    for row in log.iter().filter(|row| row.t >= from) {
        for (axis, r) in range.iter_mut().enumerate() {
            let v = row.state.q_dot[axis];
            r[0] = r[0].min(v);
            r[1] = r[1].max(v);
        }
    }
    range
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{self, summary_of};

    /// A row with e_x = `e` (e_y = 0, e_θ = 2e-3 rad, always above the settling threshold) and
    /// the first wheel's torque `tau`.
    fn row(t: f64, e: f64, tau: f64) -> LogRow {
        test_support::row(t, [e, 0.0, 2e-3], [0.0; 3], [tau, 0.0, 0.0, 0.0])
    }

    #[test]
    fn settling_time_is_the_row_after_the_last_crossing() {
        let log = [
            row(0.0, 0.1, 0.0),
            row(1.0, 1e-4, 0.0),
            row(2.0, 2e-3, 0.0),
            row(3.0, 1e-4, 0.0),
        ];
        assert_eq!(settling_time(&log, 0, 1e-3), Some(3.0));
        assert_eq!(settling_time(&log, 1, 1e-3), Some(0.0)); // never above
        assert_eq!(settling_time(&log, 2, 1e-3), None); // still above at the end
    }

    #[test]
    fn time_above_counts_whole_steps() {
        let log = [
            row(0.0, 0.0, 2.0),
            row(0.5, 0.0, -3.0),
            row(1.5, 0.0, 1.0),
            row(2.0, 0.0, 9.0),
        ];
        // Steps [0, 0.5] and [0.5, 1.5] exceed; the last row's torque acts on no step.
        assert_eq!(time_above(&log, 1.5), 1.5);
    }

    /// The log-derived numbers agree with the simulator's own metrics where they overlap, on a
    /// real closed-loop run (3.5 s of the paper's circle from rest).
    #[test]
    fn summary_agrees_with_the_simulator_metrics() {
        let text = "[robot]\npreset = \"paper\"\n[trajectory]\n\
                    [initial]\npose = [1.0, 0.0, 1.5707963267948966]\n\
                    [simulation]\nduration = 3.5\nsettling_time = 3.0\n";
        let scenario = mecanum::scenario::Scenario::from_toml_str(
            text,
            "short.toml",
            std::path::Path::new("."),
        )
        .unwrap();
        let out = scenario.run(mecanum_sim::Recording::FullLog).unwrap();
        let s = RunSummary::new(&out.metrics, &out.log);
        // The same rows (t ≥ 3 s) and the same max: bit-identical.
        assert_eq!(s.error_after(3.0), Some(out.metrics.settled_max_abs_error));
        assert_eq!(s.error_after(0.0), None); // not one of WINDOW_STARTS
        assert_eq!(
            window_max_abs_error(&out.log, 0.0),
            out.metrics.max_abs_error
        );
        for axis in 0..3 {
            let t = s.settling_time[axis].unwrap();
            let (before, after): (Vec<&LogRow>, Vec<&LogRow>) =
                out.log.iter().partition(|r| r.t < t);
            assert!(
                after
                    .iter()
                    .all(|r| r.error[axis].abs() < SETTLING_THRESHOLD)
            );
            if let Some(last) = before.last() {
                assert!(last.error[axis].abs() >= SETTLING_THRESHOLD);
            }
        }
        // This run starts from rest: the start-up peak exceeds the paper's bound.
        assert!(s.time_above_torque_bound > 0.0);
        assert!(s.peak_torque() > PAPER_TORQUE_BOUND);
    }

    #[test]
    fn windows_start_at_their_time() {
        let log = [
            row(0.0, 0.5, 0.0),
            row(2.0, -0.25, 0.0),
            row(3.0, 0.125, 0.0),
        ];
        assert_eq!(window_max_abs_error(&log, 2.0)[0], 0.25);
        assert_eq!(window_max_abs_error(&log, 3.0)[0], 0.125);
        assert_eq!(window_max_abs_error(&log, 0.0)[0], 0.5);
    }

    /// e_x = e₀ exp(−t/τ) sampled every h crosses the threshold at t* = τ ln(e₀/threshold):
    /// the settling time is the first sample after t*, exactly (the samples are k·h).
    #[test]
    fn settling_time_of_an_exponential_decay() {
        let (e0, tau, h) = (0.1, 0.5, 1e-3);
        let log: Vec<LogRow> = (0..=4000)
            .map(|k| {
                let t = k as f64 * h;
                test_support::row(t, [e0 * (-t / tau).exp(), 0.0, 0.0], [0.0; 3], [0.0; 4])
            })
            .collect();
        let crossing = tau * (e0 / SETTLING_THRESHOLD).ln(); // 2.3026 s
        let first_after = (crossing / h).floor() as usize + 1;
        assert_eq!(
            settling_time(&log, 0, SETTLING_THRESHOLD),
            Some(log[first_after].t)
        );
        assert!(log[first_after - 1].t < crossing && crossing < log[first_after].t);
    }

    /// τ = 3 sin(2πt) exceeds 1.5 N m where |sin 2πt| > 1/2: 2/3 of each period. On a grid of
    /// step h each of the four crossings per period is off by less than one step, hence the
    /// tolerance 4h.
    #[test]
    fn time_above_a_sine_is_two_thirds_of_its_period() {
        let h = 1e-4;
        let log: Vec<LogRow> = (0..=10_000)
            .map(|k| {
                let t = k as f64 * h;
                let tau = 3.0 * (2.0 * std::f64::consts::PI * t).sin();
                test_support::row(t, [0.0; 3], [0.0; 3], [0.0, 0.0, -tau, 0.0])
            })
            .collect();
        let above = time_above(&log, PAPER_TORQUE_BOUND);
        assert!((above - 2.0 / 3.0).abs() <= 4.0 * h, "{above}");
    }

    /// ẋ = t − 1, ẏ = −2ẋ, θ̇ = 0.4 on t = 0, 0.5, …, 3 (exact binary fractions): the ranges
    /// over the run and after 2 s are those of the lines.
    #[test]
    fn velocity_ranges_of_straight_lines() {
        let log: Vec<LogRow> = (0..=6)
            .map(|k| {
                let t = 0.5 * k as f64;
                test_support::row(t, [0.0; 3], [t - 1.0, 2.0 - 2.0 * t, 0.4], [0.0; 4])
            })
            .collect();
        assert_eq!(
            velocity_range(&log, 0.0),
            [[-1.0, 2.0], [-4.0, 2.0], [0.4, 0.4]]
        );
        assert_eq!(
            velocity_range(&log, VELOCITY_WINDOW_START),
            [[1.0, 2.0], [-4.0, -2.0], [0.4, 0.4]]
        );
    }

    /// The summary of a hand-made log: the start-up torque peak counts in the range and the
    /// time above the bound but not in the settled peak; the windows and the settled window of
    /// the simulator's metrics see the same rows.
    #[test]
    fn summary_of_a_hand_made_log() {
        let log = [
            row(0.0, 0.2, 9.0),
            row(1.0, -0.1, -3.0),
            row(2.0, 0.05, 1.0),
            row(3.0, -0.01, -1.2),
            row(4.0, 1e-4, 0.5),
        ];
        let s = summary_of(&log, 3.0);
        assert_eq!(s.torque_range, [-3.0, 9.0]);
        assert_eq!(s.peak_torque(), 9.0);
        assert_eq!(s.settled_peak_torque, 1.2);
        assert_eq!(s.time_above_torque_bound, 2.0); // [0, 1] and [1, 2]
        assert_eq!(s.error_after(2.0).map(|e| e[0]), Some(0.05));
        assert_eq!(s.error_after(3.0), Some(s.settled_max_abs_error));
        assert_eq!(s.error_after(15.0).map(|e| e[0]), Some(0.0)); // no row after 15 s
        assert_eq!(s.settling_time, [Some(4.0), Some(0.0), None]);
        assert_eq!(s.max_abs_error[0], 0.2);
        assert_eq!(s.steps, log.len() - 1);
    }
}
