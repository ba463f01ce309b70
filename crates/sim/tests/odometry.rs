//! Wheel odometry (`mecanum_model::Odometry`) against the simulator: from the wheel angles of a
//! simulated lap alone, it reconstructs the simulated pose.

// Test helpers outside #[test] functions unwrap too: a panic there is a failed test.
#![allow(clippy::unwrap_used)]

use mecanum_model::{Odometry, Robot};
use mecanum_sim::{
    HybridLqr, HybridLqrSettings, PlantState, Recording, SimulationSettings, simulate,
};
use mecanum_trajectories::{Circle, Trajectory};
use nalgebra::Vector4;

/// One lap of the paper's circle, started off the reference so that the controller manoeuvres:
/// the plant's wheel angles (what encoders count) agree with the trapezoid-rule integral of
/// the logged wheel speeds φ̇ = J R(θ) q̇; the odometry fed with them stays within 1e-5 m (and
/// 1e-5 rad) of the simulated pose over the whole lap.
#[test]
fn odometry_tracks_a_simulated_lap() {
    let robot = Robot::paper();
    let settings = HybridLqrSettings {
        feedforward: true,
        ..HybridLqrSettings::paper()
    };
    let mut controller = HybridLqr::design(&robot, &settings).unwrap();
    let circle = Circle::paper();
    let start = circle.reference(0.0);
    let initial = PlantState::new(
        start.pose + nalgebra::Vector3::new(0.05, -0.03, 0.1),
        nalgebra::Vector3::zeros(),
    );
    let sim = SimulationSettings::paper_circle();
    let out = simulate(
        &robot,
        &mut controller,
        &circle,
        initial,
        &sim,
        Recording::FullLog,
    )
    .unwrap();
    assert!(out.log.len() > 15_000);
    let first = &out.log[0];
    let mut odometry = Odometry::new(&robot, first.state.q);
    odometry.update_angles(&first.state.phi);
    // The plant's wheel angles are the RK4 quadrature of φ̇ = J R(θ) q̇; the trapezoid rule on
    // the logged wheel speeds is an independent quadrature of the same integral, within its
    // O(h²) error.
    let mut trapezoid = Vector4::zeros();
    let (mut worst_xy, mut worst_theta, mut worst_angle) = (0.0_f64, 0.0_f64, 0.0_f64);
    for pair in out.log.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        trapezoid += (a.wheel_speeds + b.wheel_speeds) * (0.5 * (b.t - a.t));
        worst_angle = worst_angle.max((trapezoid - b.state.phi).amax());
        let pose = odometry.update_angles(&b.state.phi);
        let error = pose - b.state.q;
        worst_xy = worst_xy.max(error.x.abs()).max(error.y.abs());
        worst_theta = worst_theta.max(error.z.abs());
    }
    println!("wheel angles: RK4 against the trapezoid rule within {worst_angle:e} rad");
    assert!(worst_angle < 1e-5, "{worst_angle}");
    println!("worst odometry error over the lap: {worst_xy:e} m, {worst_theta:e} rad");
    assert!(worst_xy < 1e-5, "{worst_xy}");
    assert!(worst_theta < 1e-5, "{worst_theta}");
    // The lap really went round: the robot travelled 2π m.
    let end = out.log.last().unwrap().state.q;
    assert!((end.z - initial.q.z).abs() > 6.0);
    // No slip in the rigid model: the null-space component stays at round-off.
    assert!(odometry.null_space_angle().abs() < 1e-9);
}
