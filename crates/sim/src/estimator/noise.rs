//! What the estimator assumes of its sensors, from which its process noise follows.

/// The gyro's error model: the measured rate is ω + b + n, with n white noise of density
/// `noise_density` (rad/s/√Hz, the angle random walk), b a bias that starts at an unknown
/// value of standard deviation `bias_std` (rad/s, the turn-on bias) and walks with density
/// `bias_walk` (rad/s/√s, the rate random walk).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GyroNoise {
    /// Rate noise density, rad/s/√Hz: over a sample of length T the integrated angle errs by
    /// a zero-mean draw of variance `noise_density`² T.
    pub noise_density: f64,
    /// Standard deviation of the turn-on bias, rad/s (the prior of the estimated bias).
    pub bias_std: f64,
    /// Bias random walk density, rad/s/√s: over T the bias changes by a draw of variance
    /// `bias_walk`² T.
    pub bias_walk: f64,
}

/// The sensors as the estimator models them. Every field zero (the default) is a perfect
/// encoder set without a gyro: the covariance then stays what the initial one propagates to.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensorNoise {
    /// One encoder count, rad (2π / counts per revolution); 0 for unquantized angles. Each
    /// reading errs by the quantization error, modelled as uniform of variance Δ²/12 and
    /// independent between readings; an increment is the difference of two readings, so the
    /// error does not accumulate (the estimator carries the last reading's error in its state).
    pub encoder_resolution: f64,
    /// Relative standard deviation of each measured wheel increment (roller slip): the
    /// increment Δφ errs by a zero-mean draw of standard deviation `wheel_slip_std` · |Δφ|.
    pub wheel_slip_std: f64,
    /// The gyro, if the robot has one: its heading increment then replaces the wheels'.
    pub gyro: Option<GyroNoise>,
}

impl SensorNoise {
    /// The variance of one reading's quantization error, Δ²/12 (rad²).
    pub fn quantization_variance(&self) -> f64 {
        self.encoder_resolution * self.encoder_resolution / 12.0
    }
}
