//! `[sensors]` in the closed loop: latency against the robustness study's delay, a scenario
//! without the table unchanged, and what the estimator does to the tracking error.

use std::path::Path;

use mecanum::robustness::{PerturbedController, run_stream};
use mecanum::scenario::Scenario;
use mecanum_model::Robot;
use mecanum_sim::{Controller, Recording};

/// The paper's circle at a 2 ms control period (RK4 steps of 1 ms), 4 s, with `sensors`
/// appended.
fn scenario(sensors: &str) -> Scenario {
    let text = format!(
        r#"
[robot]
preset = "paper"
[trajectory]
kind = "circle"
[initial]
pose = [1.0, 0.0, 1.5707963267948966]
[simulation]
duration = 4.0
step = 0.001
control_period = 0.002
settling_time = 1.0
{sensors}
"#
    );
    Scenario::from_toml_str(&text, "sensors.toml", Path::new("")).expect("valid scenario")
}

/// With every other sensor off, `latency = k` is the robustness study's `delay = k`, bit for
/// bit: the same rows, states and torques.
#[test]
fn latency_k_is_the_robustness_delay_k_bit_for_bit() {
    let plain = scenario("");
    let robot = Robot::new(*plain.robot()).expect("robot");
    for k in [1_usize, 2, 5, 16] {
        let sensed = scenario(&format!("[sensors]\nlatency = {k}\n"));
        let with_latency = sensed.run(Recording::FullLog).expect("runs");
        let design = plain
            .design(plain.hybrid_lqr().expect("hybrid"))
            .expect("design");
        let mut delayed =
            PerturbedController::new(design, &robot, [0.0; 3], 0.0, k, run_stream(0, 0, 0))
                .expect("delay");
        let with_delay = plain
            .simulate(
                &robot,
                &mut delayed as &mut dyn Controller,
                Recording::FullLog,
            )
            .expect("runs");
        assert_eq!(with_latency.log.len(), with_delay.log.len());
        for (a, b) in with_latency.log.iter().zip(&with_delay.log) {
            assert_eq!(a, b, "latency {k} at t = {}", a.t);
        }
        assert_eq!(with_latency.metrics, with_delay.metrics, "latency {k}");
        // The delay changes the run (the test compares two non-trivial runs).
        let undelayed = plain.run(Recording::MetricsOnly).expect("runs");
        assert_ne!(undelayed.metrics.objective, with_latency.metrics.objective);
    }
}

/// Sensors make the tracking error what the estimate allows: with 1024-count encoders, 2 %
/// slip and no fixes the true error grows beyond the ideal run's, the estimation error is of
/// its size, and a pose fix every 20 ms holds both down.
#[test]
fn estimation_sets_the_tracking_error() {
    let ideal = scenario("")
        .run(Recording::MetricsOnly)
        .expect("runs")
        .metrics;
    let run = |sensors: &str| {
        let scenario = scenario(sensors);
        let mut estimation = None;
        let run = scenario
            .run_streaming_sensed(&mut |_, _| Ok::<(), ()>(()))
            .expect("sink")
            .expect("runs");
        if let Some(e) = run.estimation {
            estimation = Some(e);
        }
        (run.output.metrics, estimation.expect("estimated"))
    };
    let odometry = "[sensors]\nencoder_counts = 1024\nwheel_slip_std = 0.02\nseed = 3\n";
    let (drifting, drift) = run(odometry);
    let fixed = format!(
        "{odometry}pose_fix_period = 0.02\npose_fix_std = [0.002, 0.002, 0.004]\npose_fix_latency = 0.01\n"
    );
    let (held, hold) = run(&fixed);
    let worst = |e: [f64; 3]| e[0].max(e[1]);
    assert!(worst(drifting.settled_max_abs_error) > 10.0 * worst(ideal.settled_max_abs_error));
    assert!(worst(drift.max_abs_error) > 1e-4);
    assert!(worst(hold.max_abs_error) < worst(drift.max_abs_error));
    assert!(
        worst(held.settled_max_abs_error) < 0.02,
        "{:?}",
        held.settled_max_abs_error
    );
    // The estimator's own uncertainty is consistent over the run (a loose check: the strict
    // χ² check is the Monte Carlo in the library's tests).
    let nees = hold.mean_nees.expect("nees");
    assert!(nees > 0.3 && nees < 30.0, "{nees}");
}

/// The same scenario and seed give the same run; another seed another one.
#[test]
fn the_sensor_stream_is_seeded() {
    let text =
        "[sensors]\nencoder_counts = 2048\nwheel_slip_std = 0.01\ngyro_noise_density = 0.001\n";
    let a = scenario(&format!("{text}seed = 1\n"))
        .run(Recording::MetricsOnly)
        .expect("runs");
    let b = scenario(&format!("{text}seed = 1\n"))
        .run(Recording::MetricsOnly)
        .expect("runs");
    let c = scenario(&format!("{text}seed = 2\n"))
        .run(Recording::MetricsOnly)
        .expect("runs");
    assert_eq!(a.metrics, b.metrics);
    assert_ne!(a.metrics.objective, c.metrics.objective);
}
