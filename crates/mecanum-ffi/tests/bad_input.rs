//! Bad input at the ABI: a null pointer, malformed JSON, a wrong wheel order, a wrong format,
//! non-finite numbers, unknown enum values and invalid parameters each give a status code and
//! a message naming what is wrong, write nothing, and never crash; the last error is the
//! calling thread's.

#![allow(unsafe_code, clippy::unwrap_used)]

mod common;

use std::ffi::{CStr, CString, c_char};
use std::ptr;

use mecanum_ffi::*;

/// The thread's last error message.
fn last_error() -> String {
    // SAFETY: the library returns a NUL-terminated string valid until the next failing call
    // on this thread; it is copied at once.
    unsafe { CStr::from_ptr(mecanum_last_error()) }
        .to_str()
        .unwrap()
        .to_owned()
}

/// `status` is a null pointer's, and the message names `name`.
#[track_caller]
fn null(status: MecanumStatus, name: &str) {
    refused(
        status,
        MecanumStatus::NullPointer,
        &[&format!("`{name}` is a null pointer")],
    );
}

/// `status` is `expected` and the message contains each of `words`.
#[track_caller]
fn refused(status: MecanumStatus, expected: MecanumStatus, words: &[&str]) {
    assert_eq!(status, expected, "message: {}", last_error());
    let message = last_error();
    for word in words {
        assert!(message.contains(word), "{word:?} not in {message:?}");
    }
}

fn paper_json() -> String {
    common::read_fixture("paper-circle-gains.json")
}

/// `mecanum_controller_from_json` of `text`: its status, and that it wrote no handle on
/// failure.
fn load(text: &str) -> (MecanumStatus, *mut MecanumController) {
    let json = CString::new(text).unwrap();
    // A sentinel that a failing call must leave alone.
    let sentinel = ptr::dangling_mut::<MecanumController>();
    let mut handle = sentinel;
    // SAFETY: a NUL-terminated string and room for the handle.
    let status = unsafe { mecanum_controller_from_json(json.as_ptr(), &mut handle) };
    if status != MecanumStatus::Ok {
        assert_eq!(handle, sentinel, "a failing call wrote its output");
    }
    (status, handle)
}

fn paper_controller() -> *mut MecanumController {
    let (status, handle) = load(&paper_json());
    assert_eq!(status, MecanumStatus::Ok);
    handle
}

fn paper_params() -> MecanumRobotParams {
    let mut params = std::mem::MaybeUninit::<MecanumRobotParams>::uninit();
    // SAFETY: room for one MecanumRobotParams; written on success.
    unsafe {
        assert_eq!(
            mecanum_robot_params_paper(params.as_mut_ptr()),
            MecanumStatus::Ok
        );
        params.assume_init()
    }
}

#[test]
fn malformed_json_is_refused_with_a_message() {
    let json = paper_json();
    let cases: [(&str, &[&str]); 5] = [
        ("{\"format\": ", &["gains JSON", "not valid JSON"]),
        ("", &["expected a JSON object"]),
        ("[1, 2]", &["expected a JSON object"]),
        (&json[..json.len() / 2], &["not valid JSON"]),
        ("{\"format\": \"mecanum-gains/1\"}", &["missing key"]),
    ];
    for (text, words) in cases {
        let (status, _) = load(text);
        refused(status, MecanumStatus::InvalidGains, words);
    }
}

#[test]
fn wrong_wheel_order_format_and_keys_are_refused_naming_the_key() {
    let json = paper_json();
    let swapped = json.replacen("\"RL\",\n    \"RR\"", "\"RR\",\n    \"RL\"", 1);
    assert_ne!(swapped, json, "the file lists its wheel order");
    let (status, _) = load(&swapped);
    refused(
        status,
        MecanumStatus::InvalidGains,
        &["`wheel_order`", "FL", "RR"],
    );

    let old = json.replacen("mecanum-gains/1", "mecanum-gains/0", 1);
    let (status, _) = load(&old);
    refused(status, MecanumStatus::InvalidGains, &["`format`"]);

    let extra = json.replacen('{', "{\n  \"gain_schedule\": 1,", 1);
    let (status, _) = load(&extra);
    refused(
        status,
        MecanumStatus::InvalidGains,
        &["unknown key `gain_schedule`"],
    );

    let negative = json.replacen("\"wheel_radius\": 0.05", "\"wheel_radius\": -0.05", 1);
    assert_ne!(negative, json);
    let (status, _) = load(&negative);
    refused(
        status,
        MecanumStatus::InvalidGains,
        &["design_model.wheel_radius"],
    );
}

#[test]
fn a_string_that_is_not_utf8_is_refused() {
    let bytes = [b'{', 0xff, b'}', 0];
    let mut handle = ptr::null_mut();
    // SAFETY: a NUL-terminated byte string and room for the handle.
    let status =
        unsafe { mecanum_controller_from_json(bytes.as_ptr().cast::<c_char>(), &mut handle) };
    refused(status, MecanumStatus::InvalidArgument, &["`json`", "UTF-8"]);
    assert!(handle.is_null());
}

/// Every pointer argument of the functions that take one, null in turn: each call gives
/// `MECANUM_STATUS_NULL_POINTER` and names the argument.
#[test]
fn null_pointers_are_named() {
    let controller = paper_controller();
    let params = paper_params();
    let (v3, v4) = ([0.1_f64; 3], [0.2_f64; 4]);
    let (mut o3, mut o4) = ([0.0_f64; 3], [0.0_f64; 4]);
    let (f3, f4, mut g4) = ([0.1_f32; 3], [0.2_f32; 4], [0.0_f32; 4]);
    let m16 = [0.0_f64; 16];
    let null3 = ptr::null::<f64>();
    let out3 = o3.as_mut_ptr();
    let out4 = o4.as_mut_ptr();
    // SAFETY: every non-null pointer points to the stated number of values; null ones are
    // what is tested.
    unsafe {
        let mut single = ptr::null_mut();
        assert_eq!(
            mecanum_controller_to_f32(controller, &mut single),
            MecanumStatus::Ok
        );
        let mut odometry = ptr::null_mut();
        assert_eq!(
            mecanum_odometry_new(&params, v3.as_ptr(), &mut odometry),
            MecanumStatus::Ok
        );
        let torques = |args: [*const f64; 6], tau: *mut f64| {
            mecanum_controller_torques(
                controller, args[0], args[1], args[2], args[3], args[4], args[5], tau,
            )
        };
        let names = [
            "q",
            "q_dot",
            "wheel_speeds",
            "pose_d",
            "velocity_d",
            "acceleration_d",
        ];
        for i in 0..6 {
            let mut args = [
                v3.as_ptr(),
                v3.as_ptr(),
                v4.as_ptr(),
                v3.as_ptr(),
                v3.as_ptr(),
                v3.as_ptr(),
            ];
            args[i] = ptr::null();
            null(torques(args, out4), names[i]);
        }
        let all = [
            v3.as_ptr(),
            v3.as_ptr(),
            v4.as_ptr(),
            v3.as_ptr(),
            v3.as_ptr(),
            v3.as_ptr(),
        ];
        null(torques(all, ptr::null_mut()), "tau");
        null(
            mecanum_controller_torques(
                ptr::null(),
                all[0],
                all[1],
                all[2],
                all[3],
                all[4],
                all[5],
                out4,
            ),
            "controller",
        );
        null(
            mecanum_controller_from_json(ptr::null(), &mut ptr::null_mut()),
            "json",
        );
        null(
            mecanum_controller_from_json(c"{}".as_ptr(), ptr::null_mut()),
            "out",
        );
        null(
            mecanum_controller_from_arrays(
                ptr::null(),
                m16.as_ptr(),
                v3.as_ptr(),
                false,
                &params,
                0.0,
                &mut ptr::null_mut(),
            ),
            "k",
        );
        null(
            mecanum_controller_from_arrays(
                m16.as_ptr(),
                ptr::null(),
                v3.as_ptr(),
                false,
                &params,
                0.0,
                &mut ptr::null_mut(),
            ),
            "v",
        );
        null(
            mecanum_controller_from_arrays(
                m16.as_ptr(),
                m16.as_ptr(),
                null3,
                false,
                &params,
                0.0,
                &mut ptr::null_mut(),
            ),
            "kinematic_gain",
        );
        null(
            mecanum_controller_from_arrays(
                m16.as_ptr(),
                m16.as_ptr(),
                v3.as_ptr(),
                false,
                ptr::null(),
                0.0,
                &mut ptr::null_mut(),
            ),
            "design_model",
        );
        null(
            mecanum_controller_set_wheel_speed_limit(ptr::null_mut(), 5.0, 0),
            "controller",
        );
        null(
            mecanum_controller_clear_wheel_speed_limit(ptr::null_mut()),
            "controller",
        );
        null(
            mecanum_controller_info(
                ptr::null(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
            ),
            "controller",
        );
        null(
            mecanum_controller_gains(
                ptr::null(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
            ),
            "controller",
        );
        null(
            mecanum_controller_to_f32(ptr::null(), &mut ptr::null_mut()),
            "controller",
        );
        null(
            mecanum_controller_to_f32(controller, ptr::null_mut()),
            "out",
        );
        null(
            mecanum_controller_f32_torques(
                single,
                ptr::null(),
                f4.as_ptr(),
                f3.as_ptr(),
                f3.as_ptr(),
                g4.as_mut_ptr(),
            ),
            "q",
        );
        null(
            mecanum_controller_f32_torques(
                single,
                f3.as_ptr(),
                f4.as_ptr(),
                f3.as_ptr(),
                f3.as_ptr(),
                ptr::null_mut(),
            ),
            "tau",
        );
        null(
            mecanum_controller_f32_torques(
                ptr::null(),
                f3.as_ptr(),
                f4.as_ptr(),
                f3.as_ptr(),
                f3.as_ptr(),
                g4.as_mut_ptr(),
            ),
            "controller",
        );
        null(
            mecanum_controller_f32_set_wheel_speed_limit(ptr::null_mut(), 5.0, 0),
            "controller",
        );
        null(mecanum_robot_params_paper(ptr::null_mut()), "out");
        null(
            mecanum_wheel_speeds(ptr::null(), v3.as_ptr(), ptr::null(), out4),
            "params",
        );
        null(
            mecanum_wheel_speeds(&params, null3, ptr::null(), out4),
            "twist",
        );
        null(
            mecanum_wheel_speeds(&params, v3.as_ptr(), ptr::null(), ptr::null_mut()),
            "wheel_speeds",
        );
        null(
            mecanum_body_twist(&params, ptr::null(), out3, ptr::null_mut()),
            "wheel_speeds",
        );
        null(
            mecanum_body_twist(&params, v4.as_ptr(), ptr::null_mut(), ptr::null_mut()),
            "twist",
        );
        null(mecanum_discretize(null3, 0.02, out3), "twist");
        null(
            mecanum_discretize(v3.as_ptr(), 0.02, ptr::null_mut()),
            "out",
        );
        null(
            mecanum_wheel_speed_limit(ptr::null(), 5.0, 0, out4),
            "speeds",
        );
        null(
            mecanum_wheel_speed_limit(v4.as_ptr(), 5.0, 0, ptr::null_mut()),
            "out",
        );
        null(
            mecanum_wheel_speed_limit_f32(f4.as_ptr(), 5.0, 0, ptr::null_mut()),
            "out",
        );
        null(
            mecanum_odometry_new(&params, null3, &mut ptr::null_mut()),
            "pose",
        );
        null(
            mecanum_odometry_new(&params, v3.as_ptr(), ptr::null_mut()),
            "out",
        );
        null(mecanum_odometry_reset(odometry, null3), "pose");
        null(
            mecanum_odometry_reset(ptr::null_mut(), v3.as_ptr()),
            "odometry",
        );
        null(
            mecanum_odometry_update_angles(odometry, ptr::null(), out3),
            "angles",
        );
        null(
            mecanum_odometry_update_angles(odometry, v4.as_ptr(), ptr::null_mut()),
            "pose",
        );
        null(
            mecanum_odometry_update_with_gyro(ptr::null_mut(), 0.0, v4.as_ptr(), out3),
            "odometry",
        );
        null(
            mecanum_odometry_state(ptr::null(), out3, ptr::null_mut()),
            "odometry",
        );
        let f3p = f3.as_ptr();
        let mut single_odometry = ptr::null_mut();
        assert_eq!(
            mecanum_odometry_f32_new(&params, f3p, &mut single_odometry),
            MecanumStatus::Ok
        );
        null(
            mecanum_odometry_f32_new(ptr::null(), f3p, &mut ptr::null_mut()),
            "params",
        );
        null(
            mecanum_odometry_f32_update_angles(single_odometry, ptr::null(), g4.as_mut_ptr()),
            "angles",
        );
        null(
            mecanum_odometry_f32_update_with_gyro(
                single_odometry,
                0.0,
                f4.as_ptr(),
                ptr::null_mut(),
            ),
            "pose",
        );
        null(mecanum_odometry_f32_reset(ptr::null_mut(), f3p), "odometry");
        null(
            mecanum_odometry_f32_state(ptr::null(), g4.as_mut_ptr(), ptr::null_mut()),
            "odometry",
        );
        mecanum_odometry_f32_free(single_odometry);
        mecanum_odometry_f32_free(ptr::null_mut());
        // Freeing null is allowed (as free(NULL) is).
        mecanum_controller_free(ptr::null_mut());
        mecanum_controller_f32_free(ptr::null_mut());
        mecanum_odometry_free(ptr::null_mut());
        mecanum_controller_f32_free(single);
        mecanum_odometry_free(odometry);
        mecanum_controller_free(controller);
    }
}

/// The message of each null pointer, one call at a time.
#[test]
fn null_pointer_messages_name_the_argument() {
    let controller = paper_controller();
    let v3 = [0.0_f64; 3];
    let mut tau = [7.0_f64; 4];
    // SAFETY: as in `null_pointers_are_named`.
    unsafe {
        refused(
            mecanum_controller_from_json(ptr::null(), &mut ptr::null_mut()),
            MecanumStatus::NullPointer,
            &["`json` is a null pointer"],
        );
        refused(
            mecanum_controller_torques(
                ptr::null(),
                v3.as_ptr(),
                v3.as_ptr(),
                tau.as_ptr(),
                v3.as_ptr(),
                v3.as_ptr(),
                v3.as_ptr(),
                tau.as_mut_ptr(),
            ),
            MecanumStatus::NullPointer,
            &["`controller` is a null pointer"],
        );
        refused(
            mecanum_controller_torques(
                controller,
                v3.as_ptr(),
                v3.as_ptr(),
                tau.as_ptr(),
                ptr::null(),
                v3.as_ptr(),
                v3.as_ptr(),
                tau.as_mut_ptr(),
            ),
            MecanumStatus::NullPointer,
            &["`pose_d` is a null pointer"],
        );
        // Nothing written on failure.
        assert_eq!(tau, [7.0; 4]);
        mecanum_controller_free(controller);
    }
}

#[test]
fn non_finite_numbers_and_unknown_enum_values_are_refused_by_index() {
    let controller = paper_controller();
    let params = paper_params();
    let mut out = [0.0_f64; 4];
    let v3 = [0.0_f64; 3];
    // SAFETY: arrays of the stated lengths, a live handle, room for the outputs.
    unsafe {
        let speeds = [0.0, 1.0, f64::INFINITY, 0.0];
        refused(
            mecanum_controller_torques(
                controller,
                v3.as_ptr(),
                v3.as_ptr(),
                speeds.as_ptr(),
                v3.as_ptr(),
                v3.as_ptr(),
                v3.as_ptr(),
                out.as_mut_ptr(),
            ),
            MecanumStatus::InvalidArgument,
            &["`wheel_speeds[2]` = inf", "finite"],
        );
        let twist = [0.1, f64::NAN, 0.0];
        refused(
            mecanum_wheel_speeds(&params, twist.as_ptr(), ptr::null(), out.as_mut_ptr()),
            MecanumStatus::InvalidArgument,
            &["`twist[1]` = NaN"],
        );
        for (max_speed, desaturate, words) in [
            (0.0, 0, &["`max_speed` = 0"][..]),
            (f64::NAN, 0, &["`max_speed` = NaN"]),
            (-3.0, 1, &["`max_speed` = -3"]),
            (5.0, 7, &["`desaturate` = 7", "0 (clamp) or 1 (scale)"]),
        ] {
            refused(
                mecanum_controller_set_wheel_speed_limit(controller, max_speed, desaturate),
                MecanumStatus::InvalidArgument,
                words,
            );
            refused(
                mecanum_wheel_speed_limit(out.as_ptr(), max_speed, desaturate, out.as_mut_ptr()),
                MecanumStatus::InvalidArgument,
                words,
            );
        }
        refused(
            mecanum_discretize(v3.as_ptr(), 0.0, out.as_mut_ptr()),
            MecanumStatus::InvalidArgument,
            &["`dt` = 0"],
        );
        let mut bad = params;
        bad.model = 9;
        refused(
            mecanum_wheel_speeds(&bad, v3.as_ptr(), ptr::null(), out.as_mut_ptr()),
            MecanumStatus::InvalidArgument,
            &["`params.model` = 9"],
        );
        let mut bad = params;
        bad.wheel_radius = -1.0;
        let mut odometry = ptr::null_mut();
        refused(
            mecanum_odometry_new(&bad, v3.as_ptr(), &mut odometry),
            MecanumStatus::InvalidArgument,
            &["`params`", "wheel_radius"],
        );
        assert!(odometry.is_null());
        mecanum_controller_free(controller);
    }
}

#[test]
fn arrays_are_checked_as_the_gains_file_is() {
    let params = paper_params();
    let (mut k, v, kp) = ([0.0_f64; 16], [0.0_f64; 16], [5.0_f64; 3]);
    let make = |k: &[f64; 16], kp: &[f64; 3], params: &MecanumRobotParams, period: f64| {
        let mut handle = ptr::null_mut();
        // SAFETY: arrays of the stated lengths and room for the handle.
        let status = unsafe {
            mecanum_controller_from_arrays(
                k.as_ptr(),
                v.as_ptr(),
                kp.as_ptr(),
                false,
                params,
                period,
                &mut handle,
            )
        };
        (status, handle)
    };
    k[6] = f64::NAN;
    let (status, handle) = make(&k, &kp, &params, 0.0);
    refused(status, MecanumStatus::InvalidGains, &["`k[1][2]` = NaN"]);
    assert!(handle.is_null());
    k[6] = 0.0;
    let (status, _) = make(&k, &[5.0, -1.0, 5.0], &params, 0.0);
    refused(
        status,
        MecanumStatus::InvalidGains,
        &["`kinematic_gain[1]` = -1"],
    );
    let (status, _) = make(&k, &kp, &params, -0.01);
    refused(
        status,
        MecanumStatus::InvalidGains,
        &["`sample_period` = -0.01"],
    );
    let bad = MecanumRobotParams {
        wheel_radius: 0.0,
        ..params
    };
    let (status, _) = make(&k, &kp, &bad, 0.0);
    refused(
        status,
        MecanumStatus::InvalidGains,
        &["`design_model.wheel_radius` = 0"],
    );
    let bad = MecanumRobotParams { model: 3, ..params };
    let (status, _) = make(&k, &kp, &bad, 0.0);
    refused(
        status,
        MecanumStatus::InvalidArgument,
        &["`design_model.model` = 3"],
    );
    let (status, handle) = make(&k, &kp, &params, 0.01);
    assert_eq!(status, MecanumStatus::Ok);
    let (mut feedforward, mut period) = (true, 0.0);
    // SAFETY: a live handle, freed once; room for the outputs.
    unsafe {
        assert_eq!(
            mecanum_controller_info(handle, &mut feedforward, &mut period, ptr::null_mut()),
            MecanumStatus::Ok
        );
        mecanum_controller_free(handle);
    }
    assert_eq!((feedforward, period), (false, 0.01));
}

#[test]
fn feedforward_gains_have_no_f32_step() {
    let (status, controller) = load(&common::read_fixture("paper-circle-ff-gains.json"));
    assert_eq!(status, MecanumStatus::Ok);
    let mut single = ptr::null_mut();
    // SAFETY: a live handle, freed once; room for the output.
    unsafe {
        refused(
            mecanum_controller_to_f32(controller, &mut single),
            MecanumStatus::FeedforwardNeedsF64,
            &["feed-forward", "f64"],
        );
        mecanum_controller_free(controller);
    }
    assert!(single.is_null());
}

/// Each thread has its own last error: a failure on one thread does not change the message
/// another thread reads, and a successful call leaves the message of the last failure.
#[test]
fn last_error_is_per_thread() {
    let (status, _) = load("not json");
    assert_eq!(status, MecanumStatus::InvalidGains);
    let here = last_error();
    assert!(here.contains("expected a JSON object"), "{here}");
    let other = std::thread::spawn(|| {
        let before = last_error();
        // SAFETY: room for the output.
        let status = unsafe { mecanum_robot_params_paper(ptr::null_mut()) };
        assert_eq!(status, MecanumStatus::NullPointer);
        (before, last_error())
    })
    .join()
    .unwrap();
    assert_eq!(other.0, "", "a new thread starts with no message");
    assert!(other.1.contains("`out` is a null pointer"), "{}", other.1);
    assert_eq!(last_error(), here);
    let _ = paper_params();
    assert_eq!(
        last_error(),
        here,
        "a success keeps the last failure's message"
    );
}
