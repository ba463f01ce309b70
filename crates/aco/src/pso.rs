//! Particle swarm optimization (argmin's `ParticleSwarm`, feature `pso`) behind the crate's
//! [`Optimizer`] interface, run by the same driver ([`Run`]) as the crate's own methods, so
//! that it follows the same budget, failure and determinism rules.
//!
//! argmin implements the canonical PSO of Zambrano-Bigiarini, Clerc & Rojas, "Standard
//! Particle Swarm Optimisation 2011 at CEC-2013" (IEEE CEC 2013, doi:10.1109/CEC.2013.6557848),
//! section II.A: each particle moves with velocity v ← w v + U(0, c₁)(p − x) + U(0, c₂)(g − x),
//! p its own best and g the swarm's best, and positions are clamped to the box. Its defaults
//! are SPSO 2011's w = 1/(2 ln 2) ≈ 0.721 and c₁ = c₂ = 1/2 + ln 2 ≈ 1.193.
//!
//! The adapter drives argmin's solver itself (`Solver::init`, then `Solver::next_iter` once
//! per iteration, with `State::update` after each, as argmin's `Executor` does) instead of
//! using the `Executor`, so that it can
//! - stop exactly at the evaluation budget: before each iteration it asks the driver what
//!   remains ([`Run::allowance`]); particles beyond that get +∞ without being evaluated, and
//!   the run ends;
//! - evaluate a swarm's particles through the driver ([`Run::evaluate`]: in parallel with
//!   rayon, collected by particle index, failures as +∞, counted and recorded) although
//!   argmin is built without its `rayon` feature, by overriding `bulk_cost`;
//! - record the history and call `progress` after every iteration ([`Run::record`]).
//!
//! Randomness: argmin draws every random number itself, serially (initial positions and
//! velocities, then the two uniform factors per particle and parameter), from one generator,
//! so the adapter gives it one ChaCha8 stream seeded with `seed` instead of the driver's
//! per-candidate streams ([`Run::stream`]); the result still depends on the seed only, never
//! on the thread count.
//! The swarm's initialization is iteration 0 of the history, like ACO_R's archive.

use std::cell::RefCell;

use argmin::core::{
    CostFunction as ArgminCostFunction, Error as ArgminError, PopulationState, Problem, SendAlias,
    Solver, State, SyncAlias,
};
use argmin::solver::particleswarm::{Particle, ParticleSwarm};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::bounds::Bounds;
use crate::budget::Budget;
use crate::check::{check, check_at_least_two, check_positive_count};
use crate::cost::CostFunction;
use crate::error::AcoError;
use crate::optimizer::Optimizer;
use crate::record::{IterationRecord, OptimizationResult};
use crate::run::Run;

/// The method's name, [`crate::Method::ParticleSwarm`]'s (a test checks that they agree).
const NAME: &str = "pso";

/// Settings of [`ParticleSwarmOptimizer`].
#[derive(Debug, Clone, PartialEq)]
pub struct ParticleSwarmSettings {
    /// Particles, ≥ 2 (SPSO 2011: 40). All of them are evaluated at initialization, so the
    /// evaluation budget must be at least this.
    pub particles: usize,
    /// Iterations after the initialization, ≥ 1 (default 74: 40 × 75 = 3000 evaluations,
    /// the paper's ACO budget); an evaluation budget may end the run earlier.
    pub iterations: usize,
    /// Inertia weight w, ≥ 0 (SPSO 2011: 1/(2 ln 2)).
    pub inertia: f64,
    /// Cognitive acceleration c₁, ≥ 0 (SPSO 2011: 1/2 + ln 2).
    pub cognitive: f64,
    /// Social acceleration c₂, ≥ 0 (SPSO 2011: 1/2 + ln 2).
    pub social: f64,
}

impl ParticleSwarmSettings {
    /// SPSO 2011's swarm of 40 particles with its coefficients (argmin's defaults), for 3000
    /// evaluations.
    pub fn spso2011() -> Self {
        let ln2 = std::f64::consts::LN_2;
        Self {
            particles: 40,
            iterations: 74,
            inertia: 1.0 / (2.0 * ln2),
            cognitive: 0.5 + ln2,
            social: 0.5 + ln2,
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`AcoError::InvalidSetting`] naming the first field out of range.
    pub fn validate(&self) -> Result<(), AcoError> {
        check_at_least_two("particles", self.particles)?;
        check_positive_count("iterations", self.iterations)?;
        for (name, value) in [
            ("inertia", self.inertia),
            ("cognitive", self.cognitive),
            ("social", self.social),
        ] {
            check(
                name,
                value,
                value.is_finite() && value >= 0.0,
                "a finite number >= 0",
            )?;
        }
        Ok(())
    }
}

impl Default for ParticleSwarmSettings {
    /// Same as [`ParticleSwarmSettings::spso2011`].
    fn default() -> Self {
        Self::spso2011()
    }
}

/// Particle swarm optimization (method name `"pso"`), argmin's `ParticleSwarm` run by the
/// crate's driver; see the module docs.
///
/// ```
/// use mecanum_aco::test_functions::Sphere;
/// use mecanum_aco::{Bounds, Budget, Optimizer, ParticleSwarmOptimizer, ParticleSwarmSettings};
///
/// let pso = ParticleSwarmOptimizer::new(ParticleSwarmSettings::spso2011())?;
/// let bounds = Bounds::uniform(3, -5.0, 5.0)?;
/// let result = pso.minimize(&Sphere, &bounds, &Budget::evaluations(1000), 1, None)?;
/// assert_eq!(result.evaluations, 1000); // the initial 40, then 24 iterations of 40
/// assert!(result.best_cost < 1e-3);
/// # Ok::<(), mecanum_aco::AcoError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ParticleSwarmOptimizer {
    settings: ParticleSwarmSettings,
}

impl ParticleSwarmOptimizer {
    /// The method with validated settings.
    ///
    /// # Errors
    /// As [`ParticleSwarmSettings::validate`].
    pub fn new(settings: ParticleSwarmSettings) -> Result<Self, AcoError> {
        settings.validate()?;
        Ok(Self { settings })
    }

    /// Its settings.
    pub fn settings(&self) -> &ParticleSwarmSettings {
        &self.settings
    }
}

/// The run as argmin's cost calls see it: the driver, and the batch of the current iteration
/// (what the budget allows it, and what it evaluated, for its record).
struct SwarmRun<'a, 'p> {
    run: Run<'a, 'p>,
    iteration: usize,
    allowance: usize,
    points: Vec<Vec<f64>>,
    costs: Vec<f64>,
}

impl<'a, 'p> SwarmRun<'a, 'p> {
    /// Opens `iteration` with up to `particles` evaluations; `false` when the budget is spent
    /// (the driver keeps the stop reason).
    fn allow(&mut self, iteration: usize, particles: usize) -> bool {
        self.iteration = iteration;
        self.allowance = self.run.allowance(particles);
        self.allowance > 0
    }

    /// Evaluates the first points the allowance covers through the driver and returns a cost
    /// for every point: theirs (failures as +∞), then +∞ for the rest, which are neither
    /// evaluated nor counted. Spends the allowance.
    fn evaluate(&mut self, mut points: Vec<Vec<f64>>) -> Vec<f64> {
        let total = points.len();
        points.truncate(self.allowance.min(total));
        self.allowance = 0;
        let mut costs = self.run.evaluate(self.iteration, &points);
        self.costs.clone_from(&costs);
        self.points = points;
        costs.resize(total, f64::INFINITY);
        costs
    }

    /// The iteration's record: the population whose spread is measured is the evaluated
    /// particles.
    fn record(&mut self) {
        self.run.record(self.iteration, &self.costs, &self.points);
    }
}

/// The cost as argmin sees it: every call goes through the run's driver. A `RefCell`, not a
/// lock: argmin (built without its `rayon` feature) calls the cost from this thread only, and
/// never while an earlier call is running.
struct SwarmCost<'r, 'a, 'p> {
    run: &'r RefCell<SwarmRun<'a, 'p>>,
}

impl ArgminCostFunction for SwarmCost<'_, '_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    /// One candidate, within the budget like [`SwarmCost::bulk_cost`] (argmin's particle swarm
    /// only calls `bulk_cost`).
    fn cost(&self, param: &Vec<f64>) -> Result<f64, ArgminError> {
        Ok(self
            .run
            .borrow_mut()
            .evaluate(vec![param.clone()])
            .first()
            .copied()
            .unwrap_or(f64::INFINITY))
    }

    /// The swarm's particles, evaluated in parallel within the budget (see [`SwarmRun`]).
    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<f64>, ArgminError>
    where
        P: std::borrow::Borrow<Vec<f64>> + SyncAlias,
        f64: SendAlias,
        Self: SyncAlias,
    {
        let points: Vec<Vec<f64>> = params.iter().map(|p| p.borrow().clone()).collect();
        Ok(self.run.borrow_mut().evaluate(points))
    }
}

/// argmin reports errors as `anyhow`-style values; its particle swarm only fails on settings
/// [`ParticleSwarmSettings::validate`] already rejects, or on an internal inconsistency.
/// `Optimizer` can only return an [`AcoError`], so such an error is reported as a rejected
/// setting of the swarm, with argmin's message.
fn argmin_failure(error: &ArgminError) -> AcoError {
    AcoError::InvalidSetting {
        name: "particle_swarm",
        value: error.to_string(),
        expected: "settings argmin's ParticleSwarm accepts",
    }
}

type SwarmState = PopulationState<Particle<Vec<f64>, f64>, f64>;

impl Optimizer for ParticleSwarmOptimizer {
    fn name(&self) -> &'static str {
        NAME
    }

    fn minimize(
        &self,
        cost: &dyn CostFunction,
        bounds: &Bounds,
        budget: &Budget,
        seed: u64,
        progress: Option<&mut dyn FnMut(&IterationRecord)>,
    ) -> Result<OptimizationResult, AcoError> {
        let s = &self.settings;
        let run = Run::new(NAME, seed, cost, bounds, *budget, progress)?;
        budget.require_at_least(NAME, s.particles)?;
        let swarm_run = RefCell::new(SwarmRun {
            run,
            iteration: 0,
            allowance: 0,
            points: Vec::new(),
            costs: Vec::new(),
        });
        let mut problem = Problem::new(SwarmCost { run: &swarm_run });
        let mut solver = ParticleSwarm::new(
            (bounds.lower().to_vec(), bounds.upper().to_vec()),
            s.particles,
        )
        .with_inertia_factor(s.inertia)
        .and_then(|pso| pso.with_cognitive_factor(s.cognitive))
        .and_then(|pso| pso.with_social_factor(s.social))
        .map_err(|e| argmin_failure(&e))?
        .with_rng_generator(ChaCha8Rng::seed_from_u64(seed));

        let mut state: Option<SwarmState> = None;
        for iteration in 0..=s.iterations {
            if !swarm_run.borrow_mut().allow(iteration, s.particles) {
                break;
            }
            let (mut next, _) = match state.take() {
                None => solver.init(&mut problem, PopulationState::new()),
                Some(current) => solver.next_iter(&mut problem, current),
            }
            .map_err(|e| argmin_failure(&e))?;
            next.update();
            state = Some(next);
            swarm_run.borrow_mut().record();
        }
        drop(problem);
        Ok(swarm_run.into_inner().run.finish())
    }
}
