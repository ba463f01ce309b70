//! The C test's fixture is what the Rust step writes today (regenerated and compared; set
//! `MECANUM_BLESS_FIXTURE=1` to rewrite it after a deliberate change), and the ABI, called
//! from Rust, returns its torques and odometry poses bit for bit: the gains loaded from the
//! JSON text and from the arrays alike.

#![allow(unsafe_code, clippy::unwrap_used)]

mod common;

use std::ffi::CString;
use std::ptr;

use common::Row;
use mecanum_ffi::*;

#[test]
fn fixture_is_what_the_rust_step_writes() {
    let dir = common::fixture_dir();
    let bless = std::env::var_os("MECANUM_BLESS_FIXTURE").is_some();
    let mut total = 0;
    for (name, text) in common::fixture_files() {
        let path = dir.join(name);
        if bless {
            std::fs::write(&path, &text).unwrap();
        }
        let stored = common::read_fixture(name);
        assert!(
            stored == text,
            "{} is not what the Rust step writes today (MECANUM_BLESS_FIXTURE=1 rewrites it)",
            path.display()
        );
        total += text.len();
    }
    // Small enough to check in (a few hundred kB at most).
    assert!(total < 200_000, "{total} bytes");
}

fn from_json(name: &str) -> *mut MecanumController {
    let json = CString::new(common::read_fixture(name)).unwrap();
    let mut handle = ptr::null_mut();
    // SAFETY: a NUL-terminated string and room for the handle.
    let status = unsafe { mecanum_controller_from_json(json.as_ptr(), &mut handle) };
    assert_eq!(status, MecanumStatus::Ok);
    assert!(!handle.is_null());
    handle
}

/// The values after `key` on its line of the arrays file.
fn array_line(text: &str, key: &str) -> Vec<String> {
    let line = text
        .lines()
        .find(|l| l.split(' ').next() == Some(key))
        .unwrap();
    line.split(' ').skip(1).map(str::to_owned).collect()
}

fn hex_values(words: &[String]) -> Vec<f64> {
    words
        .iter()
        .map(|w| f64::from_bits(u64::from_str_radix(w, 16).unwrap()))
        .collect()
}

/// The controller of `paper-circle-gains-arrays.txt`, built from its arrays.
fn from_arrays() -> *mut MecanumController {
    let text = common::read_fixture("paper-circle-gains-arrays.txt");
    let k = hex_values(&array_line(&text, "k"));
    let v = hex_values(&array_line(&text, "v"));
    let kp = hex_values(&array_line(&text, "kinematic_gain"));
    let period = hex_values(&array_line(&text, "sample_period"))[0];
    let feedforward = array_line(&text, "feedforward")[0] == "1";
    let p = hex_values(&array_line(&text, "design_model"));
    let model: u32 = array_line(&text, "model")[0].parse().unwrap();
    let params = MecanumRobotParams {
        platform_mass: p[0],
        wheel_mass: p[1],
        platform_inertia: p[2],
        wheel_inertia: p[3],
        wheel_radius: p[4],
        half_length: p[5],
        half_width: p[6],
        mass_center_offset: [p[7], p[8]],
        friction_coefficient: p[9],
        gravity: p[10],
        friction_smoothing: p[11],
        model,
    };
    let mut handle = ptr::null_mut();
    // SAFETY: arrays of the stated lengths and room for the handle.
    let status = unsafe {
        mecanum_controller_from_arrays(
            k.as_ptr(),
            v.as_ptr(),
            kp.as_ptr(),
            feedforward,
            &params,
            period,
            &mut handle,
        )
    };
    assert_eq!(status, MecanumStatus::Ok);
    handle
}

/// τ from the ABI's f64 step for the row's inputs.
///
/// # Safety
/// `controller` is a live handle.
unsafe fn torques(controller: *const MecanumController, row: &Row) -> [f64; 4] {
    let mut tau = [f64::NAN; 4];
    // SAFETY: the row's columns have the stated lengths; a live handle.
    let status = unsafe {
        mecanum_controller_torques(
            controller,
            row.ptr("q"),
            row.ptr("q_dot"),
            row.ptr("wheel_speeds"),
            row.ptr("pose_d"),
            row.ptr("velocity_d"),
            row.ptr("acceleration_d"),
            tau.as_mut_ptr(),
        )
    };
    assert_eq!(status, MecanumStatus::Ok);
    tau
}

/// τ from the ABI's f32 step for the row's inputs rounded to f32.
///
/// # Safety
/// `controller` is a live handle.
unsafe fn torques_f32(controller: *const MecanumControllerF32, row: &Row) -> [f32; 4] {
    let (q, phi_dot, pose_d, velocity_d) = (
        row.get32::<3>("q"),
        row.get32::<4>("wheel_speeds"),
        row.get32::<3>("pose_d"),
        row.get32::<3>("velocity_d"),
    );
    let mut tau = [f32::NAN; 4];
    // SAFETY: arrays of the stated lengths; a live handle.
    let status = unsafe {
        mecanum_controller_f32_torques(
            controller,
            q.as_ptr(),
            phi_dot.as_ptr(),
            pose_d.as_ptr(),
            velocity_d.as_ptr(),
            tau.as_mut_ptr(),
        )
    };
    assert_eq!(status, MecanumStatus::Ok);
    tau
}

fn bits64(values: [f64; 4]) -> [u64; 4] {
    values.map(f64::to_bits)
}

fn bits32(values: &[f32]) -> Vec<u32> {
    values.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn abi_replays_the_fixture_bit_for_bit() {
    let rows = common::parse_rows(&common::read_fixture("paper-circle-replay.txt"));
    assert_eq!(rows.len(), common::ROWS);
    let (json, arrays, ff) = (
        from_json("paper-circle-gains.json"),
        from_arrays(),
        from_json("paper-circle-ff-gains.json"),
    );
    // SAFETY: live handles and room for the outputs throughout; each freed once at the end.
    unsafe {
        let limited = from_json("paper-circle-gains.json");
        let limit = common::LIMIT;
        assert_eq!(
            mecanum_controller_set_wheel_speed_limit(
                limited,
                limit.max_speed,
                MecanumDesaturate::Scale as u32
            ),
            MecanumStatus::Ok
        );
        let (mut single, mut single_limited) = (ptr::null_mut(), ptr::null_mut());
        assert_eq!(
            mecanum_controller_to_f32(json, &mut single),
            MecanumStatus::Ok
        );
        // The limit is carried into the f32 step.
        assert_eq!(
            mecanum_controller_to_f32(limited, &mut single_limited),
            MecanumStatus::Ok
        );
        for row in &rows {
            let tau = row.get::<4>("tau");
            assert_eq!(
                bits64(torques(json, row)),
                bits64(tau),
                "t = {}",
                row.f64s[0]
            );
            assert_eq!(bits64(torques(arrays, row)), bits64(tau));
            assert_eq!(bits64(torques(ff, row)), bits64(row.get("tau_ff")));
            assert_eq!(
                bits64(torques(limited, row)),
                bits64(row.get("tau_limited"))
            );
            assert_eq!(bits32(&torques_f32(single, row)), bits32(&row.f32s[..4]));
            assert_eq!(
                bits32(&torques_f32(single_limited, row)),
                bits32(&row.f32s[4..8])
            );
        }
        // The columns differ where they should: the feed-forward matters on this run (the
        // robot accelerates from rest), the limit is active, f32 is not f64.
        let differ = |a: &str, b: &str| {
            rows.iter()
                .map(|r| {
                    let (x, y) = (r.get::<4>(a), r.get::<4>(b));
                    (0..4).map(|i| (x[i] - y[i]).abs()).fold(0.0, f64::max)
                })
                .fold(0.0, f64::max)
        };
        assert!(differ("tau", "tau_ff") > 1e-2);
        assert!(differ("tau", "tau_limited") > 1e-2);
        assert!(rows.iter().any(|r| {
            let tau = r.get::<4>("tau");
            (0..4).any(|i| f64::from(r.f32s[i]) != tau[i])
        }));
        mecanum_controller_f32_free(single);
        mecanum_controller_f32_free(single_limited);
        for controller in [json, arrays, ff, limited] {
            mecanum_controller_free(controller);
        }
    }
}

/// The f32 step against the f64 step on the fixture's rows: the inputs are rounded to f32
/// (relative 6e-8), then the arithmetic of the step runs in f32. The torques are
/// τ = V φ̇_ref − K φ̇ with |V φ̇_ref| and |K φ̇| each of order 10 N m here (|V|, |K| ≈ 1.3 N m
/// s/rad entries, speeds ≈ 8 rad/s) while τ is of order 1 N m: the cancellation keeps the
/// absolute error of the terms, a few ε_f32 of 10 N m, ≈ 1e-5 N m. Bound: 1e-4 N m.
#[test]
fn f32_step_is_within_rounding_of_the_f64_step() {
    let rows = common::parse_rows(&common::read_fixture("paper-circle-replay.txt"));
    let mut worst = 0.0_f64;
    for row in &rows {
        let tau = row.get::<4>("tau");
        for i in 0..4 {
            worst = worst.max((f64::from(row.f32s[i]) - tau[i]).abs());
        }
    }
    assert!(worst < 1e-4 && worst > 0.0, "{worst:e}");
}

#[test]
fn abi_odometry_replays_the_fixture_bit_for_bit() {
    let rows = common::parse_rows(&common::read_fixture("paper-circle-replay.txt"));
    let mut params = std::mem::MaybeUninit::<MecanumRobotParams>::uninit();
    // SAFETY: room for the outputs, live handles throughout, each freed once.
    unsafe {
        assert_eq!(
            mecanum_robot_params_paper(params.as_mut_ptr()),
            MecanumStatus::Ok
        );
        let params = params.assume_init();
        let start = rows[0].get::<3>("q");
        let (mut wheels, mut gyro) = (ptr::null_mut(), ptr::null_mut());
        assert_eq!(
            mecanum_odometry_new(&params, start.as_ptr(), &mut wheels),
            MecanumStatus::Ok
        );
        assert_eq!(
            mecanum_odometry_new(&params, start.as_ptr(), &mut gyro),
            MecanumStatus::Ok
        );
        let mut single = ptr::null_mut();
        let start32 = start.map(|x| x as f32);
        assert_eq!(
            mecanum_odometry_f32_new(&params, start32.as_ptr(), &mut single),
            MecanumStatus::Ok
        );
        let (mut worst, mut worst_f32) = (0.0_f64, 0.0_f64);
        for row in &rows {
            let mut pose32 = [f32::NAN; 3];
            let phi32 = row.get32::<4>("phi");
            assert_eq!(
                mecanum_odometry_f32_update_angles(single, phi32.as_ptr(), pose32.as_mut_ptr()),
                MecanumStatus::Ok
            );
            assert_eq!(bits32(&pose32), bits32(&row.f32s[8..]));
            let odometry = row.get::<3>("odometry");
            worst_f32 = (0..3)
                .map(|i| (f64::from(pose32[i]) - odometry[i]).abs())
                .fold(worst_f32, f64::max);
            let mut pose = [f64::NAN; 3];
            assert_eq!(
                mecanum_odometry_update_angles(wheels, row.ptr("phi"), pose.as_mut_ptr()),
                MecanumStatus::Ok
            );
            assert_eq!(
                pose.map(f64::to_bits),
                row.get::<3>("odometry").map(f64::to_bits)
            );
            let q = row.get::<3>("q");
            worst = (0..3).map(|i| (pose[i] - q[i]).abs()).fold(worst, f64::max);
            assert_eq!(
                mecanum_odometry_update_with_gyro(
                    gyro,
                    row.get::<1>("gyro")[0],
                    row.ptr("phi"),
                    pose.as_mut_ptr()
                ),
                MecanumStatus::Ok
            );
            assert_eq!(
                pose.map(f64::to_bits),
                row.get::<3>("odometry_gyro").map(f64::to_bits)
            );
        }
        // Dead reckoning from the plant's own wheel angles follows the true pose: the plant's
        // φ is the integral of J R(θ) q̇ (no slip in the model), so J⁺ Δφ is the sample's
        // mean body twist, and the only error is composing it as a constant twist while it
        // changes. That error is of order dt · (ω dt) · Δv / 12 per sample: dt = 10 ms,
        // ω ≤ 0.4 rad/s, Δv ≤ 0.04 m/s (the start from rest, ≈ 4 m/s²), ≈ 1.3e-8 m, so
        // ≤ 1.3e-6 m over 100 samples. Bound: 1e-5 m (measured: 1.3e-7 m).
        assert!(worst < 1e-5, "{worst:e}");
        // f32 against f64: the wheel angles reach 8 rad, where a float step is 9.5e-7 rad, so
        // each increment errs by ≤ 9.5e-7 rad per wheel, ≤ r · 9.5e-7 = 4.8e-8 m through J⁺,
        // ≤ 4.8e-6 m over 100 samples; the f32 pose sums (100 samples, ≤ 3 roundings of
        // ε_f32 · 1.6 m each, 6e-8 · 1.6 · 300 ≈ 2.9e-5 m) add more. Bound: 5e-5 m.
        assert!(worst_f32 < 5e-5 && worst_f32 > 0.0, "{worst_f32:e}");
        let mut null_space = f64::NAN;
        assert_eq!(
            mecanum_odometry_state(wheels, ptr::null_mut(), &mut null_space),
            MecanumStatus::Ok
        );
        assert!(null_space.abs() < 1e-9, "{null_space:e}");
        mecanum_odometry_free(wheels);
        mecanum_odometry_free(gyro);
        mecanum_odometry_f32_free(single);
    }
}
