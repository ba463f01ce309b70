//! Kinematics (equations 1–6): the wheel Jacobian J, its pseudo-inverse J⁺, the rotation R(θ)
//! and the null direction of J⁺.

#[cfg(not(feature = "std"))]
use nalgebra::ComplexField;
use nalgebra::{Matrix3, Matrix3x4, Matrix4x3, Vector4};

/// The wheel-speed pattern that no rigid motion of the platform produces,
/// n = (1, 1, −1, −1)/2 in the paper's wheel order (FL, FR, RL, RR).
///
/// n is a unit vector with Jᵀ n = 0, so J⁺ n = 0 and J J⁺ = I₄ − n nᵀ. Front wheels spinning
/// forward while the rear wheels spin backward (at equal speeds) only makes the rollers slip or
/// the wheels fight each other; the rigid model cannot express it.
pub const NULL_DIRECTION: [f64; 4] = [0.5, 0.5, -0.5, -0.5];

/// [`NULL_DIRECTION`] as a vector: n = (1, 1, −1, −1)/2.
pub fn null_direction() -> Vector4<f64> {
    Vector4::from(NULL_DIRECTION)
}

/// R_L^G(θ) of equation 4: maps a velocity given in the global frame to the body frame,
/// ν = R(θ) q̇ with ν = (v_x, v_y, ω) and q̇ = (ẋ, ẏ, θ̇).
///
/// ```text
/// R(θ) = [  cos θ   sin θ   0 ]
///        [ −sin θ   cos θ   0 ]
///        [    0       0     1 ]
/// ```
///
/// It is orthonormal, so its inverse (body → global) is R(θ)ᵀ = R(−θ).
pub fn rotation(theta: f64) -> Matrix3<f64> {
    rotation_from_sin_cos(theta.sin_cos())
}

/// R(θ) from (sin θ, cos θ), so that one evaluation of the dynamics computes them once.
pub(crate) fn rotation_from_sin_cos((s, c): (f64, f64)) -> Matrix3<f64> {
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// J of equation 1, for wheel radius r and L = a + b:
/// J = (1/r) [[1, −1, −L], [1, 1, L], [1, 1, −L], [1, −1, L]], rows in the order FL, FR, RL, RR.
pub(crate) fn jacobian(wheel_radius: f64, half_sum: f64) -> Matrix4x3<f64> {
    let k = 1.0 / wheel_radius;
    let l = half_sum;
    Matrix4x3::new(k, -k, -k * l, k, k, k * l, k, k, -k * l, k, -k, k * l)
}

/// J⁺ = (Jᵀ J)⁻¹ Jᵀ of equation 5, in closed form. The columns of J are orthogonal,
/// Jᵀ J = (1/r²) diag(4, 4, 4L²), hence
/// J⁺ = (r/4) [[1, 1, 1, 1], [−1, 1, 1, −1], [−1/L, 1/L, −1/L, 1/L]].
pub(crate) fn jacobian_pinv(wheel_radius: f64, half_sum: f64) -> Matrix3x4<f64> {
    let k = wheel_radius / 4.0;
    let w = k / half_sum;
    Matrix3x4::new(k, k, k, k, -k, k, k, -k, -w, w, -w, w)
}
