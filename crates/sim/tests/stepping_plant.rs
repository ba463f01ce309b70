//! `Plant`, the plant a user's own loop steps: the same bits as `simulate`'s RK4 path, a
//! closed-form manoeuvre, and its refusals.

#![allow(clippy::unwrap_used)]

mod common;

use common::{LAP, paper_settings};
use mecanum_model::{ModelVariant, Robot, RobotParams};
use mecanum_sim::{
    ActuatorLimits, Controller, Desaturate, FixedGainLqr, Gains, Plant, PlantState, Recording,
    SimError, SimulationSettings, TorqueSpeedLine, simulate,
};
use mecanum_trajectories::{Circle, Trajectory};
use nalgebra::{Vector3, Vector4};

/// Limits that bind on the paper's circle: a torque-speed line, scaling desaturation and a
/// wheel-speed wall, so that every branch of the limits is on the compared path.
fn binding_limits() -> ActuatorLimits {
    ActuatorLimits {
        max_torque: Some(1.2),
        torque_speed: Some(TorqueSpeedLine {
            stall_torque: 1.5,
            free_speed: 40.0,
        }),
        desaturate: Desaturate::Scale,
        max_wheel_speed: Some(12.0),
    }
}

/// The paper's circle lap in a user's loop (the controller sampled every `period_steps` RK4
/// steps, its torques limited once per sample and held) against `simulate` on the same
/// settings: every state and every applied torque equal bit for bit.
fn user_loop_equals_simulate(period_steps: usize) {
    let robot = Robot::paper();
    let gains = Gains::design(&robot, &paper_settings(true)).unwrap();
    let circle = Circle::paper();
    let start = PlantState::at_rest(circle.reference(0.0).pose);
    let step = 1e-3;
    let settings = SimulationSettings {
        duration: LAP,
        step,
        control_period: Some(period_steps as f64 * step),
        actuator: Some(binding_limits()),
        ..SimulationSettings::paper_circle()
    };

    let mut controller = FixedGainLqr::from_gains(&gains).unwrap();
    let simulated = simulate(
        &robot,
        &mut controller,
        &circle,
        start,
        &settings,
        Recording::FullLog,
    )
    .unwrap();
    assert!(
        simulated.metrics.saturated_steps.iter().any(|n| *n > 0),
        "the limits must bind for the comparison to cover them"
    );

    let mut controller = FixedGainLqr::from_gains(&gains).unwrap();
    controller.reset(&settings.run_context());
    let mut plant = Plant::new(robot, start)
        .unwrap()
        .with_actuator_limits(binding_limits())
        .unwrap();
    let steps = simulated.log.len() - 1;
    let mut applied = plant.apply_limits(&Vector4::zeros());
    for (k, row) in simulated.log.iter().enumerate() {
        assert_eq!(plant.state(), &row.state, "state at row {k}");
        if k % period_steps == 0 {
            // simulate's time grid: k h, and exactly the duration at the last row.
            let t = if k == steps {
                settings.duration
            } else {
                k as f64 * step
            };
            let reference = circle.reference(t);
            let commanded = controller.torques(t, plant.state(), &plant.wheel_speeds(), &reference);
            applied = plant.apply_limits(&commanded);
        }
        assert_eq!(applied.torques(), &row.torques, "torques at row {k}");
        if k == steps {
            break;
        }
        // The last step ends exactly at the duration, as simulate's time grid does.
        let dt = if k + 1 == steps {
            settings.duration - k as f64 * step
        } else {
            step
        };
        plant.step_held(&applied, dt).unwrap();
    }
    assert_eq!(plant.steps(), steps);
}

#[test]
fn a_user_loop_sampled_every_step_is_simulate_bit_for_bit() {
    user_loop_equals_simulate(1);
}

#[test]
fn a_user_loop_holding_torques_for_ten_steps_is_simulate_bit_for_bit() {
    user_loop_equals_simulate(10);
}

/// Equal torques τ on the four wheels of a robot without friction and with its mass centre at
/// C, from rest at θ = 0: pure forward translation at the constant acceleration
/// a = 4 τ / (r m), m = m_r + 4 m_w + 4 I_w / r² (the wheels' spin adds 4 I_w / r² of
/// translational inertia), so x = a t² / 2 and every wheel angle is x / r. RK4 integrates a
/// quadratic exactly: what remains is rounding, ~1e-16 per step relative over 2000 steps.
#[test]
fn equal_wheel_torques_give_the_closed_form_uniform_acceleration() {
    let params = RobotParams {
        variant: ModelVariant::Nonholonomic,
        friction_coefficient: 0.0,
        mass_center_offset: [0.0, 0.0],
        wheel_mass: 0.3,
        ..RobotParams::paper()
    };
    let robot = Robot::new(params).unwrap();
    let tau = 0.4;
    let dt = 1e-3;
    let mut plant = Plant::new(robot, PlantState::at_rest(Vector3::zeros())).unwrap();
    for _ in 0..2000 {
        plant.step(&Vector4::repeat(tau), dt).unwrap();
    }
    let r = params.wheel_radius;
    let m = params.platform_mass + 4.0 * params.wheel_mass + 4.0 * params.wheel_inertia / (r * r);
    let a = 4.0 * tau / (r * m);
    let t = plant.time();
    assert!((t - 2.0).abs() < 1e-12);
    let x = 0.5 * a * t * t;
    let state = plant.state();
    let relative = |value: f64, expected: f64| (value - expected).abs() / expected.abs();
    assert!(relative(state.q.x, x) < 1e-12, "x {} vs {x}", state.q.x);
    assert!(relative(state.q_dot.x, a * t) < 1e-12);
    assert!(state.q.y.abs() < 1e-15 && state.q.z.abs() < 1e-15);
    for (wheel, angle) in state.phi.iter().enumerate() {
        assert!(relative(*angle, x / r) < 1e-12, "phi_{} {angle}", wheel + 1);
    }
}

#[test]
fn the_limits_are_applied_at_the_present_wheel_speeds() {
    let limits = binding_limits();
    let moving = PlantState::new(Vector3::zeros(), Vector3::new(0.3, 0.0, 0.0));
    let plant = Plant::new(Robot::paper(), moving)
        .unwrap()
        .with_actuator_limits(limits)
        .unwrap();
    let command = Vector4::new(3.0, -0.1, 0.5, 2.0);
    let applied = plant.apply_limits(&command);
    let (expected, saturated) = limits.apply_with_saturation(&command, &plant.wheel_speeds());
    assert_eq!(applied.torques(), &expected);
    assert_eq!(applied.saturated(), saturated);
    assert!(saturated.iter().any(|s| *s));
    // Without limits the command passes unchanged.
    let free = Plant::new(Robot::paper(), moving).unwrap();
    assert_eq!(free.apply_limits(&command).torques(), &command);
    assert_eq!(free.apply_limits(&command).saturated(), [false; 4]);
}

#[test]
fn bad_steps_are_refused_by_name_and_leave_the_state() {
    let mut plant = Plant::new(Robot::paper(), PlantState::at_rest(Vector3::zeros())).unwrap();
    let before = *plant.state();
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let err = plant.step(&Vector4::zeros(), dt).unwrap_err();
        assert!(
            matches!(err, SimError::InvalidSetting { name: "dt", .. }),
            "{dt}: {err}"
        );
    }
    let err = plant
        .step(&Vector4::new(0.0, f64::NAN, 0.0, 0.0), 1e-3)
        .unwrap_err();
    assert!(matches!(
        err,
        SimError::InvalidSetting {
            name: "torques",
            ..
        }
    ));
    assert_eq!(plant.state(), &before);
    assert_eq!(plant.steps(), 0);

    let not_finite = PlantState::new(Vector3::new(0.0, f64::NAN, 0.0), Vector3::zeros());
    let err = Plant::new(Robot::paper(), not_finite).unwrap_err();
    assert!(matches!(
        err,
        SimError::InvalidSetting {
            name: "initial.y",
            ..
        }
    ));
    assert!(plant.set_state(not_finite).is_err());
    let bad_limits = ActuatorLimits::clamp(-1.0);
    assert!(plant.clone().with_actuator_limits(bad_limits).is_err());
}

#[test]
fn a_diverging_plant_is_reported_at_its_step_and_time() {
    let mut plant = Plant::new(Robot::paper(), PlantState::at_rest(Vector3::zeros())).unwrap();
    let huge = Vector4::new(1e300, -1e300, 1e300, -1e300);
    let mut outcome = Ok(());
    for _ in 0..10 {
        outcome = plant.step(&huge, 1e-3).map(|_| ());
        if outcome.is_err() {
            break;
        }
    }
    match outcome {
        Err(SimError::Diverged { step, time, .. }) => {
            assert_eq!(step, plant.steps());
            assert!((time - plant.time()).abs() < 1e-15);
        }
        other => panic!("expected a divergence, got {other:?}"),
    }
}

#[test]
fn set_state_restarts_the_count() {
    let mut plant = Plant::new(Robot::paper(), PlantState::at_rest(Vector3::zeros())).unwrap();
    plant.step(&Vector4::repeat(0.1), 1e-3).unwrap();
    let state = PlantState::at_rest(Vector3::new(1.0, 2.0, 0.5));
    plant.set_state(state).unwrap();
    assert_eq!(plant.state(), &state);
    assert_eq!((plant.steps(), plant.time()), (0, 0.0));
    assert_eq!(plant.wheel_speeds(), Vector4::zeros());
}
