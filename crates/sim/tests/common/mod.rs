//! Helpers shared by the integration tests.
#![allow(dead_code, clippy::unwrap_used)]

use mecanum_model::{ModelVariant, Robot, RobotParams};
use mecanum_sim::{
    HybridLqr, HybridLqrSettings, PlantState, Recording, SimulationOutput, SimulationSettings,
    simulate,
};
use mecanum_trajectories::{Heading, Line, Trajectory};

/// One lap of the paper's circle, 2π/0.4 s.
pub(crate) const LAP: f64 = std::f64::consts::TAU / 0.4;

/// The paper's robot with the chosen variant and friction coefficient.
pub(crate) fn robot(variant: ModelVariant, friction_coefficient: f64) -> Robot {
    Robot::new(RobotParams {
        variant,
        friction_coefficient,
        ..RobotParams::paper()
    })
    .unwrap()
}

/// The paper's controller settings, with or without our feed-forward.
pub(crate) fn paper_settings(feedforward: bool) -> HybridLqrSettings {
    HybridLqrSettings {
        feedforward,
        ..HybridLqrSettings::paper()
    }
}

/// The paper's controller designed on `robot`, with or without our feed-forward.
pub(crate) fn paper_hybrid(robot: &Robot, feedforward: bool) -> HybridLqr {
    HybridLqr::design(robot, &paper_settings(feedforward)).unwrap()
}

/// Starts on the reference: desired pose, and the desired velocity or rest.
pub(crate) fn start(trajectory: &dyn Trajectory, at_reference_speed: bool) -> PlantState {
    let r = trajectory.reference(0.0);
    if at_reference_speed {
        PlantState::new(r.pose, r.velocity)
    } else {
        PlantState::at_rest(r.pose)
    }
}

/// A run of the hybrid controller designed on the plant itself, with a full log.
pub(crate) fn run_hybrid(
    plant: &Robot,
    controller_settings: &HybridLqrSettings,
    trajectory: &dyn Trajectory,
    initial: PlantState,
    settings: &SimulationSettings,
) -> SimulationOutput {
    let mut controller = HybridLqr::design(plant, controller_settings).unwrap();
    simulate(
        plant,
        &mut controller,
        trajectory,
        initial,
        settings,
        Recording::FullLog,
    )
    .unwrap()
}

/// A reference that stays at the origin (for open-loop plant tests, where it only feeds the
/// error metrics).
pub(crate) fn standstill() -> Line {
    Line::new([0.0, 0.0], [0.0, 0.0], Heading::Fixed(0.0)).unwrap()
}

/// Settings for `duration` s at step `step`, sampled every step, no saturation.
pub(crate) fn settings(duration: f64, step: f64) -> SimulationSettings {
    SimulationSettings {
        duration,
        step,
        control_period: None,
        actuator: None,
        settling_time: 0.0,
        integrator: mecanum_sim::Integrator::Rk4,
    }
}
