//! The robot-side pose estimator (`no_std`, deterministic, no allocation): what a mecanum
//! base runs between its encoders, its gyro and its localizer, and what the controller reads
//! instead of the true pose.
//!
//! * [`PoseEstimator`]: wheel odometry on the measured encoder angles (J⁺ Δφ composed on SE(2)
//!   by `mecanum_model::se2_exp`, the odometry of `mecanum_model::Odometry`), the heading
//!   increment taken from a gyro when there is one (as WPILib's `MecanumDriveOdometry` does)
//!   with the gyro's bias estimated, and absolute pose fixes fused by an extended Kalman
//!   filter. A late fix is applied at its own sample and the odometry since then replayed from
//!   a fixed-capacity history ([`DEFAULT_HISTORY`] samples), as WPILib's
//!   `MecanumDrivePoseEstimator` does with its pose buffer.
//! * [`SensorNoise`]: what the filter assumes of its sensors; the process noise is derived
//!   from it (quantization as uniform noise of variance Δ²/12 per reading, relative slip of
//!   each increment, the gyro's angle random walk, turn-on bias and bias walk).
//! * [`WheelSpeedEstimator`]: wheel speeds from encoder angles, by the difference over one
//!   sample or a first-order low-pass filter of it.
//!
//! The state and the covariance are exposed ([`PoseEstimator::pose`],
//! [`PoseEstimator::covariance`], [`PoseEstimator::gyro_bias`]); see `docs/sensors.md` for the
//! model and its derivation.

mod covariance;
mod history;
mod noise;
mod pose_estimator;
mod wheel_speed;

pub use noise::{GyroNoise, SensorNoise};
pub use pose_estimator::{DEFAULT_HISTORY, FixError, OdometryInput, PoseEstimator};
pub use wheel_speed::{WheelSpeedEstimator, WheelSpeedMethod};

#[cfg(test)]
mod tests;
