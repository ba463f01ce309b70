//! The paper's two runs as a real robot would run them: the controller reads a pose estimate
//! from encoders, a gyro and latency (`mecanum::sensors`) instead of the true state. Its own
//! table (`sensed_report`), beside the paper-literal comparison, which stays as it is.

use anyhow::{Context, Result};
use mecanum::sensors::{GyroConfig, SensorConfig};
use mecanum_sim::{Recording, SimulationSettings, WheelSpeedMethod};
use serde::Serialize;

use crate::tracks::{Scenarios, Track};

/// The sensor set: 4096-count encoders (after quadrature decoding) with ±1 % effective-radius
/// errors and 0.5 % slip, a 1 kHz loop with one period of latency, and a gyro with the noise of
/// a MEMS yaw-rate sensor's datasheet (0.1 °/s/√Hz, a turn-on bias of 0.05 °/s, a bias walk
/// of 0.005 °/s/√s); no absolute pose fix.
pub(crate) fn realistic() -> SensorConfig {
    let degree = std::f64::consts::PI / 180.0;
    SensorConfig {
        encoder_counts: Some(4096),
        encoder_scale_error: [0.01, -0.01, 0.01, -0.01],
        wheel_slip_std: 0.005,
        wheel_speed_estimate: WheelSpeedMethod::Difference,
        gyro: Some(GyroConfig {
            noise_density: 0.1 * degree,
            bias: 0.05 * degree,
            bias_walk: 0.005 * degree,
        }),
        latency: 1,
        pose_fix: None,
        seed: 0,
        estimated: true,
    }
}

/// One trajectory with and without the sensors.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct SensedRecord {
    /// `circle` or `infinity`.
    pub(crate) track: &'static str,
    /// Settled max |e| (x, y, θ) with the true state at the same 1 ms loop.
    pub(crate) ideal_settled_max_abs_error: [f64; 3],
    /// Settled max |e| (x, y, θ), the true tracking error, with the sensors.
    pub(crate) sensed_settled_max_abs_error: [f64; 3],
    /// Settled max |estimate − truth| (x, y, θ).
    pub(crate) estimation_settled_max_abs_error: [f64; 3],
    /// The estimator's mean NEES over the run.
    pub(crate) mean_nees: Option<f64>,
}

/// Runs both trajectories at a 1 ms control period, with the true state and with
/// [`realistic`] sensors.
pub(crate) fn run(base: &Scenarios) -> Result<Vec<SensedRecord>> {
    Track::BOTH
        .iter()
        .map(|&track| {
            let scenario = base.get(track);
            let sampled = scenario.with_simulation(SimulationSettings {
                control_period: Some(0.001),
                ..*scenario.simulation()
            })?;
            let ideal = sampled.run(Recording::MetricsOnly)?.metrics;
            let sensed = sampled.with_sensors(Some(realistic()))?;
            let run = sensed
                .run_streaming_sensed(&mut |_, _| Ok::<(), std::convert::Infallible>(()))
                .unwrap_or_else(|never| match never {})?;
            let estimation = run
                .estimation
                .context("a run with sensors reports its estimation error")?;
            Ok(SensedRecord {
                track: track.key(),
                ideal_settled_max_abs_error: ideal.settled_max_abs_error,
                sensed_settled_max_abs_error: run.output.metrics.settled_max_abs_error,
                estimation_settled_max_abs_error: estimation.settled_max_abs_error,
                mean_nees: estimation.mean_nees,
            })
        })
        .collect()
}
