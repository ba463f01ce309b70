//! Scalar against batched, side by side, in nanoseconds per robot-step at the paper's settings
//! (the circle, RK4 at 1 ms, the controller every step, the paper's hybrid LQR without
//! feed-forward): 32 robots with platform masses spread ±20 % around the paper's, one design
//! for all, over the tuner's 5 s horizon (5 000 steps each), simulated one at a time by `simulate` and four at a
//! time by `simulate_batch`. The throughput is robot-steps, so criterion's element rate is the
//! figure to compare.
//!
//! `cargo bench -p mecanum-sim --bench batch`

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_main};
use mecanum_model::{Robot, RobotParams};
use mecanum_sim::{
    BatchLane, HybridLqr, HybridLqrSettings, PlantState, Recording, SimulationSettings, simulate,
    simulate_batch,
};
use mecanum_trajectories::{Circle, Trajectory};

/// The family: 32 robots, platform mass from 0.8 to 1.2 times the paper's.
fn family() -> Vec<Robot> {
    (0..32)
        .map(|i| {
            let scale = 0.8 + 0.4 * f64::from(i) / 31.0;
            let params = RobotParams {
                platform_mass: RobotParams::paper().platform_mass * scale,
                ..RobotParams::paper()
            };
            Robot::new(params).unwrap_or_else(|e| panic!("{e}"))
        })
        .collect()
}

fn scalar_vs_batched(c: &mut Criterion) {
    let robots = family();
    let circle = Circle::paper();
    let settings = SimulationSettings {
        duration: 5.0,
        ..SimulationSettings::paper_circle()
    };
    let start = PlantState::at_rest(circle.reference(0.0).pose);
    let Ok(design) = HybridLqr::design(&Robot::paper(), &HybridLqrSettings::paper()) else {
        panic!("the paper's design must succeed");
    };
    let robot_steps = robots.len() as u64 * 5_000;

    let mut group = c.benchmark_group("closed_loop_per_robot_step");
    group.throughput(Throughput::Elements(robot_steps));
    let mut controllers = vec![design.clone(); robots.len()];
    group.bench_function("scalar", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for (robot, controller) in robots.iter().zip(&mut controllers) {
                match simulate(
                    robot,
                    controller,
                    &circle,
                    black_box(start),
                    &settings,
                    Recording::MetricsOnly,
                ) {
                    Ok(out) => sum += out.metrics.objective,
                    Err(e) => panic!("{e}"),
                }
            }
            sum
        })
    });
    group.bench_function("batched", |b| {
        b.iter(|| {
            let mut lanes: Vec<BatchLane<'_>> = robots
                .iter()
                .zip(&mut controllers)
                .map(|(plant, controller)| BatchLane {
                    plant,
                    controller,
                    initial: black_box(start),
                })
                .collect();
            let mut sum = 0.0;
            for result in simulate_batch(&mut lanes, &circle, &settings) {
                match result {
                    Ok(out) => sum += out.metrics.objective,
                    Err(e) => panic!("{e}"),
                }
            }
            sum
        })
    });
    group.finish();
}

fn benches() {
    let mut criterion = Criterion::default().configure_from_args();
    scalar_vs_batched(&mut criterion);
}

criterion_main!(benches);
