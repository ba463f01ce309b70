//! Wheel odometry (with an optional gyro) in single precision, for the FPU the f32 control
//! step is for: `mecanum_odometry_*` with `float` poses and angles (J⁺ rounded to `float`
//! once).

// The ABI needs it: exported unmangled symbols that take the caller's raw pointers (each
// function's `# Safety` says what the C caller guarantees; the dereferences are in
// `pointers`).
#![allow(unsafe_code)]

use mecanum_model::Odometry;

use crate::odometry_body::{self, OdometryHandle};
use crate::status::{MecanumStatus, guard};
use crate::values::MecanumRobotParams;

/// Dead reckoning from the four wheel encoders (and optionally a gyro) in single precision.
/// Opaque; free it with `mecanum_odometry_f32_free`. Absolute encoder angles lose resolution
/// in `float` as they grow (at 1000 rad a `float` step is 6e-5 rad): reset the encoders' count
/// or use the double-precision odometry for long runs.
#[derive(Debug)]
pub struct MecanumOdometryF32(Odometry<f32>);

impl OdometryHandle for MecanumOdometryF32 {
    type T = f32;

    fn wrap(odometry: Odometry<f32>) -> Self {
        Self(odometry)
    }

    fn odometry(&self) -> &Odometry<f32> {
        &self.0
    }

    fn odometry_mut(&mut self) -> &mut Odometry<f32> {
        &mut self.0
    }
}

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
        // SAFETY: the caller's guarantee, passed on.
        unsafe { odometry_body::new(params, pose, out) }
    })
}

/// Frees a single-precision odometry (null is ignored).
///
/// # Safety
/// `odometry` is null or a live handle, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_f32_free(odometry: *mut MecanumOdometryF32) {
    let _ = guard(|| {
        // SAFETY: the caller's guarantee, passed on.
        unsafe { odometry_body::free(odometry) };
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
        // SAFETY: the caller's guarantee, passed on.
        unsafe { odometry_body::reset(odometry, pose) }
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
        // SAFETY: the caller's guarantee, passed on.
        unsafe { odometry_body::update(odometry, None, angles, pose) }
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
        // SAFETY: the caller's guarantee, passed on.
        unsafe { odometry_body::update(odometry, Some(gyro_heading), angles, pose) }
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
        // SAFETY: the caller's guarantee, passed on.
        unsafe { odometry_body::state(odometry, pose, null_space) }
    })
}
