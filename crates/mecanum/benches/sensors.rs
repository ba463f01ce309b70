//! The closed loop with sensors and the pose estimator: one lap of the paper's circle
//! (15 708 RK4 steps of 1 ms, a 1 kHz control loop) from
//! `fixtures/scenarios/paper-circle-sensors.toml` (4096-count encoders with scale errors and
//! slip, a filtered wheel speed, a gyro, one period of latency, a 10 Hz pose fix 50 ms late),
//! against the same lap reading the true state. Target: ≤ 350 ns per RK4 step with sensors
//! and estimator.
//!
//! Run: `cargo bench --workspace --bench sensors -- --warm-up-time 1 --measurement-time 5`.
//!
//! Wall clock on the shared 2-core development machine is too noisy to compare commits (the
//! true-state lap alone varied 8.3–9.2 ms between runs under a load average of 2–4.5); the
//! instruction counts of `examples/lap_cost.rs` under callgrind repeat exactly. On
//! 2026-12-24: `true_state` 8.76–9.24 ms per lap (558–588 ns per step),
//! `sensors_and_estimator` 29.2–30.4 ms (1.86–1.94 µs per step); 2,119 instructions per step
//! with the true state, 5,985 with sensors and estimator (7,219 before the filter's
//! covariance products were written out for the structure of its Jacobians and the
//! prediction's two headings shared one sin/cos). The target is not met. Of the 3,866
//! instructions the sensors and the estimator add per step, about 1,650 are the filter's
//! predictions (1.5 per step: each 10 Hz fix replays the about 50 samples since its pose), about
//! 790 the six normal draws (Box–Muller: `ln`, `sqrt`, `sincos`), about 210 the measured
//! velocity's rotation, about 150 the estimation metrics' NEES, about 150 `memcpy` (the
//! history's copy of the belief, the latency line's packets).

// Setup errors in a benchmark should abort it loudly.
#![allow(clippy::unwrap_used)]

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, Throughput, criterion_main};
use mecanum::scenario::Scenario;
use mecanum_model::Robot;
use mecanum_sim::Recording;

fn fixture(name: &str) -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    Scenario::from_toml_path(&root.join("fixtures/scenarios").join(name)).unwrap()
}

fn lap(c: &mut Criterion) {
    let mut group = c.benchmark_group("paper_circle_lap");
    for (label, name) in [
        ("true_state", "paper-circle.toml"),
        ("sensors_and_estimator", "paper-circle-sensors.toml"),
    ] {
        let scenario = fixture(name);
        let plant = Robot::new(*scenario.robot()).unwrap();
        let mut controller = scenario.controller_for_run().unwrap();
        let steps = scenario
            .simulate(&plant, controller.as_controller(), Recording::MetricsOnly)
            .unwrap()
            .metrics
            .steps;
        group.throughput(Throughput::Elements(steps as u64));
        group.bench_function(label, |b| {
            b.iter(|| {
                scenario
                    .simulate(
                        &plant,
                        black_box(controller.as_controller()),
                        Recording::MetricsOnly,
                    )
                    .unwrap()
                    .metrics
                    .objective
            });
        });
    }
    group.finish();
}

fn benches() {
    let mut criterion = Criterion::default().configure_from_args();
    lap(&mut criterion);
}

criterion_main!(benches);
