//! The rows `--plot` draws when the run is streamed: all of them up to [`MAX_FIGURE_ROWS`], so
//! that the figures of such a run are those of its full log; beyond, every k-th row and the
//! last, so that the figures of a long run take bounded memory and an SVG a viewer can open.

use mecanum_sim::{Integrator, LogRow, SimulationSettings};

/// Most rows kept for the figures (about 25 MB of rows, and SVG paths of that many points).
pub const MAX_FIGURE_ROWS: usize = 100_000;

/// Collects the rows to draw while a run streams its log.
#[derive(Debug)]
pub struct FigureRows {
    stride: usize,
    pushed: usize,
    rows: Vec<LogRow>,
    /// The last row pushed, when the stride skipped it.
    held: Option<LogRow>,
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
            held: None,
        }
    }

    /// Every how many rows one is kept (1: all).
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// The next row of the run.
    pub fn push(&mut self, row: &LogRow) {
        let index = self.pushed;
        self.pushed += 1;
        if index.is_multiple_of(self.stride) {
            self.held = None;
            self.rows.push(*row);
        } else {
            self.held = Some(*row);
        }
    }

    /// The rows kept, the run's last row included.
    pub fn finish(mut self) -> Vec<LogRow> {
        if let Some(last) = self.held.take() {
            self.rows.push(last);
        }
        self.rows
    }
}
