//! The kinematics against WPILib's own test vectors (its MecanumDriveKinematicsTest): wheels at
//! (±12, ±12), i.e. a = b = 12, with r = 1 so that WPILib's wheel surface speeds (m/s) are our
//! wheel speeds (rad/s). WPILib's conventions are ours: wheel order front-left, front-right,
//! rear ("back") left, rear right; x forward, y left, counter-clockwise positive; its
//! `toChassisSpeeds` is the least-squares J⁺ of equation 5. WPILib checks these vectors to 0.1
//! (they are rounded to a few digits); the inverse vectors are exact integers, so they are
//! checked here to round-off.

use mecanum_model::{Robot, RobotParams, body_velocity_about};
use nalgebra::{Vector2, Vector3, Vector4};

fn wpilib_robot() -> Robot {
    Robot::new(RobotParams {
        half_length: 12.0,
        half_width: 12.0,
        wheel_radius: 1.0,
        ..RobotParams::paper()
    })
    .expect("valid parameters")
}

/// The front-left wheel's position, WPILib's `m_fl`.
const FRONT_LEFT: Vector2<f64> = Vector2::new(12.0, 12.0);

fn close4(a: &Vector4<f64>, b: [f64; 4], tol: f64) {
    assert!((a - Vector4::from(b)).amax() <= tol, "{a} vs {b:?}");
}

fn close3(a: &Vector3<f64>, b: [f64; 3], tol: f64) {
    assert!((a - Vector3::from(b)).amax() <= tol, "{a} vs {b:?}");
}

#[test]
fn inverse_kinematics_about_the_centre() {
    let robot = wpilib_robot();
    let speeds = |v: [f64; 3]| robot.wheel_speeds_from_body(&Vector3::from(v));
    close4(&speeds([5.0, 0.0, 0.0]), [5.0, 5.0, 5.0, 5.0], 1e-12);
    close4(&speeds([0.0, 4.0, 0.0]), [-4.0, 4.0, 4.0, -4.0], 1e-12);
    let turn = 24.0 * 2.0 * std::f64::consts::PI; // WPILib's 150.79645
    close4(
        &speeds([0.0, 0.0, 2.0 * std::f64::consts::PI]),
        [-turn, turn, -turn, turn],
        1e-12,
    );
    close4(&speeds([2.0, 3.0, 1.0]), [-25.0, 29.0, -19.0, 23.0], 1e-12);
}

/// WPILib's testOffCenterRotationInverseKinematics and
/// testOffCenterTranslationRotationInverseKinematics: about the front-left wheel.
#[test]
fn inverse_kinematics_about_the_front_left_wheel() {
    let robot = wpilib_robot();
    let about = |v: [f64; 3]| robot.wheel_speeds_about(&Vector3::from(v), &FRONT_LEFT);
    close4(&about([0.0, 0.0, 1.0]), [0.0, 24.0, -24.0, 48.0], 1e-12);
    close4(&about([5.0, 2.0, 1.0]), [3.0, 31.0, -17.0, 51.0], 1e-12);
    // The wheel at the centre of rotation does not move when only turning, whichever it is.
    for (wheel, center) in [(1, [12.0, -12.0]), (2, [-12.0, 12.0]), (3, [-12.0, -12.0])] {
        let speeds = robot.wheel_speeds_about(&Vector3::new(0.0, 0.0, 0.7), &Vector2::from(center));
        assert!(speeds[wheel].abs() < 1e-12, "wheel {wheel}: {speeds}");
    }
}

/// WPILib's forward vectors (its own inputs rounded to 3–6 digits, hence its 0.1 tolerance;
/// ours is 2e-3, a few units of the last digit it gives), including the off-centre ones, whose
/// forward kinematics give the twist of C: body_velocity_about of the twist about the wheel.
#[test]
fn forward_kinematics_wpilib_vectors() {
    let robot = wpilib_robot();
    let twist = |w: [f64; 4]| robot.body_velocity_from_wheels(&Vector4::from(w));
    close3(
        &twist([3.536, 3.536, 3.536, 3.536]),
        [3.536, 0.0, 0.0],
        1e-12,
    );
    close3(
        &twist([-2.828427, 2.828427, 2.828427, -2.828427]),
        [0.0, 2.828427, 0.0],
        1e-12,
    );
    close3(
        &twist([-150.79645, 150.79645, -150.79645, 150.79645]),
        [0.0, 0.0, 2.0 * std::f64::consts::PI],
        1e-6,
    );
    close3(
        &twist([-17.677670, 20.51, -13.44, 16.26]),
        [1.413, 2.122, 0.707],
        2e-3,
    );
    close3(
        &twist([0.0, 16.971, -16.971, 33.941]),
        [8.48525, -8.48525, 0.707],
        2e-3,
    );
    close3(
        &twist([2.12, 21.92, -12.02, 36.06]),
        [12.02, -7.07, 0.707],
        2e-3,
    );
    // The off-centre ones are the inverse vectors about the front-left wheel, seen at C.
    let about_wheel = body_velocity_about(&Vector3::new(0.0, 0.0, 0.707), &FRONT_LEFT);
    close3(&about_wheel, [8.48525, -8.48525, 0.707], 2e-3);
}

/// About any centre, the wheel speeds are those of a rigid motion (no null-space part) and the
/// point `center` moves at the given (v_x, v_y): the velocity of C minus ω × (C − center).
#[test]
fn any_centre_is_a_rigid_motion() {
    let robot = Robot::paper();
    let twist = Vector3::new(0.3, -0.2, 0.9);
    for center in [[0.0, 0.0], [0.2, 0.15], [-1.0, 3.0], [0.5, -0.25]] {
        let center = Vector2::from(center);
        let speeds = robot.wheel_speeds_about(&twist, &center);
        assert!(mecanum_model::null_direction().dot(&speeds).abs() < 1e-12);
        let nu = robot.body_velocity_from_wheels(&speeds);
        // Velocity of the body point `center`: ν_xy + ω × center.
        let at_center = Vector2::new(nu.x - nu.z * center.y, nu.y + nu.z * center.x);
        assert!((at_center - twist.xy()).amax() < 1e-12, "{at_center}");
        assert!((nu.z - twist.z).abs() < 1e-12);
    }
}
