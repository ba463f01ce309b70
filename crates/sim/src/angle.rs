//! Wrapping of heading errors, and the pose error of equation 34 (`no_std`).

use nalgebra::{RealField, Vector3};

/// Wraps an angle (rad) to the half-open interval (−π, π], in `f64` or `f32` (π and 2π are
/// the float type's own constants).
///
/// Headings are kept unwrapped everywhere (plant state, references); only the heading *error*
/// θ_d − θ of equation 34 is wrapped, so that a robot that has turned one full lap more than the
/// reference is not driven back by 2π. Angles already in (−π, π] are returned bit for bit.
///
/// ```
/// use mecanum_sim::wrap_angle;
/// use std::f64::consts::PI;
/// assert_eq!(wrap_angle(0.25), 0.25);
/// assert_eq!(wrap_angle(-PI), PI);
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
/// ```
#[inline]
pub fn wrap_angle<T: RealField + Copy>(angle: T) -> T {
    let (pi, tau) = (T::pi(), T::two_pi());
    if angle > -pi && angle <= pi {
        return angle;
    }
    // `floor` is the float's own (libm's under `no_std`); floor is exact either way.
    let wrapped = angle - tau * ((angle + pi) / tau).floor();
    // `floor` of a rounded quotient can land one period off at the interval ends.
    if wrapped <= -pi {
        wrapped + tau
    } else if wrapped > pi {
        wrapped - tau
    } else {
        wrapped
    }
}

/// The pose error e = q_d − q of equation 34, heading error wrapped to (−π, π].
#[inline]
pub fn pose_error<T: RealField + Copy>(desired: &Vector3<T>, actual: &Vector3<T>) -> Vector3<T> {
    let mut e = desired - actual;
    e.z = wrap_angle(e.z);
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{PI, TAU};

    #[test]
    fn interval_ends() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert_eq!(wrap_angle(3.0 * PI), PI);
        assert!((wrap_angle(TAU) - 0.0).abs() < 1e-15);
    }

    #[test]
    fn non_finite_stays_non_finite() {
        assert!(wrap_angle(f64::NAN).is_nan());
        assert!(!wrap_angle(f64::INFINITY).is_finite());
    }

    proptest::proptest! {
        #[test]
        fn in_range_and_congruent(angle in -1e4f64..1e4) {
            let w = wrap_angle(angle);
            proptest::prop_assert!(w > -PI && w <= PI);
            // w - angle is a whole number of turns, up to the round-off of angle (|angle| ε).
            let turns = (w - angle) / TAU;
            proptest::prop_assert!((turns - turns.round()).abs() < 1e-12);
        }
    }
}
