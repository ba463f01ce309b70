//! The filter's belief and its two steps: the odometry prediction and the pose-fix update.
//!
//! The error state is ε = (ε_c, ε_e): ε_c the error of the core state c = (x, y, θ, b)
//! (pose and gyro bias) and ε_e the error of the last encoder reading's quantization error
//! (4 wheels), each as estimate − truth. A reading φ̃ₖ = ψₖ + eₖ (ψ the encoder shaft angle,
//! e its quantization error), so the increment the odometry uses, φ̃ₖ − φ̃ₖ₋₁ + êₖ₋₁, errs by
//! eₖ + ε_e,ₖ₋₁ (plus slip): consecutive errors cancel in a sum of increments, which a white
//! increment noise would not model (its variance would grow with every sample).
//!
//! Linearized about the estimate, one prediction is
//!
//! ```text
//! ε_c' = A ε_c + M (eₖ + ε_e + sₖ) + Gᵧ nₖ + wₖ,   ε_e' = −eₖ
//! ```
//!
//! with A = ∂c'/∂c (the SE(2) exponential's Jacobian in the pose, the gyro bias's effect on
//! the heading), M = ∂c'/∂Δφ = [G B; 0] (G = ∂pose'/∂u, B = ∂u/∂Δφ = J⁺, its heading row
//! zero when the gyro gives the heading), sₖ the slip (variance (σ_s Δφᵢ)² per wheel), nₖ the
//! gyro's integrated rate noise (variance σ_g² T), wₖ the bias walk (σ_b² T) and eₖ the new
//! reading's quantization error (variance q = Δ²/12 per wheel). The covariance follows in
//! closed form, in 4 × 4 blocks (no 8 × 8 product is formed).

use mecanum_model::se2_exp;
use nalgebra::{Matrix3, Matrix3x4, Matrix4, Matrix4x3, Vector3, Vector4};

use super::noise::SensorNoise;
use crate::angle::wrap_angle;

/// One sample's odometry input: the measured wheel-angle increments and, with a gyro, its
/// integrated rate over the sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdometryInput {
    /// Measured wheel-angle increments Δφ̃ over the sample, rad (paper order FL, FR, RL, RR).
    pub increments: Vector4<f64>,
    /// The gyro's integrated rate over the sample (rad, counter-clockwise, bias included),
    /// `None` without a gyro.
    pub gyro_increment: Option<f64>,
    /// The sample's length T, s.
    pub period: f64,
}

/// The filter's mean and covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Belief {
    /// (x, y, θ, b): pose (m, m, rad; θ continuous) and gyro bias (rad/s).
    pub(super) core: Vector4<f64>,
    /// The estimated quantization error of the last reading, rad (zero unless a fix
    /// informed it).
    pub(super) reading_error: Vector4<f64>,
    /// Cov(ε_c).
    pub(super) cc: Matrix4<f64>,
    /// Cov(ε_c, ε_e).
    pub(super) ce: Matrix4<f64>,
    /// Cov(ε_e).
    pub(super) ee: Matrix4<f64>,
}

impl Belief {
    /// At `pose` with pose covariance `pose_covariance`, the gyro bias at 0 with variance
    /// `bias_variance`, and the first reading's quantization error of variance `q` per wheel.
    pub(super) fn new(
        pose: &Vector3<f64>,
        pose_covariance: &Matrix3<f64>,
        bias_variance: f64,
        q: f64,
    ) -> Self {
        let mut cc = Matrix4::zeros();
        cc.fixed_view_mut::<3, 3>(0, 0).copy_from(pose_covariance);
        cc[(3, 3)] = bias_variance;
        Self {
            core: Vector4::new(pose.x, pose.y, pose.z, 0.0),
            reading_error: Vector4::zeros(),
            cc,
            ce: Matrix4::zeros(),
            ee: Matrix4::identity() * q,
        }
    }

    pub(super) fn pose(&self) -> Vector3<f64> {
        self.core.xyz()
    }

    /// One odometry step.
    pub(super) fn predict(
        &mut self,
        jacobian_pinv: &Matrix3x4<f64>,
        noise: &SensorNoise,
        input: &OdometryInput,
    ) {
        let increments = input.increments + self.reading_error;
        let mut body = jacobian_pinv * increments;
        let mut wheel_map = *jacobian_pinv;
        let gyro = noise.gyro.zip(input.gyro_increment);
        if let Some((_, gyro_increment)) = gyro {
            body.z = gyro_increment - self.core.w * input.period;
            wheel_map.row_mut(2).fill(0.0);
        }
        let pose = self.pose();
        let next = se2_exp(&pose, &body);

        // A: the exponential's Jacobian in the pose is exact (the translation turns with θ);
        // G = ∂pose'/∂u to first order in the increment, about the mid-sample heading.
        let mut a = Matrix4::identity();
        a[(0, 2)] = -(next.y - pose.y);
        a[(1, 2)] = next.x - pose.x;
        let (s, c) = nalgebra::ComplexField::sin_cos(pose.z + 0.5 * body.z);
        let g = Matrix3::new(
            c,
            -s,
            -0.5 * (c * body.y + s * body.x),
            s,
            c,
            0.5 * (c * body.x - s * body.y),
            0.0,
            0.0,
            1.0,
        );
        let heading_column = g.column(2).into_owned();
        if gyro.is_some() {
            let bias_effect = -heading_column * input.period;
            a.fixed_view_mut::<3, 1>(0, 3).copy_from(&bias_effect);
        }
        let mut m = Matrix4::zeros();
        m.fixed_view_mut::<3, 4>(0, 0).copy_from(&(g * wheel_map));

        let q = noise.quantization_variance();
        let slip = noise.wheel_slip_std;
        let mut reading = self.ee;
        for i in 0..4 {
            let s = slip * input.increments[i];
            reading[(i, i)] += q + s * s;
        }
        let a_ce = a * self.ce;
        let mut cc = a * self.cc * a.transpose()
            + a_ce * m.transpose()
            + m * a_ce.transpose()
            + m * reading * m.transpose();
        if let Some((gyro_noise, _)) = gyro {
            let rate = gyro_noise.noise_density;
            let heading = heading_column * (rate * rate * input.period);
            let mut added = Matrix4::zeros();
            added
                .fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&(heading * heading_column.transpose()));
            added[(3, 3)] = gyro_noise.bias_walk * gyro_noise.bias_walk * input.period;
            cc += added;
        }
        self.cc = symmetric(&cc);
        self.ce = -m * q;
        self.ee = Matrix4::identity() * q;
        self.core = Vector4::new(next.x, next.y, next.z, self.core.w);
        self.reading_error = Vector4::zeros();
    }

    /// Fuses a measurement of the pose, `fix`, with covariance `fix_covariance`. Returns the
    /// normalized innovation squared, or `None` (nothing changed) when the innovation's
    /// covariance is singular.
    pub(super) fn update(
        &mut self,
        fix: &Vector3<f64>,
        fix_covariance: &Matrix3<f64>,
    ) -> Option<f64> {
        let mut innovation = fix - self.pose();
        innovation.z = wrap_angle(innovation.z);
        let s = self.cc.fixed_view::<3, 3>(0, 0) + fix_covariance;
        let s_inv = symmetric3(&s).try_inverse()?;
        let core_h: Matrix4x3<f64> = self.cc.fixed_view::<4, 3>(0, 0).into_owned();
        let reading_h: Matrix4x3<f64> = self.ce.transpose().fixed_view::<4, 3>(0, 0).into_owned();
        let core_gain = core_h * s_inv;
        let reading_gain = reading_h * s_inv;
        self.core += core_gain * innovation;
        self.reading_error += reading_gain * innovation;
        self.cc = symmetric(&(self.cc - core_gain * core_h.transpose()));
        self.ce -= core_gain * reading_h.transpose();
        self.ee = symmetric(&(self.ee - reading_gain * reading_h.transpose()));
        Some(innovation.dot(&(s_inv * innovation)))
    }
}

fn symmetric(m: &Matrix4<f64>) -> Matrix4<f64> {
    (m + m.transpose()) * 0.5
}

fn symmetric3(m: &Matrix3<f64>) -> Matrix3<f64> {
    (m + m.transpose()) * 0.5
}
