//! A scenario or robot-only file's reader (`scenario_or_robot_from_str`, what `mecanum
//! design` and `mecanum identify --robot` read): never a panic, and every refusal names the
//! file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mecanum::scenario::robot_file::scenario_or_robot_from_str;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = scenario_or_robot_from_str(text, "fuzz.toml", Path::new(".")) {
        assert!(e.to_string().contains("fuzz.toml"), "{e}");
    }
});
