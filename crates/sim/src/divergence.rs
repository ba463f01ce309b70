//! When a run counts as diverged.
//!
//! A run stops with [`SimError::Diverged`] at the first row where any of these holds:
//! - a state component, reference component, wheel speed or commanded torque is not finite;
//! - a velocity component |ẋ|, |ẏ| (m/s) or |θ̇| (rad/s) exceeds [`MAX_SPEED`];
//! - a position error |e_x| or |e_y| exceeds [`MAX_POSITION_ERROR`] m.
//!
//! The bounds are far outside anything a mobile robot of this size does (the paper's circle needs
//! 0.4 m/s and 0.4 rad/s) yet far below where f64 arithmetic loses meaning, so that a run that
//! blows up stops long before it produces infinities, with the time and the quantity that left
//! the bounds. The heading error is wrapped and hence always bounded.

use nalgebra::{Vector3, Vector4};

use crate::error::SimError;
use crate::state::{PlantState, STATE_NAMES};

/// Largest admissible |ẋ|, |ẏ| (m/s) and |θ̇| (rad/s) of the plant.
pub const MAX_SPEED: f64 = 1e3;

/// Largest admissible position error |e_x|, |e_y|, m.
pub const MAX_POSITION_ERROR: f64 = 1e4;

const TORQUE_NAMES: [&str; 4] = ["tau_1", "tau_2", "tau_3", "tau_4"];
const REFERENCE_NAMES: [&str; 9] = [
    "x_d",
    "y_d",
    "theta_d",
    "x_dot_d",
    "y_dot_d",
    "theta_dot_d",
    "x_ddot_d",
    "y_ddot_d",
    "theta_ddot_d",
];
const ERROR_NAMES: [&str; 2] = ["e_x", "e_y"];

/// Where the check happens: the time and row index put into the error.
#[derive(Debug, Clone, Copy)]
pub(crate) struct At {
    pub(crate) time: f64,
    pub(crate) step: usize,
}

impl At {
    fn diverged(self, quantity: &'static str, value: f64) -> SimError {
        SimError::Diverged {
            time: self.time,
            step: self.step,
            quantity,
            value,
        }
    }
}

/// True when every value is finite: one branch-free pass (the checks run at every step; only
/// a failing check looks for the first offending value, in the documented order).
///
/// 0·x is ±0 for every finite x and NaN for ±∞ and NaN, and a NaN survives every sum, so
/// the sums of 0·x over the even and the odd positions are both zero exactly when all values
/// are finite; two independent sums are two lanes of one packed multiply and add per pair.
#[inline(always)]
fn all_finite<const N: usize>(values: [f64; N]) -> bool {
    let mut sums = [0.0_f64; 2];
    for (i, v) in values.iter().enumerate() {
        sums[i % 2] += 0.0 * v;
    }
    (sums[0] == 0.0) & (sums[1] == 0.0)
}

/// Plant state: finite, and speeds within [`MAX_SPEED`]. `at` is called only for an error
/// (the time of the next row costs a conversion and a product the passing check does not need).
#[inline]
pub(crate) fn check_state(state: &PlantState, at: impl FnOnce() -> At) -> Result<(), SimError> {
    let (q, v) = (&state.q, &state.q_dot);
    // Fast path, branch-free: all six components finite, and the largest speed within the
    // bound (a maximum of finite values, so no NaN to lose in it).
    let largest_speed =
        [v[0].abs(), v[1].abs(), v[2].abs()]
            .into_iter()
            .fold(
                0.0,
                |largest, speed| if speed > largest { speed } else { largest },
            );
    if all_finite([q[0], q[1], q[2], v[0], v[1], v[2]]) & (largest_speed <= MAX_SPEED) {
        return Ok(());
    }
    if let Some((name, value)) = state.first_non_finite() {
        return Err(at().diverged(name, value));
    }
    for axis in 0..3 {
        let value = state.q_dot[axis];
        if value.abs() > MAX_SPEED {
            return Err(at().diverged(STATE_NAMES[3 + axis], value));
        }
    }
    Ok(())
}

/// Reference pose, velocity and acceleration: finite.
#[inline]
pub(crate) fn check_reference(
    pose: &Vector3<f64>,
    velocity: &Vector3<f64>,
    acceleration: &Vector3<f64>,
    at: At,
) -> Result<(), SimError> {
    let (p, v, a) = (pose, velocity, acceleration);
    if all_finite([p[0], p[1], p[2], v[0], v[1], v[2], a[0], a[1], a[2]]) {
        return Ok(());
    }
    let values = pose
        .iter()
        .chain(velocity.iter())
        .chain(acceleration.iter());
    match REFERENCE_NAMES
        .iter()
        .zip(values)
        .find(|(_, v)| !v.is_finite())
    {
        Some((name, value)) => Err(at.diverged(name, *value)),
        None => Ok(()),
    }
}

/// Commanded torques: finite.
#[inline]
pub(crate) fn check_torques(torques: &Vector4<f64>, at: At) -> Result<(), SimError> {
    if all_finite([torques[0], torques[1], torques[2], torques[3]]) {
        return Ok(());
    }
    match TORQUE_NAMES
        .iter()
        .zip(torques.iter())
        .find(|(_, v)| !v.is_finite())
    {
        Some((name, value)) => Err(at.diverged(name, *value)),
        None => Ok(()),
    }
}

/// Position errors: within [`MAX_POSITION_ERROR`] (finite since state and reference are).
#[inline]
pub(crate) fn check_error(error: &Vector3<f64>, at: At) -> Result<(), SimError> {
    // `|e| <= MAX_POSITION_ERROR` is false for NaN (which the state and reference checks make
    // unreachable anyway) and for ±∞: one test per axis, no separate finiteness test.
    let within = |value: f64| value.abs() <= MAX_POSITION_ERROR;
    if within(error[0]) & within(error[1]) {
        return Ok(());
    }
    let axis = usize::from(within(error[0]));
    Err(at.diverged(ERROR_NAMES[axis], error[axis]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_finite_finds_any_non_finite_value_at_any_position() {
        let finite = [
            0.0,
            -0.0,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
            -1.5,
            1e300,
            3.0,
        ];
        assert!(all_finite(finite));
        for position in 0..finite.len() {
            for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN, -f64::NAN] {
                let mut values = finite;
                values[position] = bad;
                assert!(!all_finite(values), "{bad} at {position}");
            }
        }
    }

    #[test]
    fn position_error_check_names_the_first_axis_out_of_bounds() {
        let at = At { time: 0.5, step: 7 };
        let named = |error: Vector3<f64>| match check_error(&error, at) {
            Err(SimError::Diverged { quantity, .. }) => Some(quantity),
            _ => None,
        };
        let far = 2.0 * MAX_POSITION_ERROR;
        assert_eq!(
            named(Vector3::new(MAX_POSITION_ERROR, -MAX_POSITION_ERROR, 9.0)),
            None
        );
        assert_eq!(named(Vector3::new(far, 0.0, 0.0)), Some("e_x"));
        assert_eq!(named(Vector3::new(0.0, -far, 0.0)), Some("e_y"));
        assert_eq!(named(Vector3::new(f64::NAN, far, 0.0)), Some("e_x"));
        assert_eq!(
            named(Vector3::new(1.0, f64::NEG_INFINITY, 0.0)),
            Some("e_y")
        );
    }
}
