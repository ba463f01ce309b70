//! The error envelope's sampler: a [`Controller`] wrapper that records the true position
//! error |(e_x, e_y)| on a coarse time grid, so that envelopes over time need no full log.

use mecanum_sim::{Controller, PlantState, RunContext, pose_error};
use mecanum_trajectories::Reference;
use nalgebra::Vector4;

/// Records √(e_x² + e_y²) (m, e = q_d − q of equation 34 from the *true* plant state, as the
/// simulator passes it in) at every `every`-th controller call, starting with the first
/// (t = 0), then calls the inner controller. The buffer is allocated once, with room for
/// `capacity` samples; [`Controller::torques`] never allocates (samples beyond the capacity
/// are dropped).
#[derive(Debug, Clone)]
pub struct EnvelopeProbe<C> {
    inner: C,
    every: usize,
    calls: usize,
    samples: Vec<f64>,
}

impl<C: Controller> EnvelopeProbe<C> {
    /// Wraps `inner`; `every` ≥ 1 controller calls per sample (0 is taken as 1).
    pub fn new(inner: C, every: usize, capacity: usize) -> Self {
        Self {
            inner,
            every: every.max(1),
            calls: 0,
            samples: Vec::with_capacity(capacity),
        }
    }

    /// The wrapped controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }

    /// The samples recorded since the last reset, in time order.
    pub fn samples(&self) -> &[f64] {
        &self.samples
    }

    /// The recorded samples, consuming the probe.
    pub fn into_samples(self) -> Vec<f64> {
        self.samples
    }
}

impl<C: Controller> Controller for EnvelopeProbe<C> {
    fn torques(
        &mut self,
        t: f64,
        state: &PlantState,
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Vector4<f64> {
        if self.calls.is_multiple_of(self.every) && self.samples.len() < self.samples.capacity() {
            let e = pose_error(&reference.pose, &state.q);
            self.samples.push(e.x.hypot(e.y));
        }
        self.calls += 1;
        self.inner.torques(t, state, wheel_speeds, reference)
    }

    fn reset(&mut self, run: &RunContext) {
        self.calls = 0;
        self.samples.clear();
        self.inner.reset(run);
    }

    /// The inner controller's design period (recording changes no design).
    fn design_sample_period(&self) -> Option<f64> {
        self.inner.design_sample_period()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mecanum_sim::OpenLoop;
    use nalgebra::Vector3;

    #[test]
    fn records_every_nth_call_within_capacity() {
        let mut probe = EnvelopeProbe::new(
            OpenLoop {
                torques: Vector4::repeat(0.5),
            },
            3,
            4,
        );
        let reference = Reference {
            pose: Vector3::new(3.0, 4.0, 0.0),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        };
        for k in 0..20 {
            let state = PlantState::at_rest(Vector3::new(0.0, k as f64 * 0.0, 7.0));
            let tau = probe.torques(0.0, &state, &Vector4::zeros(), &reference);
            assert_eq!(tau, Vector4::repeat(0.5));
        }
        // Calls 0, 3, 6, 9 fit the capacity of 4; the error is |(3, 4)| = 5 m.
        assert_eq!(probe.samples(), &[5.0; 4]);
        probe.reset(&RunContext::default());
        assert!(probe.samples().is_empty());
    }
}
