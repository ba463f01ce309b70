//! `mecanum simulate` with `[sensors]`: each bad key exits 2 naming it (nothing written), and
//! a good table adds the estimate to log.csv and the estimation error to summary.json.

use std::fs;
use std::path::Path;
use std::process::Command;

const BASE: &str = "[robot]\npreset = \"paper\"\n[trajectory]\n\
[simulation]\nduration = 0.2\nstep = 0.001\nsettling_time = 0.1\n";

fn simulate(dir: &Path, scenario: &str) -> std::process::Output {
    let file = dir.join("s.toml");
    fs::write(&file, scenario).expect("write");
    Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("simulate")
        .arg(&file)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .expect("run mecanum")
}

#[test]
fn each_bad_sensor_key_exits_2_naming_it() {
    let with_period = BASE.replace("step = 0.001", "step = 0.001\ncontrol_period = 0.002");
    let cases: [(&str, &str, &str); 12] = [
        (BASE, "encoder_counts = 0", "sensors.encoder_counts"),
        (BASE, "encoder_counts = 1.5", "sensors.encoder_counts"),
        (BASE, "wheel_slip_std = -0.01", "sensors.wheel_slip_std"),
        (
            BASE,
            "gyro_noise_density = -1e-3",
            "sensors.gyro_noise_density",
        ),
        (BASE, "gyro_bias = -1e-3", "sensors.gyro_bias"),
        (BASE, "gyro_bias_walk = -1e-3", "sensors.gyro_bias_walk"),
        (&with_period, "latency = 17", "sensors.latency"),
        (BASE, "latency = 1", "sensors.latency"),
        (
            BASE,
            "pose_fix_period = 0.1\npose_fix_std = [0.01, 0.01]",
            "sensors.pose_fix_std",
        ),
        (
            BASE,
            "encoder_scale_error = [0.01, 0.0, 0.0]",
            "sensors.encoder_scale_error",
        ),
        (
            BASE,
            "wheel_speed_estimate = \"filtered\"",
            "sensors.wheel_speed_cutoff",
        ),
        (BASE, "encoder_count = 4096", "encoder_count"),
    ];
    for (base, sensors, key) in cases {
        let dir = tempfile::tempdir().expect("temp");
        let output = simulate(dir.path(), &format!("{base}[sensors]\n{sensors}\n"));
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{sensors}: {stderr}");
        assert!(stderr.starts_with("error: "), "{stderr}");
        assert!(
            stderr.contains(key),
            "{sensors}: expected {key:?} in {stderr}"
        );
        assert!(!dir.path().join("out").join("log.csv").exists());
    }
    // Latency is refused under Dormand-Prince.
    let dir = tempfile::tempdir().expect("temp");
    let dp = "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nduration = 0.2\n\
              settling_time = 0.1\nintegrator = \"dormand-prince\"\n[sensors]\nlatency = 1\n";
    let output = simulate(dir.path(), dp);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("sensors.latency"), "{stderr}");
}

#[test]
fn sensors_add_the_estimate_and_the_estimation_error() {
    let dir = tempfile::tempdir().expect("temp");
    let scenario = format!(
        "{BASE}[sensors]\nencoder_counts = 4096\nwheel_slip_std = 0.01\n\
         gyro_noise_density = 0.001\npose_fix_period = 0.05\npose_fix_std = [0.01, 0.01, 0.01]\n"
    );
    let output = simulate(dir.path(), &scenario);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let log = fs::read_to_string(dir.path().join("out/log.csv")).expect("log");
    let mut lines = log.lines();
    let header = lines.next().expect("header");
    assert!(header.ends_with(",phi_4,x_hat,y_hat,theta_hat"), "{header}");
    let columns = header.split(',').count();
    let last = lines.last().expect("rows");
    assert_eq!(last.split(',').count(), columns);
    let summary: serde_json::Value = serde_json::from_str(
        &fs::read_to_string(dir.path().join("out/summary.json")).expect("summary"),
    )
    .expect("json");
    let estimation = &summary["estimation"];
    assert!(estimation["max_abs_error"]["x"].as_f64().expect("number") > 0.0);
    assert_eq!(summary["settings"]["sensors"]["encoder_counts"], 4096);
    // Without [sensors], neither.
    let plain = tempfile::tempdir().expect("temp");
    let output = simulate(plain.path(), BASE);
    assert_eq!(output.status.code(), Some(0));
    let log = fs::read_to_string(plain.path().join("out/log.csv")).expect("log");
    assert!(log.lines().next().expect("header").ends_with(",phi_4"));
    let summary = fs::read_to_string(plain.path().join("out/summary.json")).expect("summary");
    assert!(!summary.contains("estimation") && !summary.contains("sensors"));
}

#[test]
fn plot_draws_the_estimate_with_sensors() {
    let dir = tempfile::tempdir().expect("temp");
    let file = dir.path().join("s.toml");
    fs::write(
        &file,
        format!("{BASE}[sensors]\nencoder_counts = 1024\nwheel_slip_std = 0.02\n"),
    )
    .expect("write");
    let output = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("simulate")
        .arg(&file)
        .arg("--out")
        .arg(dir.path().join("out"))
        .arg("--plot")
        .output()
        .expect("run mecanum");
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let path = fs::read_to_string(dir.path().join("out/path.svg")).expect("path.svg");
    assert!(path.contains("estimate (x̂, ŷ the controller read)"));
    let errors = fs::read_to_string(dir.path().join("out/errors.svg")).expect("errors.svg");
    assert!(errors.contains("estimation error (estimate − truth)"));
}
