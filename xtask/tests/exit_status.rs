//! The exit status of `cargo xtask reproduce` on bad input: 2, with a message naming what is
//! wrong, before any of the reproduction runs (so these tests take milliseconds).

use std::process::{Command, Output};

fn xtask(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .output()
        .expect("the xtask binary runs")
}

/// An `--out` that is a file cannot be the output directory: exit 2, the path in the message.
#[test]
fn an_unusable_out_directory_is_bad_input() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let file = dir.path().join("a-file");
    std::fs::write(&file, "not a directory").expect("written");
    let below = file.join("below");
    for out in [&file, &below] {
        let output = xtask(&["reproduce", "--out", &out.to_string_lossy()]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(&*out.to_string_lossy()), "{stderr}");
        assert!(stderr.contains("output directory"), "{stderr}");
        // Nothing ran: the reproduction prints its thread count first.
        assert!(!String::from_utf8_lossy(&output.stdout).contains("rayon threads"));
    }
}

/// Arguments clap refuses are bad input too: `--check` with `--bless`, an unknown flag.
#[test]
fn refused_arguments_are_bad_input() {
    for args in [
        &["reproduce", "--check", "--bless"][..],
        &["reproduce", "--no-such-flag"][..],
        &["no-such-command"][..],
    ] {
        let output = xtask(args);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        assert!(!output.stderr.is_empty(), "{args:?}");
    }
}
