//! Inverse kinematics about a centre of rotation other than C (WPILib's
//! `toWheelSpeeds(speeds, centerOfRotation)`): the platform turns at ω about a point
//! `center` of the body frame while that point moves at (v_x, v_y).

use nalgebra::{Vector2, Vector3, Vector4};

use crate::robot::Robot;

/// The body velocity ν of C (the wheel-rectangle centre) when the body point `center`
/// (body frame, m, relative to C) moves at (v_x, v_y) and the platform turns at ω:
/// `twist` = (v_x, v_y, ω) given at `center`. A rigid body's velocity at C is the velocity at
/// `center` plus ω × (C − center):
///
/// ```text
/// ν = (v_x + ω c_y,  v_y − ω c_x,  ω)
/// ```
///
/// ```
/// use mecanum_model::body_velocity_about;
/// use nalgebra::{Vector2, Vector3};
/// // Turning in place about a point 1 m ahead: C swings sideways, to the right.
/// let nu = body_velocity_about(&Vector3::new(0.0, 0.0, 0.5), &Vector2::new(1.0, 0.0));
/// assert_eq!(nu, Vector3::new(0.0, -0.5, 0.5));
/// ```
pub fn body_velocity_about(twist: &Vector3<f64>, center: &Vector2<f64>) -> Vector3<f64> {
    Vector3::new(
        twist.x + twist.z * center.y,
        twist.y - twist.z * center.x,
        twist.z,
    )
}

impl Robot {
    /// Inverse kinematics about a centre of rotation: the wheel speeds φ̇ = J ν (rad/s, paper
    /// order FL, FR, RL, RR) when the body point `center` (body frame: x forward, y left, m,
    /// relative to C) moves at (v_x, v_y) while the platform turns at ω about it, `twist` =
    /// (v_x, v_y, ω) in (m/s, m/s, rad/s); ν is [`body_velocity_about`]. `center` = 0 is
    /// [`wheel_speeds_from_body`](Self::wheel_speeds_from_body).
    ///
    /// ```
    /// use mecanum_model::Robot;
    /// use nalgebra::{Vector2, Vector3};
    /// let robot = Robot::paper();
    /// let twist = Vector3::new(0.2, 0.1, 0.4);
    /// assert_eq!(robot.wheel_speeds_about(&twist, &Vector2::zeros()), robot.wheel_speeds_from_body(&twist));
    /// ```
    pub fn wheel_speeds_about(&self, twist: &Vector3<f64>, center: &Vector2<f64>) -> Vector4<f64> {
        self.wheel_speeds_from_body(&body_velocity_about(twist, center))
    }
}
