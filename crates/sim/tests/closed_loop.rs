//! Closed-loop behaviour of the paper's hybrid controller with the paper's Q and R
//! (equations 35–36), K_p = 5 /s, on the paper's plant (the default nonholonomic model).
//!
//! The measured figures quoted in comments come from `cargo test -p mecanum-sim --release
//! --test closed_loop -- --nocapture` (x86-64, rustc 1.95); bounds leave margins stated per test.

// Test helpers outside #[test] functions unwrap too: a panic there is a failed test.
#![allow(clippy::unwrap_used)]

mod common;

use common::{robot, run_hybrid, start};
use mecanum_model::ModelVariant;
use mecanum_sim::{HybridLqrSettings, LqrDesign, SimulationSettings};
use mecanum_trajectories::{Circle, Lissajous};
use nalgebra::Vector3;

fn max_torque_after(out: &mecanum_sim::SimulationOutput, t0: f64) -> f64 {
    out.log
        .iter()
        .filter(|row| row.t >= t0)
        .map(|row| row.torques.amax())
        .fold(0.0, f64::max)
}

/// With the feed-forward on and the robot started on the circle at the circle's speed, the
/// tracking error stays at round-off: the model and the feed-forward agree exactly, and on the
/// circle with a tangent heading the body-frame motion is steady (constant body velocity,
/// constant torques), so the zero-order hold of the torques is exact, and RK4's truncation error
/// for a rotation at 0.4 rad/s with h = 1 ms is ~(ωh)⁵ ~ 1e-17. What remains is the round-off
/// of ~16 000 steps on an unwrapped heading that grows to 7.9 rad (ulp ≈ 9e-16): measured
/// max |e| after 3 s ≈ (2.6e-15 m, 2.9e-15 m, 1.7e-13 rad). The bound 1e-10 leaves three orders
/// of magnitude for other platforms' libm, and is seven orders below the error without the
/// feed-forward (next test).
#[test]
fn circle_with_feedforward_from_reference_speed_stays_at_round_off() {
    let plant = robot(ModelVariant::Nonholonomic, 0.01);
    let circle = Circle::paper();
    let out = run_hybrid(
        &plant,
        &common::paper_settings(true),
        &circle,
        start(&circle, true),
        &SimulationSettings::paper_circle(),
    );
    let m = &out.metrics;
    println!(
        "feed-forward, at speed: settled {:?}, final {:?}",
        m.settled_max_abs_error, m.final_abs_error
    );
    assert!(m.settled_max_abs_error.iter().all(|e| *e < 1e-10), "{m:?}");
    assert!(m.max_abs_error.iter().all(|e| *e < 1e-10), "{m:?}");
    // The torques are the steady feed-forward torques, well inside the paper's ±1.5 N m
    // (measured −0.344 … 0.352 N m).
    assert!(m.torque_min > -0.5 && m.torque_max < 0.5, "{m:?}");
}

/// Without the feed-forward the LQR can only produce the steady torques τ_ss that the circle
/// needs from a steady error. In the body frame, τ = K (φ̇_ref − φ̇) ≈ K J K_p e_b once
/// q̇ ≈ q̇_d, so e_b ≈ (K_p K J)⁺ τ_ss (least squares: 4 equations, 3 unknowns), ignoring the
/// rotation of e at ω = 0.4 rad/s. Predicted |e_position| = 6.004e-5 m; measured 6.028e-5 m,
/// θ 2.4e-4 rad. (On the paper-lagrangian plant the same run settles at 1.97e-3 m: there the
/// 160 kg of wheel spin inertia wrongly carries linear momentum, so the circle needs a 27 N
/// centripetal force instead of the platform's 1.3 N.) The test checks the level against the
/// prediction within 2 % (measured 0.39 %; the neglected rotation coupling is what the margin
/// is for) and that it stays bounded and steady.
#[test]
fn circle_without_feedforward_settles_at_the_predicted_level() {
    let plant = robot(ModelVariant::Nonholonomic, 0.01);
    let circle = Circle::paper();
    let settings = SimulationSettings::paper_circle();
    let out = run_hybrid(
        &plant,
        &common::paper_settings(false),
        &circle,
        start(&circle, true),
        &settings,
    );
    let m = &out.metrics;
    println!(
        "no feed-forward, at speed: settled {:?}, final {:?}",
        m.settled_max_abs_error, m.final_abs_error
    );

    // Prediction from the last row's state.
    let controller = common::paper_hybrid(&plant, false);
    let last = out.log.last().unwrap();
    let tau_ss = plant.inverse_dynamics(
        &last.reference.pose,
        &last.reference.velocity,
        &last.reference.acceleration,
    );
    let kj = controller.gain() * plant.jacobian() * 5.0;
    let predicted = kj.svd(true, true).solve(&tau_ss, 1e-12).unwrap();
    let predicted_position = predicted.xy().norm();
    let measured_position = last.error.xy().norm();
    println!("predicted |e_xy| {predicted_position:.4e} m, measured {measured_position:.4e} m");
    assert!((measured_position / predicted_position - 1.0).abs() < 0.02);
    // Steady: the settled window's maximum position error is the final level.
    let settled_xy = Vector3::from(m.settled_max_abs_error).xy().amax();
    assert!(settled_xy < 1.1 * measured_position, "{m:?}");
    assert!(m.settled_max_abs_error[2] < 1e-3, "{m:?}");
    assert!(m.torque_min > -0.5 && m.torque_max < 0.5, "{m:?}");
}

/// From rest on the circle (the paper's initial pose, as the paper does not give an initial
/// velocity) the wheel speeds must jump from 0 to ≈ 8 rad/s: the first sample commands
/// τ(0) = V φ̇_ref(0) + τ_ff(0), ≈ 29 N m on one wheel, and the largest torque of the run is that
/// first one. Within 0.5 s the transient is over and the torques are back inside the paper's
/// ±1.5 N m; after 3 s the errors have decayed to 1e-8 (measured settled max ≈ 1.1e-8 m) and
/// keep decaying to round-off at the end of the lap.
#[test]
fn circle_from_rest_torques_are_bounded_and_errors_settle() {
    let plant = robot(ModelVariant::Nonholonomic, 0.01);
    let circle = Circle::paper();
    let out = run_hybrid(
        &plant,
        &common::paper_settings(true),
        &circle,
        start(&circle, false),
        &SimulationSettings::paper_circle(),
    );
    let m = &out.metrics;
    let first = out.log[0].torques.amax();
    println!(
        "from rest: first torque {first:.3} N m, run max {:.3}, after 0.5 s {:.3}, settled {:?}, final {:?}",
        m.torque_max.max(-m.torque_min),
        max_torque_after(&out, 0.5),
        m.settled_max_abs_error,
        m.final_abs_error
    );
    assert_eq!(m.torque_max.max(-m.torque_min), first);
    assert!(first < 30.0, "{first}");
    assert!(max_torque_after(&out, 0.5) < 1.5);
    assert!(m.settled_max_abs_error.iter().all(|e| *e < 1e-7), "{m:?}");
    assert!(m.final_abs_error.iter().all(|e| *e < 1e-10), "{m:?}");
}

/// The same start from rest without feed-forward settles at the level of the at-speed run
/// (measured 6.03e-5 m on x and y, 2.4e-4 rad; bound 1.5e-4 m, 2.5 times the level, and far
/// below the 1.97e-3 m the paper-lagrangian plant settles at).
#[test]
fn circle_from_rest_without_feedforward_settles() {
    let plant = robot(ModelVariant::Nonholonomic, 0.01);
    let circle = Circle::paper();
    let out = run_hybrid(
        &plant,
        &common::paper_settings(false),
        &circle,
        start(&circle, false),
        &SimulationSettings::paper_circle(),
    );
    let m = &out.metrics;
    println!(
        "from rest, no feed-forward: max {:?} settled {:?}",
        m.max_abs_error, m.settled_max_abs_error
    );
    assert!(
        m.settled_max_abs_error[..2].iter().all(|e| *e < 1.5e-4),
        "{m:?}"
    );
    assert!(m.settled_max_abs_error[2] < 1e-3, "{m:?}");
    assert!(m.max_abs_error.iter().all(|e| *e < 0.05), "{m:?}");
}

/// The paper's figure-eight (equations 39–40) from rest with the feed-forward: the errors settle.
/// Unlike the circle, the body-frame motion is not steady, so the zero-order hold of the torques
/// leaves an O(h) residual error (next test); measured max |e| after 5 s ≈ (1.5e-6 m, 6.2e-7 m,
/// 1.6e-5 rad), from a transient of (8e-3 m, 1.4e-2 m, 2.5e-3 rad). Bound 1e-4 on every axis;
/// the torques are back inside ±1.5 N m (measured 0.53 N m) half a second after the start.
#[test]
fn figure_eight_settles() {
    let plant = robot(ModelVariant::Nonholonomic, 0.01);
    let figure_eight = Lissajous::paper_infinity();
    let settings = SimulationSettings {
        duration: 10.0 * std::f64::consts::PI,
        settling_time: 5.0,
        ..SimulationSettings::paper_circle()
    };
    let out = run_hybrid(
        &plant,
        &common::paper_settings(true),
        &figure_eight,
        start(&figure_eight, false),
        &settings,
    );
    let m = &out.metrics;
    println!(
        "figure eight: max {:?} settled {:?} final {:?} torque [{}, {}]",
        m.max_abs_error, m.settled_max_abs_error, m.final_abs_error, m.torque_min, m.torque_max
    );
    assert!(m.settled_max_abs_error.iter().all(|e| *e < 1e-4), "{m:?}");
    assert!(max_torque_after(&out, 0.5) < 1.5);
}

/// The residual figure-eight error is the zero-order hold's: halving h halves it (first order),
/// so it vanishes in the continuous-time limit where model and feed-forward agree exactly.
#[test]
fn figure_eight_residual_error_is_first_order_in_the_step() {
    let plant = robot(ModelVariant::Nonholonomic, 0.01);
    let figure_eight = Lissajous::paper_infinity();
    let level = |step: f64| {
        let settings = SimulationSettings {
            duration: 10.0,
            step,
            settling_time: 3.0,
            ..SimulationSettings::paper_circle()
        };
        let out = run_hybrid(
            &plant,
            &common::paper_settings(true),
            &figure_eight,
            start(&figure_eight, true),
            &settings,
        );
        Vector3::from(out.metrics.settled_max_abs_error).amax()
    };
    let (coarse, fine) = (level(2e-3), level(1e-3));
    println!(
        "figure eight residual: h = 2 ms {coarse:.3e}, h = 1 ms {fine:.3e}, ratio {:.3}",
        coarse / fine
    );
    assert!((1.8..2.2).contains(&(coarse / fine)), "{coarse} {fine}");
}

/// A discrete design for a 10 ms sample period, run with that period (zero-order hold over ten
/// 1 ms RK4 steps), tracks the circle from rest as well as the continuous design does.
#[test]
fn discrete_design_with_sampled_controller_settles() {
    let plant = robot(ModelVariant::Nonholonomic, 0.01);
    let circle = Circle::paper();
    let controller = HybridLqrSettings {
        design: LqrDesign::Discrete { period: 0.01 },
        ..common::paper_settings(true)
    };
    let settings = SimulationSettings {
        control_period: Some(0.01),
        ..SimulationSettings::paper_circle()
    };
    let out = run_hybrid(
        &plant,
        &controller,
        &circle,
        start(&circle, false),
        &settings,
    );
    let m = &out.metrics;
    println!("discrete 10 ms: settled {:?}", m.settled_max_abs_error);
    assert!(m.settled_max_abs_error.iter().all(|e| *e < 1e-7), "{m:?}");
}

/// The as-printed plant with a controller designed on it (feed-forward from the as-printed
/// inverse dynamics) still tracks the circle; its M(θ) is not rotation-invariant, so the body
/// torques vary along the circle and the zero-order hold leaves a small error (measured
/// ≈ 1e-7).
#[test]
fn as_printed_plant_is_tracked_too() {
    let plant = robot(ModelVariant::AsPrinted, 0.01);
    let circle = Circle::paper();
    let out = run_hybrid(
        &plant,
        &common::paper_settings(true),
        &circle,
        start(&circle, true),
        &SimulationSettings::paper_circle(),
    );
    let m = &out.metrics;
    println!("as printed: settled {:?}", m.settled_max_abs_error);
    assert!(m.settled_max_abs_error.iter().all(|e| *e < 1e-5), "{m:?}");
}

/// Model mismatch: the controller is designed (K, V and feed-forward) on the paper's robot, the
/// plant carries 25 % more platform mass and twice the friction. The feed-forward then
/// under-compensates, and the feedback must supply the missing part of the steady torques from a
/// steady error: the extra platform mass's centripetal force Δm_r v²/R = 2 · 0.16 = 0.32 N (the
/// same in every model, since it is the platform's) and the doubled friction. Measured settled
/// max 7.6e-5 m (x, y) and 5.6e-5 rad; bound 2e-4, a factor 2.6 of margin. (On this plant
/// that is of the order of the no-feed-forward level, 6e-5 m: the steady forces left to the
/// feedback are of the same size in both runs.)
#[test]
fn mismatched_plant_is_still_tracked() {
    let design = mecanum_model::Robot::paper();
    let plant = mecanum_model::Robot::new(mecanum_model::RobotParams {
        platform_mass: 10.0,
        friction_coefficient: 0.02,
        ..mecanum_model::RobotParams::paper()
    })
    .unwrap();
    let circle = Circle::paper();
    let mut controller = common::paper_hybrid(&design, true);
    let out = mecanum_sim::simulate(
        &plant,
        &mut controller,
        &circle,
        start(&circle, false),
        &SimulationSettings::paper_circle(),
        mecanum_sim::Recording::MetricsOnly,
    )
    .unwrap();
    let m = &out.metrics;
    println!("mismatch: settled {:?}", m.settled_max_abs_error);
    assert!(m.settled_max_abs_error.iter().all(|e| *e < 2e-4), "{m:?}");
}
