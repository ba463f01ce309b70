//! Pass/fail gates of `mecanum simulate` (`--max-error`, `--max-torque`): after the outputs
//! are written, a run whose settled tracking error or peak torque exceeds its bound is a
//! failure (exit status 1), so that the CI of a downstream robot can gate on a scenario.

use mecanum_sim::Metrics;

use crate::CliError;
use mecanum::scenario::Scenario;

/// The bounds asked for on the command line; `None` checks nothing.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Gates {
    /// Largest settled tracking error allowed, m: max(|e_x|, |e_y|) over
    /// [settling_time, duration].
    pub max_error: Option<f64>,
    /// Largest applied wheel torque allowed, N m: max_i |τ_i| over the run.
    pub max_torque: Option<f64>,
}

impl Gates {
    /// The settled tracking error of a run, m: the larger of the settled max |e_x| and |e_y|
    /// (the position error; the heading error has another unit and is not gated).
    pub fn settled_error(metrics: &Metrics) -> f64 {
        metrics.settled_max_abs_error[0].max(metrics.settled_max_abs_error[1])
    }

    /// Ok when every bound holds; otherwise a run-time error with one line per bound exceeded,
    /// naming the option, the bound and the value.
    ///
    /// # Errors
    /// [`CliError::Runtime`] when a bound is exceeded.
    pub fn check(&self, scenario: &Scenario, metrics: &Metrics) -> Result<(), CliError> {
        let sim = &scenario.simulation();
        let mut failures = Vec::new();
        if let Some(bound) = self.max_error {
            let error = Self::settled_error(metrics);
            if error > bound {
                failures.push(format!(
                    "--max-error {bound} m exceeded: the settled tracking error max(|e_x|, |e_y|) \
                     over [{} s, {} s] is {error:?} m",
                    sim.settling_time, sim.duration
                ));
            }
        }
        if let Some(bound) = self.max_torque {
            let peak = metrics.peak_abs_torque();
            if peak > bound {
                failures.push(format!(
                    "--max-torque {bound} N m exceeded: the peak applied wheel torque is \
                     {peak:?} N m"
                ));
            }
        }
        if failures.is_empty() {
            Ok(())
        } else {
            Err(CliError::runtime(format!(
                "{}: {} (the outputs are written)",
                scenario.source(),
                failures.join("; ")
            )))
        }
    }
}
