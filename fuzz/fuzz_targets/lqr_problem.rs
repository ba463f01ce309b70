//! The lqr problem file's reader (`LqrProblem::from_json_str`): never a panic, and every
//! refusal names the file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mecanum::lqr_problem::LqrProblem;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = LqrProblem::from_json_str(text, "fuzz.json") {
        assert!(e.to_string().contains("fuzz.json"), "{e}");
    }
});
