//! The simulation loop: plant (equation 11) integrated by RK4, controller sampled with a
//! zero-order hold — or integrated by adaptive Dormand–Prince with a continuous-time
//! controller —, optional saturation, metrics on the fly, optional full log.

use mecanum_model::Robot;
use mecanum_trajectories::{Reference, Trajectory};
use nalgebra::{Vector3, Vector4};

use crate::actuator::ActuatorLimits;
use crate::angle::pose_error;
use crate::controller::Controller;
use crate::divergence::{At, check_error, check_reference, check_state, check_torques};
use crate::dopri::{Adaptive, IntegrationStats};
use crate::error::SimError;
use crate::metrics::{Metrics, MetricsAccumulator};
use crate::plant::{Plant, validate_initial};
use crate::settings::{DormandPrinceSettings, Integrator, SimulationSettings};
use crate::state::PlantState;
use crate::time_grid::TimeGrid;

use core::convert::Infallible;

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
///
/// With [`Integrator::DormandPrince`] there is one row per accepted step (t_k the end of the
/// k-th accepted step, not equally spaced; no dense output) and the torques are those applied at
/// t_k: the controller is continuous-time, so they vary within a step.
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
    /// Steps and right-hand-side evaluations (RK4: N accepted steps, none rejected, 4N
    /// evaluations).
    pub stats: IntegrationStats,
}

/// Simulates `plant` (the model's forward dynamics, equation 11) under `controller` along
/// `trajectory` from `initial`.
///
/// Each row k (t_k = k·h): the reference at t_k is evaluated; the wheel speeds φ̇ = J R(θ) q̇ of
/// the plant are "measured"; at control instants (every `control_period / step` rows, starting at
/// row 0) the controller is asked for torques, which are saturated and then held (zero-order
/// hold); the row enters the metrics (and the log); one RK4 step with the held torques advances
/// the plant to t_{k+1}. The wheel angles φ are integrated by the same RK4 stages from
/// φ̇ = J R(θ) q̇. The controller is [`Controller::reset`] first with the run's
/// [`crate::RunContext`] ([`SimulationSettings::run_context`]: the actuators' wheel-speed limit,
/// `None` without `max_wheel_speed`, and the control period), so repeated runs are identical.
///
/// With [`Integrator::DormandPrince`] the plant is integrated adaptively and the controller is
/// continuous-time: at every stage (t, y) of every step the reference at t and the wheel speeds
/// of y are evaluated, the controller is asked for torques, which are saturated and enter the
/// forward dynamics. The reference and the torques are checked for divergence at every stage;
/// a stage whose state or derivative is not finite makes its step rejected (and smaller). The
/// log and the metrics have one row per accepted step, with time-weighted metrics
/// ([`MetricsAccumulator::time_weighted`]).
///
/// # Errors
/// - [`SimError::InvalidSetting`] for invalid `settings` or a non-finite initial state; with
///   Dormand–Prince also for a controller with a discrete-time design (named `design.period`,
///   see [`Controller::design_sample_period`]);
/// - [`SimError::Diverged`] at the first non-finite or out-of-bounds value
///   (see [`crate::divergence`]): the run stops there, so no output ever contains NaN;
/// - with Dormand–Prince, [`SimError::TooManySteps`] and [`SimError::StepSizeTooSmall`].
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
    let mut log = Vec::new();
    let rows: Option<&mut dyn Rows<Infallible>> = match recording {
        Recording::MetricsOnly => None,
        Recording::FullLog => Some(&mut log),
    };
    match run_with_rows(plant, controller, trajectory, initial, settings, rows) {
        Ok((metrics, stats)) => Ok(SimulationOutput {
            metrics,
            log,
            stats,
        }),
        Err(Stop::Simulation(error)) => Err(error),
        Err(Stop::Rows(never)) => match never {},
    }
}

/// Where the log's rows go: kept ([`Recording::FullLog`]) or handed to a caller's sink
/// ([`simulate_streaming`]).
trait Rows<E> {
    /// The run will make `rows` rows (known before the first with RK4).
    fn expect(&mut self, rows: usize);
    /// The next row.
    fn push(&mut self, row: &LogRow) -> Result<(), E>;
}

impl Rows<Infallible> for Vec<LogRow> {
    fn expect(&mut self, rows: usize) {
        self.reserve_exact(rows);
    }

    #[inline]
    fn push(&mut self, row: &LogRow) -> Result<(), Infallible> {
        Vec::push(self, *row);
        Ok(())
    }
}

/// A caller's sink.
struct Sink<'a, E>(&'a mut dyn FnMut(&LogRow) -> Result<(), E>);

impl<E> Rows<E> for Sink<'_, E> {
    fn expect(&mut self, _rows: usize) {}

    fn push(&mut self, row: &LogRow) -> Result<(), E> {
        (self.0)(row)
    }
}

/// Why a run with a row sink stopped early: the simulation failed, or the sink did.
#[derive(Debug)]
pub enum StreamError<E> {
    /// The simulation's own error, as [`simulate`] returns it.
    Simulation(SimError),
    /// The sink's error (for example, writing the row to a file failed); the run stopped at
    /// the row it refused.
    Rows(E),
}

/// Internal name of the same two outcomes.
type Stop<E> = StreamError<E>;

impl<E> From<SimError> for StreamError<E> {
    fn from(error: SimError) -> Self {
        Self::Simulation(error)
    }
}

/// [`simulate`], handing every row of the log to `rows` as it is made instead of keeping
/// them: the memory of a run does not grow with its length. The rows are those of
/// [`Recording::FullLog`], in order, and the returned output's `log` is empty.
///
/// # Errors
/// [`StreamError::Simulation`] for every error of [`simulate`]; [`StreamError::Rows`] with
/// the sink's error when `rows` fails, which stops the run.
///
/// ```
/// use mecanum_model::Robot;
/// use mecanum_sim::{HybridLqr, HybridLqrSettings, PlantState, SimulationSettings, StreamError, simulate_streaming};
/// use mecanum_trajectories::{Circle, Trajectory};
/// let robot = Robot::paper();
/// let mut controller = HybridLqr::design(&robot, &HybridLqrSettings::paper())?;
/// let circle = Circle::paper();
/// let start = PlantState::at_rest(circle.reference(0.0).pose);
/// let mut largest = 0.0_f64;
/// let out = simulate_streaming(&robot, &mut controller, &circle, start,
///     &SimulationSettings::paper_circle(),
///     &mut |row| { largest = largest.max(row.error.x.abs()); Ok::<(), std::io::Error>(()) })
///     .map_err(|e| match e { StreamError::Simulation(e) => e, StreamError::Rows(e) => panic!("{e}") })?;
/// assert_eq!(largest, out.metrics.max_abs_error[0]);
/// # Ok::<(), mecanum_sim::SimError>(())
/// ```
pub fn simulate_streaming<E>(
    plant: &Robot,
    controller: &mut dyn Controller,
    trajectory: &dyn Trajectory,
    initial: PlantState,
    settings: &SimulationSettings,
    rows: &mut dyn FnMut(&LogRow) -> Result<(), E>,
) -> Result<SimulationOutput, StreamError<E>> {
    let mut sink = Sink(rows);
    let (metrics, stats) = run_with_rows(
        plant,
        controller,
        trajectory,
        initial,
        settings,
        Some(&mut sink),
    )?;
    Ok(SimulationOutput {
        metrics,
        log: Vec::new(),
        stats,
    })
}

/// The validation, the controller's reset and the integrator's loop, with the log's rows
/// handed to `rows` when there is a sink.
fn run_with_rows<E>(
    plant: &Robot,
    controller: &mut dyn Controller,
    trajectory: &dyn Trajectory,
    initial: PlantState,
    settings: &SimulationSettings,
    rows: Option<&mut dyn Rows<E>>,
) -> Result<(Metrics, IntegrationStats), Stop<E>> {
    settings.validate()?;
    validate_initial(&initial)?;
    // The run's limits and period reach the controller through its one required preparation
    // call (a limit an earlier run set is replaced, so that runs do not depend on each other).
    controller.reset(&settings.run_context());
    match settings.integrator {
        Integrator::Rk4 => simulate_rk4(plant, controller, trajectory, initial, settings, rows),
        Integrator::DormandPrince(dp) => {
            if let Some(period) = controller.design_sample_period() {
                return Err(Stop::Simulation(SimError::InvalidSetting {
                    name: "design.period",
                    value: period,
                    expected: "a continuous-time controller design: the Dormand-Prince \
                               integrator evaluates the controller at every stage, without the \
                               zero-order hold a discrete design assumes",
                }));
            }
            simulate_dormand_prince(plant, controller, trajectory, initial, settings, &dp, rows)
        }
    }
}

/// The fixed-step RK4 loop with a zero-order hold (validated settings and initial state), on a
/// [`Plant`]: the torques are limited at each control instant and held until the next.
fn simulate_rk4<E>(
    robot: &Robot,
    controller: &mut dyn Controller,
    trajectory: &dyn Trajectory,
    initial: PlantState,
    settings: &SimulationSettings,
    mut rows: Option<&mut dyn Rows<E>>,
) -> Result<(Metrics, IntegrationStats), Stop<E>> {
    let grid = TimeGrid::new(settings);
    let steps = grid.steps();
    if let Some(rows) = &mut rows {
        rows.expect(steps + 1);
    }
    let steps_per_sample = settings.steps_per_sample();
    let mut plant = Plant::new(robot.clone(), initial)?.with_validated_limits(settings.actuator);

    // A controller that is its control step is evaluated inline, without a call through the
    // trait: the same torques (a copy, taken after the wheel-speed limit was set).
    let inline_step = controller.as_control_step().cloned();
    let mut metrics = MetricsAccumulator::new(settings.settling_time);
    let mut applied = plant.apply_limits(&Vector4::zeros());
    // The outer loop's desaturation, seen through the inline control step: whether the held
    // command was desaturated, and in how many steps (`None`: a controller the simulator sees
    // only through the trait).
    let mut desaturated = false;
    let mut desaturated_steps = inline_step.as_ref().map(|_| 0usize);
    // Only a step with a wheel-speed limit can desaturate: the check is skipped without one.
    let limited_step = inline_step
        .as_ref()
        .filter(|step| step.wheel_speed_limit().is_some());
    // Rows until the next control instant (k % steps_per_sample == 0, without a division).
    let mut until_sample = 0usize;

    // `0..steps + 1` rather than `0..=steps`, whose iterator carries an extra exhaustion test
    // (validated settings have at most 1e9 steps: no overflow).
    for k in 0..steps + 1 {
        let t = grid.time(k);
        let at = At { time: t, step: k };
        let reference = trajectory.reference(t);
        check_reference(
            &reference.pose,
            &reference.velocity,
            &reference.acceleration,
            at,
        )?;
        // sin θ, cos θ and the wheel speeds φ̇ = J R(θ) q̇ of the row's state, which the plant
        // evaluated once: for the measurement, the controller, the limits and the first RK4
        // stage.
        let state = plant.state();
        let heading = plant.heading_sin_cos();
        let wheel_speeds = plant.wheel_speeds();
        if until_sample == 0 {
            until_sample = steps_per_sample;
            let commanded = match &inline_step {
                Some(step) => step.torques(
                    &state.q,
                    &state.q_dot,
                    heading,
                    &wheel_speeds,
                    (
                        &reference.pose,
                        &reference.velocity,
                        &reference.acceleration,
                    ),
                ),
                None => {
                    controller.torques_with_heading(t, state, heading, &wheel_speeds, &reference)
                }
            };
            check_torques(&commanded, at)?;
            applied = plant.apply_limits(&commanded);
            if let Some(step) = limited_step {
                desaturated = step.feedback().wheel_speed_command_beyond_limit(
                    &state.q,
                    heading,
                    (&reference.pose, &reference.velocity),
                );
            }
        }
        let torques = *applied.torques();
        let error = pose_error(&reference.pose, &state.q);
        check_error(&error, at)?;
        metrics.push_with_saturation(t, &error, &torques, &wheel_speeds, applied.saturated());
        if let Some(rows) = &mut rows {
            rows.push(&LogRow {
                t,
                state: *state,
                reference,
                error,
                wheel_speeds,
                torques,
            })
            .map_err(Stop::Rows)?;
        }
        until_sample -= 1;
        if k == steps {
            break;
        }
        if desaturated && let Some(count) = &mut desaturated_steps {
            *count += 1;
        }
        plant.advance(&applied, grid.step_length(k), || At {
            time: grid.time(k + 1),
            step: k + 1,
        })?;
    }
    let stats = IntegrationStats {
        accepted_steps: steps,
        rejected_steps: 0,
        evaluations: 4 * steps,
    };
    let mut metrics = metrics.finish();
    metrics.wheel_speed_desaturated_steps = desaturated_steps;
    Ok((metrics, stats))
}

/// The closed loop as the right-hand side of the adaptive integrator: every evaluation asks the
/// controller, and remembers what it computed (after an accepted step, the last evaluation is
/// at the new point: FSAL).
struct ClosedLoop<'a> {
    plant: &'a Robot,
    controller: &'a mut dyn Controller,
    trajectory: &'a dyn Trajectory,
    limit: Option<ActuatorLimits>,
    /// Index of the row the current step starts from (for divergence reports).
    row: usize,
    reference: Reference,
    wheel_speeds: Vector4<f64>,
    torques: Vector4<f64>,
    saturated: [bool; 4],
}

impl ClosedLoop<'_> {
    /// ẏ = (q̇, q̈) at stage (t, y) under the continuous-time controller.
    #[inline]
    fn rate(&mut self, t: f64, y: &PlantState) -> Result<PlantState, SimError> {
        if y.first_non_finite().is_some() {
            // A trial stage left the domain: a non-finite derivative makes the step rejected.
            return Ok(PlantState {
                q: Vector3::repeat(f64::NAN),
                q_dot: Vector3::repeat(f64::NAN),
                phi: Vector4::repeat(f64::NAN),
            });
        }
        let at = At {
            time: t,
            step: self.row,
        };
        let reference = self.trajectory.reference(t);
        check_reference(
            &reference.pose,
            &reference.velocity,
            &reference.acceleration,
            at,
        )?;
        let heading = y.q.z.sin_cos();
        let motion = self.plant.body_motion(heading, &y.q_dot);
        let wheel_speeds = motion.wheel_speeds();
        let commanded =
            self.controller
                .torques_with_heading(t, y, heading, &wheel_speeds, &reference);
        check_torques(&commanded, at)?;
        let (torques, saturated) = match &self.limit {
            Some(l) => l.apply_with_saturation(&commanded, &wheel_speeds),
            None => (commanded, [false; 4]),
        };
        self.saturated = saturated;
        self.reference = reference;
        self.wheel_speeds = wheel_speeds;
        self.torques = torques;
        Ok(PlantState {
            q: y.q_dot,
            q_dot: self
                .plant
                .forward_dynamics_of_motion(heading, &y.q_dot, &motion, &torques),
            phi: wheel_speeds,
        })
    }
}

/// The adaptive Dormand–Prince loop with continuous-time control (validated settings and
/// initial state, continuous-time controller).
fn simulate_dormand_prince<E>(
    plant: &Robot,
    controller: &mut dyn Controller,
    trajectory: &dyn Trajectory,
    initial: PlantState,
    settings: &SimulationSettings,
    dp: &DormandPrinceSettings,
    mut rows: Option<&mut dyn Rows<E>>,
) -> Result<(Metrics, IntegrationStats), Stop<E>> {
    let mut metrics = MetricsAccumulator::time_weighted(settings.settling_time);
    let mut closed = ClosedLoop {
        plant,
        controller,
        trajectory,
        limit: settings.actuator,
        row: 0,
        reference: trajectory.reference(0.0),
        wheel_speeds: Vector4::zeros(),
        torques: Vector4::zeros(),
        saturated: [false; 4],
    };
    // Rows whose wheel-speed command was desaturated (the last row's is taken off at the end:
    // no step follows it); `None` for a controller seen only through the trait.
    let mut desaturated_rows = closed.controller.as_control_step().map(|_| 0usize);
    let mut last_desaturated = false;
    let mut record = |closed: &ClosedLoop<'_>, t: f64, state: PlantState, row: usize| {
        if let (Some(step), Some(count)) =
            (closed.controller.as_control_step(), &mut desaturated_rows)
        {
            // Only a step with a wheel-speed limit can desaturate: no heading evaluated without.
            last_desaturated = step.wheel_speed_limit().is_some()
                && step.feedback().wheel_speed_command_beyond_limit(
                    &state.q,
                    state.q.z.sin_cos(),
                    (&closed.reference.pose, &closed.reference.velocity),
                );
            *count += usize::from(last_desaturated);
        }
        let error = pose_error(&closed.reference.pose, &state.q);
        check_error(&error, At { time: t, step: row })?;
        metrics.push_with_saturation(
            t,
            &error,
            &closed.torques,
            &closed.wheel_speeds,
            closed.saturated,
        );
        if let Some(rows) = &mut rows {
            rows.push(&LogRow {
                t,
                state,
                reference: closed.reference,
                error,
                wheel_speeds: closed.wheel_speeds,
                torques: closed.torques,
            })
            .map_err(Stop::Rows)?;
        }
        Ok::<(), Stop<E>>(())
    };
    let f0 = closed.rate(0.0, &initial)?;
    record(&closed, 0.0, initial, 0)?;
    let mut driver = Adaptive::start(
        &mut |t, y: &PlantState| closed.rate(t, y),
        0.0,
        initial,
        f0,
        settings.duration,
        dp,
    )?;
    while !driver.finished() {
        let row = driver.stats().accepted_steps;
        closed.row = row;
        driver.advance(&mut |t, y: &PlantState| closed.rate(t, y))?;
        let (t, state) = (driver.t(), *driver.y());
        check_state(&state, || At {
            time: t,
            step: row + 1,
        })?;
        // The last evaluation was f(t, state) (FSAL): `closed` holds its reference, wheel
        // speeds and torques.
        record(&closed, t, state, row + 1)?;
    }
    let stats = driver.stats();
    let mut metrics = metrics.finish();
    metrics.wheel_speed_desaturated_steps =
        desaturated_rows.map(|count| count - usize::from(last_desaturated));
    Ok((metrics, stats))
}
