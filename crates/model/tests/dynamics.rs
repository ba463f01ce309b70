//! Dynamics (equations 7–19): the mass matrix, the Coriolis matrix, energy and power balance,
//! and inverse dynamics against forward dynamics.

mod common;

use common::{any_robot, body_frame_robot, max_abs, pose, robot, torques, vector3, velocity};
use mecanum_model::{ModelVariant, Robot, RobotParams, null_direction, rotation};
use nalgebra::{Cholesky, Matrix3, Vector3, Vector4};
use proptest::prelude::*;

/// dM/dθ by a central difference. M is a trigonometric polynomial of degree 1 in θ with
/// coefficients of size m_r |h|, so the truncation error is h²/6 · m_r |h| ≈ 1e-11 m_r |h| and
/// the rounding error ε · I / h ≈ 1e-11 I: both far below the tolerances used with it.
fn mass_matrix_derivative(robot: &Robot, theta: f64) -> Matrix3<f64> {
    let h = 1e-5;
    (robot.mass_matrix(theta + h) - robot.mass_matrix(theta - h)) / (2.0 * h)
}

/// The size of the largest entry of M, to scale tolerances.
fn mass_scale(robot: &Robot) -> f64 {
    max_abs(&robot.mass_matrix(0.0))
}

proptest! {
    #[test]
    fn mass_matrix_is_symmetric_positive_definite(robot in any_robot(), theta in -10.0..10.0f64) {
        let m = robot.mass_matrix(theta);
        prop_assert_eq!(m, m.transpose());
        prop_assert!(Cholesky::new(m).is_some(), "{:?}: Cholesky fails for {m}", robot.variant());
        let smallest = m.symmetric_eigenvalues().min();
        prop_assert!(smallest > 0.0, "smallest eigenvalue {smallest}");
    }

    #[test]
    fn mass_matrix_is_the_rotated_body_matrix(
        robot in body_frame_robot(),
        theta in -10.0..10.0f64,
    ) {
        let r = rotation(theta);
        let rotated = r.transpose() * robot.body_mass_matrix() * r;
        let err = max_abs(&(robot.mass_matrix(theta) - rotated));
        prop_assert!(err < 1e-12 * mass_scale(&robot), "error {err}");
    }

    /// The paper-lagrangian T = ½ q̇ᵀ M q̇ equals equation 9 (with ½ on every term) evaluated
    /// term by term from the velocity of D (equations 7–8) and the wheel speeds (equation 3).
    /// This checks M against the Lagrangian itself, not against another formula for M.
    #[test]
    fn paper_lagrangian_kinetic_energy_is_equation_9(
        robot in robot(ModelVariant::PaperLagrangian),
        q in pose(),
        q_dot in velocity(),
    ) {
        let p = robot.params();
        let [h1, h2] = p.mass_center_offset;
        let nu = rotation(q[2]) * q_dot; // v_C in the body frame (equation 7) and ω
        let v_d = Vector3::new(nu[0] - nu[2] * h2, nu[1] + nu[2] * h1, 0.0); // v_C + ω × r_D (eq. 8)
        let phi_dot = robot.wheel_speeds_from_global(q[2], &q_dot);
        let r = p.wheel_radius;
        let equation_9 = 0.5
            * (p.platform_mass * v_d.norm_squared()
                + p.platform_inertia * nu[2] * nu[2]
                + p.wheel_mass * (r * phi_dot).norm_squared()
                + p.wheel_inertia * phi_dot.norm_squared());
        let t = robot.kinetic_energy(&q, &q_dot);
        prop_assert!((t - equation_9).abs() < 1e-12 * (1.0 + equation_9), "{t} vs {equation_9}");
    }

    /// The nonholonomic T sums the bodies: the platform (D and its yaw), the hub masses at
    /// (±a, ±b) at their own velocities, and the wheels' spin ½ I_w φ̇².
    #[test]
    fn nonholonomic_kinetic_energy_sums_the_bodies(
        robot in robot(ModelVariant::Nonholonomic),
        q in pose(),
        q_dot in velocity(),
    ) {
        let p = robot.params();
        let [h1, h2] = p.mass_center_offset;
        let nu = rotation(q[2]) * q_dot;
        let point = |x: f64, y: f64| (nu[0] - nu[2] * y, nu[1] + nu[2] * x); // v_C + ω × (x, y)
        let speed_squared = |(u, v): (f64, f64)| u * u + v * v;
        let (a, b) = (p.half_length, p.half_width);
        let hubs: f64 = [(a, b), (a, -b), (-a, b), (-a, -b)]
            .iter()
            .map(|&(x, y)| speed_squared(point(x, y)))
            .sum();
        let phi_dot = robot.wheel_speeds_from_global(q[2], &q_dot);
        let bodies = 0.5
            * (p.platform_mass * speed_squared(point(h1, h2))
                + p.platform_inertia * nu[2] * nu[2]
                + p.wheel_mass * hubs
                + p.wheel_inertia * phi_dot.norm_squared());
        let t = robot.kinetic_energy(&q, &q_dot);
        prop_assert!((t - bodies).abs() < 1e-12 * (1.0 + bodies), "{t} vs {bodies}");
    }

    #[test]
    fn m_dot_minus_two_c_is_skew_symmetric(
        robot in body_frame_robot(),
        theta in -10.0..10.0f64,
        theta_dot in -5.0..5.0f64,
    ) {
        let m_dot = mass_matrix_derivative(&robot, theta) * theta_dot;
        let n = m_dot - robot.coriolis_matrix(theta, theta_dot) * 2.0;
        let err = max_abs(&(n + n.transpose()));
        // Finite-difference error (see mass_matrix_derivative) times |θ̇| ≤ 5.
        prop_assert!(err < 1e-8 * mass_scale(&robot), "N + Nᵀ = {}", n + n.transpose());
    }

    /// dT/dt = τᵀ φ̇ − τ_fᵀ φ̇ along the dynamics, where dT/dt = q̇ᵀ M q̈ + ½ θ̇ q̇ᵀ (dM/dθ) q̇.
    #[test]
    fn power_balance_holds(
        robot in body_frame_robot(),
        q in pose(),
        q_dot in velocity(),
        tau in torques(),
    ) {
        let q_ddot = robot.forward_dynamics(&q, &q_dot, &tau);
        let m = robot.mass_matrix(q[2]);
        let inertial = q_dot.dot(&(m * q_ddot));
        let geometric = 0.5 * q_dot[2] * q_dot.dot(&(mass_matrix_derivative(&robot, q[2]) * q_dot));
        let t_dot = inertial + geometric;

        let phi_dot = robot.wheel_speeds_from_global(q[2], &q_dot);
        let input_power = tau.dot(&phi_dot);
        let friction_power = robot.friction_torques(&phi_dot).dot(&phi_dot);
        prop_assert!(friction_power >= 0.0);
        let expected = input_power - friction_power;
        // Each side is a sum of terms of the sizes below; the forward solve loses at most
        // cond(M)·ε relative to them, and cond(M) stays below ~1e6 for these parameters.
        let scale = inertial.abs() + geometric.abs() + input_power.abs() + friction_power;
        prop_assert!(
            (t_dot - expected).abs() <= 1e-8 * (scale + 1e-12),
            "dT/dt = {t_dot}, power = {expected}"
        );
    }

    #[test]
    fn inverse_then_forward_dynamics_returns_the_wanted_acceleration(
        robot in any_robot(),
        q in pose(),
        q_dot in velocity(),
        q_ddot in vector3(10.0),
    ) {
        let tau = robot.inverse_dynamics(&q, &q_dot, &q_ddot);
        let back = robot.forward_dynamics(&q, &q_dot, &tau);
        // The solve is backward stable: error ≲ cond(M) ε times the size of the acceleration
        // terms (q̈ itself, C q̇ / m ≈ |h| θ̇², friction / m). cond(M) ≤ ~1e6 here.
        let m = robot.mass_matrix(q[2]);
        let eig = m.symmetric_eigenvalues();
        let cond = eig.max() / eig.min();
        let scale = q_ddot.norm() + q_dot.norm_squared() + 1.0;
        let err = (back - q_ddot).norm();
        prop_assert!(err < 100.0 * cond * f64::EPSILON * scale, "error {err}, cond {cond}");
        // Minimum norm: all solutions differ by multiples of n (the null space of Jᵀ), so the
        // least-norm one is orthogonal to n.
        let n = null_direction();
        prop_assert!(n.dot(&tau).abs() < 1e-9 * (1.0 + tau.norm()), "nᵀτ = {}", n.dot(&tau));
    }

    #[test]
    fn generalized_force_is_b_transpose_tau_over_r(
        robot in any_robot(),
        theta in -10.0..10.0f64,
        tau in torques(),
    ) {
        let b = robot.input_matrix(theta);
        let expected = b.transpose() * tau / robot.params().wheel_radius;
        let force = robot.generalized_force(theta, &tau);
        prop_assert!((force - expected).norm() < 1e-12 * (1.0 + expected.norm()));
    }

    #[test]
    fn friction_opposes_rotation_and_is_bounded(robot in any_robot(), phi in common::vector4(100.0)) {
        let friction = robot.friction_torques(&phi);
        let p = robot.params();
        let bound = p.wheel_radius * p.friction_coefficient * robot.normal_loads()[0];
        for i in 0..4 {
            prop_assert!(friction[i] * phi[i] >= 0.0, "wheel {i} gains energy");
            prop_assert!(friction[i].abs() <= bound * (1.0 + 1e-15));
            // Odd in φ̇.
            prop_assert_eq!(robot.friction_torques(&-phi)[i], -friction[i]);
        }
    }

    /// The wheel-space inertia gives the kinetic energy back for feasible wheel speeds, and is
    /// positive definite.
    #[test]
    fn wheel_space_inertia_is_the_kinetic_energy_in_wheel_coordinates(
        robot in body_frame_robot(),
        nu in vector3(3.0),
    ) {
        let w = robot.wheel_space_inertia();
        prop_assert!(max_abs(&(w - w.transpose())) < 1e-12 * max_abs(&w));
        prop_assert!(Cholesky::new(w).is_some());
        let phi_dot = robot.wheel_speeds_from_body(&nu);
        let t_wheels = 0.5 * phi_dot.dot(&(w * phi_dot));
        let t_body = robot.kinetic_energy(&Vector3::zeros(), &nu); // θ = 0: q̇ = ν
        prop_assert!((t_wheels - t_body).abs() < 1e-10 * (1.0 + t_body));
        let n = null_direction();
        prop_assert!((w * n - n * robot.params().wheel_inertia).norm() < 1e-10 * max_abs(&w));
    }
}

/// The printed model is not energy-consistent: with τ = 0 and μ = 0, its dT/dt is not zero.
/// This is the inconsistency `docs/model.md` reports; the test fails if the as-printed variant
/// ever silently becomes an energy-consistent one.
#[test]
fn as_printed_model_does_not_conserve_energy() {
    let params = RobotParams {
        friction_coefficient: 0.0,
        variant: ModelVariant::AsPrinted,
        ..RobotParams::paper()
    };
    let robot = Robot::new(params).unwrap();
    let q = Vector3::new(0.0, 0.0, 0.3);
    let q_dot = Vector3::new(0.4, -0.2, 1.0);
    let q_ddot = robot.forward_dynamics(&q, &q_dot, &Vector4::zeros());
    let t_dot = q_dot.dot(&(robot.mass_matrix(q[2]) * q_ddot))
        + 0.5 * q_dot[2] * q_dot.dot(&(mass_matrix_derivative(&robot, q[2]) * q_dot));
    // Closed form: ½ q̇ᵀṀq̇ − q̇ᵀCq̇ = −2 m_r θ̇² sin θ (h2 ẋ + h1 ẏ) for the printed M and C.
    let (h1, h2) = (0.35, 0.25);
    let expected = -2.0 * 8.0 * q_dot[2].powi(2) * q[2].sin() * (h2 * q_dot[0] + h1 * q_dot[1]);
    assert!(
        (t_dot - expected).abs() < 1e-8,
        "dT/dt = {t_dot}, expected {expected}"
    );
    assert!(expected.abs() > 0.1);
}

#[test]
fn nonholonomic_model_at_rest_with_no_torque_stays_at_rest() {
    let robot = Robot::paper();
    let q_ddot = robot.forward_dynamics(
        &Vector3::new(1.0, 2.0, 3.0),
        &Vector3::zeros(),
        &Vector4::zeros(),
    );
    assert_eq!(q_ddot, Vector3::zeros());
}

/// The friction's linearization at rest is what `friction_linearization_rate` reports, and for
/// the paper's parameters it is far from stiff at RK4's 1 ms step.
#[test]
fn friction_linearization_rate_matches_finite_differences() {
    let robot = Robot::paper();
    let q = Vector3::new(0.0, 0.0, 0.7);
    // ∂q̈/∂q̇ at q̇ = 0 by central differences (C q̇ is quadratic in q̇: no contribution at 0).
    // h = 1e-8 keeps |φ̇| ≤ 2e-7 rad/s, so φ̇/ε ≤ 2e-5 and tanh is linear to (φ̇/ε)²/3 ≈ 1e-10
    // relative; the rounding error of the difference is ≈ ε |q̈| / h ≈ 1e-9 relative.
    let h = 1e-8;
    let mut jacobian = Matrix3::zeros();
    for k in 0..3 {
        let mut dq = Vector3::zeros();
        dq[k] = h;
        let column = (robot.forward_dynamics(&q, &dq, &Vector4::zeros())
            - robot.forward_dynamics(&q, &-dq, &Vector4::zeros()))
            / (2.0 * h);
        jacobian.set_column(k, &column);
    }
    let eigenvalues = jacobian.complex_eigenvalues();
    let fastest = eigenvalues.iter().map(|z| z.re).fold(0.0, f64::min);
    let rate = robot.friction_linearization_rate(q[2]);
    assert!(
        (-fastest - rate).abs() < 1e-6 * rate,
        "FD {fastest}, reported {rate}"
    );
    assert!(rate * 1e-3 < 0.05, "h λ = {} at h = 1 ms", rate * 1e-3);
}

proptest! {
    /// `Robot::new` accepts the as-printed variant exactly when its M(θ) is positive definite
    /// for every θ. The worst headings are θ = ±π/4 (where sin 2θ = sgn(h1 h2)); the printed
    /// M there is rebuilt here from equations 13–16.
    #[test]
    fn as_printed_acceptance_is_positive_definiteness(
        // Light wheels and a light platform inertia put about a third of the cases beyond
        // the boundary m I = m_r² (|h1| + |h2|)².
        params in (common::params(ModelVariant::AsPrinted), 1e-5..1e-2f64, 0.01..0.3f64).prop_map(
            |(p, wheel_inertia, platform_inertia)| RobotParams { wheel_inertia, platform_inertia, ..p },
        ),
    ) {
        let r = params.wheel_radius;
        let l = params.half_length + params.half_width;
        let [h1, h2] = params.mass_center_offset;
        let m_r = params.platform_mass;
        let wheel = params.wheel_mass + params.wheel_inertia / (r * r);
        let m = m_r + 4.0 * wheel;
        let i = params.platform_inertia + m_r * (h1 * h1 + h2 * h2) + 4.0 * wheel * l * l;
        let smallest = [std::f64::consts::FRAC_PI_4, -std::f64::consts::FRAC_PI_4]
            .iter()
            .map(|&theta: &f64| {
                let (s, c) = theta.sin_cos();
                let (m13, m23) = (m_r * (h1 * s + h2 * c), m_r * (h1 * c + h2 * s));
                Matrix3::new(m, 0.0, m13, 0.0, m, m23, m13, m23, i).symmetric_eigenvalues().min()
            })
            .fold(f64::INFINITY, f64::min);
        // Near the boundary the eigenvalue and the Schur-complement test may disagree by
        // round-off and by the 1e-10 · I margin; skip that sliver.
        prop_assume!(smallest.abs() > 1e-8 * i);
        prop_assert_eq!(Robot::new(params).is_ok(), smallest > 0.0, "smallest eigenvalue {}", smallest);
    }
}
