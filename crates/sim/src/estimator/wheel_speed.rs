//! Wheel speeds from encoder angles, as a robot's firmware estimates them.

use core::f64::consts::TAU;

use nalgebra::Vector4;

/// How wheel speeds are estimated from the encoder angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WheelSpeedMethod {
    /// The angle difference over one sample divided by its length: no lag beyond half a
    /// sample, but one count per sample of resolution (Δ / T rad/s).
    Difference,
    /// The difference passed through a first-order low-pass filter of cutoff `cutoff` Hz
    /// (discretized exactly for a held input: y ← y + (1 − e^(−2π f_c T)) (Δφ/T − y)): less
    /// quantization noise, a lag of about 1 / (2π f_c) s.
    Filtered {
        /// The cutoff frequency, Hz (> 0).
        cutoff: f64,
    },
}

/// Estimates wheel speeds from successive encoder readings. Zero until the second reading.
///
/// ```
/// use mecanum_sim::{WheelSpeedEstimator, WheelSpeedMethod};
/// use nalgebra::Vector4;
///
/// let mut speeds = WheelSpeedEstimator::new(WheelSpeedMethod::Difference);
/// speeds.update(&Vector4::zeros(), 0.01);
/// assert_eq!(speeds.update(&Vector4::repeat(0.05), 0.01), Vector4::repeat(5.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct WheelSpeedEstimator {
    method: WheelSpeedMethod,
    last_angles: Option<Vector4<f64>>,
    speeds: Vector4<f64>,
    /// The filter's gain 1 − e^(−2π f_c T) for the period T it was computed for (the loop's
    /// period is fixed, so the exponential is evaluated once).
    gain: Option<(f64, f64)>,
}

impl WheelSpeedEstimator {
    /// An estimator with no reading yet.
    pub fn new(method: WheelSpeedMethod) -> Self {
        Self {
            method,
            last_angles: None,
            speeds: Vector4::zeros(),
            gain: None,
        }
    }

    /// Forgets the readings.
    pub fn reset(&mut self) {
        self.last_angles = None;
        self.speeds = Vector4::zeros();
    }

    /// The current estimate, rad/s.
    pub fn speeds(&self) -> Vector4<f64> {
        self.speeds
    }

    /// Takes the next reading `angles` (rad), `period` s after the previous one, and returns
    /// the estimate.
    pub fn update(&mut self, angles: &Vector4<f64>, period: f64) -> Vector4<f64> {
        if let Some(last) = self.last_angles {
            let difference = (angles - last) / period;
            self.speeds = match self.method {
                WheelSpeedMethod::Difference => difference,
                WheelSpeedMethod::Filtered { cutoff } => {
                    let alpha = match self.gain {
                        Some((gain_period, gain)) if gain_period == period => gain,
                        _ => {
                            let gain = 1.0 - libm_exp(-TAU * cutoff * period);
                            self.gain = Some((period, gain));
                            gain
                        }
                    };
                    self.speeds + (difference - self.speeds) * alpha
                }
            };
        }
        self.last_angles = Some(*angles);
        self.speeds
    }
}

/// e^x through nalgebra's float trait (std's, or libm's under `no_std`).
fn libm_exp(x: f64) -> f64 {
    nalgebra::ComplexField::exp(x)
}
