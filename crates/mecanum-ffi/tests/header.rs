//! The checked-in header `include/mecanum.h` is the one cbindgen generates from the source
//! today; `MECANUM_BLESS_HEADER=1 cargo test --workspace --test header` rewrites it.

use std::path::PathBuf;

#[test]
fn checked_in_header_is_current() {
    let generated = include_str!(concat!(env!("OUT_DIR"), "/mecanum.h"));
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("include/mecanum.h");
    if std::env::var_os("MECANUM_BLESS_HEADER").is_some() {
        std::fs::write(&path, generated).expect("writes the header");
    }
    let stored = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        stored == generated,
        "{} differs from the generated header: regenerate it with MECANUM_BLESS_HEADER=1 \
         cargo test --workspace --test header",
        path.display()
    );
}
