//! The gains file's reader (`read_gains_str`, what a robot's crate reads): never a panic,
//! and every refusal names the file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mecanum_sim::gains_file::read_gains_str;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = read_gains_str(text, "fuzz.json") {
        assert!(e.to_string().contains("fuzz.json"), "{e}");
    }
});
