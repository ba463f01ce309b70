//! The controller interface and the controllers of the paper.

mod fixed_gain;
mod hybrid;
mod open_loop;

pub use fixed_gain::{FixedGainLqr, Gains};
pub use hybrid::{HybridLqr, HybridLqrSettings, LqrDesign, wheel_space_design_model};
pub use open_loop::OpenLoop;

use mecanum_trajectories::Reference;
use nalgebra::Vector4;

use crate::control_step::ControlStep;
use crate::desaturate::WheelSpeedLimit;
use crate::state::PlantState;

/// What a run tells its controller before the first step ([`Controller::reset`]): the
/// actuators' limits and the run's period.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunContext {
    /// The actuators' largest wheel speed (`None`: unlimited), from
    /// [`crate::ActuatorLimits::wheel_speed_limit`]. A controller whose outer loop commands
    /// wheel speeds desaturates its command to it.
    pub wheel_speed_limit: Option<WheelSpeedLimit>,
    /// The run's control period (s): the zero-order hold's period of a sampled run
    /// ([`crate::SimulationSettings::control_period`]), `None` for a continuous-time run
    /// (Dormand–Prince, where the controller is evaluated at every stage).
    pub control_period: Option<f64>,
}

impl RunContext {
    /// A run without limits at `control_period` (`None`: continuous time).
    pub fn unlimited(control_period: Option<f64>) -> Self {
        Self {
            wheel_speed_limit: None,
            control_period,
        }
    }
}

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

    /// Prepares a run: clears internal state and takes the run's limits and period. The
    /// simulator calls it at the start of every run, so that two runs with the same controller
    /// are identical and every run uses its own limits; a robot's loop calls it once before its
    /// first step. There is no default body: a wrapper must pass `run` on to the controller it
    /// wraps, and the compiler makes every implementation say what it does with it.
    ///
    /// A controller whose outer loop commands wheel speeds desaturates that command to
    /// [`RunContext::wheel_speed_limit`] ([`HybridLqr`] and [`FixedGainLqr`] do); one that
    /// commands torques only ([`OpenLoop`]) has nothing to clear and ignores it.
    fn reset(&mut self, run: &RunContext);

    /// The sample period (s) the controller was designed for, if it assumes a zero-order hold
    /// at that period (a discrete-time design); `None` for a continuous-time controller. The
    /// simulator refuses to run a controller that returns `Some` under the continuous-time
    /// [`crate::Integrator::DormandPrince`]. There is no default body: a wrapper returns its
    /// inner controller's.
    ///
    /// Under Dormand–Prince the controller is called at every stage of every step, rejected
    /// steps included, so times are not monotone: it should be a function of its inputs (as the
    /// controllers of this crate are).
    fn design_sample_period(&self) -> Option<f64>;

    /// The control step this controller's torques are, when they are exactly
    /// [`ControlStep::torques`] of it (no internal state, nothing added or changed), so that
    /// the simulator can evaluate it inline rather than through this trait; `None` (the
    /// default) otherwise. [`HybridLqr`] and [`FixedGainLqr`] return theirs; a wrapper that
    /// changes the torques must not forward it.
    fn as_control_step(&self) -> Option<&ControlStep> {
        None
    }
}
