//! [`PoseEstimator`]: odometry, gyro and pose fixes in one extended Kalman filter on SE(2).

use core::fmt;

use mecanum_model::Robot;
use nalgebra::{Matrix3, Matrix3x4, Matrix4, Vector3, Vector4};

use super::covariance::Belief;
pub use super::covariance::OdometryInput;
use super::history::{Entry, History};
use super::noise::SensorNoise;

/// Samples of history kept by default for replaying late fixes: 256 (a quarter of a second at
/// a 1 kHz loop).
pub const DEFAULT_HISTORY: usize = 256;

/// Why a pose fix was not fused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FixError {
    /// Its sample is newer than the newest odometry sample: it cannot be placed yet.
    Future {
        /// The fix's sample.
        sample: u64,
        /// The newest odometry sample.
        newest: u64,
    },
    /// Its sample is older than the history holds.
    TooOld {
        /// The fix's sample.
        sample: u64,
        /// The oldest sample held.
        oldest: u64,
    },
    /// The innovation's covariance is singular (a fix of zero covariance on a pose known
    /// exactly): nothing was changed.
    Singular,
    /// No odometry sample has been processed yet.
    NoOdometry,
}

impl fmt::Display for FixError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FixError::Future { sample, newest } => write!(
                f,
                "pose fix at sample {sample} is newer than the odometry (sample {newest})"
            ),
            FixError::TooOld { sample, oldest } => write!(
                f,
                "pose fix at sample {sample} is older than the history (oldest sample {oldest})"
            ),
            FixError::Singular => write!(f, "pose fix with a singular innovation covariance"),
            FixError::NoOdometry => write!(f, "pose fix before the first encoder reading"),
        }
    }
}

impl core::error::Error for FixError {}

/// A pose estimator for a mecanum base: wheel odometry on measured encoder angles, a gyro's
/// heading when present, pose fixes fused by an extended Kalman filter, late fixes replayed
/// from a history of `N` samples ([`DEFAULT_HISTORY`]).
///
/// Samples are numbered by the caller (the control loop's sample counter): each
/// [`update`](Self::update) is the next sample, and a fix names the sample its pose was taken
/// at. No method allocates; the struct is fixed-size (about 450 bytes per history entry).
///
/// ```
/// use mecanum_model::Robot;
/// use mecanum_sim::{PoseEstimator, SensorNoise};
/// use nalgebra::{Matrix3, Vector3, Vector4};
///
/// let robot = Robot::paper();
/// let noise = SensorNoise { encoder_resolution: 2.0 * std::f64::consts::PI / 4096.0, wheel_slip_std: 0.01, gyro: None };
/// let mut estimator = PoseEstimator::<64>::new(&robot, noise, Vector3::zeros(), Matrix3::zeros());
/// // Four wheels one radian forward per sample: 0.05 m per sample straight ahead.
/// for k in 0..=10 {
///     estimator.update(&Vector4::repeat(k as f64), None, 0.01);
/// }
/// assert!((estimator.pose() - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-12);
/// // The slip made the pose uncertain; a fix 0.1 m ahead, 2 samples late, pulls it forward.
/// let before = estimator.covariance()[(0, 0)];
/// estimator.fuse_pose_fix(8, &Vector3::new(0.5, 0.0, 0.0), &Vector3::new(0.01, 0.01, 0.01))?;
/// assert!(estimator.pose().x > 0.5 && estimator.covariance()[(0, 0)] < before);
/// # Ok::<(), mecanum_sim::FixError>(())
/// ```
#[derive(Debug, Clone)]
pub struct PoseEstimator<const N: usize = DEFAULT_HISTORY> {
    jacobian_pinv: Matrix3x4<f64>,
    noise: SensorNoise,
    belief: Belief,
    last_angles: Option<Vector4<f64>>,
    /// The newest sample's number (valid once `last_angles` is set).
    sample: u64,
    history: History<N>,
}

impl<const N: usize> PoseEstimator<N> {
    /// An estimator for `robot`'s wheels (J⁺ from its r, a and b) with sensors `noise`,
    /// starting at `pose` with covariance `pose_covariance` (m², rad²).
    pub fn new(
        robot: &Robot,
        noise: SensorNoise,
        pose: Vector3<f64>,
        pose_covariance: Matrix3<f64>,
    ) -> Self {
        let belief = initial_belief(&noise, &pose, &pose_covariance);
        Self {
            jacobian_pinv: robot.jacobian_pinv(),
            noise,
            belief,
            last_angles: None,
            sample: 0,
            history: History::new(),
        }
    }

    /// Restarts at `pose` with covariance `pose_covariance`; the next
    /// [`update`](Self::update) is sample 0 and only records the encoders' reference.
    pub fn reset(&mut self, pose: Vector3<f64>, pose_covariance: Matrix3<f64>) {
        self.belief = initial_belief(&self.noise, &pose, &pose_covariance);
        self.last_angles = None;
        self.sample = 0;
        self.history.clear();
    }

    /// The sensors the filter assumes.
    pub fn noise(&self) -> &SensorNoise {
        &self.noise
    }

    /// The estimated pose (x, y, θ): m, m, rad (θ continuous).
    pub fn pose(&self) -> Vector3<f64> {
        self.belief.pose()
    }

    /// The covariance of the pose estimate's error (m², m² rad, rad²).
    pub fn covariance(&self) -> Matrix3<f64> {
        self.belief.cc.fixed_view::<3, 3>(0, 0).into_owned()
    }

    /// The estimated gyro bias, rad/s (0 without a gyro).
    pub fn gyro_bias(&self) -> f64 {
        self.belief.core.w
    }

    /// The covariance of (x, y, θ, b): the pose and the gyro bias.
    pub fn state_covariance(&self) -> Matrix4<f64> {
        self.belief.cc
    }

    /// The newest sample's number (`None` before the first reading).
    pub fn sample(&self) -> Option<u64> {
        self.last_angles.map(|_| self.sample)
    }

    /// Processes the next sample's encoder readings `angles` (rad, unwrapped, as counts times
    /// the count's angle) and, with a gyro, its integrated rate `gyro_increment` over the
    /// sample of length `period` (s). The first call after [`new`](Self::new) or
    /// [`reset`](Self::reset) records the encoders' reference (sample 0). Returns the pose.
    pub fn update(
        &mut self,
        angles: &Vector4<f64>,
        gyro_increment: Option<f64>,
        period: f64,
    ) -> Vector3<f64> {
        let input = match self.last_angles {
            None => None,
            Some(last) => {
                self.sample += 1;
                let input = OdometryInput {
                    increments: angles - last,
                    gyro_increment,
                    period,
                };
                self.belief
                    .predict(&self.jacobian_pinv, &self.noise, &input);
                Some(input)
            }
        };
        self.last_angles = Some(*angles);
        self.history.push(Entry {
            input,
            fix: None,
            prior: self.belief,
        });
        self.pose()
    }

    /// Fuses an absolute pose measurement `fix` (x, y, θ) with standard deviations `std`
    /// (m, m, rad), taken at sample `sample`. A fix older than the newest sample is applied
    /// to the belief of its sample and the samples since are replayed from the history.
    /// Returns the fix's normalized innovation squared (χ² with 3 degrees of freedom for a
    /// consistent filter).
    ///
    /// # Errors
    /// [`FixError`] when the sample is not in the history (or not yet processed), or the
    /// innovation's covariance is singular; the estimate is then unchanged.
    pub fn fuse_pose_fix(
        &mut self,
        sample: u64,
        fix: &Vector3<f64>,
        std: &Vector3<f64>,
    ) -> Result<f64, FixError> {
        if self.last_angles.is_none() {
            return Err(FixError::NoOdometry);
        }
        if sample > self.sample {
            return Err(FixError::Future {
                sample,
                newest: self.sample,
            });
        }
        let back = usize::try_from(self.sample - sample).unwrap_or(usize::MAX);
        let covariance = Matrix3::from_diagonal(&std.component_mul(std));
        let oldest = self.sample + 1 - self.history.len() as u64;
        let entry = self
            .history
            .get_mut(back)
            .ok_or(FixError::TooOld { sample, oldest })?;
        // A second fix at the same sample is fused with the first into the one measurement
        // both are (information-weighted), so that a replay applies it once.
        let (fix, covariance) = match entry.fix {
            None => (*fix, covariance),
            Some((first, first_covariance)) => {
                combined_fix(&first, &first_covariance, fix, &covariance)
                    .ok_or(FixError::Singular)?
            }
        };
        let mut belief = entry.prior;
        let nis = belief.update(&fix, &covariance).ok_or(FixError::Singular)?;
        entry.fix = Some((fix, covariance));
        for later in (0..back).rev() {
            let Some(entry) = self.history.get_mut(later) else {
                break;
            };
            if let Some(input) = &entry.input {
                belief.predict(&self.jacobian_pinv, &self.noise, input);
            }
            entry.prior = belief;
            if let Some((fix, covariance)) = &entry.fix {
                // Its innovation covariance was regular when it was first fused and the
                // replayed belief is no more certain; should it be singular, it is skipped.
                let _ = belief.update(fix, covariance);
            }
        }
        self.belief = belief;
        Ok(nis)
    }
}

fn initial_belief(noise: &SensorNoise, pose: &Vector3<f64>, covariance: &Matrix3<f64>) -> Belief {
    let bias_variance = noise.gyro.map_or(0.0, |g| g.bias_std * g.bias_std);
    Belief::new(
        pose,
        covariance,
        bias_variance,
        noise.quantization_variance(),
    )
}

/// Two measurements (z₁, R₁), (z₂, R₂) of the same pose as one: R = (R₁⁻¹ + R₂⁻¹)⁻¹,
/// z = R (R₁⁻¹ z₁ + R₂⁻¹ z₂), with θ₂ taken the short way from θ₁.
fn combined_fix(
    first: &Vector3<f64>,
    first_covariance: &Matrix3<f64>,
    second: &Vector3<f64>,
    second_covariance: &Matrix3<f64>,
) -> Option<(Vector3<f64>, Matrix3<f64>)> {
    let mut second = *second;
    second.z = first.z + crate::angle::wrap_angle(second.z - first.z);
    let (i1, i2) = (
        first_covariance.try_inverse()?,
        second_covariance.try_inverse()?,
    );
    let covariance = (i1 + i2).try_inverse()?;
    Some((covariance * (i1 * first + i2 * second), covariance))
}
