//! The nonholonomic model against an independent formulation: Newton–Euler for every body, with
//! the wheel angles as coordinates and the rolling constraints imposed on the accelerations.
//!
//! Nothing of the model's mass matrix, velocity terms or body frame is used here. The bodies are
//! the platform (mass m_r at D, yaw inertia I_r about D), four hub point masses m_w at
//! (±a, ±b) moving with the platform, and four wheels spinning about their axles with inertia
//! I_w. Each wheel touches the ground through massless free rollers at 45°, so the ground can
//! push it only along the roller axis s_i = (1, σ_i) (body frame), σ = (−1, 1, 1, −1) for
//! FL, FR, RL, RR; the force g_i s_i acts at the hub's position in the plane. The unknowns, in
//! the global frame, are the acceleration of C, θ̈, the four φ̈_i and the four g_i; the
//! equations are
//!
//! * linear momentum: m_r a_D + Σ m_w a_i = Σ g_i S_i (S_i = s_i turned to the global frame);
//! * angular momentum about C: Σ ρ_j × m_j a_j + I_r θ̈ = Σ ρ_i × g_i S_i;
//! * each wheel's spin: I_w φ̈_i = τ_i − τ_f,i − r g_i (g_i is the x component of the force, the
//!   one along the wheel's rolling direction, and it acts at the rim);
//! * each rolling constraint V_i · S_i = r φ̇_i, differentiated: A_i · S_i + V_i · Ṡ_i = r φ̈_i,
//!
//! with a_j = a_C + θ̈ k × ρ_j − θ̇² ρ_j for every point ρ_j rigidly attached at C. An 11 × 11
//! linear solve gives q̈, compared with `Robot::forward_dynamics`.

mod common;

use mecanum_model::{ModelVariant, Robot};
use nalgebra::{SMatrix, SVector, Vector2, Vector3, Vector4};
use proptest::prelude::*;

/// Roller-axis slopes σ_i in wheel order FL, FR, RL, RR.
const SIGMA: [f64; 4] = [-1.0, 1.0, 1.0, -1.0];

/// k × v for the unit vertical k: (−v_y, v_x).
fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v[1], v[0])
}

/// The planar cross product u × v (its vertical component).
fn cross(u: Vector2<f64>, v: Vector2<f64>) -> f64 {
    u[0] * v[1] - u[1] * v[0]
}

/// q̈ by Newton–Euler, and the ground forces g_i, for the robot's parameters.
fn newton_euler(
    robot: &Robot,
    q: &Vector3<f64>,
    q_dot: &Vector3<f64>,
    tau: &Vector4<f64>,
) -> (Vector3<f64>, Vector4<f64>) {
    let p = robot.params();
    let (s, c) = q[2].sin_cos();
    let theta_dot = q_dot[2];
    // Body axes in the global frame, and a body-frame point turned to a global offset from C.
    let (e1, e2) = (Vector2::new(c, s), Vector2::new(-s, c));
    let global = |x: f64, y: f64| e1 * x + e2 * y;
    let (a, b) = (p.half_length, p.half_width);
    let hubs = [global(a, b), global(a, -b), global(-a, b), global(-a, -b)];
    let rollers: [Vector2<f64>; 4] = std::array::from_fn(|i| global(1.0, SIGMA[i]));
    let v_c = Vector2::new(q_dot[0], q_dot[1]);
    let hub_velocity = |rho: Vector2<f64>| v_c + perp(rho) * theta_dot;

    // The point masses (position from C, mass): the platform's centre D and the four hubs.
    let d = global(p.mass_center_offset[0], p.mass_center_offset[1]);
    let mut masses = vec![(d, p.platform_mass)];
    masses.extend(hubs.iter().map(|&rho| (rho, p.wheel_mass)));

    // Friction, from the wheel speeds the constraint gives: r μ N tanh(φ̇ / ε), N even.
    let normal_load = (p.platform_mass + 4.0 * p.wheel_mass) * p.gravity / 4.0;
    let wheel_speed = |i: usize| hub_velocity(hubs[i]).dot(&rollers[i]) / p.wheel_radius;
    let friction = |i: usize| {
        p.wheel_radius
            * p.friction_coefficient
            * normal_load
            * (wheel_speed(i) / p.friction_smoothing).tanh()
    };

    // Unknowns: 0, 1 = a_C; 2 = θ̈; 3..7 = φ̈_i; 7..11 = g_i.
    let mut lhs = SMatrix::<f64, 11, 11>::zeros();
    let mut rhs = SVector::<f64, 11>::zeros();
    for &(rho, m) in &masses {
        // m a_j = m (a_C + θ̈ k × ρ − θ̇² ρ).
        lhs[(0, 0)] += m;
        lhs[(1, 1)] += m;
        lhs[(0, 2)] += m * perp(rho)[0];
        lhs[(1, 2)] += m * perp(rho)[1];
        rhs[0] += m * theta_dot * theta_dot * rho[0];
        rhs[1] += m * theta_dot * theta_dot * rho[1];
        // ρ × m a_j = m (ρ × a_C + θ̈ |ρ|²) (ρ × ρ = 0).
        lhs[(2, 0)] += m * cross(rho, Vector2::new(1.0, 0.0));
        lhs[(2, 1)] += m * cross(rho, Vector2::new(0.0, 1.0));
        lhs[(2, 2)] += m * rho.norm_squared();
    }
    lhs[(2, 2)] += p.platform_inertia;
    for i in 0..4 {
        let (rho, roller) = (hubs[i], rollers[i]);
        let g = 7 + i;
        let phi_ddot = 3 + i;
        // The ground forces on the right-hand side of the momentum equations.
        lhs[(0, g)] -= roller[0];
        lhs[(1, g)] -= roller[1];
        lhs[(2, g)] -= cross(rho, roller);
        // Spin: I_w φ̈_i + r g_i = τ_i − τ_f,i.
        lhs[(3 + i, phi_ddot)] = p.wheel_inertia;
        lhs[(3 + i, g)] = p.wheel_radius;
        rhs[3 + i] = tau[i] - friction(i);
        // Rolling, differentiated: S·a_C + θ̈ S·(k × ρ) − r φ̈ = θ̇² S·ρ − θ̇ V·(k × S).
        let row = 7 + i;
        lhs[(row, 0)] = roller[0];
        lhs[(row, 1)] = roller[1];
        lhs[(row, 2)] = roller.dot(&perp(rho));
        lhs[(row, phi_ddot)] = -p.wheel_radius;
        rhs[row] = theta_dot * theta_dot * roller.dot(&rho)
            - theta_dot * hub_velocity(rho).dot(&perp(roller));
    }
    let x = lhs
        .lu()
        .solve(&rhs)
        .expect("the Newton–Euler system is regular");
    (
        Vector3::new(x[0], x[1], x[2]),
        Vector4::new(x[7], x[8], x[9], x[10]),
    )
}

/// The size of the terms q̈ is made of, to scale the tolerance: the acceleration itself, the
/// velocity products (θ̇ times a speed, θ̇² times a lever arm) and 1.
fn acceleration_scale(q_ddot: &Vector3<f64>, q_dot: &Vector3<f64>) -> f64 {
    q_ddot.norm() + q_dot.norm_squared() + 1.0
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Random parameters (wheel mass, offset mass centre, a ≠ b, friction), states and torques:
    /// the model's forward dynamics is the Newton–Euler solution to 1e-10 relative.
    ///
    /// The tolerance: both sides are backward-stable solves of systems whose condition number
    /// stays below ~1e5 for these parameters (the 11 × 11 one mixes masses up to 70 kg with
    /// inertias down to 1e-4 kg m²), so each carries about 1e5 · ε ≈ 2e-11 relative error.
    #[test]
    fn forward_dynamics_is_newton_euler(
        robot in common::robot(ModelVariant::Nonholonomic),
        q in common::pose(),
        q_dot in common::velocity(),
        tau in common::torques(),
    ) {
        let (expected, _) = newton_euler(&robot, &q, &q_dot, &tau);
        let q_ddot = robot.forward_dynamics(&q, &q_dot, &tau);
        let err = (q_ddot - expected).norm();
        prop_assert!(
            err <= 1e-10 * acceleration_scale(&expected, &q_dot),
            "model {q_ddot}, Newton–Euler {expected}, error {err}"
        );
    }

    /// The inverse dynamics' torques, fed to Newton–Euler, produce the wanted acceleration.
    #[test]
    fn inverse_dynamics_is_newton_euler(
        robot in common::robot(ModelVariant::Nonholonomic),
        q in common::pose(),
        q_dot in common::velocity(),
        wanted in common::vector3(10.0),
    ) {
        let tau = robot.inverse_dynamics(&q, &q_dot, &wanted);
        let (q_ddot, _) = newton_euler(&robot, &q, &q_dot, &tau);
        let err = (q_ddot - wanted).norm();
        prop_assert!(err <= 1e-10 * acceleration_scale(&wanted, &q_dot), "error {err}");
    }
}

/// The test can tell the models apart: on a turning, moving robot the paper-lagrangian model
/// misses Newton–Euler by the gyroscopic term's effect, far beyond the tolerance above.
#[test]
fn paper_lagrangian_model_is_not_newton_euler() {
    let nonholonomic = Robot::paper();
    let substituted = Robot::new(mecanum_model::RobotParams {
        variant: ModelVariant::PaperLagrangian,
        ..*nonholonomic.params()
    })
    .unwrap();
    let q = Vector3::new(0.3, -0.2, 0.7);
    let q_dot = Vector3::new(0.4, -0.1, 0.4);
    let tau = Vector4::new(0.2, -0.1, 0.3, 0.05);
    let (expected, _) = newton_euler(&nonholonomic, &q, &q_dot, &tau);
    let right = (nonholonomic.forward_dynamics(&q, &q_dot, &tau) - expected).norm();
    let wrong = (substituted.forward_dynamics(&q, &q_dot, &tau) - expected).norm();
    assert!(right < 1e-12, "nonholonomic error {right}");
    // The missing force k θ̇ |v| = 160 · 0.4 · 0.41 ≈ 26 N on 168 kg: ≈ 0.16 m/s².
    assert!(wrong > 0.05, "paper-lagrangian error {wrong}");
}
