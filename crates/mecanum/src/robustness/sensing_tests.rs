//! Studies with sensors: a configuration's `sensors` table against `Scenario::run` with the
//! same `[sensors]` and the derived seed, the scenario's own `[sensors]` when the
//! configuration has none, distinct streams per run, thread-count determinism and the
//! checker's errors under the study file's key paths.

use std::path::Path;

use mecanum_sim::Recording;

use super::*;
use crate::scenario::Scenario;

/// Encoders with slip and scale errors and a gyro: every sensor model draws.
const SENSORS: &str = "encoder_counts = 1024\nencoder_scale_error = [0.01, -0.01, 0.005, 0.0]\n\
                       wheel_slip_std = 0.02\ngyro_noise_density = 0.001\ngyro_bias = 0.002\n";

/// The paper's circle from rest over 1.5 s with a 10 ms controller, `extra` appended.
fn scenario(extra: &str) -> Scenario {
    let text = crate::scenario::test_support::naming_the_paper_robot(&format!(
        "[simulation]\nduration = 1.5\nsettling_time = 1.0\ncontrol_period = 0.01\n{extra}"
    ));
    Scenario::from_toml_str(&text, "short.toml", Path::new(".")).expect("valid scenario")
}

fn study(text: &str) -> Study {
    Study::from_toml_str(text, "study.toml").expect("valid study")
}

fn with_threads(scenario: &Scenario, study: &Study, threads: usize) -> StudyResult {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
        .install(|| run_study(scenario, study, &|| {}))
        .expect("study runs")
}

/// The study's only run against the scenario's own run: same objective and errors, bit for
/// bit.
fn assert_single_run_is(result: &StudyResult, direct: &mecanum_sim::Metrics) {
    let r = &result.configurations[0];
    assert_eq!(r.runs, 1);
    let objective = r.objective.expect("completed");
    assert_eq!(objective.worst.to_bits(), direct.objective.to_bits());
    for axis in 0..3 {
        assert_eq!(
            r.settled_max_abs_error[axis]
                .expect("completed")
                .worst
                .to_bits(),
            direct.settled_max_abs_error[axis].to_bits(),
            "axis {axis}"
        );
        assert_eq!(
            r.max_abs_error[axis].expect("completed").worst.to_bits(),
            direct.max_abs_error[axis].to_bits(),
            "axis {axis}"
        );
    }
}

#[test]
fn a_configurations_sensors_give_the_scenario_run_with_the_derived_seed() {
    let study = study(&format!(
        "seed = 11\nruns = 1\n[[configuration]]\nname = \"sensed\"\n\
         [configuration.sensors]\n{SENSORS}"
    ));
    let seed = sensor_seed(11, 0, 0);
    let direct = scenario(&format!("[sensors]\n{SENSORS}seed = {seed}\n"))
        .run(Recording::MetricsOnly)
        .expect("runs")
        .metrics;
    let plain = scenario("");
    let result = run_study(&plain, &study, &|| {}).expect("study runs");
    assert_single_run_is(&result, &direct);
    // The sensors matter: the true-state run is another one.
    let truth = plain.run(Recording::MetricsOnly).expect("runs").metrics;
    assert_ne!(truth.objective, direct.objective);
}

#[test]
fn without_a_table_a_configuration_runs_on_the_scenarios_sensors_with_the_derived_seed() {
    let study = study("seed = 5\nruns = 1\n[[configuration]]\nname = \"inherits\"\n");
    // The scenario's own seed is replaced by the derived one.
    let sensed = scenario(&format!("[sensors]\n{SENSORS}seed = 99\n"));
    let derived = scenario(&format!(
        "[sensors]\n{SENSORS}seed = {}\n",
        sensor_seed(5, 0, 0)
    ));
    let direct = derived.run(Recording::MetricsOnly).expect("runs").metrics;
    let result = run_study(&sensed, &study, &|| {}).expect("study runs");
    assert_single_run_is(&result, &direct);
    // A configuration's table replaces the scenario's as a whole: latency alone is the
    // true state, delayed, whatever the scenario's encoders.
    let replaced = Study::from_toml_str(
        "seed = 5\nruns = 1\n[[configuration]]\nname = \"late\"\n\
         [configuration.sensors]\nlatency = 1\n",
        "study.toml",
    )
    .expect("valid study");
    let late = scenario("[sensors]\nlatency = 1\n")
        .run(Recording::MetricsOnly)
        .expect("runs")
        .metrics;
    let result = run_study(&sensed, &replaced, &|| {}).expect("study runs");
    assert_single_run_is(&result, &late);
}

#[test]
fn runs_draw_distinct_sensor_streams_and_any_thread_count_gives_the_same_study() {
    let study = study(&format!(
        "seed = 3\nruns = 4\n[[configuration]]\nname = \"sensed\"\n\
         sensors = {{ encoder_counts = 512, wheel_slip_std = 0.05, gyro_noise_density = 0.002 }}\n\
         [[configuration]]\nname = \"noisy-sensed\"\npose_noise = [0.001, 0.001, 0.01]\n\
         [configuration.sensors]\n{SENSORS}"
    ));
    let plain = scenario("");
    let one = with_threads(&plain, &study, 1);
    let two = with_threads(&plain, &study, 2);
    assert_eq!(one.configurations, two.configurations);
    assert_eq!(
        study_json(&one).expect("json"),
        study_json(&two).expect("json")
    );
    assert_eq!(envelope_csv(&one), envelope_csv(&two));
    for c in &one.configurations {
        let objective = c.objective.expect("completed");
        // Nothing but the sensor stream differs between the runs of "sensed".
        assert!(
            objective.p5 < objective.worst,
            "{}: {objective:?}",
            c.configuration.name
        );
    }
}

#[test]
fn bad_sensor_keys_name_the_study_files_key_path() {
    let plain = scenario("");
    let unsampled = Scenario::from_toml_str(
        &crate::scenario::test_support::naming_the_paper_robot(
            "[simulation]\nduration = 1.5\nsettling_time = 1.0\n",
        ),
        "unsampled.toml",
        Path::new("."),
    )
    .expect("valid scenario");
    let cases = [
        (
            &plain,
            "encoder_counts = 0",
            "configuration[1].sensors.encoder_counts",
        ),
        (
            &plain,
            "gyro_bias = -0.1",
            "configuration[1].sensors.gyro_bias",
        ),
        (&plain, "latency = 17", "configuration[1].sensors.latency"),
        (
            &unsampled,
            "latency = 1",
            "configuration[1].sensors.latency",
        ),
        (
            &plain,
            "pose_fix_period = 0.1\npose_fix_std = [0.01, 0.01]",
            "configuration[1].sensors.pose_fix_std",
        ),
    ];
    for (scenario, keys, key) in cases {
        let study = study(&format!(
            "runs = 1\n[[configuration]]\nname = \"a\"\n[[configuration]]\nname = \"b\"\n\
             [configuration.sensors]\n{keys}\n"
        ));
        let error = run_study(scenario, &study, &|| {}).expect_err(keys);
        let message = error.to_string();
        assert!(
            message.contains("study.toml") && message.contains(&format!("`{key}`")),
            "{keys}: {message}"
        );
    }
    for (text, key) in [
        ("seed = 1", "configuration[0].sensors.seed"),
        (
            "encoder_count = 1",
            "configuration[0].sensors.encoder_count",
        ),
    ] {
        let error = Study::from_toml_str(
            &format!("[[configuration]]\nname = \"a\"\n[configuration.sensors]\n{text}\n"),
            "study.toml",
        )
        .expect_err(text)
        .to_string();
        assert!(error.contains(&format!("`{key}`")), "{text}: {error}");
    }
}
