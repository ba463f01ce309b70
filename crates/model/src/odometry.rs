//! Wheel odometry: encoder angle increments → pose, integrated on SE(2).
//!
//! Over one sample the wheels turn by Δφ (rad, paper order FL, FR, RL, RR). The body-frame
//! displacement ("twist" over the sample) is the least-squares Δν = J⁺ Δφ (equation 5), and the
//! pose is composed with its exponential, q ← q ∘ exp(Δν), as ROS 2's and WPILib's mecanum
//! odometry do. The exponential is exact for a constant body twist over the sample, so a robot
//! driving a constant twist (an arc) is tracked exactly however coarse the sampling; the
//! forward-Euler update q ← q + R(θ)ᵀ Δν is not.
//!
//! The part of Δφ that no rigid motion produces, n · Δφ with n = (1, 1, −1, −1)/2
//! ([`crate::NULL_DIRECTION`]), is dropped by J⁺; [`Odometry`] accumulates it: on a robot that
//! does not slip it stays near zero, and it grows steadily when a wheel is wired backwards or two
//! wheels are swapped.

use nalgebra::{Matrix3x4, Vector3, Vector4};

#[cfg(not(feature = "std"))]
use nalgebra::ComplexField;

use crate::kinematics::null_direction;
use crate::robot::Robot;

/// Below this |Δθ| (rad) the exponential's coefficients sin(Δθ)/Δθ and (1 − cos Δθ)/Δθ are
/// taken from their Taylor series (truncation error < Δθ⁶/5040 ≈ 2e-22), avoiding the
/// cancellation of the closed form.
const SMALL_ANGLE: f64 = 1e-3;

/// The pose `pose` = (x, y, θ) (global frame) composed with the exponential of the body-frame
/// displacement `body` = (Δx, Δy, Δθ): the pose reached by moving at the constant body twist
/// `body` for unit time.
///
/// ```text
/// (x, y)ᵀ += R(θ)ᵀ [ [ s, −c ], [ c, s ] ] (Δx, Δy)ᵀ,  θ += Δθ,
/// s = sin Δθ / Δθ,  c = (1 − cos Δθ) / Δθ
/// ```
///
/// θ is not wrapped (it stays continuous, like the simulator's).
///
/// ```
/// use mecanum_model::se2_exp;
/// use nalgebra::Vector3;
/// // Half a turn on a circle of radius 1: forward π m while turning π rad.
/// let end = se2_exp(&Vector3::zeros(), &Vector3::new(std::f64::consts::PI, 0.0, std::f64::consts::PI));
/// assert!((end - Vector3::new(0.0, 2.0, std::f64::consts::PI)).norm() < 1e-12);
/// ```
pub fn se2_exp(pose: &Vector3<f64>, body: &Vector3<f64>) -> Vector3<f64> {
    let (dx, dy, dw) = (body[0], body[1], body[2]);
    let (s, c) = if dw.abs() < SMALL_ANGLE {
        let w2 = dw * dw;
        (
            1.0 - w2 / 6.0 * (1.0 - w2 / 20.0),
            dw / 2.0 * (1.0 - w2 / 12.0 * (1.0 - w2 / 30.0)),
        )
    } else {
        let (sin, cos) = dw.sin_cos();
        (sin / dw, (1.0 - cos) / dw)
    };
    let local_x = s * dx - c * dy;
    let local_y = c * dx + s * dy;
    let (sin_t, cos_t) = pose[2].sin_cos();
    Vector3::new(
        pose[0] + cos_t * local_x - sin_t * local_y,
        pose[1] + sin_t * local_x + cos_t * local_y,
        pose[2] + dw,
    )
}

/// Dead reckoning from the four wheel encoders.
///
/// ```
/// use mecanum_model::{Odometry, Robot};
/// use nalgebra::{Vector3, Vector4};
///
/// let robot = Robot::paper();
/// let mut odometry = Odometry::new(&robot, Vector3::zeros());
/// // All four wheels one turn forward: the robot moves 2π r = 0.314 m straight ahead.
/// let turn = 2.0 * std::f64::consts::PI;
/// odometry.update_angles(&Vector4::zeros());
/// let pose = odometry.update_angles(&Vector4::repeat(turn));
/// assert!((pose - Vector3::new(turn * 0.05, 0.0, 0.0)).norm() < 1e-15);
/// ```
#[derive(Debug, Clone)]
pub struct Odometry {
    jacobian_pinv: Matrix3x4<f64>,
    pose: Vector3<f64>,
    last_angles: Option<Vector4<f64>>,
    null_space: f64,
}

impl Odometry {
    /// Odometry for `robot`'s wheels (it uses J⁺, i.e. r and a + b), starting at `pose`.
    pub fn new(robot: &Robot, pose: Vector3<f64>) -> Self {
        Self {
            jacobian_pinv: robot.jacobian_pinv(),
            pose,
            last_angles: None,
            null_space: 0.0,
        }
    }

    /// The current pose estimate (x, y, θ): m, m, rad (θ continuous, not wrapped).
    pub fn pose(&self) -> Vector3<f64> {
        self.pose
    }

    /// The accumulated null-space component Σ n · Δφ, rad: the part of the wheel motion that
    /// no rigid motion of the platform explains (slip, or a wiring / sign / order error).
    pub fn null_space_angle(&self) -> f64 {
        self.null_space
    }

    /// Restarts at `pose`; the next [`update_angles`](Self::update_angles) only sets the
    /// encoders' reference.
    pub fn reset(&mut self, pose: Vector3<f64>) {
        self.pose = pose;
        self.last_angles = None;
        self.null_space = 0.0;
    }

    /// Integrates one sample's wheel angle increments Δφ (rad, paper order) and returns the
    /// new pose.
    pub fn update_increments(&mut self, increments: &Vector4<f64>) -> Vector3<f64> {
        let body = self.jacobian_pinv * increments;
        self.null_space += null_direction().dot(increments);
        self.pose = se2_exp(&self.pose, &body);
        self.pose
    }

    /// Integrates from absolute encoder angles φ (rad, paper order; unwrapped, as encoder
    /// counts are): the increment is the difference to the previous call. The first call
    /// after [`new`](Self::new) or [`reset`](Self::reset) only records the angles.
    pub fn update_angles(&mut self, angles: &Vector4<f64>) -> Vector3<f64> {
        if let Some(last) = self.last_angles {
            self.update_increments(&(angles - last));
        }
        self.last_angles = Some(*angles);
        self.pose
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RobotParams;

    fn robot() -> Robot {
        Robot::paper()
    }

    fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) {
        assert!((a - b).amax() < tol, "{a} vs {b}");
    }

    #[test]
    fn pure_rotation_turns_in_place() {
        let robot = robot();
        let mut odometry = Odometry::new(&robot, Vector3::new(1.0, 2.0, 0.5));
        // ω = 0.7 rad/s for 3 s in 300 samples.
        let increments = robot.wheel_speeds_from_body(&Vector3::new(0.0, 0.0, 0.7)) * 0.01;
        for _ in 0..300 {
            odometry.update_increments(&increments);
        }
        close(&odometry.pose(), &Vector3::new(1.0, 2.0, 0.5 + 2.1), 1e-12);
        assert!(odometry.null_space_angle().abs() < 1e-12);
    }

    #[test]
    fn straight_line_at_a_heading() {
        let robot = robot();
        let theta = 2.0_f64;
        let mut odometry = Odometry::new(&robot, Vector3::new(0.0, 0.0, theta));
        // Sideways (body y) at 0.3 m/s for 2 s.
        let increments = robot.wheel_speeds_from_body(&Vector3::new(0.0, 0.3, 0.0)) * 0.002;
        for _ in 0..1000 {
            odometry.update_increments(&increments);
        }
        let expected = Vector3::new(-0.6 * theta.sin(), 0.6 * theta.cos(), theta);
        close(&odometry.pose(), &expected, 1e-12);
    }

    /// A constant twist draws an arc; the exponential is exact for it, so 4 samples give the
    /// same pose as 4000, and both equal the closed form. Forward Euler would be off by
    /// centimetres with 4 samples: the test fails for the wrong integrator.
    #[test]
    fn constant_twist_arc_is_exact_at_any_sampling() {
        let robot = robot();
        let (vx, vy, w, t): (f64, f64, f64, f64) = (0.3, -0.1, 0.8, 3.0);
        // Closed form: body velocity (vx, vy) rotating at w, from the origin at heading 0.
        let (s, c) = (w * t).sin_cos();
        let expected = Vector3::new(
            (vx * s - vy * (1.0 - c)) / w,
            (vx * (1.0 - c) + vy * s) / w,
            w * t,
        );
        for samples in [1_u32, 4, 4000] {
            let mut odometry = Odometry::new(&robot, Vector3::zeros());
            let dt = t / f64::from(samples);
            let increments = robot.wheel_speeds_from_body(&Vector3::new(vx, vy, w)) * dt;
            for _ in 0..samples {
                odometry.update_increments(&increments);
            }
            close(&odometry.pose(), &expected, 1e-12);
        }
        // One forward-Euler step from heading 0: q + ν t.
        let euler = Vector3::new(vx, vy, w) * t;
        assert!((euler - expected).norm() > 0.1);
    }

    /// Tiny turning angles use the series: continuous across the threshold and exact for a
    /// straight line.
    #[test]
    fn small_angle_series_matches_the_closed_form() {
        let pose = Vector3::new(0.1, -0.2, 0.3);
        for dw in [
            SMALL_ANGLE * (1.0 - 1e-9),
            SMALL_ANGLE * (1.0 + 1e-9),
            1e-7,
            0.0,
        ] {
            let body = Vector3::new(0.05, 0.02, dw);
            let series = se2_exp(&pose, &body);
            // The closed form without cancellation: 1 − cos Δθ = 2 sin²(Δθ/2).
            let (s, c) = if dw == 0.0 {
                (1.0, 0.0)
            } else {
                (dw.sin() / dw, 2.0 * (dw / 2.0).sin().powi(2) / dw)
            };
            let (lx, ly) = (s * 0.05 - c * 0.02, c * 0.05 + s * 0.02);
            let (st, ct) = 0.3_f64.sin_cos();
            let expected =
                Vector3::new(0.1 + ct * lx - st * ly, -0.2 + st * lx + ct * ly, 0.3 + dw);
            close(&series, &expected, 1e-14);
        }
    }

    #[test]
    fn angles_first_call_sets_the_reference_and_null_space_is_reported() {
        let robot = Robot::new(RobotParams {
            wheel_radius: 0.04,
            ..RobotParams::paper()
        })
        .expect("valid");
        let mut odometry = Odometry::new(&robot, Vector3::zeros());
        let start = Vector4::new(10.0, -3.0, 7.0, 1.0);
        assert_eq!(odometry.update_angles(&start), Vector3::zeros());
        // A rigid motion plus a null-space pattern: the pose sees only the rigid part.
        let rigid = robot.wheel_speeds_from_body(&Vector3::new(0.2, 0.0, 0.0));
        let pose = odometry.update_angles(&(start + rigid + null_direction() * 0.5));
        close(&pose, &Vector3::new(0.2, 0.0, 0.0), 1e-14);
        assert!((odometry.null_space_angle() - 0.5).abs() < 1e-14);
        odometry.reset(Vector3::new(1.0, 1.0, 1.0));
        assert_eq!(odometry.null_space_angle(), 0.0);
        assert_eq!(odometry.update_angles(&start), Vector3::new(1.0, 1.0, 1.0));
    }
}
