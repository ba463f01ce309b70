//! Desired trajectories q_d(t) = (x_d, y_d, θ_d) for the mecanum robot, with their velocity and
//! acceleration in closed form (no numerical differentiation), in the global frame.
//!
//! The paper tests its controller on two paths:
//!
//! - the circle x_d = cos(0.4t), y_d = sin(0.4t) (equations 37–38): [`Circle::paper`], starting
//!   at the paper's initial pose q = (1, 0, π/2)ᵀ;
//! - the "infinity shape" x_d = sin(0.2t), y_d = sin(0.4t) (equations 39–40):
//!   [`Lissajous::paper_infinity`].
//!
//! Both are parameterized ([`Circle::new`], [`Lissajous::new`]); [`Line`], [`Polyline`]
//! (straight segments driven rest to rest with a trapezoidal speed profile, stopping at every
//! corner), [`Spline`] (a C² cubic spline through timed waypoints, from code or from a CSV
//! file, optionally with headings and with ends at rest) and [`TwistTrajectory`] (body twists)
//! let users track their own paths. Every kind implements [`Trajectory`], whose [`Trajectory::reference`] returns a
//! [`Reference`]: pose, velocity and acceleration.
//!
//! # Heading
//!
//! [`Heading::Fixed`] keeps θ_d constant. [`Heading::Tangent`] points the robot along its
//! motion, θ_d = atan2(ẏ_d, ẋ_d), *unwrapped*: continuous in time, so that a lap of a circle
//! adds exactly 2π rather than jumping back by 2π at the −x direction. Unwrapping never
//! integrates or samples: it is exact for the circle (θ_d = ωt + φ ± π/2), uses the
//! closed-form zeros of ẏ_d for the Lissajous curve, and the closed-form zeros of ẋ_d and ẏ_d
//! (quadratics) computed once at construction for the spline. θ̇_d = (ẋÿ − ẏẍ)/(ẋ² + ẏ²) and
//! θ̈_d follows from the third derivative. Where the path stops the tangent is undefined; each
//! kind documents what it does (rejecting such paths at construction wherever it can detect
//! them), and no kind ever returns NaN for a validated trajectory.
//!
//! # Waypoint CSV
//!
//! ```text
//! # t (s), x (m), y (m)
//! t,x,y
//! 0.0, 0.0, 0.0
//! 2.0, 1.0, 0.5
//! 4.0, 2.0, 0.0
//! ```
//!
//! The header `t,x,y` is required (exact names, spaces allowed), or `t,x,y,theta` with a
//! heading (rad) per waypoint, which θ_d then follows ([`Spline::with_headings`]) instead of
//! the heading rule; `#` comment lines and blank lines are ignored; at least two rows, finite
//! numbers, strictly increasing times. Errors name the file (when read from one), the line,
//! the column and what was expected, e.g.
//! `waypoints.csv line 4: column `x`: `abc` is not a number`.
//!
//! # Example
//!
//! ```
//! use std::f64::consts::{FRAC_PI_2, TAU};
//! use mecanum_trajectories::{Circle, Heading, Spline, Trajectory};
//!
//! // The paper's circle starts at its initial pose q = (1, 0, π/2).
//! let circle = Circle::paper();
//! let start = circle.reference(0.0);
//! assert!((start.pose - nalgebra::Vector3::new(1.0, 0.0, FRAC_PI_2)).norm() < 1e-15);
//! // One lap later the heading has turned by exactly 2π (unwrapped).
//! let lap = circle.reference(circle.period());
//! assert!((lap.pose.z - start.pose.z - TAU).abs() < 1e-12);
//!
//! // A user path through timed waypoints.
//! let csv = "t,x,y\n0,0,0\n2,1,0.5\n4,2,0\n";
//! let spline = Spline::from_csv_str(csv, Heading::Tangent)?;
//! let r = spline.reference(2.0);
//! assert!((r.pose.x - 1.0).abs() < 1e-12 && (r.pose.y - 0.5).abs() < 1e-12);
//! # Ok::<(), mecanum_trajectories::TrajectoryError>(())
//! ```

mod circle;
mod error;
mod heading;
mod line;
mod lissajous;
mod polyline;
mod profile;
mod ratio;
mod read;
mod reference;
mod spline;
mod table;
mod twist;

pub use circle::Circle;
pub use error::TrajectoryError;
pub use heading::Heading;
pub use line::Line;
pub use lissajous::Lissajous;
pub use polyline::{Polyline, PolylineHeading, PolylineLimits};
pub use read::MAX_CSV_BYTES;
pub use reference::{Reference, Trajectory};
pub use spline::{Spline, SplineEnds, Waypoint, WaypointRows};
pub use twist::{TwistSample, TwistTrajectory};
