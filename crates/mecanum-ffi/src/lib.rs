//! The C ABI of mecanum's robot-side code: the hybrid controller's control step from stored
//! gains (double and single precision, with the wheel-speed limit), wheel odometry with an
//! optional gyro, and the kinematics. For firmware in C or C++ (Arduino, STM32 HAL,
//! micro-ROS, ros2_control plugins): link `libmecanum_ffi.a` (or the shared library) and
//! include `include/mecanum.h`, which cbindgen generates from this crate (`build.rs`; the
//! checked-in copy is kept current by `tests/header.rs`).
//!
//! The rules of the ABI (`docs/embedding.md`, section "From C"):
//! * Objects are opaque handles (`MecanumController`, `MecanumControllerF32`,
//!   `MecanumOdometry`, `MecanumOdometryF32`), created by a `_new`/`_from_*`/`_to_f32`
//!   function that writes the handle to an out pointer and freed by its `_free` function.
//! * Every function that can fail returns a `MecanumStatus`; on failure it writes no output
//!   and `mecanum_last_error()` gives a message naming the argument, the index or the key at
//!   fault (per thread, valid until the next failing call on that thread).
//! * Arrays are fixed-length `double` (or `float`) arrays in the paper's wheel order FL, FR,
//!   RL, RR and SI units; numbers must be finite.
//! * Nothing panics across the boundary: every exported function runs its body under
//!   `catch_unwind`, and a caught panic is `MECANUM_STATUS_INTERNAL`.
//! * A handle is not shared between threads during a call.
//!
//! The double-precision step is `mecanum_sim::ControlStep`, so the torques are those of the
//! Rust step bit for bit (the C test `tests/c/replay.c` replays the paper's circle and
//! checks that).
//!
//! ```c
//! #include "mecanum.h"
//!
//! MecanumController *controller = NULL;
//! if (mecanum_controller_from_json(gains_json_text, &controller) != MECANUM_STATUS_OK) {
//!     fprintf(stderr, "gains: %s\n", mecanum_last_error()); /* names the key at fault */
//!     return 2;
//! }
//! double tau[4]; /* every sample: N m, FL, FR, RL, RR */
//! if (mecanum_controller_torques(controller, q, q_dot, wheel_speeds, pose_d, velocity_d,
//!                                acceleration_d, tau) != MECANUM_STATUS_OK) { /* ... */ }
//! mecanum_controller_free(controller);
//! ```
//!
//! Only the modules that export functions, `odometry_body` (the odometry functions' bodies,
//! once for both precisions) and `pointers` use `unsafe` (the crate denies it elsewhere):
//! exported unmangled symbols and the caller's raw pointers are what a C ABI is.

use std::ffi::c_char;

mod controller;
mod kinematics;
mod odometry;
mod odometry_body;
mod odometry_f32;
mod pointers;
mod status;
mod values;

pub use controller::{
    MecanumController, MecanumControllerF32, mecanum_controller_clear_wheel_speed_limit,
    mecanum_controller_f32_clear_wheel_speed_limit, mecanum_controller_f32_free,
    mecanum_controller_f32_set_wheel_speed_limit, mecanum_controller_f32_torques,
    mecanum_controller_free, mecanum_controller_from_arrays, mecanum_controller_from_json,
    mecanum_controller_gains, mecanum_controller_info, mecanum_controller_set_wheel_speed_limit,
    mecanum_controller_to_f32, mecanum_controller_torques,
};
pub use kinematics::{
    mecanum_body_twist, mecanum_discretize, mecanum_robot_params_paper, mecanum_wheel_speed_limit,
    mecanum_wheel_speed_limit_f32, mecanum_wheel_speeds,
};
pub use odometry::{
    MecanumOdometry, mecanum_odometry_free, mecanum_odometry_new, mecanum_odometry_reset,
    mecanum_odometry_state, mecanum_odometry_update_angles, mecanum_odometry_update_with_gyro,
};
pub use odometry_f32::{
    MecanumOdometryF32, mecanum_odometry_f32_free, mecanum_odometry_f32_new,
    mecanum_odometry_f32_reset, mecanum_odometry_f32_state, mecanum_odometry_f32_update_angles,
    mecanum_odometry_f32_update_with_gyro,
};
pub use status::MecanumStatus;
pub use values::{MecanumDesaturate, MecanumModel, MecanumRobotParams};

/// The thread's last error message (UTF-8, NUL-terminated; empty before any failure). The
/// pointer stays valid until the next failing call on the same thread; copy the text to keep
/// it.
// The ABI needs it: an exported unmangled symbol.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn mecanum_last_error() -> *const c_char {
    status::last_error_ptr()
}

/// The library's version, "MAJOR.MINOR.PATCH" (NUL-terminated, static).
// The ABI needs it: an exported unmangled symbol.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn mecanum_version() -> *const c_char {
    const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), "\0");
    VERSION.as_ptr().cast()
}
