//! The batched closed loop: several robots, or several controllers, simulated in lockstep,
//! four at a time on SIMD lanes, each lane's result bit for bit what [`crate::simulate`]
//! returns for it.
//!
//! [`simulate_batch`] takes lanes of (robot, controller, initial state) that share one
//! trajectory and one [`SimulationSettings`]: the robots of a Monte Carlo family under one
//! controller, or one robot under the candidates of a tuner, or both. The reference is
//! evaluated once per row for all lanes. The plant (the body-frame forward dynamics and the
//! RK4 step, most of the work) runs on structure-of-arrays lanes of four `f64`s, dispatched at
//! run time by `pulp` to AVX2 where the processor has it (and to plain scalar code otherwise,
//! so the binary runs on any x86-64); the control step, the actuator limits, the divergence
//! checks and the metrics run per lane with the scalar simulator's own functions.
//!
//! Bit for bit, not within a tolerance: the lanes perform the scalar code's IEEE operations in
//! its order (no fused multiply-add, no reassociation), and sin, cos and tanh are std's scalar
//! functions called per lane (`tests/batch_bits.rs` compares every field of every lane's
//! [`Metrics`](crate::Metrics) with the scalar run's, with actuator limits binding,
//! feed-forward on and off, different robots and gains, and diverging lanes).
//!
//! A lane that diverges ends with the error [`crate::simulate`] reports for it, at the same
//! row, and leaves the other lanes undisturbed. A lane the engine cannot run batched is run by
//! [`crate::simulate`] in its place, with the same result by definition: settings with the
//! Dormand–Prince integrator, the as-printed model (no body-frame form), a controller that is
//! not a control step (`Controller::as_control_step` is `None`: open loop, or a wrapper that
//! adds noise or delay), invalid settings or initial state (the error then comes from
//! `simulate`).
//!
//! ```
//! use mecanum_model::{Robot, RobotParams};
//! use mecanum_sim::{BatchLane, HybridLqr, HybridLqrSettings, PlantState, Recording,
//!     SimulationSettings, simulate, simulate_batch};
//! use mecanum_trajectories::{Circle, Trajectory};
//!
//! let circle = Circle::paper();
//! let settings = SimulationSettings {
//!     duration: 1.0,
//!     settling_time: 0.5,
//!     ..SimulationSettings::paper_circle()
//! };
//! let start = PlantState::at_rest(circle.reference(0.0).pose);
//! // Five robots with 0 %, 5 %, ... 20 % more platform mass, one design for all.
//! let robots: Vec<Robot> = (0..5)
//!     .map(|i| Robot::new(RobotParams {
//!         platform_mass: RobotParams::paper().platform_mass * (1.0 + 0.05 * i as f64),
//!         ..RobotParams::paper()
//!     }))
//!     .collect::<Result<_, _>>()?;
//! let design = HybridLqr::design(&Robot::paper(), &HybridLqrSettings::paper())?;
//! let mut controllers = vec![design; robots.len()];
//! let mut lanes: Vec<BatchLane<'_>> = robots
//!     .iter()
//!     .zip(&mut controllers)
//!     .map(|(plant, controller)| BatchLane { plant, controller, initial: start })
//!     .collect();
//! let batched = simulate_batch(&mut lanes, &circle, &settings);
//! // Each lane is the scalar run of its robot, to the last bit.
//! let mut scalar = HybridLqr::design(&Robot::paper(), &HybridLqrSettings::paper())?;
//! let alone = simulate(&robots[3], &mut scalar, &circle, start, &settings, Recording::MetricsOnly)?;
//! assert_eq!(
//!     batched[3].as_ref().map(|out| out.metrics.objective.to_bits()).ok(),
//!     Some(alone.metrics.objective.to_bits()),
//! );
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod dynamics;
mod lanes;
mod run;

use mecanum_model::Robot;
use mecanum_trajectories::Trajectory;

use crate::controller::Controller;
use crate::error::SimError;
use crate::plant::validate_initial;
use crate::settings::{Integrator, SimulationSettings};
use crate::simulate::{Recording, SimulationOutput, simulate};
use crate::state::PlantState;
use run::{ChunkRun, PreparedLane};

/// The number of lanes the engine runs in lockstep (f64 × 4: one AVX2 register).
pub const LANES: usize = 4;

/// One lane of a batch: the plant to simulate, its controller and its initial state.
pub struct BatchLane<'a> {
    /// The robot whose dynamics the lane integrates.
    pub plant: &'a Robot,
    /// The lane's controller; it is [`Controller::reset`] with the run's context, as
    /// [`crate::simulate`] does.
    pub controller: &'a mut dyn Controller,
    /// The lane's initial state.
    pub initial: PlantState,
}

/// Simulates every lane along `trajectory` under `settings`, [`LANES`] at a time in lockstep;
/// the result of lane i is, bit for bit, `simulate(lane.plant, lane.controller, trajectory,
/// lane.initial, settings, Recording::MetricsOnly)` (see the [module docs](self)).
///
/// Deterministic: the lanes are grouped in their order, and no lane's result depends on the
/// others.
pub fn simulate_batch(
    lanes: &mut [BatchLane<'_>],
    trajectory: &dyn Trajectory,
    settings: &SimulationSettings,
) -> Vec<Result<SimulationOutput, SimError>> {
    let mut results: Vec<Option<Result<SimulationOutput, SimError>>> =
        (0..lanes.len()).map(|_| None).collect();
    let batchable = settings.validate().is_ok() && settings.integrator == Integrator::Rk4;
    let mut prepared: Vec<(usize, PreparedLane)> = Vec::with_capacity(lanes.len());
    for (index, lane) in lanes.iter_mut().enumerate() {
        match batchable.then(|| prepare(lane, settings)).flatten() {
            Some(ready) => prepared.push((index, ready)),
            None => {
                results[index] = Some(simulate(
                    lane.plant,
                    lane.controller,
                    trajectory,
                    lane.initial,
                    settings,
                    Recording::MetricsOnly,
                ));
            }
        }
    }
    let arch = pulp::Arch::new();
    for chunk in prepared.chunks(LANES) {
        // A short last chunk repeats its first lane in the empty lanes; their results are
        // dropped.
        let lane = |i: usize| &chunk[if i < chunk.len() { i } else { 0 }].1;
        let outputs = arch.dispatch(ChunkRun {
            lanes: [lane(0), lane(1), lane(2), lane(3)],
            trajectory,
            settings,
        });
        for ((index, _), output) in chunk.iter().zip(outputs) {
            results[*index] = Some(output);
        }
    }
    // Every lane was either simulated alone or in its chunk: all are `Some`.
    results.into_iter().flatten().collect()
}

/// The lane ready for the batched loop, or `None` when it must run alone: an invalid initial
/// state, the as-printed model, or a controller that is not a control step after its reset.
fn prepare(lane: &mut BatchLane<'_>, settings: &SimulationSettings) -> Option<PreparedLane> {
    validate_initial(&lane.initial).ok()?;
    let constants = lane.plant.body_dynamics_constants()?;
    lane.controller.reset(&settings.run_context());
    let step = lane.controller.as_control_step()?.clone();
    Some(PreparedLane {
        constants,
        step,
        initial: lane.initial,
    })
}
