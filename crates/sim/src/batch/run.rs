//! The closed loop of four lanes in lockstep: the plant on [`F4`] lanes, the control step,
//! the actuator limits, the divergence checks and the metrics per lane with the scalar
//! simulator's own functions, in the scalar loop's order (`crate::simulate`'s RK4 path).

use mecanum_model::BodyDynamicsConstants;
use mecanum_trajectories::Trajectory;
use nalgebra::{Vector3, Vector4};

use super::dynamics::{LaneMotion, LaneRobots, LaneState, rk4_step};
use super::lanes::F4;
use crate::actuator::ActuatorLimits;
use crate::angle::pose_error;
use crate::control_step::ControlStep;
use crate::divergence::{At, check_error, check_reference, check_state, check_torques};
use crate::dopri::IntegrationStats;
use crate::error::SimError;
use crate::metrics::MetricsAccumulator;
use crate::settings::SimulationSettings;
use crate::simulate::SimulationOutput;
use crate::state::PlantState;
use crate::time_grid::TimeGrid;

/// A lane ready to run batched: its robot's dynamics constants, its controller's control step
/// (after the run's reset) and its validated initial state.
#[derive(Debug, Clone)]
pub(crate) struct PreparedLane {
    pub(crate) constants: BodyDynamicsConstants,
    pub(crate) step: ControlStep,
    pub(crate) initial: PlantState,
}

/// What one lane carries besides its plant state.
struct LaneRun {
    step: ControlStep,
    /// Whether the step has a wheel-speed limit (only then can it desaturate).
    limited: bool,
    initial: PlantState,
    metrics: MetricsAccumulator,
    torques: Vector4<f64>,
    saturated: [bool; 4],
    desaturated: bool,
    desaturated_steps: usize,
    /// The error that ended the lane's run, if one did.
    failure: Option<SimError>,
}

/// Four prepared lanes (validated settings with the RK4 integrator) along `trajectory`, each
/// lane's result what [`crate::simulate`] returns for it with [`crate::Recording::MetricsOnly`].
pub(crate) struct ChunkRun<'a> {
    pub(crate) lanes: [&'a PreparedLane; 4],
    pub(crate) trajectory: &'a dyn Trajectory,
    pub(crate) settings: &'a SimulationSettings,
}

impl pulp::WithSimd for ChunkRun<'_> {
    type Output = [Result<SimulationOutput, SimError>; 4];

    /// Inlined into pulp's dispatch, which compiles it with the processor's vector extension
    /// enabled (AVX2 where there is one): the `F4` operations become packed instructions.
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        self.run()
    }
}

/// The heading (sin θ, cos θ) and motion of four states.
#[inline(always)]
fn enter(robots: &LaneRobots, state: &LaneState) -> ((F4, F4), LaneMotion) {
    let heading = state.q[2].sin_cos();
    (heading, robots.motion(heading, &state.q_dot))
}

/// Lane `lane` of four states.
#[inline(always)]
fn plant_state(state: &LaneState, lane: usize) -> PlantState {
    PlantState {
        q: Vector3::from_fn(|i, _| state.q[i].0[lane]),
        q_dot: Vector3::from_fn(|i, _| state.q_dot[i].0[lane]),
        phi: Vector4::from_fn(|i, _| state.phi[i].0[lane]),
    }
}

/// Puts `value` into lane `lane` of four states.
fn set_lane(state: &mut LaneState, lane: usize, value: &PlantState) {
    for i in 0..3 {
        state.q[i].0[lane] = value.q[i];
        state.q_dot[i].0[lane] = value.q_dot[i];
    }
    for i in 0..4 {
        state.phi[i].0[lane] = value.phi[i];
    }
}

impl ChunkRun<'_> {
    #[inline(always)]
    fn run(self) -> [Result<SimulationOutput, SimError>; 4] {
        let settings = self.settings;
        let limits: Option<ActuatorLimits> = settings.actuator;
        let grid = TimeGrid::new(settings);
        let steps = grid.steps();
        let steps_per_sample = settings.steps_per_sample();
        let robots = LaneRobots::new(&self.lanes.map(|lane| lane.constants));
        let mut runs = self.lanes.map(|lane| LaneRun {
            limited: lane.step.wheel_speed_limit().is_some(),
            step: lane.step.clone(),
            initial: lane.initial,
            metrics: MetricsAccumulator::new(settings.settling_time),
            torques: Vector4::zeros(),
            saturated: [false; 4],
            desaturated: false,
            desaturated_steps: 0,
            failure: None,
        });
        let mut state = LaneState {
            q: core::array::from_fn(|i| F4::gather(|lane| runs[lane].initial.q[i])),
            q_dot: core::array::from_fn(|i| F4::gather(|lane| runs[lane].initial.q_dot[i])),
            phi: core::array::from_fn(|i| F4::gather(|lane| runs[lane].initial.phi[i])),
        };
        let (mut heading, mut motion) = enter(&robots, &state);
        let mut held = [F4::splat(0.0); 4];
        let mut until_sample = 0usize;
        let mut alive = 4usize;

        // A lane that fails keeps running in lockstep from its initial state under zero
        // torques, so that its values stay tame; its result is its error.
        let fail = |run: &mut LaneRun,
                    error: SimError,
                    lane: usize,
                    state: &mut LaneState,
                    held: &mut [F4; 4],
                    alive: &mut usize| {
            run.failure = Some(error);
            set_lane(state, lane, &run.initial);
            for torque in held.iter_mut() {
                torque.0[lane] = 0.0;
            }
            *alive -= 1;
        };

        for k in 0..steps + 1 {
            let t = grid.time(k);
            let at = At { time: t, step: k };
            let reference = self.trajectory.reference(t);
            let control = until_sample == 0;
            if control {
                until_sample = steps_per_sample;
            }
            let mut reset = false;
            for (lane, run) in runs.iter_mut().enumerate() {
                if run.failure.is_some() {
                    continue;
                }
                if let Err(error) = check_reference(
                    &reference.pose,
                    &reference.velocity,
                    &reference.acceleration,
                    at,
                ) {
                    fail(run, error, lane, &mut state, &mut held, &mut alive);
                    reset = true;
                    continue;
                }
                let q = Vector3::from_fn(|i, _| state.q[i].0[lane]);
                let q_dot = Vector3::from_fn(|i, _| state.q_dot[i].0[lane]);
                let sin_cos = (heading.0.0[lane], heading.1.0[lane]);
                let wheel_speeds = Vector4::from_fn(|i, _| motion.wheels[i].0[lane]);
                if control {
                    let commanded = run.step.torques(
                        &q,
                        &q_dot,
                        sin_cos,
                        &wheel_speeds,
                        (
                            &reference.pose,
                            &reference.velocity,
                            &reference.acceleration,
                        ),
                    );
                    if let Err(error) = check_torques(&commanded, at) {
                        fail(run, error, lane, &mut state, &mut held, &mut alive);
                        reset = true;
                        continue;
                    }
                    (run.torques, run.saturated) = match &limits {
                        Some(limits) => limits.apply_with_saturation(&commanded, &wheel_speeds),
                        None => (commanded, [false; 4]),
                    };
                    for (wheel, torque) in held.iter_mut().enumerate() {
                        torque.0[lane] = run.torques[wheel];
                    }
                    if run.limited {
                        run.desaturated = run.step.feedback().wheel_speed_command_beyond_limit(
                            &q,
                            sin_cos,
                            (&reference.pose, &reference.velocity),
                        );
                    }
                }
                let error = pose_error(&reference.pose, &q);
                if let Err(error) = check_error(&error, at) {
                    fail(run, error, lane, &mut state, &mut held, &mut alive);
                    reset = true;
                    continue;
                }
                run.metrics.push_with_saturation(
                    t,
                    &error,
                    &run.torques,
                    &wheel_speeds,
                    run.saturated,
                );
            }
            if alive == 0 {
                break;
            }
            if reset {
                (heading, motion) = enter(&robots, &state);
            }
            until_sample -= 1;
            if k == steps {
                break;
            }
            for run in &mut runs {
                run.desaturated_steps += usize::from(run.desaturated);
            }
            state = rk4_step(
                &robots,
                &state,
                (heading, &motion),
                &held,
                grid.step_length(k),
            );
            for (lane, run) in runs.iter_mut().enumerate() {
                if run.failure.is_some() {
                    continue;
                }
                let next = plant_state(&state, lane);
                if let Err(error) = check_state(&next, || At {
                    time: grid.time(k + 1),
                    step: k + 1,
                }) {
                    fail(run, error, lane, &mut state, &mut held, &mut alive);
                }
            }
            if alive == 0 {
                break;
            }
            (heading, motion) = enter(&robots, &state);
        }
        runs.map(|run| match run.failure {
            Some(error) => Err(error),
            None => {
                let mut metrics = run.metrics.finish();
                metrics.wheel_speed_desaturated_steps = Some(run.desaturated_steps);
                Ok(SimulationOutput {
                    metrics,
                    log: Vec::new(),
                    stats: IntegrationStats {
                        accepted_steps: steps,
                        rejected_steps: 0,
                        evaluations: 4 * steps,
                    },
                })
            }
        })
    }
}
