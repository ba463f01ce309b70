//! The batched engine against the scalar simulator, bit for bit: every field of every lane's
//! metrics (and every error) equals what `simulate` returns for that lane alone, for lanes of
//! different robots (mass, inertia, offset mass centre, friction, both body-frame variants)
//! and different gains (Q, R, K_p), feed-forward on and off, torque limits, a torque–speed
//! line and a wheel-speed limit binding, a control period of several steps, a short last chunk,
//! lanes that diverge at the first row and in the middle of the run, and lanes the engine runs
//! through the scalar path (the as-printed model, an open-loop controller).

#![allow(clippy::unwrap_used)]

use mecanum_model::{ModelVariant, Robot, RobotParams};
use mecanum_sim::{
    ActuatorLimits, BatchLane, Controller, Desaturate, HybridLqr, HybridLqrSettings, Metrics,
    OpenLoop, PlantState, Recording, SimError, SimulationOutput, SimulationSettings,
    TorqueSpeedLine, simulate, simulate_batch,
};
use mecanum_trajectories::{Circle, Trajectory};
use nalgebra::Vector3;

/// Every number of the metrics as bits (counts as themselves).
fn metric_bits(m: &Metrics) -> Vec<u64> {
    let mut bits = vec![m.objective.to_bits()];
    for values in [m.max_abs_error, m.final_abs_error, m.settled_max_abs_error] {
        bits.extend(values.map(f64::to_bits));
    }
    bits.extend(
        [
            m.torque_min,
            m.torque_max,
            m.wheel_speed_min,
            m.wheel_speed_max,
            m.effort,
        ]
        .map(f64::to_bits),
    );
    bits.extend(m.saturated_time.map(f64::to_bits));
    bits.extend(m.saturated_steps.map(|n| n as u64));
    bits.push(m.steps as u64);
    bits.push(
        m.wheel_speed_desaturated_steps
            .map_or(u64::MAX, |n| n as u64),
    );
    bits
}

/// A comparable form of a run's outcome: metrics bits and stats, or the error's text.
fn outcome(result: &Result<SimulationOutput, SimError>) -> Result<(Vec<u64>, String), String> {
    match result {
        Ok(out) => Ok((metric_bits(&out.metrics), format!("{:?}", out.stats))),
        Err(error) => Err(format!("{error:?}")),
    }
}

fn robot(change: impl FnOnce(&mut RobotParams)) -> Robot {
    let mut params = RobotParams::paper();
    change(&mut params);
    Robot::new(params).unwrap()
}

/// A lane's ingredients, the controller made fresh for each path.
struct Case {
    plant: Robot,
    controller: fn(&Robot) -> Box<dyn Controller>,
    initial: PlantState,
}

fn design(robot: &Robot, settings: HybridLqrSettings) -> Box<dyn Controller> {
    Box::new(HybridLqr::design(robot, &settings).unwrap())
}

fn cases(start: PlantState) -> Vec<Case> {
    let paper = |r: &Robot| design(r, HybridLqrSettings::paper());
    let feedforward = |r: &Robot| {
        design(
            r,
            HybridLqrSettings {
                feedforward: true,
                ..HybridLqrSettings::paper()
            },
        )
    };
    let aggressive = |r: &Robot| {
        design(
            r,
            HybridLqrSettings {
                q: [50.0, 80.0, 20.0, 5.0],
                r: [0.01, 0.02, 0.05, 0.01],
                kinematic_gain: [8.0, 3.0, 12.0],
                ..HybridLqrSettings::paper()
            },
        )
    };
    let unstable_outer_loop = |r: &Robot| {
        design(
            r,
            HybridLqrSettings {
                kinematic_gain: [4000.0, 4000.0, 4000.0],
                feedforward: true,
                ..HybridLqrSettings::paper()
            },
        )
    };
    let open_loop = |_: &Robot| -> Box<dyn Controller> { Box::new(OpenLoop::zero()) };
    let heavy = robot(|p| {
        p.platform_mass *= 1.2;
        p.mass_center_offset = [0.03, -0.02];
    });
    let slippery = robot(|p| {
        p.friction_coefficient *= 0.5;
        p.platform_inertia *= 0.8;
        p.friction_smoothing = 0.5;
    });
    let lagrangian = robot(|p| {
        p.variant = ModelVariant::PaperLagrangian;
        p.wheel_radius *= 1.1;
    });
    let printed = robot(|p| p.variant = ModelVariant::AsPrinted);
    let moving = PlantState::new(start.q, Vector3::new(0.05, 0.3, 0.2));
    let far = PlantState::at_rest(start.q + Vector3::new(2e4, 0.0, 0.0));
    vec![
        Case {
            plant: Robot::paper(),
            controller: paper,
            initial: start,
        },
        Case {
            plant: heavy.clone(),
            controller: feedforward,
            initial: start,
        },
        Case {
            plant: slippery.clone(),
            controller: aggressive,
            initial: moving,
        },
        Case {
            plant: lagrangian.clone(),
            controller: feedforward,
            initial: moving,
        },
        Case {
            plant: heavy.clone(),
            controller: unstable_outer_loop,
            initial: start,
        },
        Case {
            plant: Robot::paper(),
            controller: paper,
            initial: far,
        },
        Case {
            plant: printed,
            controller: paper,
            initial: start,
        },
        Case {
            plant: slippery,
            controller: open_loop,
            initial: start,
        },
        Case {
            plant: lagrangian,
            controller: aggressive,
            initial: start,
        },
        Case {
            plant: heavy,
            controller: paper,
            initial: moving,
        },
        Case {
            plant: Robot::paper(),
            controller: aggressive,
            initial: start,
        },
    ]
}

/// Runs every case batched and alone, and compares; returns the scalar outcomes.
fn batch_equals_scalar(
    settings: &SimulationSettings,
    count: usize,
) -> Vec<Result<(Vec<u64>, String), String>> {
    let circle = Circle::paper();
    let start = PlantState::at_rest(circle.reference(0.0).pose);
    let cases: Vec<Case> = cases(start).into_iter().take(count).collect();
    let scalar: Vec<_> = cases
        .iter()
        .map(|case| {
            let mut controller = (case.controller)(&Robot::paper());
            outcome(&simulate(
                &case.plant,
                controller.as_mut(),
                &circle,
                case.initial,
                settings,
                Recording::MetricsOnly,
            ))
        })
        .collect();
    let mut controllers: Vec<Box<dyn Controller>> = cases
        .iter()
        .map(|case| (case.controller)(&Robot::paper()))
        .collect();
    let mut lanes: Vec<BatchLane<'_>> = cases
        .iter()
        .zip(&mut controllers)
        .map(|(case, controller)| BatchLane {
            plant: &case.plant,
            controller: controller.as_mut(),
            initial: case.initial,
        })
        .collect();
    let batched: Vec<_> = simulate_batch(&mut lanes, &circle, settings)
        .iter()
        .map(outcome)
        .collect();
    assert_eq!(batched.len(), scalar.len());
    // Valid settings: the first case, the paper's robot and controller from rest, finishes.
    assert!(scalar[0].is_ok(), "{:?}", scalar[0]);
    for (lane, (b, s)) in batched.iter().zip(&scalar).enumerate() {
        assert_eq!(b, s, "lane {lane}");
    }
    scalar
}

fn short(duration: f64) -> SimulationSettings {
    SimulationSettings {
        duration,
        settling_time: duration / 2.0,
        ..SimulationSettings::paper_circle()
    }
}

#[test]
fn unlimited_lanes_equal_the_scalar_runs_including_divergences() {
    let scalar = batch_equals_scalar(&short(3.0), 11);
    // The cases exercise what they claim: a divergence in the middle of the run and one at
    // the first row, the others finishing.
    let diverged_at = |i: usize| match &scalar[i] {
        Err(text) => text.clone(),
        Ok(_) => String::new(),
    };
    assert!(diverged_at(4).contains("Diverged"), "{}", diverged_at(4));
    assert!(!diverged_at(4).contains("step: 0,"), "{}", diverged_at(4));
    assert!(diverged_at(5).contains("step: 0,"), "{}", diverged_at(5));
    assert_eq!(scalar.iter().filter(|s| s.is_ok()).count(), 9);
}

#[test]
fn torque_limited_lanes_equal_the_scalar_runs() {
    let settings = SimulationSettings {
        actuator: Some(ActuatorLimits::clamp(1.5)),
        ..short(3.0)
    };
    let scalar = batch_equals_scalar(&settings, 11);
    // The limit binds: some wheel saturated on some lane.
    let saturated = scalar
        .iter()
        .flatten()
        .any(|(bits, _)| bits[19..23].iter().any(|&n| n > 0));
    assert!(saturated);
}

#[test]
fn scaled_torque_speed_and_wheel_speed_limits_with_a_control_period() {
    let settings = SimulationSettings {
        actuator: Some(ActuatorLimits {
            max_torque: Some(2.0),
            torque_speed: Some(TorqueSpeedLine {
                stall_torque: 3.0,
                free_speed: 40.0,
            }),
            desaturate: Desaturate::Scale,
            max_wheel_speed: Some(5.0),
        }),
        control_period: Some(5e-3),
        ..short(2.5)
    };
    let scalar = batch_equals_scalar(&settings, 7);
    // The wheel-speed limit's desaturation counted on some lane.
    let desaturated = scalar.iter().flatten().any(|(bits, _)| {
        let last = bits[bits.len() - 1];
        last != u64::MAX && last > 0
    });
    assert!(desaturated);
}

#[test]
fn a_single_lane_and_a_short_chunk() {
    batch_equals_scalar(&short(0.5), 1);
    batch_equals_scalar(&short(0.5), 6);
}
