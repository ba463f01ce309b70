//! `max_wheel_speed` in the closed loop: a line at (2, 1) m/s with
//! a fixed heading needs 60 rad/s on two wheels of the paper's robot; with a 26 rad/s limit
//! and `desaturate = "scale"` the wheels stay within it and the robot keeps the direction of
//! travel, with `clamp` the direction bends.
#![allow(clippy::unwrap_used)]

use mecanum_model::Robot;
use mecanum_sim::{
    ActuatorLimits, Desaturate, HybridLqr, HybridLqrSettings, PlantState, Recording,
    SimulationOutput, SimulationSettings, simulate,
};
use mecanum_trajectories::{Heading, Line, Trajectory};

const MAX_WHEEL_SPEED: f64 = 26.0;

/// Two seconds of the line from rest on it, under the paper's controller and the limit.
fn line_run(desaturate: Desaturate) -> SimulationOutput {
    let plant = Robot::paper();
    let line = Line::new([0.0, 0.0], [2.0, 1.0], Heading::Fixed(0.0)).unwrap();
    let mut controller = HybridLqr::design(&plant, &HybridLqrSettings::paper()).unwrap();
    let settings = SimulationSettings {
        duration: 2.0,
        settling_time: 1.0,
        actuator: Some(ActuatorLimits {
            // Far above the paper controller's torques here: only the speed limit acts.
            max_torque: Some(1e3),
            torque_speed: None,
            desaturate,
            max_wheel_speed: Some(MAX_WHEEL_SPEED),
        }),
        ..SimulationSettings::paper_circle()
    };
    let start = PlantState::at_rest(line.reference(0.0).pose);
    simulate(
        &plant,
        &mut controller,
        &line,
        start,
        &settings,
        Recording::FullLog,
    )
    .unwrap()
}

/// The direction of travel atan2(ẏ, ẋ) of each row from 1 s on, degrees.
fn directions_after_one_second(out: &SimulationOutput) -> Vec<f64> {
    out.log
        .iter()
        .filter(|row| row.t >= 1.0)
        .map(|row| row.state.q_dot.y.atan2(row.state.q_dot.x).to_degrees())
        .collect()
}

/// The fastest plant wheel speed |φ̇_i| over the run, rad/s.
fn fastest_wheel(out: &SimulationOutput) -> f64 {
    out.log
        .iter()
        .map(|row| row.wheel_speeds.amax())
        .fold(0.0, f64::max)
}

/// atan2(1, 2), the direction of the line, degrees.
fn line_direction() -> f64 {
    1.0f64.atan2(2.0).to_degrees()
}

#[test]
fn scale_keeps_the_wheels_within_the_limit_and_the_direction_of_travel() {
    let out = line_run(Desaturate::Scale);
    // The plant's wheels, not only the commands: 25.995 rad/s measured. The tolerance, 0.1 %
    // (0.026 rad/s), is for the speed wall, which cannot be exact: torque is held over a 1 ms
    // sample, and the platform couples the wheels (one wheel's torque accelerates the others).
    let fastest = fastest_wheel(&out);
    assert!(fastest <= MAX_WHEEL_SPEED * (1.0 + 1e-3), "{fastest} rad/s");
    // The scaled command has the line's direction: measured within 0.06 degrees from 1 s on.
    let worst = directions_after_one_second(&out)
        .iter()
        .map(|d| (d - line_direction()).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.5, "{worst} degrees off atan2(1, 2)");
    // The limit is what holds the robot back: slower than the line, the error grows.
    assert!(out.metrics.final_abs_error[0] > 1.0, "{:?}", out.metrics);
}

#[test]
fn clamp_bends_the_direction_of_travel() {
    let out = line_run(Desaturate::Clamp);
    // Clipping the two fast wheels (60 -> 26 rad/s) and not the slow ones (20 rad/s) gives
    // wheel speeds (20, 26, 26, 20), a body velocity (1.15, 0.15) m/s: 7.4 degrees instead of
    // 26.6. Measured from 1 s on: 7.5-7.7 degrees, 19 degrees of bend; asserted: over 15.
    let directions = directions_after_one_second(&out);
    for d in &directions {
        let bend = line_direction() - d;
        assert!(bend > 15.0 && bend < 22.0, "{d} degrees");
    }
    // Unscaled, the clipped wheels sit at the limit while the platform, driven by the others,
    // pushes them a little past it: 26.13 rad/s measured (0.5 %); asserted within 1 %.
    let fastest = fastest_wheel(&out);
    assert!(fastest <= MAX_WHEEL_SPEED * 1.01, "{fastest} rad/s");
}

/// The controllers of this crate take the run's wheel-speed limit from `reset` (the one call a
/// run makes before its first step), and a later run without a limit clears it: the designed
/// controller and the same step from stored gains see the same limit.
#[test]
fn each_run_gives_the_controllers_its_own_limit() {
    use mecanum_sim::{Controller, FixedGainLqr, Gains};
    let plant = Robot::paper();
    let settings = HybridLqrSettings::paper();
    let mut designed = HybridLqr::design(&plant, &settings).unwrap();
    let mut stored = FixedGainLqr::from_gains(&Gains::of(&plant, &designed)).unwrap();
    let line = Line::new([0.0, 0.0], [2.0, 1.0], Heading::Fixed(0.0)).unwrap();
    let limited = SimulationSettings {
        duration: 0.01,
        settling_time: 0.0,
        actuator: Some(ActuatorLimits {
            max_torque: Some(1e3),
            torque_speed: None,
            desaturate: Desaturate::Scale,
            max_wheel_speed: Some(MAX_WHEEL_SPEED),
        }),
        ..SimulationSettings::paper_circle()
    };
    let unlimited = SimulationSettings {
        actuator: None,
        ..limited
    };
    let start = PlantState::at_rest(line.reference(0.0).pose);
    let limit_of = |c: &dyn Controller| c.as_control_step().unwrap().wheel_speed_limit();
    for controller in [&mut designed as &mut dyn Controller, &mut stored] {
        assert_eq!(limit_of(controller), None);
        simulate(
            &plant,
            controller,
            &line,
            start,
            &limited,
            Recording::MetricsOnly,
        )
        .unwrap();
        assert_eq!(
            limit_of(controller),
            limited.run_context().wheel_speed_limit
        );
        assert_eq!(
            limit_of(controller).map(|l| (l.max_speed, l.desaturate)),
            Some((MAX_WHEEL_SPEED, Desaturate::Scale))
        );
        simulate(
            &plant,
            controller,
            &line,
            start,
            &unlimited,
            Recording::MetricsOnly,
        )
        .unwrap();
        assert_eq!(limit_of(controller), None);
    }
}

/// The line's own reference needs 60 rad/s: every sample's command is beyond the 26 rad/s
/// limit, so the metric counts every step, under RK4 (held commands) and Dormand–Prince (every
/// row), with either desaturation rule; with the limit far above the line's speeds it counts
/// none; a controller the simulator sees only through the trait reports `None`.
#[test]
fn desaturated_steps_are_counted_under_both_integrators() {
    use mecanum_sim::{DormandPrinceSettings, Integrator, OpenLoop};
    for desaturate in [Desaturate::Clamp, Desaturate::Scale] {
        let out = line_run(desaturate);
        assert_eq!(
            out.metrics.wheel_speed_desaturated_steps,
            Some(out.metrics.steps)
        );
        assert_eq!(out.metrics.wheel_speed_desaturated_fraction(), Some(1.0));
    }
    let plant = Robot::paper();
    let line = Line::new([0.0, 0.0], [2.0, 1.0], Heading::Fixed(0.0)).unwrap();
    let start = PlantState::at_rest(line.reference(0.0).pose);
    let limited = |max_wheel_speed: f64, integrator: Integrator| SimulationSettings {
        duration: 2.0,
        settling_time: 1.0,
        integrator,
        actuator: Some(ActuatorLimits {
            max_torque: Some(1e3),
            torque_speed: None,
            desaturate: Desaturate::Scale,
            max_wheel_speed: Some(max_wheel_speed),
        }),
        ..SimulationSettings::paper_circle()
    };
    let dp = Integrator::DormandPrince(DormandPrinceSettings::ode45());
    for (max_wheel_speed, integrator, all) in [
        (MAX_WHEEL_SPEED, dp, true),
        (1e3, dp, false),
        (1e3, Integrator::Rk4, false),
    ] {
        let mut controller = HybridLqr::design(&plant, &HybridLqrSettings::paper()).unwrap();
        let out = simulate(
            &plant,
            &mut controller,
            &line,
            start,
            &limited(max_wheel_speed, integrator),
            Recording::MetricsOnly,
        )
        .unwrap();
        let expected = if all { out.metrics.steps } else { 0 };
        assert!(out.metrics.steps > 10);
        assert_eq!(out.metrics.wheel_speed_desaturated_steps, Some(expected));
    }
    let out = simulate(
        &plant,
        &mut OpenLoop::zero(),
        &line,
        start,
        &limited(MAX_WHEEL_SPEED, Integrator::Rk4),
        Recording::MetricsOnly,
    )
    .unwrap();
    assert_eq!(out.metrics.wheel_speed_desaturated_steps, None);
}
