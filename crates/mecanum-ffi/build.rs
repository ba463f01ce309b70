//! Generates the C header `mecanum.h` from this crate's source with cbindgen, into OUT_DIR
//! (a build never writes into the source tree). `tests/header.rs` and `ci.sh` check that the
//! checked-in `include/mecanum.h` is this header; `MECANUM_BLESS_HEADER=1 cargo test
//! --workspace --test header` replaces it.

use std::path::PathBuf;

fn main() {
    let crate_dir = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("set by cargo")).join("mecanum.h");
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml"))
        .expect("cbindgen.toml is valid");
    cbindgen::Builder::new()
        .with_crate(&crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header")
        .write_to_file(out);
}
