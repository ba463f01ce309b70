//! Simulation of the four-mecanum-wheeled robot under the paper's hybrid LQR controller
//! ("Kinematic and Dynamic Modeling Based on Trajectory Tracking Control of Mobile Robot with
//! Mecanum Wheels", sections 3–4; equation numbers are the paper's).
//!
//! * [`rk4_step`] / [`rk4_integrate`]: fixed-step classical Runge–Kutta, generic over the state
//!   ([`OdeState`]).
//! * The plant: `mecanum_model::Robot::forward_dynamics` (equation 11), any model variant,
//!   with state [`PlantState`] y = (q, q̇, φ) (φ the wheel angles, what encoders count);
//!   [`Plant`] is the plant as a value you step, one RK4 step per call with the actuator
//!   limits applied.
//! * [`Controller`]: state in, four torques out, no allocation. [`HybridLqr`] is the paper's
//!   controller (kinematic outer loop, LQR inner loop on the wheel speeds designed through
//!   `mecanum_lqr`, optional dynamic feed-forward; see `docs/controller.md`); [`OpenLoop`]
//!   applies constant torques.
//! * [`dopri5_step`] / [`dopri5_integrate`]: adaptive Dormand–Prince RK5(4) (`ode45`),
//!   generic over the state ([`OdeVector`]).
//! * [`simulate`]: RK4 integration with a controller sample period (zero-order hold) separate
//!   from the step, or ([`Integrator::DormandPrince`]) adaptive integration with a
//!   continuous-time controller evaluated at every stage; optional per-wheel actuator limits
//!   ([`ActuatorLimits`]: clamp or direction-keeping scale, optional DC-motor torque–speed
//!   line, saturation counted per wheel), [`Metrics`] on the fly (the paper's objective and
//!   the control effort among them) and an optional full log; a run that diverges stops with
//!   [`SimError::Diverged`] saying when and what.
//!
//! # Example
//!
//! The paper's circle with the paper's method (its Q and R, no feed-forward), starting on the
//! reference at the reference speed, for two seconds; the LQR holds the robot within a
//! millimetre and a milliradian of the circle (it needs a steady error to produce the torques):
//!
//! ```
//! use mecanum_model::Robot;
//! use mecanum_sim::{HybridLqr, HybridLqrSettings, PlantState, Recording, SimulationSettings, simulate};
//! use mecanum_trajectories::{Circle, Trajectory};
//!
//! let robot = Robot::paper();
//! let mut controller = HybridLqr::design(&robot, &HybridLqrSettings::paper())?;
//! let circle = Circle::paper();
//! let start = circle.reference(0.0);
//! let initial = PlantState::new(start.pose, start.velocity);
//! let settings = SimulationSettings { duration: 2.0, settling_time: 1.0, ..SimulationSettings::paper_circle() };
//! let out = simulate(&robot, &mut controller, &circle, initial, &settings, Recording::FullLog)?;
//! assert_eq!(out.log.len(), 2001);
//! assert!(out.metrics.max_abs_error.iter().all(|e| *e < 1e-3));
//! assert!(out.metrics.torque_max < 1.5 && out.metrics.torque_min > -1.5);
//! # Ok::<(), mecanum_sim::SimError>(())
//! ```

// Without the default `std` feature only the control step builds (`no_std`, float functions
// from libm through nalgebra): what a robot's controller runs. Everything that designs,
// simulates or allocates needs `std`.
#![cfg_attr(not(feature = "std"), no_std)]

#[cfg(feature = "std")]
mod actuator;
mod angle;
#[cfg(feature = "std")]
pub mod batch;
mod control_step;
#[cfg(feature = "std")]
mod controller;
mod desaturate;
#[cfg(feature = "std")]
pub mod divergence;
#[cfg(feature = "std")]
mod dopri;
#[cfg(feature = "std")]
mod error;
pub mod estimator;
#[cfg(feature = "gains-file")]
pub mod gains_file;
#[cfg(feature = "std")]
mod metrics;
#[cfg(feature = "std")]
mod plant;
#[cfg(feature = "std")]
mod rk4;
#[cfg(feature = "std")]
mod settings;
#[cfg(feature = "std")]
mod simulate;
#[cfg(feature = "std")]
mod state;
#[cfg(feature = "std")]
mod time_grid;

#[cfg(feature = "std")]
pub use actuator::{ActuatorLimits, TorqueSpeedLine};
pub use angle::{pose_error, wrap_angle};
#[cfg(feature = "std")]
pub use batch::{BatchLane, simulate_batch};
pub use control_step::{ControlStep, FeedbackStep, FeedforwardNeedsF64};
#[cfg(feature = "std")]
pub use controller::{Controller, FixedGainLqr, Gains, OpenLoop, RunContext};
#[cfg(feature = "design")]
pub use controller::{HybridLqr, HybridLqrSettings, LqrDesign, wheel_space_design_model};
pub use desaturate::{Desaturate, WheelSpeedLimit};
#[cfg(feature = "std")]
pub use dopri::{Dopri5Step, IntegrationStats, OdeVector, dopri5_integrate, dopri5_step};
#[cfg(feature = "std")]
pub use error::SimError;
pub use estimator::{
    FixError, GyroNoise, OdometryInput, PoseEstimator, SensorNoise, WheelSpeedEstimator,
    WheelSpeedMethod,
};
#[cfg(feature = "std")]
pub use metrics::{Metrics, MetricsAccumulator};
#[cfg(feature = "std")]
pub use plant::{AppliedTorques, Plant};
#[cfg(feature = "std")]
pub use rk4::{OdeState, rk4_integrate, rk4_step};
#[cfg(feature = "std")]
pub use settings::{
    DEFAULT_MAX_DP_STEPS, DormandPrinceSettings, Integrator, MAX_STEPS, MULTIPLE_TOLERANCE,
    SimulationSettings,
};
#[cfg(feature = "std")]
pub use simulate::{
    LogRow, Recording, SimulationOutput, StreamError, simulate, simulate_streaming,
};
#[cfg(feature = "std")]
pub use state::PlantState;
