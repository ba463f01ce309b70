//! Kinematics (equations 1–6): pseudo-inverse identities, round trips, the rotation, the null
//! direction and the ROS 2 wheel order.

mod common;

use common::{max_abs, pose, robot, vector3, vector4};
use mecanum_model::ros2::{from_ros2_wheel_order, to_ros2_wheel_order};
use mecanum_model::{ModelVariant, Robot, null_direction, rotation};
use nalgebra::{Matrix3, Matrix4, Vector3};
use proptest::prelude::*;

// Entries of J are O(1/r) and of J⁺ O(r/L); every product below sums at most four terms of
// magnitude ≤ max(1, 1/L, L): a few ulps of that, i.e. 1e-12 with L ≥ 0.02 m, is plenty and
// still catches any wrong entry.
const TOL: f64 = 1e-12;

#[test]
fn jacobian_is_equation_1_for_the_paper() {
    let robot = Robot::paper();
    let l = 0.35; // a + b = 0.2 + 0.15
    let expected = nalgebra::Matrix4x3::new(
        1.0, -1.0, -l, //
        1.0, 1.0, l, //
        1.0, 1.0, -l, //
        1.0, -1.0, l,
    ) / 0.05;
    assert!(max_abs(&(robot.jacobian() - expected)) < 1e-12);
}

#[test]
fn pinv_closed_form_matches_its_definition() {
    let robot = Robot::paper();
    let j = robot.jacobian();
    let jtj_inv = (j.transpose() * j).try_inverse().unwrap();
    let definition = jtj_inv * j.transpose(); // equation 5: J⁺ = (JᵀJ)⁻¹ Jᵀ
    assert!(max_abs(&(robot.jacobian_pinv() - definition)) < 1e-12);
}

proptest! {
    #[test]
    fn pinv_is_a_left_inverse(robot in robot(ModelVariant::Nonholonomic)) {
        let product = robot.jacobian_pinv() * robot.jacobian();
        prop_assert!(max_abs(&(product - Matrix3::identity())) < TOL, "J⁺J = {product}");
    }

    #[test]
    fn jj_pinv_is_the_projector_orthogonal_to_n(robot in robot(ModelVariant::Nonholonomic)) {
        let p = robot.jacobian() * robot.jacobian_pinv();
        let n = null_direction();
        prop_assert!(max_abs(&(p - p.transpose())) < TOL, "not symmetric: {p}");
        prop_assert!(max_abs(&(p * p - p)) < TOL, "not idempotent: {p}");
        prop_assert!((p * n).norm() < TOL, "n not in the null space: {}", p * n);
        // A symmetric idempotent matrix has eigenvalues 0 or 1, so its rank is its trace.
        prop_assert!((p.trace() - 3.0).abs() < TOL, "rank = trace = {}", p.trace());
        prop_assert!(max_abs(&(p - (Matrix4::identity() - n * n.transpose()))) < TOL);
        prop_assert!((robot.jacobian().transpose() * n).norm() < 1e-9 / robot.params().wheel_radius);
    }

    #[test]
    fn body_kinematics_round_trip(robot in robot(ModelVariant::Nonholonomic), nu in vector3(5.0)) {
        let back = robot.body_velocity_from_wheels(&robot.wheel_speeds_from_body(&nu));
        prop_assert!((back - nu).norm() < TOL * (1.0 + nu.norm()), "{nu} -> {back}");
    }

    #[test]
    fn global_kinematics_round_trip(
        robot in robot(ModelVariant::Nonholonomic),
        q in pose(),
        q_dot in vector3(5.0),
    ) {
        let wheels = robot.wheel_speeds_from_global(q[2], &q_dot);
        let back = robot.global_velocity_from_wheels(q[2], &wheels);
        prop_assert!((back - q_dot).norm() < TOL * (1.0 + q_dot.norm()), "{q_dot} -> {back}");
        // Equation 3 is equation 2 applied to ν = R(θ) q̇ (equation 7).
        let via_body = robot.wheel_speeds_from_body(&(rotation(q[2]) * q_dot));
        prop_assert!((wheels - via_body).norm() < TOL * (1.0 + wheels.norm()));
    }

    #[test]
    fn wheel_speeds_in_the_range_of_j_round_trip(
        robot in robot(ModelVariant::Nonholonomic),
        theta in -10.0..10.0f64,
        phi in vector4(50.0),
    ) {
        // Remove the null component: what remains is produced by exactly one rigid motion.
        let n = null_direction();
        let feasible = phi - n * n.dot(&phi);
        let back = robot.wheel_speeds_from_global(
            theta,
            &robot.global_velocity_from_wheels(theta, &feasible),
        );
        prop_assert!((back - feasible).norm() < TOL * (1.0 + feasible.norm()));
        // And the null component alone moves nothing.
        prop_assert!(robot.body_velocity_from_wheels(&n).norm() < TOL);
    }

    #[test]
    fn rotation_is_orthonormal_and_inverted_by_negating_theta(theta in -20.0..20.0f64) {
        let r = rotation(theta);
        prop_assert!(max_abs(&(r.transpose() * r - Matrix3::identity())) < 1e-15 * 4.0);
        prop_assert!((r.determinant() - 1.0).abs() < 1e-15 * 4.0);
        prop_assert!(max_abs(&(r.transpose() - rotation(-theta))) == 0.0);
    }

    #[test]
    fn ros2_order_reproduces_the_ros2_controller_formulas(
        robot in robot(ModelVariant::Nonholonomic),
        nu in vector3(3.0),
    ) {
        // The inverse kinematics of ROS 2 mecanum_drive_controller, written out in its own order
        // FL, FR, RR, RL with wheels_radius = r and
        // sum_of_robot_center_projection_on_X_Y_axis = a + b.
        let p = robot.params();
        let (r, l) = (p.wheel_radius, p.half_length + p.half_width);
        let (vx, vy, wz) = (nu[0], nu[1], nu[2]);
        let ros2 = nalgebra::Vector4::new(
            (vx - vy - l * wz) / r,
            (vx + vy + l * wz) / r,
            (vx - vy + l * wz) / r,
            (vx + vy - l * wz) / r,
        );
        let ours = robot.wheel_speeds_from_body(&nu);
        prop_assert!((to_ros2_wheel_order(&ours) - ros2).norm() < TOL * (1.0 + ros2.norm()));
        prop_assert_eq!(from_ros2_wheel_order(&to_ros2_wheel_order(&ours)), ours);
    }
}

#[test]
fn rotation_maps_global_to_body() {
    // Heading +90°: moving along global +y is moving forward (body +x).
    let nu = rotation(std::f64::consts::FRAC_PI_2) * Vector3::new(0.0, 1.0, 0.0);
    assert!((nu - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-15);
}

#[test]
fn pure_motions_give_the_expected_wheel_patterns() {
    let robot = Robot::paper();
    // Forward at 0.05 m/s: every wheel at 1 rad/s.
    let forward = robot.wheel_speeds_from_body(&Vector3::new(0.05, 0.0, 0.0));
    assert!((forward - nalgebra::Vector4::repeat(1.0)).norm() < 1e-12);
    // Left at 0.05 m/s: FL and RR backward, FR and RL forward (X-configured rollers).
    let left = robot.wheel_speeds_from_body(&Vector3::new(0.0, 0.05, 0.0));
    assert!((left - nalgebra::Vector4::new(-1.0, 1.0, 1.0, -1.0)).norm() < 1e-12);
    // Counter-clockwise: left wheels backward, right wheels forward.
    let ccw = robot.wheel_speeds_from_body(&Vector3::new(0.0, 0.0, 1.0));
    let s = 0.35 / 0.05;
    assert!((ccw - nalgebra::Vector4::new(-s, s, -s, s)).norm() < 1e-12);
}
