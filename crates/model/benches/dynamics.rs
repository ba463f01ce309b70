//! Cost of one evaluation of the dynamics: forward dynamics is called four times per RK4 step,
//! inverse dynamics once per control period by the feed-forward.
//!
//! Run with `cargo bench -p mecanum-model --bench dynamics`.

use std::hint::black_box;

use criterion::{Criterion, criterion_main};
use mecanum_model::{ModelVariant, Robot, RobotParams};
use nalgebra::{Vector3, Vector4};

fn dynamics(c: &mut Criterion) {
    // A state on the paper's circle, moving, with friction active on every wheel.
    let q = Vector3::new(1.0, 0.0, std::f64::consts::FRAC_PI_2);
    let q_dot = Vector3::new(0.0, 0.4, 0.4);
    let q_ddot = Vector3::new(-0.16, 0.0, 0.0);
    let tau = Vector4::new(0.3, -0.2, 0.25, -0.1);
    for variant in ModelVariant::ALL {
        let Ok(robot) = Robot::new(RobotParams {
            variant,
            ..RobotParams::paper()
        }) else {
            continue;
        };
        c.bench_function(&format!("forward_dynamics/{variant}"), |b| {
            b.iter(|| {
                black_box(&robot).forward_dynamics(
                    black_box(&q),
                    black_box(&q_dot),
                    black_box(&tau),
                )
            })
        });
        c.bench_function(&format!("inverse_dynamics/{variant}"), |b| {
            b.iter(|| {
                black_box(&robot).inverse_dynamics(
                    black_box(&q),
                    black_box(&q_dot),
                    black_box(&q_ddot),
                )
            })
        });
    }
    let robot = Robot::paper();
    let nu = Vector3::new(0.4, 0.0, 0.4);
    c.bench_function("body_forward_dynamics/nonholonomic", |b| {
        b.iter(|| black_box(&robot).body_forward_dynamics(black_box(&nu), black_box(&tau)))
    });
    c.bench_function("kinetic_energy/nonholonomic", |b| {
        b.iter(|| black_box(&robot).kinetic_energy(black_box(&q), black_box(&q_dot)))
    });
}

// The macro defines a public `benches` function that cannot carry a doc comment.
#[allow(missing_docs)]
mod group {
    criterion::criterion_group!(benches, super::dynamics);
}
use group::benches;
criterion_main!(benches);
