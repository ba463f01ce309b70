//! The particle swarm adapter (feature `pso`) under the crate's rules: the exact budget
//! (counted at the cost function), determinism over thread counts, agreement with argmin's
//! own `Executor`, failures as +∞, and its refusals.

use std::sync::atomic::{AtomicUsize, Ordering};

use mecanum_aco::test_functions::{Rosenbrock, Sphere};
use mecanum_aco::{
    AcoError, Bounds, Budget, CostError, CostFunction, EvaluationFailure, IterationRecord, Method,
    Optimizer, ParticleSwarmOptimizer, ParticleSwarmSettings,
};

mod common;

fn swarm(particles: usize, iterations: usize) -> ParticleSwarmOptimizer {
    ParticleSwarmOptimizer::new(ParticleSwarmSettings {
        particles,
        iterations,
        ..ParticleSwarmSettings::spso2011()
    })
    .expect("valid settings")
}

/// Counts its calls, to check the budget against the cost function itself.
struct Counted<C> {
    inner: C,
    calls: AtomicUsize,
}

impl<C: CostFunction> CostFunction for Counted<C> {
    fn cost(&self, x: &[f64]) -> Result<f64, CostError> {
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.inner.cost(x)
    }
}

#[test]
fn swarm_spends_the_budget_exactly_and_calls_the_cost_that_often() {
    let cost = Counted {
        inner: Sphere,
        calls: AtomicUsize::new(0),
    };
    let bounds = Bounds::uniform(4, -3.0, 3.0).expect("bounds");
    // 1000 = 30 + 32 × 30 + 10: the last iteration is cut to 10 particles.
    let result = swarm(30, 1000)
        .minimize(&cost, &bounds, &Budget::evaluations(1000), 5, None)
        .expect("run");
    assert_eq!(result.evaluations, 1000);
    assert_eq!(cost.calls.load(Ordering::Relaxed), 1000);
    assert_eq!(
        result.stop_reason,
        mecanum_aco::StopReason::EvaluationBudget
    );
    let counts: Vec<usize> = result.history.iter().map(|r| r.evaluations).collect();
    let mut expected: Vec<usize> = (1..=33).map(|k| 30 * k).collect();
    expected.push(1000);
    assert_eq!(counts, expected);
    assert_eq!(result.history[0].iteration, 0);
    // The best-so-far never increases and ends at the result's best.
    assert!(
        result
            .history
            .windows(2)
            .all(|w| w[1].best_cost <= w[0].best_cost)
    );
    assert_eq!(
        result.history.last().map(|r| r.best_cost),
        Some(result.best_cost)
    );
    assert_eq!(Sphere.cost(&result.best_x), Ok(result.best_cost));
    assert!(bounds.contains(&result.best_x));
}

#[test]
fn swarm_is_deterministic_for_a_seed_whatever_the_thread_count() {
    let bounds = Bounds::uniform(5, -2.0, 2.0).expect("bounds");
    let budget = Budget::evaluations(700);
    let swarm = swarm(20, 50);
    let run = |threads, seed| {
        common::run_on_threads(threads, &swarm, &Rosenbrock, &bounds, &budget, seed)
    };
    let (a, b, c) = (run(1, 11), run(2, 11), run(2, 12));
    assert_eq!(common::fingerprint(&a), common::fingerprint(&b));
    assert_ne!(a.best_x, c.best_x, "another seed must give another run");
}

/// The sphere as argmin sees it, to run argmin's own `Executor`.
struct ArgminSphere;

impl argmin::core::CostFunction for ArgminSphere {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        Ok(x.iter().map(|v| v * v).sum())
    }
}

#[test]
fn swarm_reproduces_argmins_own_executor() {
    use argmin::core::Executor;
    use argmin::solver::particleswarm::ParticleSwarm;
    use rand::SeedableRng;

    let (particles, iterations, seed) = (12, 25, 3);
    let bounds = Bounds::uniform(3, -4.0, 4.0).expect("bounds");
    let solver = ParticleSwarm::new((vec![-4.0; 3], vec![4.0; 3]), particles)
        .with_rng_generator(rand_chacha::ChaCha8Rng::seed_from_u64(seed));
    let reference = Executor::new(ArgminSphere, solver)
        .configure(|state| state.max_iters(iterations as u64))
        .run()
        .expect("argmin run");
    let ours = swarm(particles, iterations)
        .minimize(&Sphere, &bounds, &Budget::unlimited(), seed, None)
        .expect("run");
    // Same draws, same arithmetic: the same bits.
    assert_eq!(
        ours.best_cost.to_bits(),
        reference.state().get_best_cost().to_bits()
    );
    assert_eq!(ours.evaluations, particles * (iterations + 1));
    assert_eq!(
        ours.stop_reason,
        mecanum_aco::StopReason::IterationsCompleted
    );
}

#[test]
fn swarm_counts_failures_as_infinite_and_keeps_going() {
    let cost = |x: &[f64]| -> Result<f64, CostError> {
        if x[0] < -1.0 {
            return Err(CostError::new("unstable"));
        }
        if x[0] > 1.5 {
            return Ok(f64::NAN);
        }
        if x[1] > 1.5 {
            panic!("deliberate panic");
        }
        Ok(x[0] * x[0] + x[1] * x[1])
    };
    let bounds = Bounds::uniform(2, -2.0, 2.0).expect("bounds");
    let mut records: Vec<IterationRecord> = Vec::new();
    let mut progress = |r: &IterationRecord| records.push(r.clone());
    let result = swarm(20, 30)
        .minimize(
            &cost,
            &bounds,
            &Budget::evaluations(400),
            1,
            Some(&mut progress),
        )
        .expect("run");
    assert_eq!(result.evaluations, 400);
    assert!(result.failed_evaluations > 0);
    let failures: usize = result.history.iter().map(|r| r.failures).sum();
    assert_eq!(failures, result.failed_evaluations);
    assert!(result.failures.len() <= mecanum_aco::MAX_FAILURE_RECORDS);
    // The failure is typed, and its text is what the outputs write.
    let unstable = result
        .failures
        .iter()
        .find(|f| matches!(&f.reason, EvaluationFailure::Cost(e) if e.message == "unstable"))
        .expect("an unstable candidate is recorded");
    assert_eq!(unstable.reason.to_string(), "cost error: unstable");
    assert!(result.best_cost.is_finite() && result.best_cost < 1e-2);
    assert_eq!(
        records, result.history,
        "progress sees every record, in order"
    );
}

#[test]
fn swarm_rejects_a_budget_below_one_swarm_and_bad_settings() {
    let bounds = Bounds::uniform(2, -1.0, 1.0).expect("bounds");
    let error = swarm(30, 5)
        .minimize(&Sphere, &bounds, &Budget::evaluations(29), 0, None)
        .expect_err("too small");
    assert_eq!(
        error,
        AcoError::BudgetTooSmall {
            method: "pso",
            needed: 30,
            max_evaluations: 29
        }
    );
    let bad = ParticleSwarmSettings {
        inertia: -0.1,
        ..ParticleSwarmSettings::spso2011()
    };
    assert!(matches!(
        ParticleSwarmOptimizer::new(bad),
        Err(AcoError::InvalidSetting {
            name: "inertia",
            ..
        })
    ));
}

#[test]
fn the_method_builds_the_swarm_under_its_name() {
    let swarm = Method::ParticleSwarm
        .optimizer(12, 3)
        .expect("pso is built with the feature");
    assert_eq!(swarm.name(), Method::ParticleSwarm.name());
    let bounds = Bounds::uniform(2, -1.0, 1.0).expect("bounds");
    let result = swarm
        .minimize(&Sphere, &bounds, &Budget::unlimited(), 0, None)
        .expect("run");
    // The initialization and 3 iterations of 12 particles.
    assert_eq!(result.evaluations, 48);
    assert_eq!(result.history.len(), 4);
    assert_eq!(Method::ParticleSwarm.minimum_budget(12), 12);
    assert!(matches!(
        Method::ParticleSwarm.optimizer(1, 3),
        Err(AcoError::InvalidSetting {
            name: "particles",
            ..
        })
    ));
}
