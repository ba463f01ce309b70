//! The public run driver on its own, as a method written outside the crate uses it: the exact
//! allowance and the stop reason, costs in candidate order with failures as +∞, the capped
//! failure records, ties to the lowest index, and bit-identical results on 1 and 2 threads.

use mecanum_aco::{
    Bounds, Budget, CostError, EvaluationFailure, MAX_FAILURE_RECORDS, OptimizationResult, Run,
    StopReason,
};
use rand::Rng;

/// Fails (error) for x < 0, is not finite for x > 0.8, else x².
fn cost(x: &[f64]) -> Result<f64, CostError> {
    match x[0] {
        v if v < 0.0 => Err(CostError::new("negative")),
        v if v > 0.8 => Ok(f64::NAN),
        v => Ok(v * v),
    }
}

/// Random search through the driver: `iterations` of `batch` candidates from the driver's
/// streams, on a pool of `threads` threads.
fn random_search(
    threads: usize,
    budget: Budget,
    batch: usize,
    iterations: usize,
) -> OptimizationResult {
    let bounds = Bounds::uniform(1, -1.0, 1.0).expect("bounds");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        let mut run = Run::new("sketch", 9, &cost, &bounds, budget, None).expect("budget");
        for iteration in 1..=iterations {
            let n = run.allowance(batch);
            if n == 0 {
                break;
            }
            let points: Vec<Vec<f64>> = (0..n)
                .map(|k| vec![run.stream(iteration, k).random_range(-1.0..=1.0)])
                .collect();
            let costs = run.evaluate(iteration, &points);
            assert_eq!(costs.len(), points.len());
            for (x, c) in points.iter().zip(&costs) {
                // In candidate order, each failure as +∞.
                let expected = cost(x)
                    .ok()
                    .filter(|v| v.is_finite())
                    .unwrap_or(f64::INFINITY);
                assert_eq!(c.to_bits(), expected.to_bits());
            }
            run.record(iteration, &costs, &points);
        }
        run.finish()
    })
}

#[test]
fn the_budget_is_exact_and_ends_the_run() {
    // 7 + 7 + 6 = 20: the third batch is cut, the fourth finds the budget spent.
    let r = random_search(1, Budget::evaluations(20), 7, 10);
    assert_eq!(r.evaluations, 20);
    assert_eq!(r.history.len(), 3);
    assert_eq!(r.history[2].evaluations, 20);
    assert_eq!(r.stop_reason, StopReason::EvaluationBudget);
    // Spent exactly by the last iteration of the method: the iterations ended the run.
    let r = random_search(1, Budget::evaluations(21), 7, 3);
    assert_eq!(r.stop_reason, StopReason::IterationsCompleted);
    assert!(
        Run::new(
            "sketch",
            0,
            &cost,
            &Bounds::uniform(1, 0.0, 1.0).expect("bounds"),
            Budget::evaluations(0),
            None
        )
        .is_err()
    );
}

#[test]
fn failures_are_counted_typed_and_capped_and_the_best_is_finite() {
    let r = random_search(2, Budget::unlimited(), 10, 20);
    assert_eq!(r.evaluations, 200);
    // About 60 % of uniform draws on [-1, 1] fail (x < 0 or x > 0.8): far above the cap.
    assert!(
        r.failed_evaluations > MAX_FAILURE_RECORDS,
        "{}",
        r.failed_evaluations
    );
    assert_eq!(r.failures.len(), MAX_FAILURE_RECORDS);
    let in_history: usize = r.history.iter().map(|h| h.failures).sum();
    assert_eq!(in_history, r.failed_evaluations);
    for f in &r.failures {
        match &f.reason {
            EvaluationFailure::Cost(e) => assert!(f.x[0] < 0.0 && e.message == "negative"),
            EvaluationFailure::NotFinite(v) => assert!(f.x[0] > 0.8 && v.is_nan()),
            other => panic!("unexpected failure {other:?}"),
        }
    }
    assert!(r.best_cost.is_finite() && (0.0..=0.8).contains(&r.best_x[0]));
    assert_eq!(cost(&r.best_x), Ok(r.best_cost));
}

#[test]
fn ties_go_to_the_lowest_index() {
    let bounds = Bounds::uniform(1, 0.0, 1.0).expect("bounds");
    let flat = |_: &[f64]| -> Result<f64, CostError> { Ok(1.0) };
    let mut run = Run::new("flat", 0, &flat, &bounds, Budget::unlimited(), None).expect("budget");
    run.evaluate(1, &[vec![0.25], vec![0.5]]);
    run.evaluate(2, &[vec![0.75]]);
    assert_eq!(run.finish().best_x, vec![0.25]);
}

#[test]
fn one_and_two_threads_give_the_same_bits() {
    let (a, b) = (
        random_search(1, Budget::evaluations(95), 8, 20),
        random_search(2, Budget::evaluations(95), 8, 20),
    );
    assert_eq!(a.best_x, b.best_x);
    assert_eq!(a.best_cost.to_bits(), b.best_cost.to_bits());
    // The failures include NaN costs: equal because a failure compares its value by bits.
    assert_eq!(a.failures, b.failures);
    assert_eq!(a.history, b.history);
}
