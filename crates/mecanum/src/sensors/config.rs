//! The validated `[sensors]` table.

use mecanum_sim::{GyroNoise, SensorNoise, WheelSpeedMethod};

/// The longest measurement latency, in control periods (the robustness study's
/// `MAX_DELAY`: `latency = k` is its `delay = k` when every other sensor is off).
pub const MAX_LATENCY: usize = crate::robustness::MAX_DELAY;

/// The longest pose-fix latency, in control periods: the estimator replays a late fix from
/// its history of `mecanum_sim::estimator::DEFAULT_HISTORY` samples, the newest included.
pub const MAX_FIX_LATENCY_SAMPLES: usize = mecanum_sim::estimator::DEFAULT_HISTORY - 1;

/// The gyro: its measured rate is ω + b + n (see [`mecanum_sim::GyroNoise`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GyroConfig {
    /// Rate noise density, rad/s/√Hz.
    pub noise_density: f64,
    /// Standard deviation of the turn-on bias, rad/s: each run draws its bias from
    /// N(0, `bias`²) (the estimator's prior is the same).
    pub bias: f64,
    /// Bias random walk, rad/s/√s.
    pub bias_walk: f64,
}

/// Absolute pose fixes (a camera or lidar localizer).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseFixConfig {
    /// Time between fixes, s (≥ the control period): a fix is taken at the first control
    /// sample at or after each multiple of it.
    pub period: f64,
    /// Standard deviations of the fix, (m, m, rad).
    pub std: [f64; 3],
    /// Time from a fix's pose to its arrival, s, on top of `latency` (rounded up to control
    /// periods).
    pub latency: f64,
}

/// A scenario's sensors. Each field absent is a perfect sensor of that kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorConfig {
    /// Counts per wheel revolution after quadrature decoding (`None`: angles unquantized).
    pub encoder_counts: Option<u32>,
    /// Per-wheel relative error of the effective radius (the encoder turns 1/(1 + sᵢ) times
    /// the angle the model's radius needs for the wheel's ground motion).
    pub encoder_scale_error: [f64; 4],
    /// Relative standard deviation of each measured wheel increment (roller slip).
    pub wheel_slip_std: f64,
    /// How the controller's wheel speeds are estimated from the counts.
    pub wheel_speed_estimate: WheelSpeedMethod,
    /// The gyro, if any.
    pub gyro: Option<GyroConfig>,
    /// Measurement latency in control periods (0 ..= [`MAX_LATENCY`]).
    pub latency: usize,
    /// Pose fixes, if any.
    pub pose_fix: Option<PoseFixConfig>,
    /// Seed of the run's sensor stream.
    pub seed: u64,
    /// Whether the table gave any sensor (a key other than `latency` and `seed`): without
    /// one the controller reads the true state, delayed by `latency` (ideal sensing);
    /// with one it reads the estimator.
    pub estimated: bool,
}

impl SensorConfig {
    /// Ideal sensing delayed by `latency` control periods.
    pub fn latency_only(latency: usize) -> Self {
        Self {
            encoder_counts: None,
            encoder_scale_error: [0.0; 4],
            wheel_slip_std: 0.0,
            wheel_speed_estimate: WheelSpeedMethod::Difference,
            gyro: None,
            latency,
            pose_fix: None,
            seed: 0,
            estimated: false,
        }
    }

    /// One encoder count, rad (0 without `encoder_counts`).
    pub fn encoder_resolution(&self) -> f64 {
        self.encoder_counts
            .map_or(0.0, |counts| std::f64::consts::TAU / f64::from(counts))
    }

    /// What the estimator assumes: the same sensors (the scale errors are unknown to it, as
    /// they are to a robot that has not calibrated them).
    pub fn estimator_noise(&self) -> SensorNoise {
        SensorNoise {
            encoder_resolution: self.encoder_resolution(),
            wheel_slip_std: self.wheel_slip_std,
            gyro: self.gyro.map(|g| GyroNoise {
                noise_density: g.noise_density,
                bias_std: g.bias,
                bias_walk: g.bias_walk,
            }),
        }
    }
}
