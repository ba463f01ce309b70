//! The hybrid controller's control step from stored gains, in double precision
//! (`MecanumController`, feed-forward included) and single precision
//! (`MecanumControllerF32`, gains without the feed-forward).

// The ABI needs it: exported unmangled symbols that take the caller's raw pointers (each
// function's `# Safety` says what the C caller guarantees; the dereferences are in
// `pointers`).
#![allow(unsafe_code)]

use std::ffi::c_char;

use mecanum_model::ModelError;
use mecanum_sim::gains_file::read_gains_str;
use mecanum_sim::{ControlStep, FeedbackStep, FixedGainLqr, Gains, SimError};
use nalgebra::{Vector3, Vector4};

use crate::pointers::{
    c_str, free_handle, handle, handle_mut, into_handle, read, write, write_one,
};
use crate::status::{Failure, MecanumStatus, guard};
use crate::values::{MecanumRobotParams, finite, robot_params, wheel_speed_limit};

/// A double-precision controller: the control step of a gains file (K, V, K_p, the
/// feed-forward and its design model) and an optional wheel-speed limit. Opaque; free it with
/// `mecanum_controller_free`.
#[derive(Debug)]
pub struct MecanumController {
    step: ControlStep,
    sample_period: Option<f64>,
}

/// A single-precision controller (from `mecanum_controller_to_f32`): the same step in `float`,
/// for an FPU with single precision only. Opaque; free it with `mecanum_controller_f32_free`.
#[derive(Debug)]
pub struct MecanumControllerF32 {
    step: FeedbackStep<f32>,
}

/// The controller of `gains` (checked: finite entries, K_p ≥ 0, a valid design model).
fn controller_of(gains: &Gains) -> Result<MecanumController, Failure> {
    let fixed = FixedGainLqr::from_gains(gains).map_err(|e| {
        let message = match e {
            SimError::InvalidSetting {
                name,
                value,
                expected,
            } => format!("`{name}` = {value}: expected {expected}"),
            SimError::Model(ModelError::InvalidParameter {
                name,
                value,
                expected,
            }) => format!("`design_model.{name}` = {value}: expected {expected}"),
            other => format!("the gains: {other}"),
        };
        Failure::new(MecanumStatus::InvalidGains, message)
    })?;
    Ok(MecanumController {
        step: fixed.control_step().clone(),
        sample_period: gains.sample_period,
    })
}

/// Reads the text of a gains.json (as `mecanum design` writes it) and makes its controller.
///
/// # Safety
/// `json` is null or a NUL-terminated string; `out` is null or points to room for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_controller_from_json(
    json: *const c_char,
    out: *mut *mut MecanumController,
) -> MecanumStatus {
    guard(|| {
        if out.is_null() {
            return Err(Failure::new(
                MecanumStatus::NullPointer,
                "`out` is a null pointer",
            ));
        }
        // SAFETY: the caller's guarantee.
        let text = unsafe { c_str(json, "json") }?;
        let gains = read_gains_str(text, "gains JSON")
            .map_err(|e| Failure::new(MecanumStatus::InvalidGains, e.0))?;
        let controller = controller_of(&gains)?;
        // SAFETY: the caller's guarantee.
        unsafe { into_handle(out, controller, "out") }
    })
}

/// Makes a controller from the gains' arrays, the keys of gains.json: `k` and `v` 16 doubles
/// each, row-major (rows: torques FL, FR, RL, RR; columns: wheel speeds), N m s/rad;
/// `kinematic_gain` 3 doubles (x, y, θ; 1/s, ≥ 0); `feedforward`; the design model's
/// parameters; `sample_period` (s, > 0, or 0 for a continuous design; informational, the
/// step does not use it). The checks are the gains file's: every entry finite, K_p ≥ 0, a
/// valid design model (`MECANUM_STATUS_INVALID_GAINS` naming the entry).
///
/// # Safety
/// Each pointer is null or points to the stated number of values; `out` to room for a
/// pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_controller_from_arrays(
    k: *const f64,
    v: *const f64,
    kinematic_gain: *const f64,
    feedforward: bool,
    design_model: *const MecanumRobotParams,
    sample_period: f64,
    out: *mut *mut MecanumController,
) -> MecanumStatus {
    guard(|| {
        if out.is_null() {
            return Err(Failure::new(
                MecanumStatus::NullPointer,
                "`out` is a null pointer",
            ));
        }
        // SAFETY: the caller's guarantee for each pointer.
        let (k, v, kp, model) = unsafe {
            (
                read::<f64, 16>(k, "k")?,
                read::<f64, 16>(v, "v")?,
                read::<f64, 3>(kinematic_gain, "kinematic_gain")?,
                read::<MecanumRobotParams, 1>(design_model, "design_model")?,
            )
        };
        let rows = |m: [f64; 16]| std::array::from_fn(|i| std::array::from_fn(|j| m[4 * i + j]));
        // 0 is a continuous design; anything else is checked as the file's `sample_period`.
        let sample_period = (sample_period != 0.0).then_some(sample_period);
        let gains = Gains {
            k: rows(k),
            v: rows(v),
            kinematic_gain: kp,
            feedforward,
            design_model: robot_params(&model[0], "design_model")?,
            sample_period,
        };
        let controller = controller_of(&gains)?;
        // SAFETY: the caller's guarantee.
        unsafe { into_handle(out, controller, "out") }
    })
}

/// Frees a controller (null is ignored).
///
/// # Safety
/// `controller` is null or a live handle, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_controller_free(controller: *mut MecanumController) {
    // A drop of plain data does not panic; the guard keeps that promise anyway.
    let _ = guard(|| {
        // SAFETY: the caller's guarantee.
        unsafe { free_handle(controller) };
        Ok(())
    });
}

/// Limits the outer loop's wheel-speed command to ±`max_speed` rad/s (finite, > 0), brought
/// within it as `desaturate` (a `MecanumDesaturate` value) says: the motors' largest speed.
///
/// # Safety
/// `controller` is null or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_controller_set_wheel_speed_limit(
    controller: *mut MecanumController,
    max_speed: f64,
    desaturate: u32,
) -> MecanumStatus {
    guard(|| {
        let limit = wheel_speed_limit(max_speed, desaturate)?;
        // SAFETY: the caller's guarantee.
        let controller = unsafe { handle_mut(controller, "controller") }?;
        controller.step.set_wheel_speed_limit(Some(limit));
        Ok(())
    })
}

/// Removes the wheel-speed limit.
///
/// # Safety
/// `controller` is null or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_controller_clear_wheel_speed_limit(
    controller: *mut MecanumController,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee.
        let controller = unsafe { handle_mut(controller, "controller") }?;
        controller.step.set_wheel_speed_limit(None);
        Ok(())
    })
}

/// Whether the gains have the feed-forward on, the design's sample period (s; 0 for a
/// continuous design) and the design model's parameters. Any output pointer may be null
/// (that output is skipped).
///
/// # Safety
/// `controller` is null or a live handle; each output null or room for its value.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_controller_info(
    controller: *const MecanumController,
    feedforward: *mut bool,
    sample_period: *mut f64,
    design_model: *mut MecanumRobotParams,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee.
        let controller = unsafe { handle(controller, "controller") }?;
        // SAFETY: the caller's guarantee for each non-null output.
        unsafe {
            if !feedforward.is_null() {
                write_one(feedforward, controller.step.feedforward(), "feedforward")?;
            }
            if !sample_period.is_null() {
                write_one(
                    sample_period,
                    controller.sample_period.unwrap_or(0.0),
                    "sample_period",
                )?;
            }
            if !design_model.is_null() {
                let params = MecanumRobotParams::from(controller.step.model().params());
                write_one(design_model, params, "design_model")?;
            }
        }
        Ok(())
    })
}

/// The controller's gains: `k` and `v` (16 doubles each, row-major, as
/// `mecanum_controller_from_arrays` takes them) and `kinematic_gain` (3 doubles), for a log
/// or a check of what was loaded. Any output pointer may be null (that output is skipped).
///
/// # Safety
/// `controller` is null or a live handle; each output null or room for its values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_controller_gains(
    controller: *const MecanumController,
    k: *mut f64,
    v: *mut f64,
    kinematic_gain: *mut f64,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee.
        let controller = unsafe { handle(controller, "controller") }?;
        let step = &controller.step;
        // Row-major: entry n is row n / 4, column n % 4.
        let rows = |m: &nalgebra::Matrix4<f64>| -> [f64; 16] {
            std::array::from_fn(|n| m[(n / 4, n % 4)])
        };
        // SAFETY: the caller's guarantee for each non-null output.
        unsafe {
            if !k.is_null() {
                write(k, rows(step.gain()), "k")?;
            }
            if !v.is_null() {
                write(v, rows(step.steady_state_gain()), "v")?;
            }
            if !kinematic_gain.is_null() {
                write(
                    kinematic_gain,
                    (*step.kinematic_gain()).into(),
                    "kinematic_gain",
                )?;
            }
        }
        Ok(())
    })
}

/// The four wheel torques `tau` (N m, FL, FR, RL, RR) from the measured pose `q` (x, y, θ:
/// m, m, rad), its rate `q_dot` (global frame), the measured `wheel_speeds` (rad/s) and the
/// reference `pose_d`, `velocity_d`, `acceleration_d`: the same bits as the Rust
/// `ControlStep::torques`. Every input must be finite.
///
/// # Safety
/// `controller` is null or a live handle; each array pointer null or the stated length
/// (3, 3, 4, 3, 3, 3; `tau` room for 4).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_controller_torques(
    controller: *const MecanumController,
    q: *const f64,
    q_dot: *const f64,
    wheel_speeds: *const f64,
    pose_d: *const f64,
    velocity_d: *const f64,
    acceleration_d: *const f64,
    tau: *mut f64,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee for each pointer.
        let (controller, q, q_dot, phi_dot, pose_d, velocity_d, acceleration_d) = unsafe {
            (
                handle(controller, "controller")?,
                finite(read::<f64, 3>(q, "q")?, "q")?,
                finite(read::<f64, 3>(q_dot, "q_dot")?, "q_dot")?,
                finite(
                    read::<f64, 4>(wheel_speeds, "wheel_speeds")?,
                    "wheel_speeds",
                )?,
                finite(read::<f64, 3>(pose_d, "pose_d")?, "pose_d")?,
                finite(read::<f64, 3>(velocity_d, "velocity_d")?, "velocity_d")?,
                finite(
                    read::<f64, 3>(acceleration_d, "acceleration_d")?,
                    "acceleration_d",
                )?,
            )
        };
        if tau.is_null() {
            return Err(Failure::new(
                MecanumStatus::NullPointer,
                "`tau` is a null pointer",
            ));
        }
        let q = Vector3::from(q);
        let torques = controller.step.torques(
            &q,
            &Vector3::from(q_dot),
            q.z.sin_cos(),
            &Vector4::from(phi_dot),
            (
                &Vector3::from(pose_d),
                &Vector3::from(velocity_d),
                &Vector3::from(acceleration_d),
            ),
        );
        // SAFETY: the caller's guarantee.
        unsafe { write(tau, torques.into(), "tau") }
    })
}

/// The single-precision controller of `controller` (its gains and wheel-speed limit rounded
/// to `float` once). Refused with `MECANUM_STATUS_FEEDFORWARD_NEEDS_F64` when the gains have
/// the feed-forward on (it is the design model's inverse dynamics, in double precision only):
/// never a controller that silently drops it.
///
/// # Safety
/// `controller` is null or a live handle; `out` null or room for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_controller_to_f32(
    controller: *const MecanumController,
    out: *mut *mut MecanumControllerF32,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee.
        let controller = unsafe { handle(controller, "controller") }?;
        if out.is_null() {
            return Err(Failure::new(
                MecanumStatus::NullPointer,
                "`out` is a null pointer",
            ));
        }
        let step = controller
            .step
            .to_f32()
            .map_err(|e| Failure::new(MecanumStatus::FeedforwardNeedsF64, e.to_string()))?;
        // SAFETY: the caller's guarantee.
        unsafe { into_handle(out, MecanumControllerF32 { step }, "out") }
    })
}

/// Frees a single-precision controller (null is ignored).
///
/// # Safety
/// `controller` is null or a live handle, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_controller_f32_free(controller: *mut MecanumControllerF32) {
    let _ = guard(|| {
        // SAFETY: the caller's guarantee.
        unsafe { free_handle(controller) };
        Ok(())
    });
}

/// `mecanum_controller_set_wheel_speed_limit` for the single-precision controller.
///
/// # Safety
/// `controller` is null or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_controller_f32_set_wheel_speed_limit(
    controller: *mut MecanumControllerF32,
    max_speed: f32,
    desaturate: u32,
) -> MecanumStatus {
    guard(|| {
        let limit = wheel_speed_limit(max_speed, desaturate)?;
        // SAFETY: the caller's guarantee.
        let controller = unsafe { handle_mut(controller, "controller") }?;
        controller.step.set_wheel_speed_limit(Some(limit));
        Ok(())
    })
}

/// Removes the single-precision controller's wheel-speed limit.
///
/// # Safety
/// `controller` is null or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_controller_f32_clear_wheel_speed_limit(
    controller: *mut MecanumControllerF32,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee.
        let controller = unsafe { handle_mut(controller, "controller") }?;
        controller.step.set_wheel_speed_limit(None);
        Ok(())
    })
}

/// The four wheel torques in single precision from the measured pose `q`, the measured
/// `wheel_speeds` and the reference `pose_d`, `velocity_d` (no rate and no acceleration: the
/// step has no feed-forward). Every input must be finite.
///
/// # Safety
/// `controller` is null or a live handle; each array pointer null or the stated length
/// (3, 4, 3, 3; `tau` room for 4).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn mecanum_controller_f32_torques(
    controller: *const MecanumControllerF32,
    q: *const f32,
    wheel_speeds: *const f32,
    pose_d: *const f32,
    velocity_d: *const f32,
    tau: *mut f32,
) -> MecanumStatus {
    guard(|| {
        // SAFETY: the caller's guarantee for each pointer.
        let (controller, q, phi_dot, pose_d, velocity_d) = unsafe {
            (
                handle(controller, "controller")?,
                finite(read::<f32, 3>(q, "q")?, "q")?,
                finite(
                    read::<f32, 4>(wheel_speeds, "wheel_speeds")?,
                    "wheel_speeds",
                )?,
                finite(read::<f32, 3>(pose_d, "pose_d")?, "pose_d")?,
                finite(read::<f32, 3>(velocity_d, "velocity_d")?, "velocity_d")?,
            )
        };
        if tau.is_null() {
            return Err(Failure::new(
                MecanumStatus::NullPointer,
                "`tau` is a null pointer",
            ));
        }
        let q = Vector3::from(q);
        let torques = controller.step.torques(
            &q,
            q.z.sin_cos(),
            &Vector4::from(phi_dot),
            (&Vector3::from(pose_d), &Vector3::from(velocity_d)),
        );
        // SAFETY: the caller's guarantee.
        unsafe { write(tau, torques.into(), "tau") }
    })
}
