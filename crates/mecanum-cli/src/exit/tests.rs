//! The policy of [`super`] on errors the library really returns (not on hand-made ones): a
//! failed LQR design is bad input, a divergence a failure at run time, an unusable `--out`
//! bad input and a busy one a failure at run time.

use std::path::Path;

use mecanum::scenario::Scenario;
use mecanum_output::{OutputSet, SetOptions};
use mecanum_sim::Recording;

use super::*;

/// A scenario of the paper's robot on the paper's circle, with `text`'s tables after them.
fn scenario(text: &str) -> Scenario {
    let text = format!("[robot]\npreset = \"paper\"\n[trajectory]\n{text}");
    Scenario::from_toml_str(&text, "x.toml", Path::new(".")).expect("a valid scenario")
}

#[test]
fn a_failed_design_is_bad_input_and_a_divergence_a_runtime_failure() {
    let zero_q = scenario("")
        .with_weights([0.0; 4], [1.0; 4])
        .expect("Q >= 0");
    let error = zero_q
        .run(Recording::MetricsOnly)
        .expect_err("no stabilizing LQR");
    assert_eq!(CliError::from(error).exit_code(), BAD_INPUT);

    let huge = scenario(
        "[controller]\nkind = \"open-loop\"\ntorque = [1e300, 1e300, 1e300, 1e300]\n\
         [simulation]\nduration = 0.01\nsettling_time = 0\n",
    );
    let error = huge.run(Recording::MetricsOnly).expect_err("overflows");
    let error = CliError::from(error);
    assert_eq!(error.exit_code(), RUNTIME_FAILURE);
    assert!(error.to_string().contains("diverged"), "{error}");
}

#[test]
fn a_scenario_file_fault_is_bad_input() {
    let error = Scenario::from_toml_str("robot = { wheel_radius = 0.0 }", "x.toml", Path::new("."))
        .expect_err("r = 0");
    assert_eq!(CliError::from(error).exit_code(), BAD_INPUT);
}

#[test]
fn an_unusable_out_is_bad_input_and_a_busy_one_a_runtime_failure() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let file = dir.path().join("file");
    std::fs::write(&file, "x").expect("file");
    let error = OutputSet::begin(&file, "test", &SetOptions::default()).expect_err("a file");
    assert_eq!(CliError::from(error).exit_code(), BAD_INPUT);
    let error =
        OutputSet::begin_file(dir.path(), "test", &SetOptions::default()).expect_err("a directory");
    assert_eq!(CliError::from(error).exit_code(), BAD_INPUT);

    let held = OutputSet::begin(dir.path(), "test", &SetOptions::default()).expect("free");
    let error = OutputSet::begin(dir.path(), "test", &SetOptions::default()).expect_err("locked");
    assert_eq!(CliError::from(error).exit_code(), RUNTIME_FAILURE);
    drop(held);
}
