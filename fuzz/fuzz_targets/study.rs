//! A robustness study file's reader (`Study::from_toml_str`): never a panic, and every
//! refusal names the file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mecanum::robustness::Study;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = Study::from_toml_str(text, "fuzz.toml") {
        assert!(e.to_string().contains("fuzz.toml"), "{e}");
    }
});
