//! The real-time promises, checked with a counting allocator: a controller's step allocates
//! nothing (the `Controller` contract, for a robot's hard real-time loop), and a metrics-only
//! simulation allocates the same whatever its length (nothing per step). Only built with the
//! `count-allocations` feature, which replaces the global allocator:
//! `cargo test -p mecanum-sim --features count-allocations --test allocations`.
#![cfg(feature = "count-allocations")]
// A panic in a test helper is a failed test.
#![allow(clippy::unwrap_used)]

mod common;

use mecanum_model::Robot;
use mecanum_sim::{
    Controller, FixedGainLqr, Gains, PlantState, Recording, SimulationSettings, simulate,
};
use mecanum_trajectories::{Circle, Trajectory};
use nalgebra::Vector4;

/// `steps` calls of `controller.torques` along the paper's circle, slightly off the
/// reference (so that the feedback acts), with the allocations they make; the last torques.
fn step_along_circle(controller: &mut dyn Controller, steps: usize) -> (u64, Vector4<f64>) {
    let circle = Circle::paper();
    let references: Vec<_> = (0..steps)
        .map(|k| circle.reference(k as f64 * 1e-3))
        .collect();
    let mut last = Vector4::zeros();
    let info = allocation_counter::measure(|| {
        for (k, reference) in references.iter().enumerate() {
            let mut state = PlantState::at_rest(reference.pose);
            state.q.x += 0.01;
            state.q_dot = reference.velocity;
            let wheel_speeds = Vector4::new(1.0, -1.0, 0.5, 0.25);
            last = controller.torques(k as f64 * 1e-3, &state, &wheel_speeds, reference);
        }
    });
    (info.count_total, last)
}

#[test]
fn the_controllers_step_without_allocating() {
    let robot = Robot::paper();
    for feedforward in [false, true] {
        let mut hybrid = common::paper_hybrid(&robot, feedforward);
        let (count, tau) = step_along_circle(&mut hybrid, 1000);
        assert_eq!(count, 0, "HybridLqr, feed-forward {feedforward}");
        assert!(tau.norm() > 0.0, "the step did work: {tau:?}");
        let mut fixed = FixedGainLqr::from_gains(&Gains::of(&robot, &hybrid)).unwrap();
        let (count, fixed_tau) = step_along_circle(&mut fixed, 1000);
        assert_eq!(count, 0, "FixedGainLqr, feed-forward {feedforward}");
        assert_eq!(fixed_tau, tau);
    }
}

#[test]
fn a_metrics_only_simulation_allocates_nothing_per_step() {
    let robot = Robot::paper();
    let circle = Circle::paper();
    let mut controller = common::paper_hybrid(&robot, false);
    let start = PlantState::at_rest(circle.reference(0.0).pose);
    let mut run = |duration: f64| {
        let settings = SimulationSettings {
            duration,
            ..SimulationSettings::paper_circle()
        };
        let mut steps = 0;
        let info = allocation_counter::measure(|| {
            let out = simulate(
                &robot,
                &mut controller,
                &circle,
                start,
                &settings,
                Recording::MetricsOnly,
            )
            .unwrap();
            steps = out.stats.accepted_steps;
        });
        (info.count_total, steps)
    };
    // Both past the paper settings' 3 s settling time.
    let (short, short_steps) = run(4.0);
    let (long, long_steps) = run(15.0);
    assert!(long_steps > 3 * short_steps, "{short_steps} {long_steps}");
    assert_eq!(short, long, "allocations of a 4 s and a 15 s run");
}

/// The pose estimator's steps allocate nothing: odometry with a gyro, and a late pose fix
/// replayed over 100 samples of its history.
#[test]
fn the_pose_estimator_steps_without_allocating() {
    use mecanum_sim::{GyroNoise, PoseEstimator, SensorNoise};
    use nalgebra::{Matrix3, Vector3};
    let robot = Robot::paper();
    let noise = SensorNoise {
        encoder_resolution: std::f64::consts::TAU / 4096.0,
        wheel_slip_std: 0.01,
        gyro: Some(GyroNoise {
            noise_density: 0.002,
            bias_std: 0.001,
            bias_walk: 1e-4,
        }),
    };
    let mut estimator =
        PoseEstimator::<256>::new(&robot, noise, Vector3::zeros(), Matrix3::zeros());
    let rates = robot.wheel_speeds_from_body(&Vector3::new(0.4, 0.1, 0.5));
    let info = allocation_counter::measure(|| {
        for k in 0..1000_u32 {
            let t = f64::from(k) * 1e-3;
            estimator.update(&(rates * t), Some(0.5e-3), 1e-3);
            if k % 100 == 99 && k >= 199 {
                // A fix 100 samples late: applied at its sample, the 100 since replayed.
                let fix = Vector3::new(0.4 * t, 0.1 * t, 0.5 * t);
                estimator
                    .fuse_pose_fix(u64::from(k) - 100, &fix, &Vector3::repeat(0.01))
                    .unwrap();
            }
        }
    });
    assert_eq!(info.count_total, 0);
    assert!(estimator.pose().x > 0.0);
}
