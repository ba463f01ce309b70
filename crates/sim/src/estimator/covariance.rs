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

#[cfg(doc)]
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

    /// One odometry step. The covariance products are written out for the structure of A
    /// (the identity but for its heading and bias columns) and M (its bias row zero): about
    /// 150 multiplications where the dense 4 × 4 products take about 500.
    pub(super) fn predict(
        &mut self,
        jacobian_pinv: &Matrix3x4<f64>,
        noise: &SensorNoise,
        input: &OdometryInput,
    ) {
        let increments = input.increments + self.reading_error;
        let mut body = jacobian_pinv * increments;
        let gyro = noise.gyro.zip(input.gyro_increment);
        if let Some((_, gyro_increment)) = gyro {
            body.z = gyro_increment - self.core.w * input.period;
        }
        let pose = self.pose();
        let (sin_t, cos_t) = nalgebra::ComplexField::sin_cos(pose.z);
        let next = exponential(&pose, &body, sin_t, cos_t);

        // A: the exponential's Jacobian in the pose is exact (the translation turns with θ);
        // G = ∂pose'/∂u to first order in the increment, about the mid-sample heading:
        // G = [[c, −s, h₀], [s, c, h₁], [0, 0, 1]] with h its heading column. (s, c) of
        // θ + Δθ/2 is (sin θ, cos θ) turned by Δθ/2, so θ's sine and cosine serve both.
        let (sin_h, cos_h) = small_sin_cos(0.5 * body.z);
        let s = sin_t * cos_h + cos_t * sin_h;
        let c = cos_t * cos_h - sin_t * sin_h;
        let heading_column = [
            -0.5 * (c * body.y + s * body.x),
            0.5 * (c * body.x - s * body.y),
            1.0,
        ];
        // A's off-identity entries: a[r][2] (r = 0, 1) and, with a gyro, a[r][3] = −h_r T
        // (r = 0, 1, 2).
        let a2 = [-(next.y - pose.y), next.x - pose.x, 0.0];
        let a3 = if gyro.is_some() {
            heading_column.map(|h| -h * input.period)
        } else {
            [0.0; 3]
        };
        // M's rows 0..3: G W, W = J⁺ with its heading row zero when the gyro gives the
        // heading (row 3 of M is zero).
        let mut m = [[0.0; 4]; 3];
        for j in 0..4 {
            let (w0, w1) = (jacobian_pinv[(0, j)], jacobian_pinv[(1, j)]);
            let w2 = if gyro.is_some() {
                0.0
            } else {
                jacobian_pinv[(2, j)]
            };
            m[0][j] = c * w0 - s * w1 + heading_column[0] * w2;
            m[1][j] = s * w0 + c * w1 + heading_column[1] * w2;
            m[2][j] = w2;
        }

        let q = noise.quantization_variance();
        let slip = noise.wheel_slip_std;
        let cc = to_rows(&self.cc);
        let ce = to_rows(&self.ce);
        let mut reading = to_rows(&self.ee);
        for (i, row) in reading.iter_mut().enumerate() {
            let s = slip * input.increments[i];
            row[i] += q + s * s;
        }
        // With K = [A M] and P = [[cc, ce], [ceᵀ, R]]: K P = [A cc + M ceᵀ, A ce + M R]
        // = [L, N], and cc' = K P Kᵀ = L Aᵀ + N Mᵀ.
        let mut l = left_a(&a2, &a3, &cc);
        let mut n = left_a(&a2, &a3, &ce);
        for r in 0..3 {
            for col in 0..4 {
                let (mut lr, mut nr) = (0.0, 0.0);
                for k in 0..4 {
                    lr += m[r][k] * ce[col][k];
                    nr += m[r][k] * reading[k][col];
                }
                l[r][col] += lr;
                n[r][col] += nr;
            }
        }
        let mut next_cc = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in i..4 {
                // (L Aᵀ)[i][j] = L[i][j] + a[j][2] L[i][2] + a[j][3] L[i][3].
                let mut value = l[i][j];
                if j < 3 {
                    value += a2[j] * l[i][2] + a3[j] * l[i][3];
                    for k in 0..4 {
                        value += n[i][k] * m[j][k];
                    }
                }
                next_cc[i][j] = value;
            }
        }
        if let Some((gyro_noise, _)) = gyro {
            let rate = gyro_noise.noise_density;
            let heading_variance = rate * rate * input.period;
            for i in 0..3 {
                for j in i..3 {
                    next_cc[i][j] += heading_column[i] * heading_column[j] * heading_variance;
                }
            }
            next_cc[3][3] += gyro_noise.bias_walk * gyro_noise.bias_walk * input.period;
        }
        self.cc = Matrix4::from_fn(|i, j| if i <= j { next_cc[i][j] } else { next_cc[j][i] });
        self.ce = Matrix4::from_fn(|i, j| if i < 3 { -m[i][j] * q } else { 0.0 });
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

/// [`se2_exp`] with θ's sine and cosine given: the same operations in the same order, so the
/// same bits (the odometry's mean is the wheel odometry's exactly).
fn exponential(pose: &Vector3<f64>, body: &Vector3<f64>, sin_t: f64, cos_t: f64) -> Vector3<f64> {
    let (dx, dy, dw) = (body.x, body.y, body.z);
    let (s, c) = exp_coefficients(dw);
    let local_x = s * dx - c * dy;
    let local_y = c * dx + s * dy;
    Vector3::new(
        pose.x + cos_t * local_x - sin_t * local_y,
        pose.y + sin_t * local_x + cos_t * local_y,
        pose.z + dw,
    )
}

/// Below this |angle| (rad) sines and cosines are taken from their Taylor series (the first
/// omitted term is below 10⁻²⁰ relative), as [`se2_exp`] does.
const SMALL_ANGLE: f64 = 1e-3;

/// (sin Δθ / Δθ, (1 − cos Δθ) / Δθ), as [`se2_exp`] evaluates them.
fn exp_coefficients(dw: f64) -> (f64, f64) {
    if dw.abs() < SMALL_ANGLE {
        let w2 = dw * dw;
        (
            1.0 - w2 / 6.0 * (1.0 - w2 / 20.0),
            dw / 2.0 * (1.0 - w2 / 12.0 * (1.0 - w2 / 30.0)),
        )
    } else {
        let half = nalgebra::ComplexField::sin(dw / 2.0);
        (nalgebra::ComplexField::sin(dw) / dw, 2.0 * half * half / dw)
    }
}

/// (sin h, cos h), from the Taylor series for a small |h|.
fn small_sin_cos(h: f64) -> (f64, f64) {
    if h.abs() < SMALL_ANGLE {
        let h2 = h * h;
        (
            h * (1.0 - h2 / 6.0 * (1.0 - h2 / 20.0)),
            1.0 - h2 / 2.0 * (1.0 - h2 / 12.0),
        )
    } else {
        nalgebra::ComplexField::sin_cos(h)
    }
}

/// The rows of `m`.
fn to_rows(m: &Matrix4<f64>) -> [[f64; 4]; 4] {
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}

/// A X for A the identity but for a[r][2] = `a2[r]` (r = 0, 1) and a[r][3] = `a3[r]`
/// (r = 0, 1, 2): rows 0 to 2 gain multiples of rows 2 and 3.
fn left_a(a2: &[f64; 3], a3: &[f64; 3], x: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut out = *x;
    for r in 0..3 {
        for col in 0..4 {
            out[r][col] += a2[r] * x[2][col] + a3[r] * x[3][col];
        }
    }
    out
}

fn symmetric(m: &Matrix4<f64>) -> Matrix4<f64> {
    (m + m.transpose()) * 0.5
}

fn symmetric3(m: &Matrix3<f64>) -> Matrix3<f64> {
    (m + m.transpose()) * 0.5
}
