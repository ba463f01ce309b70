//! The odometry functions' bodies, once for both precisions: `odometry` (f64) and
//! `odometry_f32` export them under their own names and handle types, each exported function
//! written out, as cbindgen needs to see it.

// The ABI needs it: the bodies take the caller's raw pointers (each exported function's
// `# Safety` says what the C caller guarantees; the dereferences are in `pointers`).
#![allow(unsafe_code)]

use mecanum_model::Odometry;
use nalgebra::{RealField, Vector3, Vector4};

use crate::pointers::{free_handle, handle, handle_mut, into_handle, read, write, write_one};
use crate::status::{Failure, MecanumStatus};
use crate::values::{MecanumRobotParams, finite, robot};

/// A float type of the ABI's odometry (`double` or `float`).
pub(crate) trait Float: RealField + Copy + Into<f64> {}

impl Float for f64 {}
impl Float for f32 {}

/// An opaque odometry handle of one precision.
pub(crate) trait OdometryHandle: Sized {
    /// Its float type.
    type T: Float;
    /// The handle around `odometry`.
    fn wrap(odometry: Odometry<Self::T>) -> Self;
    /// The odometry it holds.
    fn odometry(&self) -> &Odometry<Self::T>;
    /// The odometry it holds, to update.
    fn odometry_mut(&mut self) -> &mut Odometry<Self::T>;
}

/// `*_new`: reads `params` and `pose`, writes the new handle to `out`.
///
/// # Safety
/// As the exported functions': `params` null or one `MecanumRobotParams`, `pose` null or 3
/// floats of `H::T`, `out` null or room for a pointer.
pub(crate) unsafe fn new<H: OdometryHandle>(
    params: *const MecanumRobotParams,
    pose: *const H::T,
    out: *mut *mut H,
) -> Result<(), Failure> {
    // SAFETY: the caller's guarantee for each pointer.
    let (params, pose) = unsafe {
        (
            read::<MecanumRobotParams, 1>(params, "params")?,
            finite(read::<H::T, 3>(pose, "pose")?, "pose")?,
        )
    };
    let odometry = Odometry::new(&robot(&params[0], "params")?, Vector3::from(pose));
    // SAFETY: the caller's guarantee.
    unsafe { into_handle(out, H::wrap(odometry), "out") }
}

/// `*_free` (null is ignored).
///
/// # Safety
/// `odometry` is null or a live handle, not used afterwards.
pub(crate) unsafe fn free<H>(odometry: *mut H) {
    // SAFETY: the caller's guarantee.
    unsafe { free_handle(odometry) };
}

/// `*_reset`.
///
/// # Safety
/// `odometry` null or a live handle; `pose` null or 3 floats.
pub(crate) unsafe fn reset<H: OdometryHandle>(
    odometry: *mut H,
    pose: *const H::T,
) -> Result<(), Failure> {
    // SAFETY: the caller's guarantee for each pointer.
    let (odometry, pose) = unsafe {
        (
            handle_mut(odometry, "odometry")?,
            finite(read::<H::T, 3>(pose, "pose")?, "pose")?,
        )
    };
    odometry.odometry_mut().reset(Vector3::from(pose));
    Ok(())
}

/// `*_update_angles` (`gyro_heading` `None`) and `*_update_with_gyro`: integrates `angles`
/// and writes the new pose to `pose`. A gyro heading is checked before the pointers.
///
/// # Safety
/// `odometry` null or a live handle; `angles` null or 4 floats; `pose` null or room for 3.
pub(crate) unsafe fn update<H: OdometryHandle>(
    odometry: *mut H,
    gyro_heading: Option<H::T>,
    angles: *const H::T,
    pose: *mut H::T,
) -> Result<(), Failure> {
    let gyro = match gyro_heading {
        Some(heading) => Some(finite([heading], "gyro_heading")?[0]),
        None => None,
    };
    // SAFETY: the caller's guarantee for each pointer.
    let (odometry, angles) = unsafe {
        (
            handle_mut(odometry, "odometry")?,
            finite(read::<H::T, 4>(angles, "angles")?, "angles")?,
        )
    };
    if pose.is_null() {
        return Err(Failure::new(
            MecanumStatus::NullPointer,
            "`pose` is a null pointer",
        ));
    }
    let angles = Vector4::from(angles);
    let new = match gyro {
        Some(heading) => odometry.odometry_mut().update_with_gyro(heading, &angles),
        None => odometry.odometry_mut().update_angles(&angles),
    };
    // SAFETY: the caller's guarantee.
    unsafe { write(pose, new.into(), "pose") }
}

/// `*_state`: the pose and the null-space angle; either output may be null.
///
/// # Safety
/// `odometry` null or a live handle; `pose` null or room for 3 floats; `null_space` null or
/// room for one.
pub(crate) unsafe fn state<H: OdometryHandle>(
    odometry: *const H,
    pose: *mut H::T,
    null_space: *mut H::T,
) -> Result<(), Failure> {
    // SAFETY: the caller's guarantee for each pointer.
    unsafe {
        let odometry = handle(odometry, "odometry")?.odometry();
        if !pose.is_null() {
            write(pose, odometry.pose().into(), "pose")?;
        }
        if !null_space.is_null() {
            write_one(null_space, odometry.null_space_angle(), "null_space")?;
        }
    }
    Ok(())
}
