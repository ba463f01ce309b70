//! `mecanum robustness` with a configuration's `sensors` table: exit status 2 naming the study
//! file's key path for every bad sensor key, before any run and with no output written; and
//! a valid table runs, byte-identical on one and two threads.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SHORT_CIRCLE: &str = "\
name = \"short-circle\"
[robot]
preset = \"paper\"
[trajectory]
[simulation]
duration = 0.6
settling_time = 0.3
";

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    fs::write(&path, text).expect("write input");
    path
}

fn robustness(scenario: &Path, study: &Path, out: &Path, threads: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("robustness")
        .arg(scenario)
        .arg("--study")
        .arg(study)
        .arg("--out")
        .arg(out)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .expect("the binary runs")
}

/// A study whose second configuration has `[configuration.sensors]` with `keys`.
fn study_with(keys: &str, control_period: bool) -> String {
    let simulation = if control_period {
        "[simulation]\ncontrol_period = 0.01\n"
    } else {
        ""
    };
    format!(
        "seed = 4\nruns = 2\nenvelope_interval = 0.1\n{simulation}[[configuration]]\n\
         name = \"nominal\"\n[[configuration]]\nname = \"sensed\"\n\
         [configuration.sensors]\n{keys}\n"
    )
}

#[test]
fn bad_sensor_keys_exit_2_naming_the_study_files_key() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write(dir.path(), "circle.toml", SHORT_CIRCLE);
    let cases = [
        (
            "encoder_counts = 0",
            true,
            "configuration[1].sensors.encoder_counts",
        ),
        (
            "wheel_slip_std = -0.1",
            true,
            "configuration[1].sensors.wheel_slip_std",
        ),
        ("latency = 17", true, "configuration[1].sensors.latency"),
        // The scenario samples every step and the study gives no control period.
        ("latency = 1", false, "configuration[1].sensors.latency"),
        (
            "pose_fix_period = 0.1\npose_fix_std = [0.01, 0.01]",
            true,
            "configuration[1].sensors.pose_fix_std",
        ),
        ("seed = 3", true, "configuration[1].sensors.seed"),
        (
            "encoder_count = 1024",
            true,
            "configuration[1].sensors.encoder_count",
        ),
    ];
    for (i, (keys, control_period, key)) in cases.iter().enumerate() {
        let study = write(
            dir.path(),
            &format!("bad{i}.toml"),
            &study_with(keys, *control_period),
        );
        let out = dir.path().join(format!("out{i}"));
        let output = robustness(&scenario, &study, &out, "1");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{keys}: {stderr}");
        assert!(
            stderr.contains(&format!("bad{i}.toml")) && stderr.contains(&format!("`{key}`")),
            "{keys}: {stderr}"
        );
        assert!(!out.join("robustness.json").exists(), "{keys}");
    }
}

#[test]
fn a_study_with_sensors_writes_the_same_bytes_on_one_and_two_threads() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write(dir.path(), "circle.toml", SHORT_CIRCLE);
    let study = write(
        dir.path(),
        "sensed.toml",
        &study_with(
            "encoder_counts = 1024\nwheel_slip_std = 0.02\ngyro_noise_density = 0.001\n\
             latency = 1",
            true,
        ),
    );
    let read = |threads: &str| {
        let out = dir.path().join(format!("out-{threads}"));
        let output = robustness(&scenario, &study, &out, threads);
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        fs::read(out.join("robustness.json")).expect("robustness.json")
    };
    assert_eq!(read("1"), read("2"));
}

#[test]
fn robust_tuning_refuses_a_configuration_with_sensors() {
    // The robust tuning's family runs on the true state, as it refuses a scenario's [sensors].
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write(dir.path(), "circle.toml", SHORT_CIRCLE);
    let study = write(
        dir.path(),
        "sensed.toml",
        &study_with("encoder_counts = 1024", true),
    );
    let out = dir.path().join("out");
    let output = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("tune")
        .arg(&scenario)
        .args(["--ants", "2", "--iterations", "1", "--out"])
        .arg(&out)
        .arg("--robust")
        .arg(&study)
        .args(["--robust-configuration", "sensed"])
        .output()
        .expect("the binary runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("sensed") && stderr.contains("without a sensors table"),
        "{stderr}"
    );
    assert!(!out.join("best.json").exists(), "{stderr}");
}
