//! The identification log's reader (`IdentificationLog::from_csv_str`): never a panic, and
//! every refusal names the file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mecanum::identify::IdentificationLog;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = IdentificationLog::from_csv_str(text, "fuzz.csv") {
        assert!(e.to_string().contains("fuzz.csv"), "{e}");
    }
});
