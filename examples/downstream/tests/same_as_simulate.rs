//! The downstream loop against the project's own simulator: the same plant, the same control
//! step, the same trajectory, so the same bits.

#![allow(clippy::unwrap_used)]

use mecanum_downstream_example::{circle_reference, follow_circle, paper_gains};
use mecanum_model::Robot;
use mecanum_sim::{FixedGainLqr, PlantState, Recording, SimulationSettings, simulate};
use mecanum_trajectories::{Reference, Trajectory};

/// The downstream crate's hand-written circle as a trajectory of the simulator.
#[derive(Debug)]
struct HandCircle;

impl Trajectory for HandCircle {
    fn reference(&self, t: f64) -> Reference {
        let [pose, velocity, acceleration] = circle_reference(t);
        Reference {
            pose,
            velocity,
            acceleration,
        }
    }
}

/// 2048 periods of 2⁻¹⁰ s (2 s): a period that is a power of two makes k·h and the last step's
/// length exact, so that `simulate`'s time grid and the loop's agree to the bit.
#[test]
fn the_downstream_loop_is_simulate_bit_for_bit() {
    let gains = paper_gains().unwrap();
    assert!(
        gains.feedforward,
        "the shipped gains have the feed-forward on"
    );
    let period = 1.0 / 1024.0;
    let steps = 2048;
    let run = follow_circle(&gains, period, steps).unwrap();

    let robot = Robot::new(gains.design_model).unwrap();
    let mut controller = FixedGainLqr::from_gains(&gains).unwrap();
    let settings = SimulationSettings {
        duration: steps as f64 * period,
        step: period,
        settling_time: 1.0,
        ..SimulationSettings::paper_circle()
    };
    let start = PlantState::at_rest(circle_reference(0.0)[0]);
    let out = simulate(
        &robot,
        &mut controller,
        &HandCircle,
        start,
        &settings,
        Recording::FullLog,
    )
    .unwrap();
    assert_eq!(out.log.len(), steps + 1);
    assert_eq!(run.last, out.log[steps].state);
    let largest = out.log[..steps]
        .iter()
        .map(|row| row.error.xy().norm())
        .fold(0.0, f64::max);
    assert_eq!(run.max_position_error, largest);
}

/// With the feed-forward on and the plant equal to the design model, the robot started at rest
/// on the reference falls behind only while it accelerates: after one lap it is within 1e-4 m
/// (the feed-forward's settled error on the paper's circle is about 2e-5 m).
#[test]
fn one_lap_settles_on_the_circle() {
    let gains = paper_gains().unwrap();
    let lap = 15_708;
    let run = follow_circle(&gains, 1e-3, lap).unwrap();
    let [pose, ..] = circle_reference(lap as f64 * 1e-3);
    let error = (pose - run.last.q).xy().norm();
    assert!(error < 1e-4, "settled error {error:e} m");
    assert!(run.max_position_error > error);
}
