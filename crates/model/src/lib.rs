//! Kinematic and dynamic model of a four-mecanum-wheeled mobile robot, after section 2 of
//! "Kinematic and Dynamic Modeling Based on Trajectory Tracking Control of Mobile Robot with
//! Mecanum Wheels" (equation numbers below are the paper's).
//!
//! * [`RobotParams`]: the physical parameters, validated; [`RobotParams::paper`] has the paper's
//!   values (section 4) and documented defaults for what it leaves out.
//! * [`Robot`]: the model itself. Kinematics: J (equation 1), J⁺ (equation 5, closed form),
//!   [`rotation`] R(θ) (equation 4), inverse and forward kinematics in the body and global
//!   frames (equations 2, 3, 5, 6). Dynamics: M(q), C(q, q̇), B(q), the regularized friction of
//!   S f (equations 11–19), forward and inverse dynamics, kinetic energy.
//! * [`BodyMotion`]: one state's body velocity ν and wheel speeds φ̇, computed once
//!   ([`Robot::body_motion`]) for a caller that measures the wheel speeds and then needs the
//!   forward dynamics there ([`Robot::forward_dynamics_of_motion`]), as the simulator does.
//! * [`ModelVariant`]: `Nonholonomic` (the physically correct dynamics of the rolling
//!   constraint, by Lagrange–d'Alembert; the default), `PaperLagrangian` (the paper's method,
//!   the constraint substituted into the Lagrangian of equation 9, typos fixed) or `AsPrinted`
//!   (equations 13–17 as the paper prints them).
//!
//! Conventions: q = (x, y, θ) is the pose of the wheel-rectangle centre C in the global frame,
//! θ counter-clockwise, and q̇ is global; the body frame has x forward, y left; the wheels are
//! ordered front-left, front-right, rear-left, rear-right (the rows of J; see [`ros2`] for ROS 2's
//! order). `docs/model.md` lists every equation as implemented and every difference from the
//! printed paper.
//!
//! The crate does no I/O and no allocation in its numerical functions: every vector and matrix
//! is a fixed-size `nalgebra` type with `f64` entries.
//!
//! # Example
//!
//! Drive the paper's robot along the circle x = cos 0.4t, y = sin 0.4t at t = 0, with the
//! heading θ = π/2 turning at 0.4 rad/s: inverse dynamics gives the torques, forward dynamics
//! gives the acceleration back.
//!
//! ```
//! use mecanum_model::Robot;
//! use nalgebra::Vector3;
//!
//! let robot = Robot::paper();
//! let q = Vector3::new(1.0, 0.0, std::f64::consts::FRAC_PI_2);
//! let q_dot = Vector3::new(0.0, 0.4, 0.4);
//! let q_ddot_wanted = Vector3::new(-0.16, 0.0, 0.0); // centripetal, 0.4² · 1 m
//!
//! let tau = robot.inverse_dynamics(&q, &q_dot, &q_ddot_wanted);
//! let q_ddot = robot.forward_dynamics(&q, &q_dot, &tau);
//! assert!((q_ddot - q_ddot_wanted).norm() < 1e-12);
//!
//! // The wheel speeds of that motion, and back (equations 3 and 6).
//! let phi_dot = robot.wheel_speeds_from_global(q[2], &q_dot);
//! let back = robot.global_velocity_from_wheels(q[2], &phi_dot);
//! assert!((back - q_dot).norm() < 1e-12);
//! ```

#![cfg_attr(not(feature = "std"), no_std)]

mod body_dynamics;
mod error;
mod friction;
mod inertia;
mod inverse_dynamics;
mod kinematics;
mod kinematics_about;
mod kinematics_se2;
mod odometry;
mod pair;
mod params;
mod robot;
pub mod ros2;

pub use body_dynamics::{BodyDynamicsConstants, BodyMotion};
pub use error::ModelError;
pub use kinematics::{NULL_DIRECTION, null_direction, rotation};
pub use kinematics_about::body_velocity_about;
pub use kinematics_se2::{discretize, se2_exp, se2_log};
pub use odometry::Odometry;
pub use params::{DEFAULT_FRICTION_SMOOTHING, ModelVariant, RobotParams};
pub use robot::Robot;
