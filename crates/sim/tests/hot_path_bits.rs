//! The simulator's hot path (the written-out body-frame dynamics, sin θ and cos θ shared between
//! the wheel-speed measurement, the controller and the first RK4 stage, the sample counter, the
//! fast divergence checks) against the generic path it replaced, bit for bit over a lap of the
//! paper's circle: the generic `rk4_step` on the matrix form of the forward dynamics
//! (R(θ)ᵀ M_b⁻¹ (Jᵀ (τ − τ_f(J R(θ) q̇)) − c(R(θ) q̇)) + θ̇ (−ẏ, ẋ, 0), as nalgebra evaluates it),
//! the controller asked through `Controller::torques`, with and without feed-forward; and the
//! control step the simulator evaluates inline (`Controller::as_control_step`) against the
//! same controller called through the trait.

// Test helpers outside #[test] functions unwrap too: a panic there is a failed test.
#![allow(clippy::unwrap_used)]

mod common;

use mecanum_model::{Robot, rotation};
use mecanum_sim::{
    Controller, HybridLqr, PlantState, Recording, SimulationSettings, pose_error, rk4_step,
    simulate,
};
use mecanum_trajectories::{Circle, Trajectory};
use nalgebra::{Vector3, Vector4};

/// The forward dynamics as matrix expressions (the code before the hot path was written out).
fn forward_dynamics_matrix(
    robot: &Robot,
    q: &Vector3<f64>,
    q_dot: &Vector3<f64>,
    tau: &Vector4<f64>,
) -> Vector3<f64> {
    let r = rotation(q[2]);
    let nu = r * q_dot;
    let j = robot.jacobian();
    let m_inv = robot.body_mass_matrix().cholesky().unwrap().inverse();
    let net = tau - robot.friction_torques(&(j * nu));
    let nu_dot = m_inv * (j.transpose() * net - robot.body_velocity_terms(&nu));
    let omega = q_dot[2];
    r.transpose() * nu_dot + Vector3::new(-omega * q_dot[1], omega * q_dot[0], 0.0)
}

fn bits<const D: usize>(v: &nalgebra::SVector<f64, D>) -> [u64; D] {
    std::array::from_fn(|i| v[i].to_bits())
}

fn lap_matches_generic_path(feedforward: bool) {
    let robot = Robot::paper();
    let circle = Circle::paper();
    let settings = SimulationSettings::paper_circle();
    let mut controller = common::paper_hybrid(&robot, feedforward);
    let start = PlantState::at_rest(circle.reference(0.0).pose);
    let out = simulate(
        &robot,
        &mut controller,
        &circle,
        start,
        &settings,
        Recording::FullLog,
    )
    .unwrap();
    assert_eq!(out.log.len(), 15_709);

    // The generic loop (the paper's settings: a control instant at every step, no limit).
    let steps = out.log.len() - 1;
    let h = settings.step;
    let mut state = start;
    for (k, row) in out.log.iter().enumerate() {
        let t = if k == steps {
            settings.duration
        } else {
            k as f64 * h
        };
        let reference = circle.reference(t);
        let wheel_speeds = robot.wheel_speeds_from_global(state.q.z, &state.q_dot);
        let torques = controller.torques(t, &state, &wheel_speeds, &reference);
        let error = pose_error(&reference.pose, &state.q);
        assert_eq!(row.t.to_bits(), t.to_bits(), "t at row {k}");
        assert_eq!(bits(&row.state.q), bits(&state.q), "q at row {k}");
        assert_eq!(
            bits(&row.state.q_dot),
            bits(&state.q_dot),
            "q_dot at row {k}"
        );
        assert_eq!(
            bits(&row.wheel_speeds),
            bits(&wheel_speeds),
            "wheel speeds at row {k}"
        );
        assert_eq!(bits(&row.torques), bits(&torques), "torques at row {k}");
        assert_eq!(bits(&row.error), bits(&error), "error at row {k}");
        if k == steps {
            break;
        }
        let step = if k + 1 == steps {
            settings.duration - k as f64 * h
        } else {
            h
        };
        state = rk4_step(
            |_t, y: &PlantState| {
                PlantState::new(
                    y.q_dot,
                    forward_dynamics_matrix(&robot, &y.q, &y.q_dot, &torques),
                )
            },
            t,
            &state,
            step,
        );
    }
}

#[test]
fn paper_lap_without_feedforward_is_bit_for_bit_the_generic_path() {
    lap_matches_generic_path(false);
}

#[test]
fn paper_lap_with_feedforward_is_bit_for_bit_the_generic_path() {
    lap_matches_generic_path(true);
}

#[test]
fn controller_with_heading_is_bit_for_bit_torques() {
    let robot = Robot::paper();
    let circle = Circle::paper();
    for feedforward in [false, true] {
        let mut controller = common::paper_hybrid(&robot, feedforward);
        for i in 0..200 {
            let t = 0.37 * i as f64;
            let reference = circle.reference(t);
            let state = PlantState::new(
                reference.pose + Vector3::new(0.01, -0.02, 0.3 * (i as f64).sin()),
                reference.velocity * 0.9,
            );
            let heading = state.q.z.sin_cos();
            let w = robot.wheel_speeds_from_global(state.q.z, &state.q_dot);
            let a = controller.torques(t, &state, &w, &reference);
            let b = controller.torques_with_heading(t, &state, heading, &w, &reference);
            assert_eq!(bits(&a), bits(&b));
        }
    }
}

/// A controller that forwards the torques of a `HybridLqr` through the trait only (it does not
/// forward `as_control_step`), so the simulator must call it.
struct Forwarding(HybridLqr);

impl Controller for Forwarding {
    fn torques(
        &mut self,
        t: f64,
        state: &PlantState,
        wheel_speeds: &Vector4<f64>,
        reference: &mecanum_trajectories::Reference,
    ) -> Vector4<f64> {
        self.0.torques(t, state, wheel_speeds, reference)
    }
    fn reset(&mut self, run: &mecanum_sim::RunContext) {
        self.0.reset(run);
    }

    fn design_sample_period(&self) -> Option<f64> {
        self.0.design_sample_period()
    }
}

#[test]
fn inline_control_step_is_bit_for_bit_the_call_through_the_trait() {
    let robot = Robot::paper();
    let circle = Circle::paper();
    let settings = SimulationSettings::paper_circle();
    let start = PlantState::at_rest(circle.reference(0.0).pose);
    for feedforward in [false, true] {
        let mut inline = common::paper_hybrid(&robot, feedforward);
        assert!(inline.as_control_step().is_some());
        let mut called = Forwarding(inline.clone());
        assert!(called.as_control_step().is_none());
        let run = |controller: &mut dyn Controller| {
            simulate(
                &robot,
                controller,
                &circle,
                start,
                &settings,
                Recording::FullLog,
            )
            .unwrap()
            .log
        };
        let (a, b) = (run(&mut inline), run(&mut called));
        assert_eq!(a.len(), b.len());
        for (k, (a, b)) in a.iter().zip(&b).enumerate() {
            assert_eq!(bits(&a.state.q), bits(&b.state.q), "q at row {k}");
            assert_eq!(
                bits(&a.state.q_dot),
                bits(&b.state.q_dot),
                "q_dot at row {k}"
            );
            assert_eq!(bits(&a.torques), bits(&b.torques), "torques at row {k}");
        }
    }
}
