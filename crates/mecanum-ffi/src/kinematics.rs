//! Kinematics of the robot's parameters: wheel speeds of a twist (about C or any centre of
//! rotation), the twist of wheel speeds, the twist correction of a loop period, and the
//! wheel-speed limit on its own.

// The ABI needs it: exported unmangled symbols that take the caller's raw pointers (each
// function's `# Safety` says what the C caller guarantees; the dereferences are in
// `pointers`).
#![allow(unsafe_code)]

use mecanum_model::RobotParams;
use nalgebra::{Vector2, Vector3, Vector4};

use crate::pointers::{read, write, write_one};
use crate::status::{Failure, MecanumStatus, guard};
use crate::values::{MecanumRobotParams, finite, robot, wheel_speed_limit};

/// Writes the paper's robot parameters (and the documented defaults for what the paper leaves
/// out) to `out`, a starting point to change.
///
/// # Safety
/// `out` null or room for one `MecanumRobotParams`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_robot_params_paper(out: *mut MecanumRobotParams) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee.
        unsafe { write_one(out, MecanumRobotParams::from(&RobotParams::paper()), "out") }
    })
}

/// The wheel speeds (rad/s, FL, FR, RL, RR) of the body twist `twist` (v_x, v_y, ω: m/s, m/s,
/// rad/s, body frame) about the body point `center` (x, y, m, relative to C; null: about C).
///
/// # Safety
/// `params` null or one `MecanumRobotParams`; `twist` null or 3 doubles; `center` null or 2;
/// `wheel_speeds` null or room for 4.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_wheel_speeds(
    params: *const MecanumRobotParams,
    twist: *const f64,
    center: *const f64,
    wheel_speeds: *mut f64,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee for each pointer.
        let (params, twist) = unsafe {
            (
                read::<MecanumRobotParams, 1>(params, "params")?,
                finite(read::<f64, 3>(twist, "twist")?, "twist")?,
            )
        };
        let center = if center.is_null() {
            [0.0, 0.0]
        } else {
            // SAFETY: the caller's guarantee.
            finite(unsafe { read::<f64, 2>(center, "center") }?, "center")?
        };
        let robot = robot(&params[0], "params")?;
        let speeds = robot.wheel_speeds_about(&Vector3::from(twist), &Vector2::from(center));
        // SAFETY: the caller's guarantee.
        unsafe { write(wheel_speeds, speeds.into(), "wheel_speeds") }
    })
}

/// The body twist (v_x, v_y, ω) of four wheel speeds (rad/s, FL, FR, RL, RR), least squares
/// (J⁺), and the null-space component n · φ̇ (rad/s; zero for a rigid motion, large for a
/// reversed or swapped wheel; `null_space` may be null).
///
/// # Safety
/// `params` null or one `MecanumRobotParams`; `wheel_speeds` null or 4 doubles; `twist` null
/// or room for 3; `null_space` null or room for one.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_body_twist(
    params: *const MecanumRobotParams,
    wheel_speeds: *const f64,
    twist: *mut f64,
    null_space: *mut f64,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee for each pointer.
        let (params, speeds) = unsafe {
            (
                read::<MecanumRobotParams, 1>(params, "params")?,
                finite(
                    read::<f64, 4>(wheel_speeds, "wheel_speeds")?,
                    "wheel_speeds",
                )?,
            )
        };
        if twist.is_null() {
            return Err(Failure::new(
                MecanumStatus::NullPointer,
                "`twist` is a null pointer",
            ));
        }
        let speeds = Vector4::from(speeds);
        let body = robot(&params[0], "params")?.body_velocity_from_wheels(&speeds);
        // SAFETY: the caller's guarantee for each output.
        unsafe {
            write(twist, body.into(), "twist")?;
            if !null_space.is_null() {
                let n = mecanum_model::null_direction().dot(&speeds);
                write_one(null_space, n, "null_space")?;
            }
        }
        Ok(())
    })
}

/// The twist to command for one loop period `dt` (s, > 0) so that the robot reaches the pose
/// (v_x dt, v_y dt, ω dt), as WPILib's `ChassisSpeeds.discretize`.
///
/// # Safety
/// `twist` null or 3 doubles; `out` null or room for 3.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_discretize(
    twist: *const f64,
    dt: f64,
    out: *mut f64,
) -> MecanumStatus {
    guard(|| {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Failure::invalid(format!(
                "`dt` = {dt}: expected a finite period > 0 s"
            )));
        }
        // SAFETY: the caller's guarantee.
        let twist = finite(unsafe { read::<f64, 3>(twist, "twist") }?, "twist")?;
        let corrected = mecanum_model::discretize(&Vector3::from(twist), dt);
        // SAFETY: the caller's guarantee.
        unsafe { write(out, corrected.into(), "out") }
    })
}

/// The wheel-speed command `speeds` (rad/s, 4) brought within ±`max_speed` as `desaturate`
/// (a `MecanumDesaturate` value) says, written to `out` (may be `speeds`).
///
/// # Safety
/// `speeds` null or 4 doubles; `out` null or room for 4.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_wheel_speed_limit(
    speeds: *const f64,
    max_speed: f64,
    desaturate: u32,
    out: *mut f64,
) -> MecanumStatus {
    guard(|| {
        let limit = wheel_speed_limit(max_speed, desaturate)?;
        // SAFETY: the caller's guarantee.
        let speeds = finite(unsafe { read::<f64, 4>(speeds, "speeds") }?, "speeds")?;
        let limited = limit.apply(&Vector4::from(speeds));
        // SAFETY: the caller's guarantee.
        unsafe { write(out, limited.into(), "out") }
    })
}

/// `mecanum_wheel_speed_limit` in single precision.
///
/// # Safety
/// `speeds` null or 4 floats; `out` null or room for 4.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_wheel_speed_limit_f32(
    speeds: *const f32,
    max_speed: f32,
    desaturate: u32,
    out: *mut f32,
) -> MecanumStatus {
    guard(|| {
        let limit = wheel_speed_limit(max_speed, desaturate)?;
        // SAFETY: the caller's guarantee.
        let speeds = finite(unsafe { read::<f32, 4>(speeds, "speeds") }?, "speeds")?;
        let limited = limit.apply(&Vector4::from(speeds));
        // SAFETY: the caller's guarantee.
        unsafe { write(out, limited.into(), "out") }
    })
}
