//! Wheel odometry (with an optional gyro) in double precision.

// The ABI needs it: exported unmangled symbols that take the caller's raw pointers (each
// function's `# Safety` says what the C caller guarantees; the dereferences are in
// `pointers`).
#![allow(unsafe_code)]

use mecanum_model::Odometry;
use nalgebra::{Vector3, Vector4};

use crate::pointers::{free_handle, handle, handle_mut, into_handle, read, write, write_one};
use crate::status::{MecanumStatus, guard};
use crate::values::{MecanumRobotParams, finite, robot};

/// Dead reckoning from the four wheel encoders (and optionally a gyro). Opaque; free it with
/// `mecanum_odometry_free`.
#[derive(Debug)]
pub struct MecanumOdometry(Odometry<f64>);

/// Odometry for the robot `params` (it uses r and a + b), starting at `pose` (x, y, θ).
///
/// # Safety
/// `params` null or one `MecanumRobotParams`; `pose` null or 3 doubles; `out` null or room
/// for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_new(
    params: *const MecanumRobotParams,
    pose: *const f64,
    out: *mut *mut MecanumOdometry,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee for each pointer.
        let (params, pose) = unsafe {
            (
                read::<MecanumRobotParams, 1>(params, "params")?,
                finite(read::<f64, 3>(pose, "pose")?, "pose")?,
            )
        };
        let odometry = Odometry::new(&robot(&params[0], "params")?, Vector3::from(pose));
        // SAFETY: the caller's guarantee.
        unsafe { into_handle(out, MecanumOdometry(odometry), "out") }
    })
}

/// Frees an odometry (null is ignored).
///
/// # Safety
/// `odometry` is null or a live handle, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_free(odometry: *mut MecanumOdometry) {
    let _ = guard(|| {
        // SAFETY: the caller's guarantee.
        unsafe { free_handle(odometry) };
        Ok(())
    });
}

/// Restarts at `pose`; the next update only records the encoders' (and gyro's) reference.
///
/// # Safety
/// `odometry` null or a live handle; `pose` null or 3 doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_reset(
    odometry: *mut MecanumOdometry,
    pose: *const f64,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee for each pointer.
        let (odometry, pose) = unsafe {
            (
                handle_mut(odometry, "odometry")?,
                finite(read::<f64, 3>(pose, "pose")?, "pose")?,
            )
        };
        odometry.0.reset(Vector3::from(pose));
        Ok(())
    })
}

/// Integrates the absolute encoder angles `angles` (rad, FL, FR, RL, RR, unwrapped) and
/// writes the new pose to `pose` (x, y, θ; θ continuous). The first call after creation or a
/// reset only records the angles.
///
/// # Safety
/// `odometry` null or a live handle; `angles` null or 4 doubles; `pose` null or room for 3.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_update_angles(
    odometry: *mut MecanumOdometry,
    angles: *const f64,
    pose: *mut f64,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee for each pointer.
        let (odometry, angles) = unsafe {
            (
                handle_mut(odometry, "odometry")?,
                finite(read::<f64, 4>(angles, "angles")?, "angles")?,
            )
        };
        if pose.is_null() {
            return Err(crate::status::Failure::new(
                MecanumStatus::NullPointer,
                "`pose` is a null pointer",
            ));
        }
        let new = odometry.0.update_angles(&Vector4::from(angles));
        // SAFETY: the caller's guarantee.
        unsafe { write(pose, new.into(), "pose") }
    })
}

/// `mecanum_odometry_update_angles` with a gyro: the heading change is the gyro's
/// (`gyro_heading`, rad, counter-clockwise, any offset; its change taken the short way, so a
/// yaw wrapped to ±π works), the translation the wheels'.
///
/// # Safety
/// As `mecanum_odometry_update_angles`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_update_with_gyro(
    odometry: *mut MecanumOdometry,
    gyro_heading: f64,
    angles: *const f64,
    pose: *mut f64,
) -> MecanumStatus {
    guard(|| {
        let [gyro] = finite([gyro_heading], "gyro_heading")?;
        // SAFETY: the caller's guarantee for each pointer.
        let (odometry, angles) = unsafe {
            (
                handle_mut(odometry, "odometry")?,
                finite(read::<f64, 4>(angles, "angles")?, "angles")?,
            )
        };
        if pose.is_null() {
            return Err(crate::status::Failure::new(
                MecanumStatus::NullPointer,
                "`pose` is a null pointer",
            ));
        }
        let new = odometry.0.update_with_gyro(gyro, &Vector4::from(angles));
        // SAFETY: the caller's guarantee.
        unsafe { write(pose, new.into(), "pose") }
    })
}

/// The current pose (3 doubles) and the accumulated null-space angle (rad: slip or a wiring
/// error); either output may be null.
///
/// # Safety
/// `odometry` null or a live handle; `pose` null or room for 3 doubles; `null_space` null or
/// room for one.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_state(
    odometry: *const MecanumOdometry,
    pose: *mut f64,
    null_space: *mut f64,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee for each pointer.
        unsafe {
            let odometry = handle(odometry, "odometry")?;
            if !pose.is_null() {
                write(pose, odometry.0.pose().into(), "pose")?;
            }
            if !null_space.is_null() {
                write_one(null_space, odometry.0.null_space_angle(), "null_space")?;
            }
        }
        Ok(())
    })
}
