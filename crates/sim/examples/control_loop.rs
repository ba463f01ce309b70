//! How a robot's own control loop would call the controller: once per sample, the measured
//! state and wheel speeds in, four wheel torques out, no allocation. Here the "robot" is the
//! model itself, stepped by RK4 with the torques held between samples (what `simulate` does);
//! on hardware, the two `measure`/`apply` lines would be the drivers.
//!
//! `cargo run --release -p mecanum-sim --example control_loop`

use std::error::Error;

use mecanum_model::{Robot, ros2};
use mecanum_sim::{Controller, HybridLqr, HybridLqrSettings, PlantState, rk4_step};
use mecanum_trajectories::{Circle, Trajectory};
use nalgebra::Vector4;

fn main() -> Result<(), Box<dyn Error>> {
    let robot = Robot::paper();
    // Designed once, before the loop (the only step that allocates).
    let mut controller = HybridLqr::design(&robot, &HybridLqrSettings::paper())?;
    let circle = Circle::paper();
    let sample_period = 0.01; // a 100 Hz loop
    let substeps = 10; // RK4 steps of the stand-in plant per sample
    let mut state = PlantState::at_rest(circle.reference(0.0).pose);

    for k in 0..=300 {
        let t = k as f64 * sample_period;
        // measure: pose and velocity from odometry/IMU, wheel speeds from the encoders.
        let wheel_speeds = robot.wheel_speeds_from_global(state.q.z, &state.q_dot);
        let tau: Vector4<f64> = controller.torques(t, &state, &wheel_speeds, &circle.reference(t));
        if k % 50 == 0 {
            let e = circle.reference(t).pose - state.q;
            // ROS 2's mecanum_drive_controller orders the wheels FL, FR, RR, RL.
            let ros_order = ros2::to_ros2_wheel_order(&tau);
            println!(
                "t = {t:4.2} s  |e_xy| = {:.2e} m  tau (paper order) = [{:+.3}, {:+.3}, {:+.3}, {:+.3}] N m  (ROS 2 order: [{:+.3}, {:+.3}, {:+.3}, {:+.3}])",
                e.xy().norm(),
                tau[0],
                tau[1],
                tau[2],
                tau[3],
                ros_order[0],
                ros_order[1],
                ros_order[2],
                ros_order[3],
            );
        }
        // apply: the motor drivers hold tau until the next sample.
        let h = sample_period / substeps as f64;
        for i in 0..substeps {
            state = rk4_step(
                |_t, y: &PlantState| {
                    PlantState::new(y.q_dot, robot.forward_dynamics(&y.q, &y.q_dot, &tau))
                },
                t + i as f64 * h,
                &state,
                h,
            );
        }
    }
    Ok(())
}
