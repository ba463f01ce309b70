//! The cost of an identification: a 20 s log at 1 kHz (20 001 samples: `mecanum excite`'s
//! program driven closed loop by the project's simulator, the wheel angles quantized at 4096
//! counts per revolution) fitted by `mecanum::identify::identify`, after reading: the
//! Savitzky–Golay smoothing, the regressor, the scaled SVD least squares with its batch-means
//! covariance (the intervals' whole cost: no separate bootstrap), the held-out validation and
//! the slip detection. `read` times the CSV reader on the same log for reference.
//!
//! Run: `cargo bench --workspace --bench identify -- --warm-up-time 1 --measurement-time 5`.
//!
//! Measured on the 2-core development machine while two other agents' builds shared it
//! (medians of 20 samples): `fit` 38.3 ms (95 % interval of criterion's estimate 36.4–40.6 ms),
//! `read` 20.7 ms. Target: ≤ 100 ms after reading, the intervals' cost included.

// Setup errors in a benchmark should abort it loudly.
#![allow(clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_main};
use mecanum::excite::plan;
use mecanum::identify::{Fixes, IdentificationLog, identify};
use mecanum::scenario::Scenario;
use mecanum_model::RobotParams;
use mecanum_sim::Recording;

/// The log as CSV text: t, the quantized angles and the applied torques, 0 ≤ t ≤ 20 s.
fn log_text(robot: &RobotParams) -> String {
    let planned = plan(robot, None, [3.0, 3.0], 20.0).unwrap();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("excitation.csv"), &planned.csv).unwrap();
    std::fs::write(dir.path().join("excitation.toml"), &planned.toml).unwrap();
    let scenario = Scenario::from_toml_path(&dir.path().join("excitation.toml")).unwrap();
    let run = scenario.run(Recording::FullLog).unwrap();
    let count = 2.0 * std::f64::consts::PI / 4096.0;
    let mut text = String::from("t,phi_1,phi_2,phi_3,phi_4,tau_1,tau_2,tau_3,tau_4\n");
    for row in run.log.iter().filter(|row| row.t <= 20.0 + 1e-9) {
        let phi: Vec<String> = (0..4)
            .map(|i| format!("{:?}", (row.state.phi[i] / count).round() * count))
            .collect();
        let tau: Vec<String> = (0..4).map(|i| format!("{:?}", row.torques[i])).collect();
        text.push_str(&format!(
            "{:?},{},{}\n",
            row.t,
            phi.join(","),
            tau.join(",")
        ));
    }
    text
}

fn bench(c: &mut Criterion) {
    let robot = RobotParams {
        platform_mass: 10.5,
        wheel_mass: 0.25,
        platform_inertia: 0.32,
        wheel_inertia: 1.5e-3,
        mass_center_offset: [0.03, -0.02],
        friction_coefficient: 0.02,
        ..RobotParams::paper()
    };
    let text = log_text(&robot);
    let log = IdentificationLog::from_csv_str(&text, "bench.csv").unwrap();
    assert_eq!(log.len(), 20_001);
    let fixes = Fixes::none();
    let mut group = c.benchmark_group("identify/20s-at-1kHz");
    group.sample_size(20);
    group.bench_function("fit", |b| {
        b.iter(|| black_box(identify(std::slice::from_ref(&log), &robot, &fixes).unwrap()))
    });
    group.bench_function("read", |b| {
        b.iter(|| black_box(IdentificationLog::from_csv_str(&text, "bench.csv").unwrap()))
    });
    group.finish();
}

// The macro generates an undocumented public function.
#[allow(missing_docs)]
mod group {
    criterion::criterion_group!(benches, super::bench);
}
use group::benches;
criterion_main!(benches);
