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
//!
//! A gyro, when the robot has one, measures the heading better than the wheels do (they slip
//! when turning): [`Odometry::update_with_gyro`] takes the heading change from it and the
//! translation from the wheels, as WPILib's `MecanumDriveOdometry.update(gyroAngle,
//! positions)` does.
//!
//! The odometry is generic over the float type: `f64` (the default) or `f32` for a
//! single-precision FPU (J⁺ is rounded to it once).

use nalgebra::{Matrix3x4, RealField, Vector3, Vector4};

use crate::kinematics::null_direction;
use crate::kinematics_se2::se2_exp;
use crate::robot::Robot;

/// Dead reckoning from the four wheel encoders, and optionally a gyro, in the float type `T`
/// (`f64` by default, or `f32`).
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
///
/// // The same in f32, with a gyro that says the robot turned by 0.1 rad meanwhile.
/// let mut single = Odometry::<f32>::new(&robot, Vector3::zeros());
/// single.update_with_gyro(0.0, &Vector4::zeros());
/// let pose = single.update_with_gyro(0.1, &Vector4::repeat(turn as f32));
/// assert_eq!(pose.z, 0.1);
/// ```
#[derive(Debug, Clone)]
pub struct Odometry<T: RealField + Copy = f64> {
    jacobian_pinv: Matrix3x4<T>,
    null_direction: Vector4<T>,
    pose: Vector3<T>,
    last_angles: Option<Vector4<T>>,
    last_gyro: Option<T>,
    null_space: T,
}

impl<T: RealField + Copy> Odometry<T> {
    /// Odometry for `robot`'s wheels (it uses J⁺, i.e. r and a + b, rounded to `T`), starting
    /// at `pose`.
    pub fn new(robot: &Robot, pose: Vector3<T>) -> Self {
        Self {
            jacobian_pinv: robot.jacobian_pinv().cast::<T>(),
            null_direction: null_direction().cast::<T>(),
            pose,
            last_angles: None,
            last_gyro: None,
            null_space: T::zero(),
        }
    }

    /// The current pose estimate (x, y, θ): m, m, rad (θ continuous, not wrapped).
    pub fn pose(&self) -> Vector3<T> {
        self.pose
    }

    /// The accumulated null-space component Σ n · Δφ, rad: the part of the wheel motion that
    /// no rigid motion of the platform explains (slip, or a wiring / sign / order error).
    pub fn null_space_angle(&self) -> T {
        self.null_space
    }

    /// Restarts at `pose`; the next [`update_angles`](Self::update_angles) or
    /// [`update_with_gyro`](Self::update_with_gyro) only sets the encoders' (and the gyro's)
    /// reference.
    pub fn reset(&mut self, pose: Vector3<T>) {
        self.pose = pose;
        self.last_angles = None;
        self.last_gyro = None;
        self.null_space = T::zero();
    }

    /// Integrates one sample's wheel angle increments Δφ (rad, paper order) and returns the
    /// new pose.
    pub fn update_increments(&mut self, increments: &Vector4<T>) -> Vector3<T> {
        let body = self.jacobian_pinv * increments;
        self.integrate(increments, body)
    }

    /// Integrates from absolute encoder angles φ (rad, paper order; unwrapped, as encoder
    /// counts are): the increment is the difference to the previous call. The first call
    /// after [`new`](Self::new) or [`reset`](Self::reset) only records the angles.
    pub fn update_angles(&mut self, angles: &Vector4<T>) -> Vector3<T> {
        if let Some(last) = self.last_angles {
            self.update_increments(&(angles - last));
        }
        self.last_angles = Some(*angles);
        self.pose
    }

    /// [`update_angles`](Self::update_angles) with a gyro: the heading change over the sample
    /// is the gyro's, `gyro_heading` (rad, counter-clockwise; any offset, wrapped or not: only
    /// its change between calls is used, taken the short way, so a yaw that jumps from π to
    /// −π is a small turn), and the translation is the wheels' J⁺ Δφ composed with that turn
    /// on SE(2). The pose's θ stays continuous. The first call after [`new`](Self::new) or
    /// [`reset`](Self::reset) only records the references (the pose keeps its heading); after
    /// calls without a gyro, the first call with one integrates the wheels alone and records
    /// the gyro's reference.
    pub fn update_with_gyro(&mut self, gyro_heading: T, angles: &Vector4<T>) -> Vector3<T> {
        if let Some(last) = self.last_angles {
            let increments = angles - last;
            let mut body = self.jacobian_pinv * increments;
            if let Some(last_gyro) = self.last_gyro {
                body.z = wrap_to_pi(gyro_heading - last_gyro);
            }
            self.integrate(&increments, body);
        }
        self.last_angles = Some(*angles);
        self.last_gyro = Some(gyro_heading);
        self.pose
    }

    fn integrate(&mut self, increments: &Vector4<T>, body: Vector3<T>) -> Vector3<T> {
        self.null_space += self.null_direction.dot(increments);
        self.pose = se2_exp(&self.pose, &body);
        self.pose
    }
}

/// `angle` (rad) moved by a whole number of turns into [−π, π]; unchanged (bit for bit) when
/// already there.
fn wrap_to_pi<T: RealField + Copy>(angle: T) -> T {
    if angle.abs() <= T::pi() {
        angle
    } else {
        angle - T::two_pi() * (angle / T::two_pi()).round()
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

    /// A yaw as an IMU reports it, wrapped to (−π, π].
    fn imu_yaw(angle: f64) -> f64 {
        angle.sin().atan2(angle.cos())
    }

    /// The closed-form pose after time t of the constant body twist (vx, vy, w) from `start`.
    fn arc(start: &Vector3<f64>, (vx, vy, w): (f64, f64, f64), t: f64) -> Vector3<f64> {
        let (s, c) = (w * t).sin_cos();
        let local = ((vx * s - vy * (1.0 - c)) / w, (vx * (1.0 - c) + vy * s) / w);
        let (st, ct) = start.z.sin_cos();
        Vector3::new(
            start.x + ct * local.0 - st * local.1,
            start.y + st * local.0 + ct * local.1,
            start.z + w * t,
        )
    }

    /// The wheels under-report the turn by 20 % (slip while turning), the gyro reports it
    /// exactly, and wraps its yaw to (−π, π] as an IMU does: with the gyro the pose is the
    /// true arc (the translation of the wheels, the heading of the gyro) over two full turns,
    /// θ continuous; without it the pose is off by metres.
    #[test]
    fn gyro_heading_corrects_slip_and_unwraps() {
        let robot = robot();
        let (vx, vy, w) = (0.3, 0.1, 0.8);
        let (samples, dt) = (2000, 0.01); // 20 s: 16 rad, more than two turns
        let slipping = robot.wheel_speeds_from_body(&Vector3::new(vx, vy, 0.8 * w)) * dt;
        let start = Vector3::new(0.5, -1.0, 3.0);
        let (mut with_gyro, mut wheels_only) =
            (Odometry::new(&robot, start), Odometry::new(&robot, start));
        let mut angles = Vector4::zeros();
        with_gyro.update_with_gyro(imu_yaw(start.z), &angles);
        wheels_only.update_angles(&angles);
        for i in 1..=samples {
            angles += slipping;
            let yaw = imu_yaw(start.z + w * dt * f64::from(i));
            with_gyro.update_with_gyro(yaw, &angles);
            wheels_only.update_angles(&angles);
        }
        let truth = arc(&start, (vx, vy, w), dt * f64::from(samples));
        close(&with_gyro.pose(), &truth, 1e-9);
        assert!((wheels_only.pose() - truth).amax() > 1.0);
    }

    /// A gyro that agrees with the wheels changes nothing but round-off; the gyro's first
    /// reading only sets its reference (any offset).
    #[test]
    fn agreeing_gyro_gives_the_wheel_pose() {
        let robot = robot();
        let twist = Vector3::new(0.2, -0.3, -0.6);
        let increments = robot.wheel_speeds_from_body(&twist) * 0.005;
        let (mut a, mut b) = (
            Odometry::new(&robot, Vector3::zeros()),
            Odometry::new(&robot, Vector3::zeros()),
        );
        let mut angles = Vector4::zeros();
        a.update_angles(&angles);
        assert_eq!(b.update_with_gyro(10.0, &angles), Vector3::zeros());
        for i in 1..=400 {
            angles += increments;
            a.update_angles(&angles);
            b.update_with_gyro(10.0 + twist.z * 0.005 * f64::from(i), &angles);
        }
        close(&a.pose(), &b.pose(), 1e-12);
        close(
            &a.pose(),
            &arc(&Vector3::zeros(), (0.2, -0.3, -0.6), 2.0),
            1e-12,
        );
    }

    /// f32 odometry against f64 over 2000 samples (6 s) of an arc. The largest term is the
    /// rounding of the absolute encoder angles to f32 (they grow to ≈ 50 rad, where an f32
    /// step is 3.8e-6 rad): each increment errs by ≤ 3.8e-6 rad per wheel, J⁺ (entries r/4)
    /// makes that ≤ r · 3.8e-6 = 1.9e-7 m per sample, ≤ 3.8e-4 m over 2000 samples if every
    /// error had the same sign; the rounding of J⁺ Δφ, of the exponential and of the pose sum
    /// (a few ε_f32 of ≤ 1.5 m per sample, 2000 · 3 · 1.2e-7 · 1.5 ≈ 1.1e-3) adds at most as
    /// much again. The test asserts the sum, 2e-3, and that f32 differs at all.
    #[test]
    fn f32_odometry_agrees_with_f64_within_rounding() {
        let robot = robot();
        let increments = robot.wheel_speeds_from_body(&Vector3::new(0.4, 0.0, 0.4)) * 0.003;
        let mut double = Odometry::new(&robot, Vector3::new(1.0, 0.0, 1.5));
        let mut single = Odometry::<f32>::new(&robot, Vector3::new(1.0, 0.0, 1.5));
        let mut angles = Vector4::<f64>::zeros();
        double.update_angles(&angles);
        single.update_angles(&angles.cast::<f32>());
        for _ in 0..2000 {
            angles += increments;
            double.update_angles(&angles);
            single.update_angles(&angles.cast::<f32>());
        }
        let error = (single.pose().cast::<f64>() - double.pose()).amax();
        assert!(error < 2e-3 && error > 0.0, "{error:e}");
    }
}
