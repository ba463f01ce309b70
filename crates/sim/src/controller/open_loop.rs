//! Constant wheel torques, for testing the plant alone.

use mecanum_trajectories::Reference;
use nalgebra::Vector4;

use crate::controller::{Controller, RunContext};
use crate::state::PlantState;

/// Applies the same four wheel torques (N m) whatever the state: no feedback. Used to test the
/// plant (energy conservation with zero torque, power balance with constant torques).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OpenLoop {
    /// The constant wheel torques τ₁..τ₄, N m.
    pub torques: Vector4<f64>,
}

impl OpenLoop {
    /// Zero torque on every wheel.
    pub fn zero() -> Self {
        Self {
            torques: Vector4::zeros(),
        }
    }
}

impl Controller for OpenLoop {
    #[inline]
    fn torques(
        &mut self,
        _t: f64,
        _state: &PlantState,
        _wheel_speeds: &Vector4<f64>,
        _reference: &Reference,
    ) -> Vector4<f64> {
        self.torques
    }

    /// Constant torques: no state, no wheel-speed command to limit.
    fn reset(&mut self, _run: &RunContext) {}

    /// Continuous time (its torques do not depend on sampling).
    fn design_sample_period(&self) -> Option<f64> {
        None
    }
}
