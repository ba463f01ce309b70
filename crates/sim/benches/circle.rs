//! One full lap of the paper's circle (2π/0.4 s ≈ 15.7 s, 15 708 RK4 steps of 1 ms) under the
//! paper's hybrid LQR controller (the paper's method, without feed-forward; `feedforward` adds
//! the model-based feed-forward), starting from rest: the cost of one evaluation of the tuning
//! objective. Target: ≤ 200 ns per step including the controller, i.e. a lap in
//! about 3.1 ms.
//!
//! The same lap with the adaptive Dormand–Prince integrator and continuous-time control, at
//! `ode45`'s default tolerances (rel 1e-3, abs 1e-6, max step T/10) and at tight ones
//! (rel 1e-10, abs 1e-12): `paper_circle_lap_dormand_prince`.
//!
//! `cargo bench -p mecanum-sim --bench circle`

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_main};
use mecanum_model::Robot;
use mecanum_sim::{
    Controller, DormandPrinceSettings, HybridLqr, HybridLqrSettings, Integrator, PlantState,
    Recording, SimulationSettings, rk4_step, simulate,
};
use mecanum_trajectories::{Circle, Trajectory};
use nalgebra::Vector4;

/// One lap's objective; a failed run is a broken benchmark.
#[inline]
fn lap_objective(
    robot: &Robot,
    controller: &mut impl Controller,
    circle: &Circle,
    initial: PlantState,
    settings: &SimulationSettings,
    recording: Recording,
) -> f64 {
    match simulate(
        robot,
        controller,
        circle,
        black_box(initial),
        settings,
        recording,
    ) {
        Ok(out) => out.metrics.objective,
        Err(e) => panic!("{e}"),
    }
}

fn circle_lap(c: &mut Criterion) {
    let robot = Robot::paper();
    let circle = Circle::paper();
    let settings = SimulationSettings::paper_circle();
    let initial = PlantState::at_rest(circle.reference(0.0).pose);
    let Ok(mut controller) = HybridLqr::design(&robot, &HybridLqrSettings::paper()) else {
        panic!("the paper's design must succeed");
    };
    let feedforward_settings = HybridLqrSettings {
        feedforward: true,
        ..HybridLqrSettings::paper()
    };
    let Ok(mut feedforward) = HybridLqr::design(&robot, &feedforward_settings) else {
        panic!("the paper's design must succeed");
    };
    let steps = 15_708;

    let mut group = c.benchmark_group("paper_circle_lap");
    group.throughput(Throughput::Elements(steps));
    for (name, recording) in [
        ("metrics_only", Recording::MetricsOnly),
        ("full_log", Recording::FullLog),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                lap_objective(
                    &robot,
                    &mut controller,
                    &circle,
                    initial,
                    &settings,
                    recording,
                )
            })
        });
    }
    group.bench_function("feedforward", |b| {
        b.iter(|| {
            lap_objective(
                &robot,
                &mut feedforward,
                &circle,
                initial,
                &settings,
                Recording::MetricsOnly,
            )
        })
    });
    group.finish();

    // The same lap with Dormand–Prince (metrics only; the step count depends on the tolerance).
    let mut dp_group = c.benchmark_group("paper_circle_lap_dormand_prince");
    for (name, dp) in [
        ("ode45_defaults", DormandPrinceSettings::ode45()),
        ("tight", DormandPrinceSettings::tight()),
    ] {
        let settings = SimulationSettings {
            integrator: Integrator::DormandPrince(dp),
            ..SimulationSettings::paper_circle()
        };
        dp_group.bench_function(name, |b| {
            b.iter(|| {
                lap_objective(
                    &robot,
                    &mut controller,
                    &circle,
                    initial,
                    &settings,
                    Recording::MetricsOnly,
                )
            })
        });
    }
    dp_group.finish();

    // The pieces of one step, for profiling.
    let mut pieces = c.benchmark_group("step_pieces");
    let state = PlantState::new(circle.reference(1.0).pose, circle.reference(1.0).velocity);
    let tau = Vector4::new(0.3, -0.2, 0.1, 0.25);
    pieces.bench_function("forward_dynamics", |b| {
        b.iter(|| robot.forward_dynamics(black_box(&state.q), black_box(&state.q_dot), &tau))
    });
    pieces.bench_function("rk4_step", |b| {
        b.iter(|| {
            rk4_step(
                |_t, y: &PlantState| {
                    PlantState::new(y.q_dot, robot.forward_dynamics(&y.q, &y.q_dot, &tau))
                },
                0.0,
                black_box(&state),
                1e-3,
            )
        })
    });
    let reference = circle.reference(1.0);
    let wheel_speeds = robot.wheel_speeds_from_global(state.q.z, &state.q_dot);
    pieces.bench_function("controller_torques", |b| {
        b.iter(|| controller.torques(1.0, black_box(&state), &wheel_speeds, &reference))
    });
    pieces.bench_function("circle_reference", |b| {
        b.iter(|| circle.reference(black_box(1.0)))
    });
    pieces.finish();
}

// The macro generates an undocumented public function.
#[allow(missing_docs)]
mod group {
    criterion::criterion_group!(benches, super::circle_lap);
}
use group::benches;
criterion_main!(benches);
