//! The inner-loop LQR design: wheel-space model, Riccati solution, V = K, discrete design.

// Test helpers outside #[test] functions unwrap too: a panic there is a failed test.
#![allow(clippy::unwrap_used)]

mod common;

use mecanum_model::{ModelVariant, Robot, null_direction};
use mecanum_sim::{
    Controller, HybridLqr, HybridLqrSettings, LqrDesign, PlantState, SimError,
    wheel_space_design_model,
};
use mecanum_trajectories::{Circle, Trajectory};
use nalgebra::{Matrix4, Vector3, Vector4};

fn q_r() -> (Matrix4<f64>, Matrix4<f64>) {
    let s = HybridLqrSettings::paper();
    (
        Matrix4::from_diagonal(&s.q.into()),
        Matrix4::from_diagonal(&s.r.into()),
    )
}

/// B = W⁻¹ with W = J⁺ᵀ M_b J⁺ + I_w n nᵀ, A = 0; W B = I to round-off (W is well conditioned:
/// eigenvalues 0.09 … 0.12 kg m²).
#[test]
fn design_model_is_the_inverse_wheel_space_inertia() {
    let robot = Robot::paper();
    let (a, b) = wheel_space_design_model(&robot).unwrap();
    assert_eq!(a, Matrix4::zeros());
    let w = robot.wheel_space_inertia();
    assert!((w * b - Matrix4::identity()).norm() < 1e-13);
    assert_eq!(b, b.transpose());
    // Along the null direction n the inertia is exactly the wheels' own I_w (J⁺ n = 0).
    let n = null_direction();
    assert!((n.dot(&(w * n)) - robot.params().wheel_inertia).abs() < 1e-15);
}

/// Without the I_w n nᵀ term the wheel-space model B = J M_b⁻¹ Jᵀ has rank 3: the null
/// direction n is an uncontrollable mode at 0, and the Riccati equation has no stabilizing
/// solution. This is why the design adds the wheels' own inertia along n.
#[test]
fn rigid_wheel_space_model_alone_has_no_stabilizing_design() {
    let robot = Robot::paper();
    let j = robot.jacobian();
    let b_rigid = j * robot.body_mass_matrix().try_inverse().unwrap() * j.transpose();
    assert!((b_rigid * null_direction()).norm() < 1e-12);
    let a = Matrix4::<f64>::zeros();
    let (q, r) = q_r();
    let view =
        |m: &Matrix4<f64>| faer::MatRef::from_column_major_slice(m.as_slice(), 4, 4).to_owned();
    let result = mecanum_lqr::solve_care(
        view(&a).as_ref(),
        view(&b_rigid).as_ref(),
        view(&q).as_ref(),
        view(&r).as_ref(),
    );
    match result {
        Err(e) => println!("rigid model: {e}"),
        Ok(sol) => panic!(
            "expected no stabilizing solution, got eigenvalues {:?}",
            sol.closed_loop_eigenvalues
        ),
    }
    // With the wheels' inertia along n, the same weights give a stabilizing design.
    let (_, b) = wheel_space_design_model(&robot).unwrap();
    assert!(
        mecanum_lqr::solve_care(
            view(&a).as_ref(),
            view(&b).as_ref(),
            view(&q).as_ref(),
            view(&r).as_ref()
        )
        .is_ok()
    );
    // And on the range of J the two models agree: B = J M_b⁻¹ Jᵀ + n nᵀ / I_w.
    let n = null_direction();
    let closed_form = b_rigid + n * n.transpose() / robot.params().wheel_inertia;
    assert!((b - closed_form).norm() < 1e-12 * b.norm());
}

/// For rigid motions (φ̇ = J ν) ½ φ̇ᵀ W φ̇ is the kinetic energy ½ νᵀ M_b ν of the derived model:
/// the design model's inertia is the plant's, linearized at rest.
#[test]
fn wheel_space_inertia_gives_the_kinetic_energy() {
    let robot = Robot::paper();
    let w = robot.wheel_space_inertia();
    for (theta, q_dot) in [
        (0.0, Vector3::new(0.4, 0.0, 0.0)),
        (1.0, Vector3::new(-0.2, 0.3, 0.7)),
        (-2.5, Vector3::new(0.0, 0.0, 2.0)),
    ] {
        let phi_dot = robot.wheel_speeds_from_global(theta, &q_dot);
        let t_wheel = 0.5 * phi_dot.dot(&(w * phi_dot));
        let t = robot.kinetic_energy(&Vector3::new(0.0, 0.0, theta), &q_dot);
        assert!((t_wheel - t).abs() < 1e-13 * t, "{t_wheel} {t}");
    }
}

/// K = R⁻¹ Bᵀ P (equation 26), P solves equation 27 with A = 0 (P B R⁻¹ Bᵀ P = Q), the closed
/// loop −BK is stable, and V = K (A = 0) to round-off although computed from equation 28.
#[test]
fn continuous_gains_satisfy_equations_26_to_28() {
    let robot = Robot::paper();
    let controller = HybridLqr::design(&robot, &HybridLqrSettings::paper()).unwrap();
    let (_, b) = wheel_space_design_model(&robot).unwrap();
    let (q, r) = q_r();
    let (k, p, v) = (
        *controller.gain(),
        *controller.riccati_solution(),
        *controller.steady_state_gain(),
    );
    let r_inv = r.try_inverse().unwrap();
    assert!((k - r_inv * b.transpose() * p).norm() < 1e-12 * k.norm());
    let residual = p * b * r_inv * b.transpose() * p - q;
    assert!(residual.norm() < 1e-12 * q.norm(), "{}", residual.norm());
    assert!((v - k).norm() < 1e-13 * k.norm(), "{}", (v - k).norm());
    let eigenvalues = (-b * k).complex_eigenvalues();
    assert!(eigenvalues.iter().all(|l| l.re < 0.0));
    let slowest = eigenvalues
        .iter()
        .map(|l| -l.re)
        .fold(f64::INFINITY, f64::min);
    assert!((slowest - controller.slowest_closed_loop_rate()).abs() < 1e-9 * slowest);
    println!(
        "K = {k:.5}, slowest rate {slowest:.3} 1/s, residual {:e}",
        controller.riccati_residual()
    );
    // The paper's weights make the inner loop a ~14–22 /s loop, much faster than K_p = 5 /s.
    assert!(slowest > 10.0 && slowest < 30.0, "{slowest}");
}

/// The discrete design for period T: A_d = I, B_d = T W⁻¹; V = (C(I − A_d + B_d K)⁻¹B_d)⁻¹ = K.
/// As T → 0 it tends to the continuous design (K depends on Q and R only through the ratio the
/// per-sample cost scales away); the difference is first order in T, measured 8.7e-4 relative
/// at T = 0.1 ms (8.7e-3 at 1 ms, 8.3e-2 at 10 ms); bound 5e-3 at 0.1 ms.
#[test]
fn discrete_design_has_v_equal_k_and_tends_to_the_continuous_one() {
    let robot = Robot::paper();
    let continuous = HybridLqr::design(&robot, &HybridLqrSettings::paper()).unwrap();
    for period in [1e-4, 1e-3, 1e-2] {
        let settings = HybridLqrSettings {
            design: LqrDesign::Discrete { period },
            ..HybridLqrSettings::paper()
        };
        let discrete = HybridLqr::design(&robot, &settings).unwrap();
        let (k, v) = (discrete.gain(), discrete.steady_state_gain());
        assert!(
            (v - k).norm() < 1e-12 * k.norm(),
            "T = {period}: {}",
            (v - k).norm()
        );
        let relative = (k - continuous.gain()).norm() / continuous.gain().norm();
        println!(
            "T = {period}: |K_d − K_c| / |K_c| = {relative:.3e}, slowest rate {:.3}",
            discrete.slowest_closed_loop_rate()
        );
        if period == 1e-4 {
            assert!(relative < 5e-3, "{relative}");
        }
        assert!(discrete.slowest_closed_loop_rate() > 0.0);
    }
}

/// The design uses the derived M_b whatever the variant (the as-printed M(θ) has no body-frame
/// form), so both variants get the same K; only the feed-forward differs.
#[test]
fn both_variants_share_the_wheel_space_design() {
    let derived = HybridLqr::design(
        &common::robot(ModelVariant::Nonholonomic, 0.01),
        &HybridLqrSettings::paper(),
    )
    .unwrap();
    let printed = HybridLqr::design(
        &common::robot(ModelVariant::AsPrinted, 0.01),
        &HybridLqrSettings::paper(),
    )
    .unwrap();
    assert_eq!(derived.gain(), printed.gain());
}

/// The control law term by term: off the reference, τ = −K φ̇ + V J R(θ)(q̇_d + K_p e) + τ_ff.
#[test]
fn torques_follow_the_control_law() {
    let robot = Robot::paper();
    let settings = HybridLqrSettings {
        kinematic_gain: [5.0, 4.0, 3.0],
        feedforward: true,
        ..HybridLqrSettings::paper()
    };
    let mut controller = HybridLqr::design(&robot, &settings).unwrap();
    let reference = Circle::paper().reference(1.3);
    let state = PlantState::new(
        reference.pose + Vector3::new(0.02, -0.01, 0.05 + std::f64::consts::TAU),
        reference.velocity + Vector3::new(0.01, 0.03, -0.1),
    );
    let measured = robot.wheel_speeds_from_global(state.q.z, &state.q_dot);
    let tau = controller.torques(1.3, &state, &measured, &reference);
    // A full extra turn in θ does not count as error (θ error wrapped).
    let e = Vector3::new(-0.02, 0.01, -0.05);
    let kp = Vector3::from(settings.kinematic_gain);
    let phi_ref =
        robot.wheel_speeds_from_global(state.q.z, &(reference.velocity + kp.component_mul(&e)));
    let q_ddot_cmd = reference.acceleration + kp.component_mul(&(reference.velocity - state.q_dot));
    let expected = -controller.gain() * measured
        + controller.steady_state_gain() * phi_ref
        + robot.inverse_dynamics(&state.q, &state.q_dot, &q_ddot_cmd);
    assert!((tau - expected).norm() < 1e-12, "{tau} {expected}");

    let mut without = HybridLqr::design(
        &robot,
        &HybridLqrSettings {
            feedforward: false,
            ..settings
        },
    )
    .unwrap();
    let tau_lqr = without.torques(1.3, &state, &measured, &reference);
    let ff = robot.inverse_dynamics(&state.q, &state.q_dot, &q_ddot_cmd);
    assert!((tau - tau_lqr - ff).norm() < 1e-12);
    // No internal state: the same inputs give the same torques, before and after reset.
    without.reset(&mecanum_sim::RunContext::default());
    assert_eq!(without.torques(1.3, &state, &measured, &reference), tau_lqr);
    let _: Vector4<f64> = tau_lqr;
}

#[test]
fn invalid_weights_are_rejected_and_undetectable_designs_fail() {
    let robot = Robot::paper();
    let mut settings = HybridLqrSettings::paper();
    settings.r[1] = -1.0;
    assert!(matches!(
        HybridLqr::design(&robot, &settings),
        Err(SimError::InvalidSetting { name: "r[1]", .. })
    ));
    // A zero Q entry leaves a direction of the undamped (A = 0) wheel-speed dynamics unweighted:
    // no stabilizing Riccati solution exists, and the lqr crate says so.
    let mut settings = HybridLqrSettings::paper();
    settings.q[0] = 0.0;
    match HybridLqr::design(&robot, &settings) {
        Err(SimError::Design(e)) => println!("q[0] = 0: {e}"),
        other => panic!("expected a design error, got {other:?}"),
    }
}
