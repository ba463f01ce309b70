//! A scenario file's reader (`Scenario::from_toml_str`): never a panic, and every refusal
//! names the file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mecanum::scenario::Scenario;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = Scenario::from_toml_str(text, "fuzz.toml", Path::new("fuzz/corpus/scenario")) {
        assert!(e.to_string().contains("fuzz.toml"), "{e}");
    }
});
