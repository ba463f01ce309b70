//! Derivative-free minimization of a cost function over a box, by ant colony optimization.
//!
//! This crate knows nothing of robots: it sees a [`CostFunction`] over [`Bounds`]. It holds
//! the paper's tuner (section 3.2, equations 29–33) and two references to judge it by:
//!
//! - [`GraphAco`] (`"graph"`): the paper's ACO. Each parameter is discretized into levels at
//!   two decimals, ants pick one level per parameter with probability ∝ τ^α η^β (eq. 29),
//!   the trail evaporates at rate ρ and each ant deposits N / L_k (eqs. 31–33). The paper
//!   leaves α, β, ρ, N and η open; the choices are documented on [`GraphAcoSettings`] and in
//!   the [`graph`] module.
//! - [`AcoR`] (`"acor"`): ACO_R of Socha & Dorigo (2008), the continuous-domain version, with
//!   its published parameters.
//! - [`RandomSearch`] (`"random"`): uniform sampling, the baseline any tuner must beat at the
//!   same [`Budget`].
//! - `ParticleSwarmOptimizer` (`"pso"`, cargo feature `pso`): argmin's particle swarm
//!   (SPSO 2011), an established method from another crate, run under the same rules.
//!
//! All four implement [`Optimizer`] and return an [`OptimizationResult`] with the best point,
//! evaluation and failure counts, and an [`IterationRecord`] per iteration. [`Method`] names
//! them (`--method`) and builds each for a colony of a given size ([`Method::optimizer`]).
//!
//! **One run driver.** The rules of a run are written once, in [`Run`], and every method runs
//! through it: the exact evaluation [`Budget`], parallel guarded evaluation, the best-so-far,
//! failure counting, the history, the progress callback and the seeded random streams.
//!
//! **Failures.** A cost that returns an error, is not finite or panics counts as +∞, is
//! counted and recorded ([`FailureRecord`] with its [`EvaluationFailure`]), deposits no
//! pheromone, and never aborts the run.
//!
//! **Parallelism and determinism.** The ants of an iteration are evaluated with one rayon
//! `par_iter` on the current pool; sampling and the pheromone update are serial and cheap.
//! Each ant draws from its own ChaCha8 stream derived from (seed, iteration, ant)
//! ([`Run::stream`]; PSO's argmin draws serially from one stream of the seed), costs are
//! collected by ant index and reduced serially in ant order, ties go to the lowest ant index:
//! the result is bit-identical for any number of threads, and depends only on the seed
//! (unless a time budget is set).
//!
//! # Example
//!
//! ```
//! use mecanum_aco::{Bounds, Budget, CostError, GraphAco, GraphAcoSettings, Optimizer};
//!
//! // A cost that fails on part of the box: failures count as +∞ and are reported.
//! let cost = |x: &[f64]| -> Result<f64, CostError> {
//!     if x[0] < -4.0 {
//!         return Err(CostError::new("unstable"));
//!     }
//!     Ok((x[0] - 2.0).powi(2) + (x[1] - 3.0).powi(2))
//! };
//! let bounds = Bounds::uniform(2, -5.0, 5.0)?;
//! let aco = GraphAco::new(GraphAcoSettings::paper())?; // 30 ants × 100 iterations
//! let mut last_best = f64::INFINITY;
//! let mut progress = |r: &mecanum_aco::IterationRecord| last_best = r.best_cost;
//!
//! // One thread or eight: the same bits.
//! let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
//! let result = pool.install(|| aco.minimize(&cost, &bounds, &Budget::unlimited(), 7, Some(&mut progress)))?;
//!
//! assert_eq!(result.evaluations, 3000);
//! assert!(result.failed_evaluations > 0);
//! assert!(result.best_cost < 1e-3);
//! assert_eq!(last_best, result.best_cost);
//! # Ok::<(), mecanum_aco::AcoError>(())
//! ```

mod acor;
mod bounds;
mod budget;
mod check;
mod cost;
mod error;
pub mod graph;
mod grid;
mod memo;
mod method;
mod optimizer;
#[cfg(feature = "pso")]
mod pso;
mod random;
mod record;
mod rng;
mod run;
pub mod test_functions;

pub use acor::{AcoR, AcoRSettings};
pub use bounds::Bounds;
pub use budget::Budget;
pub use cost::{CostFunction, evaluate_guarded};
pub use error::{AcoError, CostError, EvaluationFailure};
pub use graph::{GraphAco, GraphAcoSettings};
pub use grid::MAX_LEVELS_PER_PARAMETER;
pub use memo::Memoized;
pub use method::Method;
pub use optimizer::Optimizer;
#[cfg(feature = "pso")]
pub use pso::{ParticleSwarmOptimizer, ParticleSwarmSettings};
pub use random::{RandomSearch, RandomSearchSettings};
pub use record::{
    FailureRecord, IterationRecord, MAX_FAILURE_RECORDS, OptimizationResult, StopReason,
    population_spread,
};
pub use run::{Progress, Run};
