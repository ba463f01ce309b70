//! The rows `--plot` draws when the run is streamed: all of them up to [`MAX_FIGURE_ROWS`], so
//! that the figures of such a run are those of its full log; beyond, every k-th row and the
//! last, so that the figures of a long run take bounded memory and an SVG a viewer can open.

use mecanum_sim::{Integrator, LogRow, SimulationSettings};
use nalgebra::Vector3;

/// Most rows kept for the figures (about 25 MB of rows, and SVG paths of that many points).
pub const MAX_FIGURE_ROWS: usize = 100_000;

/// Collects the rows to draw while a run streams its log.
#[derive(Debug)]
pub struct FigureRows {
    stride: usize,
    pushed: usize,
    rows: Vec<LogRow>,
    /// The pose estimate of each kept row, when the run has `[sensors]`.
    estimates: Vec<Vector3<f64>>,
    /// The last row pushed (and its estimate), when the stride skipped it.
    held: Option<(LogRow, Option<Vector3<f64>>)>,
}

impl FigureRows {
    /// For a run with `settings`: RK4 makes duration / step + 1 rows; Dormand–Prince at most
    /// `max_steps` + 1.
    pub fn new(settings: &SimulationSettings) -> Self {
        let expected = match settings.integrator {
            Integrator::Rk4 => (settings.duration / settings.step).ceil() + 1.0,
            Integrator::DormandPrince(dp) => dp.max_steps as f64 + 1.0,
        };
        let stride = (expected / MAX_FIGURE_ROWS as f64).ceil().max(1.0);
        // `expected` is bounded by the validated settings' step count (at most 1e9 + 1).
        let stride = if stride < usize::MAX as f64 {
            stride as usize
        } else {
            usize::MAX
        };
        Self {
            stride,
            pushed: 0,
            rows: Vec::new(),
            estimates: Vec::new(),
            held: None,
        }
    }

    /// Every how many rows one is kept (1: all).
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// The next row of the run.
    pub fn push(&mut self, row: &LogRow) {
        self.push_with_estimate(row, None);
    }

    /// The next row of the run, with the pose estimate the controller read (a run with
    /// `[sensors]`: every row has one).
    pub fn push_with_estimate(&mut self, row: &LogRow, estimate: Option<Vector3<f64>>) {
        let index = self.pushed;
        self.pushed += 1;
        if index.is_multiple_of(self.stride) {
            self.held = None;
            self.keep(row, estimate);
        } else {
            self.held = Some((*row, estimate));
        }
    }

    fn keep(&mut self, row: &LogRow, estimate: Option<Vector3<f64>>) {
        self.rows.push(*row);
        if let Some(estimate) = estimate {
            self.estimates.push(estimate);
        }
    }

    /// The rows kept, the run's last row included.
    pub fn finish(self) -> Vec<LogRow> {
        self.finish_with_estimates().0
    }

    /// The rows kept and, when every one had an estimate, the estimates.
    pub fn finish_with_estimates(mut self) -> (Vec<LogRow>, Option<Vec<Vector3<f64>>>) {
        if let Some((last, estimate)) = self.held.take() {
            self.keep(&last, estimate);
        }
        let estimates = (!self.estimates.is_empty() && self.estimates.len() == self.rows.len())
            .then_some(self.estimates);
        (self.rows, estimates)
    }
}
