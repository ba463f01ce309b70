//! What sets the nonholonomic model apart from the substituted (paper-lagrangian) one, in closed
//! form and along trajectories: the turning robot's wheel torques, the workless gyroscopic term,
//! the body-frame form, and energy conservation (which both models satisfy, so it cannot tell
//! them apart on its own).

// Test helpers outside #[test] functions unwrap too: a panic there is a failed test.
#![allow(clippy::unwrap_used)]

mod common;

use common::{body_frame_robot, pose, robot, torques, velocity};
use mecanum_model::{ModelVariant, Robot, RobotParams, null_direction, rotation};
use nalgebra::{Cholesky, Matrix3, Vector3, Vector4};
use proptest::prelude::*;

fn with_variant(params: RobotParams, variant: ModelVariant) -> Robot {
    Robot::new(RobotParams { variant, ..params }).unwrap()
}

/// dR/dθ, written out: R = [[c, s, 0], [−s, c, 0], [0, 0, 1]].
fn rotation_derivative(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(-s, c, 0.0, -c, -s, 0.0, 0.0, 0.0, 0.0)
}

/// The discriminating manoeuvre: constant global velocity (q̈ = 0) while turning at constant θ̇,
/// mass centre at C. The platform needs no force; the wheel speeds φ̇ = J R(θ) q̇ still change,
/// φ̈ = J (dR/dθ) θ̇ q̇, so each wheel needs the torque I_w φ̈_i (plus friction). The
/// nonholonomic inverse dynamics gives exactly that; the paper-lagrangian model (constraint
/// substituted before differentiating) predicts zero generalized force, i.e. only friction.
#[test]
fn turning_at_constant_velocity_needs_the_wheels_spin_torques() {
    for (wheel_mass, friction_coefficient) in [(0.0, 0.0), (0.5, 0.01), (2.0, 0.1)] {
        let params = RobotParams {
            mass_center_offset: [0.0, 0.0],
            wheel_mass,
            friction_coefficient,
            half_length: 0.25,
            half_width: 0.1,
            ..RobotParams::paper()
        };
        let nonholonomic = with_variant(params, ModelVariant::Nonholonomic);
        let substituted = with_variant(params, ModelVariant::PaperLagrangian);
        for (theta, q_dot) in [
            (0.3, Vector3::new(0.4, 0.0, 0.4)),
            (-2.0, Vector3::new(-0.3, 0.8, -1.5)),
            (5.0, Vector3::new(1.0, 1.0, 2.0)),
        ] {
            let q = Vector3::new(1.0, -2.0, theta);
            let phi_dot = nonholonomic.wheel_speeds_from_global(theta, &q_dot);
            let phi_ddot =
                nonholonomic.jacobian() * (rotation_derivative(theta) * q_dot * q_dot[2]);
            let n = null_direction();
            let friction = nonholonomic.friction_torques(&phi_dot);
            let friction_in_range = friction - n * n.dot(&friction);
            let spin = phi_ddot * params.wheel_inertia;
            let expected = spin + friction_in_range;

            let tau = nonholonomic.inverse_dynamics(&q, &q_dot, &Vector3::zeros());
            // Sizes: |spin| ≈ I_w |v| θ̇ / r ≈ 0.1 · 1.4 · 2 / 0.05 = 5.6 N m; the inverse
            // dynamics adds a few products of that size, so 1e-12 absolute is ~100 ε.
            assert!((tau - expected).norm() < 1e-12, "{tau} vs {expected}");
            assert!(
                spin.norm() > 0.1,
                "the manoeuvre needs spin torques: {spin}"
            );

            let tau_substituted = substituted.inverse_dynamics(&q, &q_dot, &Vector3::zeros());
            assert!(
                (tau_substituted - friction_in_range).norm() < 1e-12,
                "paper-lagrangian: {tau_substituted}"
            );
            // And the forward dynamics agrees: with those torques the nonholonomic robot keeps
            // its velocity.
            let q_ddot = nonholonomic.forward_dynamics(&q, &q_dot, &tau);
            assert!(q_ddot.norm() < 1e-12, "q̈ = {q_ddot}");
        }
    }
}

proptest! {
    /// The gyroscopic term is the whole difference between the two models' velocity terms: it
    /// is k θ̇ (ẏ, −ẋ, 0) with k = 4 I_w / r², it does no work (q̇ᵀ · it = 0), and it is not
    /// zero, so a conservation law alone cannot see it.
    #[test]
    fn gyroscopic_term_is_workless_and_of_the_predicted_size(
        params in common::params(ModelVariant::Nonholonomic),
        theta in -10.0..10.0f64,
        q_dot in velocity(),
    ) {
        let nonholonomic = with_variant(params, ModelVariant::Nonholonomic);
        let substituted = with_variant(params, ModelVariant::PaperLagrangian);
        let k = 4.0 * params.wheel_inertia / (params.wheel_radius * params.wheel_radius);
        prop_assert!((nonholonomic.gyroscopic_coefficient() - k).abs() <= 1e-12 * k);
        prop_assert_eq!(substituted.gyroscopic_coefficient(), 0.0);

        let theta_dot = q_dot[2];
        let difference = nonholonomic.coriolis_matrix(theta, theta_dot) * q_dot
            - substituted.coriolis_matrix(theta, theta_dot) * q_dot;
        let predicted = Vector3::new(q_dot[1], -q_dot[0], 0.0) * (k * theta_dot);
        let scale = k * theta_dot.abs() * q_dot.norm();
        prop_assert!((difference - predicted).norm() <= 1e-12 * (1.0 + scale));
        prop_assert!(q_dot.dot(&difference).abs() <= 1e-12 * (1.0 + scale * q_dot.norm()));
    }

    /// The body-frame forward dynamics (the hot path, built from c(ν)) is the global equation
    /// M(θ) q̈ + C q̇ = Rᵀ Jᵀ (τ − τ_f) solved by Cholesky (built from M(θ) and C), and
    /// ν̇ = R q̈ + ω (v_y, −v_x, 0).
    #[test]
    fn body_frame_form_is_the_global_equation(
        robot in body_frame_robot(),
        q in pose(),
        q_dot in velocity(),
        tau in torques(),
    ) {
        let theta = q[2];
        let phi_dot = robot.wheel_speeds_from_global(theta, &q_dot);
        let force = robot.generalized_force(theta, &(tau - robot.friction_torques(&phi_dot)))
            - robot.coriolis_matrix(theta, q_dot[2]) * q_dot;
        let global = Cholesky::new(robot.mass_matrix(theta)).unwrap().solve(&force);
        let q_ddot = robot.forward_dynamics(&q, &q_dot, &tau);
        let scale = q_ddot.norm() + q_dot.norm_squared() + 1.0;
        // cond(M) ≤ ~1e6 for these parameters (see dynamics.rs).
        prop_assert!((q_ddot - global).norm() < 1e-9 * scale, "{q_ddot} vs {global}");

        let nu = rotation(theta) * q_dot;
        let nu_dot = robot.body_forward_dynamics(&nu, &tau);
        let from_global = rotation(theta) * q_ddot + Vector3::new(nu[1], -nu[0], 0.0) * nu[2];
        prop_assert!((nu_dot - from_global).norm() < 1e-9 * scale);
    }
}

/// Classical RK4 on (q, q̇) with zero torque, for the conservation tests (independent of the
/// simulator crate).
fn rk4_free_motion(
    robot: &Robot,
    q: Vector3<f64>,
    q_dot: Vector3<f64>,
    h: f64,
    steps: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let f =
        |q: &Vector3<f64>, v: &Vector3<f64>| (*v, robot.forward_dynamics(q, v, &Vector4::zeros()));
    let (mut q, mut v) = (q, q_dot);
    for _ in 0..steps {
        let (k1q, k1v) = f(&q, &v);
        let (k2q, k2v) = f(&(q + k1q * (h / 2.0)), &(v + k1v * (h / 2.0)));
        let (k3q, k3v) = f(&(q + k2q * (h / 2.0)), &(v + k2v * (h / 2.0)));
        let (k4q, k4v) = f(&(q + k3q * h), &(v + k3v * h));
        q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0);
        v += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
    }
    (q, v)
}

/// With τ = 0 and μ = 0 the nonholonomic robot (offset mass centre, hub masses, a ≠ b) keeps
/// its kinetic energy while it turns and drifts for 3 s: RK4 at 1 ms conserves it to its
/// truncation error (≈ h⁴ times the motion's rates), far below 1e-9 relative. The
/// paper-lagrangian robot conserves its energy too, yet follows a different path: the
/// conservation law cannot tell them apart, the path can.
#[test]
fn free_motion_conserves_energy_and_the_models_part_ways() {
    let params = RobotParams {
        wheel_mass: 0.8,
        half_length: 0.3,
        half_width: 0.12,
        friction_coefficient: 0.0,
        ..RobotParams::paper()
    };
    let q0 = Vector3::new(0.0, 0.0, 0.2);
    let q_dot0 = Vector3::new(0.5, -0.2, 1.2);
    let mut finals = Vec::new();
    for variant in [ModelVariant::Nonholonomic, ModelVariant::PaperLagrangian] {
        let robot = with_variant(params, variant);
        let (q, q_dot) = rk4_free_motion(&robot, q0, q_dot0, 1e-3, 3000);
        let (t0, t1) = (
            robot.kinetic_energy(&q0, &q_dot0),
            robot.kinetic_energy(&q, &q_dot),
        );
        assert!((t1 - t0).abs() < 1e-9 * t0, "{variant}: T {t0} → {t1}");
        finals.push(q);
    }
    let apart = (finals[0] - finals[1]).norm();
    assert!(apart > 0.05, "the two models end {apart} apart");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Random nonholonomic robots (μ = 0) conserve energy along a random free motion.
    #[test]
    fn free_motion_conserves_energy_for_random_robots(
        robot in robot(ModelVariant::Nonholonomic).prop_map(|r| {
            with_variant(RobotParams { friction_coefficient: 0.0, ..*r.params() }, ModelVariant::Nonholonomic)
        }),
        q_dot in velocity(),
    ) {
        let q0 = Vector3::zeros();
        let (q, q_dot1) = rk4_free_motion(&robot, q0, q_dot, 1e-3, 500);
        let (t0, t1) = (robot.kinetic_energy(&q0, &q_dot), robot.kinetic_energy(&q, &q_dot1));
        // RK4's truncation over 0.5 s: h⁴ · (rates up to ~|θ̇|·mass ratios)⁵ · t; the random
        // robots turn at up to 3 rad/s with mass ratios up to ~50, still below 1e-6.
        prop_assert!((t1 - t0).abs() <= 1e-6 * t0 + 1e-15, "T {} → {}", t0, t1);
    }
}
