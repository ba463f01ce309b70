//! The shape of a robot's control loop with stored gains: read the encoders, update the
//! odometry, compute the torques with `FixedGainLqr`, and time one step.
//!
//! The "robot" here is simulated by `Plant` (its wheel angles are the encoders, its wheel
//! speeds the measured speeds, its RK4 step the motors), so the closed loop runs anywhere:
//! `cargo run -p mecanum-sim --example robot_loop`.
//! On a robot, the gains come from `mecanum design SCENARIO.toml --out gains.json`, read with
//! `mecanum_sim::gains_file::read_gains_file` (feature `gains-file`); here they are designed
//! in place.

use std::time::Instant;

use mecanum_model::{Odometry, Robot};
use mecanum_sim::{
    Controller, FixedGainLqr, Gains, HybridLqrSettings, Plant, PlantState, SimError,
};
use mecanum_trajectories::{Circle, Trajectory};

fn main() -> Result<(), SimError> {
    let robot = Robot::paper();
    let gains = Gains::design(
        &robot,
        &HybridLqrSettings {
            feedforward: true,
            ..HybridLqrSettings::paper()
        },
    )?;
    // On the robot: let gains = mecanum::design::read_gains_file(path)?;
    let mut controller = FixedGainLqr::from_gains(&gains)?;
    let circle = Circle::paper();
    let period = 0.001;

    let start = circle.reference(0.0);
    let mut odometry = Odometry::new(controller.model(), start.pose);
    // The simulated robot, started on the reference at its speed; its wheel angles (rad, paper
    // order FL, FR, RL, RR) stand in for the encoders.
    let mut plant = Plant::new(robot, PlantState::new(start.pose, start.velocity))?;
    odometry.update_angles(plant.wheel_angles());

    let mut slowest = 0.0_f64;
    for step in 0..1000 {
        let t = f64::from(step) * period;
        let began = Instant::now();
        // 1. Read the encoders and the wheel speeds.
        let (encoder_angles, wheel_speeds) = (*plant.wheel_angles(), plant.wheel_speeds());
        // 2. Update the odometry: pose from the angle increments.
        let pose = odometry.update_angles(&encoder_angles);
        // The velocity estimate from the wheel speeds (forward kinematics).
        let velocity = controller
            .model()
            .global_velocity_from_wheels(pose.z, &wheel_speeds);
        let state = PlantState::new(pose, velocity);
        // 3. The torques (paper order; reorder with mecanum_model::ros2 for a ROS 2 driver).
        let reference = circle.reference(t);
        let torques = controller.torques(t, &state, &wheel_speeds, &reference);
        slowest = slowest.max(began.elapsed().as_secs_f64());
        // 4. The motors: one period of the plant under the torques.
        plant.step(&torques, period)?;
        if step % 250 == 0 {
            println!(
                "t = {t:.3} s: pose ({:.4}, {:.4}, {:.4}), torques {:.4?}",
                pose.x,
                pose.y,
                pose.z,
                torques.as_slice()
            );
        }
    }
    // The encoders after the last period: the odometry against the true pose.
    odometry.update_angles(plant.wheel_angles());
    println!(
        "slowest step (encoders, odometry, torques): {:.1} µs; null-space angle {:.2e} rad; \
         odometry off the true pose by {:.2e} m",
        slowest * 1e6,
        odometry.null_space_angle(),
        (odometry.pose() - plant.state().q).xy().norm()
    );
    Ok(())
}
