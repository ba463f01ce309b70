//! What the controller really sees: encoder counts, a gyro, pose fixes and latency, and the
//! pose estimator that turns them into the pose the controller reads.
//!
//! The sensor models draw random numbers (seeded, one ChaCha8 stream per run), so they live
//! here, in `std`, wrapping the controller as the robustness study's noise and delay do
//! ([`SensedController`]); the estimator they feed is `mecanum_sim::PoseEstimator`, the
//! deterministic `no_std` type a robot runs. The simulator's core stays free of randomness.
//!
//! * [`SensorConfig`]: the `[sensors]` table of a scenario, validated.
//! * [`SensedController`]: the wrapper; [`EstimateTap`] lets a log writer read the estimate
//!   the controller used at each row; [`EstimationMetrics`] the estimation error of a run.
//!
//! See `docs/sensors.md` for the models, the estimator and the latency convention.

mod config;
mod controller;
mod metrics;
mod models;

pub use config::{GyroConfig, MAX_FIX_LATENCY_SAMPLES, MAX_LATENCY, PoseFixConfig, SensorConfig};
pub use controller::{EstimateTap, SensedController};
pub use metrics::EstimationMetrics;

#[cfg(test)]
mod tests;
