//! Wheel odometry (with an optional gyro) in single precision, for the FPU the f32 control
//! step is for: `mecanum_odometry_*` with `float` poses and angles (J⁺ rounded to `float`
//! once).

// The ABI needs it: exported unmangled symbols that take the caller's raw pointers (each
// function's `# Safety` says what the C caller guarantees; the dereferences are in
// `pointers`).
#![allow(unsafe_code)]

use mecanum_model::Odometry;
use nalgebra::{Vector3, Vector4};

use crate::pointers::{free_handle, handle, handle_mut, into_handle, read, write, write_one};
use crate::status::{Failure, MecanumStatus, guard};
use crate::values::{MecanumRobotParams, finite, robot};

/// Dead reckoning from the four wheel encoders (and optionally a gyro) in single precision.
/// Opaque; free it with `mecanum_odometry_f32_free`. Absolute encoder angles lose resolution
/// in `float` as they grow (at 1000 rad a `float` step is 6e-5 rad): reset the encoders' count
/// or use the double-precision odometry for long runs.
#[derive(Debug)]
pub struct MecanumOdometryF32(Odometry<f32>);

/// `mecanum_odometry_new` in single precision.
///
/// # Safety
/// `params` null or one `MecanumRobotParams`; `pose` null or 3 floats; `out` null or room
/// for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_f32_new(
    params: *const MecanumRobotParams,
    pose: *const f32,
    out: *mut *mut MecanumOdometryF32,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee for each pointer.
        let (params, pose) = unsafe {
            (
                read::<MecanumRobotParams, 1>(params, "params")?,
                finite(read::<f32, 3>(pose, "pose")?, "pose")?,
            )
        };
        let odometry = Odometry::new(&robot(&params[0], "params")?, Vector3::from(pose));
        // SAFETY: the caller's guarantee.
        unsafe { into_handle(out, MecanumOdometryF32(odometry), "out") }
    })
}

/// Frees a single-precision odometry (null is ignored).
///
/// # Safety
/// `odometry` is null or a live handle, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_f32_free(odometry: *mut MecanumOdometryF32) {
    let _ = guard(|| {
        // SAFETY: the caller's guarantee.
        unsafe { free_handle(odometry) };
        Ok(())
    });
}

/// `mecanum_odometry_reset` in single precision.
///
/// # Safety
/// `odometry` null or a live handle; `pose` null or 3 floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_f32_reset(
    odometry: *mut MecanumOdometryF32,
    pose: *const f32,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee for each pointer.
        let (odometry, pose) = unsafe {
            (
                handle_mut(odometry, "odometry")?,
                finite(read::<f32, 3>(pose, "pose")?, "pose")?,
            )
        };
        odometry.0.reset(Vector3::from(pose));
        Ok(())
    })
}

/// `mecanum_odometry_update_angles` in single precision.
///
/// # Safety
/// `odometry` null or a live handle; `angles` null or 4 floats; `pose` null or room for 3.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_f32_update_angles(
    odometry: *mut MecanumOdometryF32,
    angles: *const f32,
    pose: *mut f32,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee for each pointer.
        let (odometry, angles) = unsafe {
            (
                handle_mut(odometry, "odometry")?,
                finite(read::<f32, 4>(angles, "angles")?, "angles")?,
            )
        };
        if pose.is_null() {
            return Err(Failure::new(
                MecanumStatus::NullPointer,
                "`pose` is a null pointer",
            ));
        }
        let new = odometry.0.update_angles(&Vector4::from(angles));
        // SAFETY: the caller's guarantee.
        unsafe { write(pose, new.into(), "pose") }
    })
}

/// `mecanum_odometry_update_with_gyro` in single precision.
///
/// # Safety
/// As `mecanum_odometry_f32_update_angles`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_f32_update_with_gyro(
    odometry: *mut MecanumOdometryF32,
    gyro_heading: f32,
    angles: *const f32,
    pose: *mut f32,
) -> MecanumStatus {
    guard(|| {
        let [gyro] = finite([gyro_heading], "gyro_heading")?;
        // SAFETY: the caller's guarantee for each pointer.
        let (odometry, angles) = unsafe {
            (
                handle_mut(odometry, "odometry")?,
                finite(read::<f32, 4>(angles, "angles")?, "angles")?,
            )
        };
        if pose.is_null() {
            return Err(Failure::new(
                MecanumStatus::NullPointer,
                "`pose` is a null pointer",
            ));
        }
        let new = odometry.0.update_with_gyro(gyro, &Vector4::from(angles));
        // SAFETY: the caller's guarantee.
        unsafe { write(pose, new.into(), "pose") }
    })
}

/// `mecanum_odometry_state` in single precision.
///
/// # Safety
/// `odometry` null or a live handle; `pose` null or room for 3 floats; `null_space` null or
/// room for one.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_f32_state(
    odometry: *const MecanumOdometryF32,
    pose: *mut f32,
    null_space: *mut f32,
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
