//! A robot project's controller crate, as `docs/embedding.md` describes it: it reads the gains
//! that `mecanum design` wrote, runs the control step at each period, and (here, off the
//! robot) drives `mecanum_sim::Plant` with the torques, so the loop runs anywhere. It depends
//! on `mecanum-sim` without its design code, and on `mecanum-model`: nothing else of ours.
//!
//! ```
//! let gains = mecanum_downstream_example::paper_gains()?;
//! let run = mecanum_downstream_example::follow_circle(&gains, 1e-3, 2000)?;
//! assert!(run.max_position_error < 0.05);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::path::Path;

use mecanum_model::Robot;
use mecanum_sim::gains_file::{GainsFileError, read_gains_file};
use mecanum_sim::{FixedGainLqr, Gains, Plant, PlantState, SimError};
use nalgebra::Vector3;

/// The gains file this crate ships with: `mecanum design fixtures/scenarios/paper-circle.toml`
/// with the feed-forward on (`fixtures/gains/paper-circle-feedforward.json`).
pub fn paper_gains() -> Result<Gains, GainsFileError> {
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/gains");
    read_gains_file(&fixtures.join("paper-circle-feedforward.json"))
}

/// The paper's circle (R = 1 m, ω = 0.4 rad/s, tangent heading): pose, velocity and
/// acceleration at `t`, global frame.
pub fn circle_reference(t: f64) -> [Vector3<f64>; 3] {
    let (w, (s, c)) = (0.4, (0.4 * t).sin_cos());
    let pose = Vector3::new(c, s, 0.4 * t + std::f64::consts::FRAC_PI_2);
    [
        pose,
        Vector3::new(-w * s, w * c, w),
        Vector3::new(-w * w * c, -w * w * s, 0.0),
    ]
}

/// What a run of [`follow_circle`] leaves.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The true state at the end.
    pub last: PlantState,
    /// Largest distance from the reference over the run, m.
    pub max_position_error: f64,
}

/// `steps` control periods of `period` s on the paper's circle: the plant is the gains' own
/// design robot, started at rest on the reference; one RK4 step per period.
///
/// # Errors
/// [`SimError`] for gains that do not validate, or a plant that diverges.
pub fn follow_circle(gains: &Gains, period: f64, steps: usize) -> Result<Run, SimError> {
    let control = FixedGainLqr::from_gains(gains)?.control_step().clone();
    let robot = Robot::new(gains.design_model).map_err(SimError::from)?;
    let mut plant = Plant::new(robot, PlantState::at_rest(circle_reference(0.0)[0]))?;
    let mut max_position_error = 0.0_f64;
    for k in 0..steps {
        let [pose, velocity, acceleration] = circle_reference(k as f64 * period);
        let state = *plant.state();
        max_position_error = max_position_error.max((pose - state.q).xy().norm());
        let heading = state.q.z.sin_cos();
        let torques = control.torques(
            &state.q,
            &state.q_dot,
            heading,
            &plant.wheel_speeds(),
            (&pose, &velocity, &acceleration),
        );
        plant.step(&torques, period)?;
    }
    Ok(Run {
        last: *plant.state(),
        max_position_error,
    })
}
