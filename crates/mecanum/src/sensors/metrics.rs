//! The estimation error of a run: the estimate the controller used against the truth at the
//! estimate's own time.

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// Estimate − truth over a run, per axis (m, m, rad; heading wrapped), at every control
/// sample the controller used an estimate, and the normalized estimation error squared.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EstimationMetrics {
    /// Samples compared.
    pub samples: usize,
    /// Largest |estimate − truth| per axis.
    pub max_abs_error: [f64; 3],
    /// Largest |estimate − truth| per axis at or after the settling time.
    pub settled_max_abs_error: [f64; 3],
    /// Root mean square of estimate − truth per axis.
    pub rms_error: [f64; 3],
    /// |estimate − truth| per axis at the last sample.
    pub final_abs_error: [f64; 3],
    /// Mean of εᵀ P⁻¹ ε over the samples with an invertible covariance P (3 for a
    /// consistent filter); `None` with ideal sensing or without such a sample.
    pub mean_nees: Option<f64>,
}

/// Accumulates [`EstimationMetrics`].
#[derive(Debug, Clone)]
pub(crate) struct EstimationAccumulator {
    settling_time: f64,
    samples: usize,
    max: Vector3<f64>,
    settled: Vector3<f64>,
    squares: Vector3<f64>,
    last: Vector3<f64>,
    nees_sum: f64,
    nees_samples: usize,
}

impl EstimationAccumulator {
    pub(crate) fn new(settling_time: f64) -> Self {
        Self {
            settling_time,
            samples: 0,
            max: Vector3::zeros(),
            settled: Vector3::zeros(),
            squares: Vector3::zeros(),
            last: Vector3::zeros(),
            nees_sum: 0.0,
            nees_samples: 0,
        }
    }

    pub(crate) fn clear(&mut self) {
        *self = Self::new(self.settling_time);
    }

    /// The error `error` (estimate − truth) at `t`, with the estimate's covariance.
    pub(crate) fn push(&mut self, t: f64, error: &Vector3<f64>, covariance: Option<&Matrix3<f64>>) {
        let abs = error.abs();
        self.samples += 1;
        self.max = self.max.sup(&abs);
        if t >= self.settling_time {
            self.settled = self.settled.sup(&abs);
        }
        self.squares += error.component_mul(error);
        self.last = abs;
        if let Some(inverse) = covariance.and_then(|p| p.try_inverse()) {
            self.nees_sum += error.dot(&(inverse * error));
            self.nees_samples += 1;
        }
    }

    pub(crate) fn finish(&self) -> EstimationMetrics {
        let n = self.samples.max(1) as f64;
        EstimationMetrics {
            samples: self.samples,
            max_abs_error: self.max.into(),
            settled_max_abs_error: self.settled.into(),
            rms_error: (self.squares / n).map(f64::sqrt).into(),
            final_abs_error: self.last.into(),
            mean_nees: (self.nees_samples > 0).then(|| self.nees_sum / self.nees_samples as f64),
        }
    }
}
