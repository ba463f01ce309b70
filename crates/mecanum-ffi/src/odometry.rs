//! Wheel odometry (with an optional gyro) in double precision.

// The ABI needs it: exported unmangled symbols that take the caller's raw pointers (each
// function's `# Safety` says what the C caller guarantees; the dereferences are in
// `pointers`).
#![allow(unsafe_code)]

use mecanum_model::Odometry;

use crate::odometry_body::{self, OdometryHandle};
use crate::status::{MecanumStatus, guard};
use crate::values::MecanumRobotParams;

/// Dead reckoning from the four wheel encoders (and optionally a gyro). Opaque; free it with
/// `mecanum_odometry_free`.
#[derive(Debug)]
pub struct MecanumOdometry(Odometry<f64>);

impl OdometryHandle for MecanumOdometry {
    type T = f64;

    fn wrap(odometry: Odometry<f64>) -> Self {
        Self(odometry)
    }

    fn odometry(&self) -> &Odometry<f64> {
        &self.0
    }

    fn odometry_mut(&mut self) -> &mut Odometry<f64> {
        &mut self.0
    }
}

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
        // SAFETY: the caller's guarantee, passed on.
        unsafe { odometry_body::new(params, pose, out) }
    })
}

/// Frees an odometry (null is ignored).
///
/// # Safety
/// `odometry` is null or a live handle, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_odometry_free(odometry: *mut MecanumOdometry) {
    let _ = guard(|| {
        // SAFETY: the caller's guarantee, passed on.
        unsafe { odometry_body::free(odometry) };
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
        // SAFETY: the caller's guarantee, passed on.
        unsafe { odometry_body::reset(odometry, pose) }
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
        // SAFETY: the caller's guarantee, passed on.
        unsafe { odometry_body::update(odometry, None, angles, pose) }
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
        // SAFETY: the caller's guarantee, passed on.
        unsafe { odometry_body::update(odometry, Some(gyro_heading), angles, pose) }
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
        // SAFETY: the caller's guarantee, passed on.
        unsafe { odometry_body::state(odometry, pose, null_space) }
    })
}
