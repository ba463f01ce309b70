//! The closed loop with sensors and the pose estimator: one lap of the paper's circle
//! (15 708 RK4 steps of 1 ms, a 1 kHz control loop) from
//! `fixtures/scenarios/paper-circle-sensors.toml` (4096-count encoders with scale errors and
//! slip, a filtered wheel speed, a gyro, one period of latency, a 10 Hz pose fix 50 ms late),
//! against the same lap reading the true state. Target: ≤ 350 ns per RK4 step with sensors
//! and estimator.
//!
//! Run: `cargo bench --workspace --bench sensors -- --warm-up-time 1 --measurement-time 5`.
//!
//! Measured on the 2-core development machine while other agents' builds shared it (load
//! about 4.5; medians of 100 samples): `true_state` 8.31 ms per lap (529 ns per step; the
//! same lap's `circle` bench targets 200 ns on an idle machine), `sensors_and_estimator`
//! 29.05 ms (1.85 µs per step). The target is not met: the sensors and the estimator add
//! about 1.3 µs per step on this loaded machine (the filter's 4 × 4 block products, six
//! Box–Muller normals, the NEES's 3 × 3 inverse at every sample, a 50-sample replay every
//! 100 ms). `perf record` of this bench: libm's `sincos` 23 % (the sensed loop evaluates
//! about twelve per step: RK4 stages, the controller through the trait, two in `se2_exp`, the
//! filter's mid-sample heading, the velocity estimate, three Box–Muller pairs), nalgebra's
//! 4 × 4 products and `Belief::predict` 27 %, the plant's RK4 14 %, the normal draws 6 %.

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
