//! The controller interface and the controllers of the paper.

mod fixed_gain;
#[cfg(feature = "design")]
mod hybrid;
mod open_loop;

pub use fixed_gain::{FixedGainLqr, Gains};
#[cfg(feature = "design")]
pub use hybrid::{HybridLqr, HybridLqrSettings, LqrDesign, wheel_space_design_model};
pub use open_loop::OpenLoop;

use mecanum_trajectories::Reference;
use nalgebra::Vector4;

use crate::control_step::ControlStep;
use crate::state::PlantState;

/// A controller that the simulator — or a real robot's control loop — calls once per sample
/// period: state in, four wheel torques out.
///
/// Implementations must not allocate in [`Controller::torques`] (everything is fixed-size), so that
/// the same code can run in a hard real-time loop.
pub trait Controller: Send {
    /// Four wheel torques τ (N m, wheel order of equation 1: front-left, front-right, rear-left,
    /// rear-right) at time `t` (s) from the measured plant state, the measured wheel speeds
    /// φ̇ (rad/s) and the reference (desired pose, velocity and acceleration at `t`).
    fn torques(
        &mut self,
        t: f64,
        state: &PlantState,
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Vector4<f64>;

    /// [`torques`](Self::torques) for a caller that has already evaluated
    /// `heading = state.q.z.sin_cos()` (the simulator does, for the wheel-speed measurement), so
    /// that a controller that needs R(θ) can skip evaluating it again. It must return exactly
    /// what [`torques`](Self::torques) returns; the default calls it and ignores `heading`.
    #[inline]
    fn torques_with_heading(
        &mut self,
        t: f64,
        state: &PlantState,
        heading: (f64, f64),
        wheel_speeds: &Vector4<f64>,
        reference: &Reference,
    ) -> Vector4<f64> {
        let _ = heading;
        self.torques(t, state, wheel_speeds, reference)
    }

    /// Clears internal state. The simulator calls it at the start of every run, so that two runs
    /// with the same controller are identical. The controllers of this crate have no internal
    /// state; delay lines or integrators would be cleared here.
    fn reset(&mut self) {}

    /// The actuators' largest wheel speed, for a controller whose outer loop commands wheel
    /// speeds: it should desaturate its command to it (`None`: unlimited). The simulator calls
    /// it at the start of every run with its [`crate::ActuatorLimits::wheel_speed_limit`]; a
    /// robot's loop calls it once with its motors' limit. The default ignores it (a controller
    /// that commands torques only, such as [`OpenLoop`]); a wrapper must forward it.
    fn limit_wheel_speed_commands(&mut self, limit: Option<crate::WheelSpeedLimit>) {
        let _ = limit;
    }

    /// The sample period (s) the controller was designed for, if it assumes a zero-order hold
    /// at that period (a discrete-time design); `None` (the default) for a continuous-time
    /// controller. The simulator refuses to run a controller that returns `Some` under the
    /// continuous-time [`crate::Integrator::DormandPrince`].
    ///
    /// Under Dormand–Prince the controller is called at every stage of every step, rejected
    /// steps included, so times are not monotone: it should be a function of its inputs (as the
    /// controllers of this crate are).
    fn design_sample_period(&self) -> Option<f64> {
        None
    }

    /// The control step this controller's torques are, when they are exactly
    /// [`ControlStep::torques`] of it (no internal state, nothing added or changed), so that
    /// the simulator can evaluate it inline rather than through this trait; `None` (the
    /// default) otherwise. [`HybridLqr`] and [`FixedGainLqr`] return theirs; a wrapper that
    /// changes the torques must not forward it.
    fn as_control_step(&self) -> Option<&ControlStep> {
        None
    }
}
