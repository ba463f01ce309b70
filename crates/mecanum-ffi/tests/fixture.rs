//! The C test's fixture is what the Rust step writes today (regenerated and compared; set
//! `MECANUM_BLESS_FIXTURE=1` to rewrite it after a deliberate change), and the ABI, called
//! from Rust, returns its torques bit for bit.

#![allow(unsafe_code, clippy::unwrap_used)]

mod common;

use std::ffi::CString;
use std::ptr;

use mecanum_ffi::*;

#[test]
fn fixture_is_what_the_rust_step_writes() {
    let dir = common::fixture_dir();
    let bless = std::env::var_os("MECANUM_BLESS_FIXTURE").is_some();
    for (name, text) in common::fixture_files() {
        let path = dir.join(name);
        if bless {
            std::fs::write(&path, &text).unwrap();
        }
        let stored = std::fs::read_to_string(&path).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (MECANUM_BLESS_FIXTURE=1 writes it)",
                path.display()
            )
        });
        assert!(
            stored == text,
            "{} is not what the Rust step writes today",
            path.display()
        );
    }
}

fn controller(name: &str) -> *mut MecanumController {
    let text = std::fs::read_to_string(common::fixture_dir().join(name)).unwrap();
    let json = CString::new(text).unwrap();
    let mut handle = ptr::null_mut();
    // SAFETY: a NUL-terminated string and room for the handle.
    let status = unsafe { mecanum_controller_from_json(json.as_ptr(), &mut handle) };
    assert_eq!(status, MecanumStatus::Ok);
    handle
}

#[test]
fn abi_replays_the_fixture_bit_for_bit() {
    let text =
        std::fs::read_to_string(common::fixture_dir().join("paper-circle-replay.txt")).unwrap();
    let rows = common::parse_rows(&text);
    assert_eq!(rows.len(), 101);
    let (plain, ff) = (
        controller("paper-circle-gains.json"),
        controller("paper-circle-ff-gains.json"),
    );
    let mut single = ptr::null_mut();
    // SAFETY: live handles and room for the outputs throughout.
    unsafe {
        assert_eq!(
            mecanum_controller_to_f32(plain, &mut single),
            MecanumStatus::Ok
        );
        let mut refused = ptr::null_mut();
        assert_eq!(
            mecanum_controller_to_f32(ff, &mut refused),
            MecanumStatus::FeedforwardNeedsF64
        );
        assert!(refused.is_null());
        for row in &rows {
            let x = &row.inputs;
            let mut tau = [0.0; 4];
            let call = |c, tau: &mut [f64; 4]| {
                mecanum_controller_torques(
                    c,
                    x[1..].as_ptr(),
                    x[4..].as_ptr(),
                    x[7..].as_ptr(),
                    x[11..].as_ptr(),
                    x[14..].as_ptr(),
                    x[17..].as_ptr(),
                    tau.as_mut_ptr(),
                )
            };
            assert_eq!(call(plain, &mut tau), MecanumStatus::Ok);
            assert_eq!(tau.map(f64::to_bits), row.tau.map(f64::to_bits).into());
            assert_eq!(call(ff, &mut tau), MecanumStatus::Ok);
            assert_eq!(tau.map(f64::to_bits), row.tau_ff.map(f64::to_bits).into());
            let x32 = x.map(|v| v as f32);
            let mut tau32 = [0.0_f32; 4];
            let status = mecanum_controller_f32_torques(
                single,
                x32[1..].as_ptr(),
                x32[7..].as_ptr(),
                x32[11..].as_ptr(),
                x32[14..].as_ptr(),
                tau32.as_mut_ptr(),
            );
            assert_eq!(status, MecanumStatus::Ok);
            assert_eq!(
                tau32.map(f32::to_bits),
                row.tau_f32.map(f32::to_bits).into()
            );
        }
        // The feed-forward matters on this run (the robot accelerates from rest).
        let last = rows.last().unwrap();
        assert!((last.tau - last.tau_ff).amax() > 1e-3);
        mecanum_controller_f32_free(single);
        mecanum_controller_free(plain);
        mecanum_controller_free(ff);
    }
}
