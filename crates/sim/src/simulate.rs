//! The simulation loop: plant (equation 11) integrated by RK4, controller sampled with a
//! zero-order hold, optional saturation, metrics on the fly, optional full log.

use mecanum_model::Robot;
use mecanum_trajectories::{Reference, Trajectory};
use nalgebra::{Vector3, Vector4};

use crate::angle::wrap_angle;
use crate::controller::Controller;
use crate::divergence::{At, check_error, check_reference, check_state, check_torques};
use crate::error::SimError;
use crate::metrics::{Metrics, MetricsAccumulator};
use crate::rk4::rk4_step;
use crate::settings::SimulationSettings;
use crate::state::PlantState;
use crate::time_grid::TimeGrid;

/// What a run keeps besides the metrics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Recording {
    /// Metrics only; no log is stored (the fast path for tuning, where a run is one cost
    /// evaluation).
    MetricsOnly,
    /// Metrics and one [`LogRow`] per integration step.
    FullLog,
}

/// One row of the log. Row k is at t_k = k·h (t = 0 included): the state at t_k, and the torques
/// applied during the step that starts at t_k (for the last row: the torques the controller
/// would apply next).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogRow {
    /// Time t_k, s.
    pub t: f64,
    /// Plant state at t_k.
    pub state: PlantState,
    /// Reference at t_k.
    pub reference: Reference,
    /// Pose error e = q_d − q (equation 34), θ component wrapped to (−π, π]: m, m, rad.
    pub error: Vector3<f64>,
    /// Wheel speeds φ̇ = J R(θ) q̇ at t_k (equation 3), rad/s.
    pub wheel_speeds: Vector4<f64>,
    /// Wheel torques applied on [t_k, t_{k+1}) after saturation, N m.
    pub torques: Vector4<f64>,
}

/// The result of a run.
#[derive(Debug, Clone)]
pub struct SimulationOutput {
    /// Metrics of the run.
    pub metrics: Metrics,
    /// One row per integration step (N + 1 rows) with [`Recording::FullLog`]; empty with
    /// [`Recording::MetricsOnly`].
    pub log: Vec<LogRow>,
}

/// The pose error e = q_d − q of equation 34, heading error wrapped to (−π, π].
#[inline]
pub fn pose_error(desired: &Vector3<f64>, actual: &Vector3<f64>) -> Vector3<f64> {
    let mut e = desired - actual;
    e.z = wrap_angle(e.z);
    e
}

/// Simulates `plant` (the model's forward dynamics, equation 11) under `controller` along
/// `trajectory` from `initial`.
///
/// Each row k (t_k = k·h): the reference at t_k is evaluated; the wheel speeds φ̇ = J R(θ) q̇ of
/// the plant are "measured"; at control instants (every `control_period / step` rows, starting at
/// row 0) the controller is asked for torques, which are saturated and then held (zero-order
/// hold); the row enters the metrics (and the log); one RK4 step with the held torques advances
/// the plant to t_{k+1}. The controller is [`Controller::reset`] first, so repeated runs are
/// identical.
///
/// # Errors
/// - [`SimError::InvalidSetting`] for invalid `settings` or a non-finite initial state;
/// - [`SimError::Diverged`] at the first non-finite or out-of-bounds value
///   (see [`crate::divergence`]): the run stops there, so no output ever contains NaN.
///
/// ```
/// use mecanum_model::Robot;
/// use mecanum_sim::{HybridLqr, HybridLqrSettings, PlantState, Recording, SimulationSettings, simulate};
/// use mecanum_trajectories::{Circle, Trajectory};
/// // The paper's circle, one lap from rest at the paper's initial pose (1, 0, π/2).
/// let robot = Robot::paper();
/// let mut controller = HybridLqr::design(&robot, &HybridLqrSettings::paper())?;
/// let circle = Circle::paper();
/// let start = PlantState::at_rest(circle.reference(0.0).pose);
/// let out = simulate(&robot, &mut controller, &circle, start,
///                    &SimulationSettings::paper_circle(), Recording::MetricsOnly)?;
/// assert_eq!(out.metrics.steps, 15_708);
/// // The paper's method (no feed-forward) settles at 6e-5 m and 2.4e-4 rad.
/// assert!(out.metrics.settled_max_abs_error.iter().all(|e| *e < 1e-3));
/// assert!(out.log.is_empty());
/// # Ok::<(), mecanum_sim::SimError>(())
/// ```
pub fn simulate(
    plant: &Robot,
    controller: &mut dyn Controller,
    trajectory: &dyn Trajectory,
    initial: PlantState,
    settings: &SimulationSettings,
    recording: Recording,
) -> Result<SimulationOutput, SimError> {
    settings.validate()?;
    validate_initial(&initial)?;
    let grid = TimeGrid::new(settings);
    let steps = grid.steps();
    let steps_per_sample = settings.steps_per_sample();
    let limit = settings.torque_limit;

    controller.reset();
    let mut metrics = MetricsAccumulator::new(settings.settling_time);
    let mut log = match recording {
        Recording::FullLog => Vec::with_capacity(steps + 1),
        Recording::MetricsOnly => Vec::new(),
    };
    let mut state = initial;
    let mut torques = Vector4::zeros();

    for k in 0..=steps {
        let t = grid.time(k);
        let at = At { time: t, step: k };
        let reference = trajectory.reference(t);
        check_reference(
            &reference.pose,
            &reference.velocity,
            &reference.acceleration,
            at,
        )?;
        let wheel_speeds = plant.wheel_speeds_from_global(state.q.z, &state.q_dot);
        if k % steps_per_sample == 0 {
            let commanded = controller.torques(t, &state, &wheel_speeds, &reference);
            check_torques(&commanded, at)?;
            torques = match limit {
                Some(l) => commanded.map(|tau| tau.clamp(-l, l)),
                None => commanded,
            };
        }
        let error = pose_error(&reference.pose, &state.q);
        check_error(&error, at)?;
        metrics.push(t, &error, &torques, &wheel_speeds);
        if recording == Recording::FullLog {
            log.push(LogRow {
                t,
                state,
                reference,
                error,
                wheel_speeds,
                torques,
            });
        }
        if k == steps {
            break;
        }
        state = rk4_step(
            |_t, y: &PlantState| PlantState {
                q: y.q_dot,
                q_dot: plant.forward_dynamics(&y.q, &y.q_dot, &torques),
            },
            t,
            &state,
            grid.step_length(k),
        );
        check_state(
            &state,
            At {
                time: grid.time(k + 1),
                step: k + 1,
            },
        )?;
    }
    Ok(SimulationOutput {
        metrics: metrics.finish(),
        log,
    })
}

/// The initial state must be finite (a setting, not a divergence).
fn validate_initial(initial: &PlantState) -> Result<(), SimError> {
    const NAMES: [&str; 6] = [
        "initial.x",
        "initial.y",
        "initial.theta",
        "initial.x_dot",
        "initial.y_dot",
        "initial.theta_dot",
    ];
    let values = initial.q.iter().chain(initial.q_dot.iter());
    match NAMES.iter().zip(values).find(|(_, v)| !v.is_finite()) {
        Some((name, value)) => Err(SimError::InvalidSetting {
            name,
            value: *value,
            expected: "a finite initial state",
        }),
        None => Ok(()),
    }
}
