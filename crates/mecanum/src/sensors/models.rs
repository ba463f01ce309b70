//! The sensors' physics and noise: encoder shaft angles with scale error and slip, their
//! counts, the gyro, the pose fixes. One seeded stream per run, drawn in a fixed order.

use mecanum_sim::PlantState;
use nalgebra::{Vector3, Vector4};
use rand_chacha::ChaCha8Rng;

use super::config::SensorConfig;
use crate::robustness::StandardNormal;

/// One sample's readings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Reading {
    /// The encoder angles, rad: counts × (2π / counts per revolution), or the shaft angles
    /// themselves without quantization.
    pub(crate) angles: Vector4<f64>,
    /// The gyro's integrated rate over the sample, rad (`None` without a gyro).
    pub(crate) gyro_increment: Option<f64>,
}

/// The sensors' state during a run.
#[derive(Debug, Clone)]
pub(crate) struct SensorModels {
    config: SensorConfig,
    period: f64,
    noise: StandardNormal<ChaCha8Rng>,
    seed_state: StandardNormal<ChaCha8Rng>,
    /// The encoders' shaft angles ψ, rad.
    shaft: Vector4<f64>,
    /// The plant's wheel angles and heading at the previous sample (`None` before the first).
    last: Option<(Vector4<f64>, f64)>,
    gyro_bias: f64,
}

impl SensorModels {
    pub(crate) fn new(config: SensorConfig, period: f64, stream: ChaCha8Rng) -> Self {
        let noise = StandardNormal::new(stream);
        let mut models = Self {
            config,
            period,
            seed_state: noise.clone(),
            noise,
            shaft: Vector4::zeros(),
            last: None,
            gyro_bias: 0.0,
        };
        models.reset();
        models
    }

    /// Back to the seed's first draw; the turn-on bias is drawn again (the same value).
    pub(crate) fn reset(&mut self) {
        self.noise = self.seed_state.clone();
        self.shaft = Vector4::zeros();
        self.last = None;
        self.gyro_bias = match self.config.gyro {
            Some(gyro) if gyro.bias > 0.0 => gyro.bias * self.noise.sample(),
            _ => 0.0,
        };
    }

    /// The readings at the plant state `state`, one control period after the previous call.
    /// Draws, in this order: the slip of each wheel (with `wheel_slip_std`), the gyro's rate
    /// noise and its bias walk (with a gyro, each only when its density is positive).
    pub(crate) fn read(&mut self, state: &PlantState) -> Reading {
        let config = self.config;
        let mut gyro_increment = None;
        match self.last {
            None => self.shaft = state.phi,
            Some((phi, theta)) => {
                let ground = state.phi - phi;
                for i in 0..4 {
                    let mut increment = ground[i] / (1.0 + config.encoder_scale_error[i]);
                    if config.wheel_slip_std > 0.0 {
                        increment *= 1.0 + config.wheel_slip_std * self.noise.sample();
                    }
                    self.shaft[i] += increment;
                }
                if let Some(gyro) = config.gyro {
                    let root_t = self.period.sqrt();
                    let mut increment = state.q.z - theta + self.gyro_bias * self.period;
                    if gyro.noise_density > 0.0 {
                        increment += gyro.noise_density * root_t * self.noise.sample();
                    }
                    if gyro.bias_walk > 0.0 {
                        self.gyro_bias += gyro.bias_walk * root_t * self.noise.sample();
                    }
                    gyro_increment = Some(increment);
                }
            }
        }
        if config.gyro.is_some() && gyro_increment.is_none() {
            gyro_increment = Some(0.0);
        }
        self.last = Some((state.phi, state.q.z));
        let resolution = config.encoder_resolution();
        let angles = if resolution > 0.0 {
            self.shaft
                .map(|psi| (psi / resolution).floor() * resolution)
        } else {
            self.shaft
        };
        Reading {
            angles,
            gyro_increment,
        }
    }

    /// A pose fix of the true pose `pose`: three draws, one per axis.
    pub(crate) fn pose_fix(&mut self, pose: &Vector3<f64>) -> Vector3<f64> {
        let std = self.config.pose_fix.map_or([0.0; 3], |fix| fix.std);
        Vector3::from_fn(|axis, _| pose[axis] + std[axis] * self.noise.sample())
    }

    /// The gyro's current bias, rad/s.
    pub(crate) fn gyro_bias(&self) -> f64 {
        self.gyro_bias
    }
}
