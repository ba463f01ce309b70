//! The regularized Coulomb friction of the wheels (equations 11 and 19).

use nalgebra::Vector4;

/// sgn(x) regularized as tanh(x / width): smooth, odd, with slope 1/width at 0 and within 1 % of
/// sgn(x) for |x| ≥ 2.65 width.
#[inline]
pub(crate) fn regularized_sign(x: f64, width: f64) -> f64 {
    (x / width).tanh()
}

/// The friction torque each wheel loses, τ_f,i = amplitude · tanh(φ̇_i / width), N m, where
/// amplitude = r μ N_i (the same for the four wheels under the even load split).
pub(crate) fn friction_torques(
    wheel_speeds: &Vector4<f64>,
    amplitude: f64,
    width: f64,
) -> Vector4<f64> {
    wheel_speeds.map(|phi_dot| amplitude * regularized_sign(phi_dot, width))
}
