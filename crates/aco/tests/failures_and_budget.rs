//! Failed costs count as +∞ and are reported; budgets stop runs exactly; the callback sees
//! every iteration.

mod common;

use std::time::Duration;

use mecanum_aco::test_functions::Sphere;
use mecanum_aco::{
    AcoR, AcoRSettings, Bounds, Budget, CostError, CostFunction, EvaluationFailure,
    IterationRecord, MAX_FAILURE_RECORDS, Optimizer, StopReason,
};

use common::all_methods;

/// Fails on the half x0 < 0 of the box: an error where x1 < 0, NaN where x1 ≥ 0.
fn half_broken(x: &[f64]) -> Result<f64, CostError> {
    if x[0] < 0.0 {
        if x[1] < 0.0 {
            return Err(CostError::new("unstable closed loop"));
        }
        return Ok(f64::NAN);
    }
    Ok((x[0] - 1.0).powi(2) + (x[1] - 1.0).powi(2))
}

#[test]
fn a_cost_failing_on_half_the_box_is_survived_counted_and_reported() {
    let bounds = Bounds::uniform(2, -3.0, 3.0).unwrap();
    for method in all_methods() {
        let r = method
            .minimize(&half_broken, &bounds, &Budget::evaluations(1500), 4, None)
            .unwrap();
        let name = method.name();
        assert_eq!(r.evaluations, 1500);
        // The initial uniform samples alone put ~half of an iteration in the broken half.
        assert!(
            r.failed_evaluations > 10,
            "{name}: {}",
            r.failed_evaluations
        );
        let in_history: usize = r.history.iter().map(|h| h.failures).sum();
        assert_eq!(in_history, r.failed_evaluations, "{name}");
        assert_eq!(
            r.failures.len(),
            r.failed_evaluations.min(MAX_FAILURE_RECORDS)
        );
        assert!(r.failures.iter().all(|f| f.x[0] < 0.0));
        // Typed failures: the cost's own error and the non-finite value, each with its text.
        let reasons: Vec<&EvaluationFailure> = r.failures.iter().map(|f| &f.reason).collect();
        assert!(
            reasons
                .iter()
                .any(|f| matches!(f, EvaluationFailure::Cost(e)
                if e.message.contains("unstable closed loop"))),
            "{name}: {reasons:?}"
        );
        assert!(
            reasons.iter().any(
                |f| matches!(f, EvaluationFailure::NotFinite(c) if !c.is_finite())
                    && f.to_string().starts_with("cost is not finite: ")
            ),
            "{name}: {reasons:?}"
        );
        // Failures poisoned nothing: the optimum (1, 1) lies in the good half and is found
        // (random search only to its sampling density: 1500 points in 36 units² → ~0.05).
        assert!(r.best_cost < 0.05, "{name}: {}", r.best_cost);
        assert!(r.best_x[0] >= 0.0);
        assert!(
            r.history
                .iter()
                .all(|h| !h.best_cost.is_nan() && !h.spread.is_nan())
        );
    }
}

#[test]
fn a_panicking_cost_is_a_reported_failure() {
    let bounds = Bounds::uniform(1, -1.0, 1.0).unwrap();
    let cost = |x: &[f64]| -> Result<f64, CostError> {
        assert!(x[0] < 0.9, "cost blew up");
        Ok(x[0] * x[0])
    };
    let r = all_methods()[2]
        .minimize(&cost, &bounds, &Budget::evaluations(200), 0, None)
        .unwrap();
    assert!(r.failed_evaluations > 0);
    assert_eq!(
        r.failures[0].reason,
        EvaluationFailure::Panicked("cost blew up".to_owned())
    );
    assert_eq!(
        r.failures[0].reason.to_string(),
        "cost function panicked: cost blew up"
    );
}

#[test]
fn a_cost_that_always_fails_gives_an_infinite_best_not_an_error() {
    let bounds = Bounds::uniform(2, 0.0, 1.0).unwrap();
    let cost = |_: &[f64]| -> Result<f64, CostError> { Err(CostError::new("never")) };
    for method in all_methods() {
        let r = method
            .minimize(&cost, &bounds, &Budget::evaluations(100), 0, None)
            .unwrap();
        assert_eq!(r.failed_evaluations, 100, "{}", method.name());
        assert_eq!(r.best_cost, f64::INFINITY);
        assert_eq!(r.best_x.len(), 2);
        assert!(r.history.iter().all(|h| h.iteration_mean.is_none()));
    }
}

#[test]
fn the_evaluation_budget_is_exact_and_the_history_consistent() {
    let bounds = Bounds::uniform(2, -1.0, 1.0).unwrap();
    for method in all_methods() {
        let r = method
            .minimize(&Sphere, &bounds, &Budget::evaluations(95), 0, None)
            .unwrap();
        let name = method.name();
        assert_eq!(r.evaluations, 95, "{name}");
        assert_eq!(r.stop_reason, StopReason::EvaluationBudget, "{name}");
        assert_eq!(r.history.last().unwrap().evaluations, 95);
        // Counts increase, the best so far never gets worse, and it is the minimum of the
        // iteration bests.
        let mut running = f64::INFINITY;
        for pair in r.history.windows(2) {
            assert!(pair[1].evaluations > pair[0].evaluations);
            assert!(pair[1].best_cost <= pair[0].best_cost);
        }
        for h in &r.history {
            running = running.min(h.iteration_best);
            assert_eq!(h.best_cost, running, "{name}");
        }
        assert_eq!(r.best_cost, running);
        assert_eq!(Sphere.cost(&r.best_x).unwrap(), r.best_cost);
    }
}

#[test]
fn without_a_budget_the_methods_run_their_iterations() {
    let bounds = Bounds::uniform(2, -1.0, 1.0).unwrap();
    let expected = [
        ("graph", 3000, 100),
        ("acor", 3000, 1476),
        ("random", 3000, 100),
    ];
    for (method, (name, evaluations, records)) in all_methods().iter().zip(expected) {
        let r = method
            .minimize(&Sphere, &bounds, &Budget::unlimited(), 0, None)
            .unwrap();
        assert_eq!(r.method, name);
        assert_eq!(r.evaluations, evaluations, "{name}");
        assert_eq!(r.history.len(), records, "{name}");
        assert_eq!(r.stop_reason, StopReason::IterationsCompleted);
    }
}

#[test]
fn a_spent_time_budget_stops_before_the_first_iteration() {
    let bounds = Bounds::uniform(2, -1.0, 1.0).unwrap();
    let budget = Budget {
        max_evaluations: None,
        max_time: Some(Duration::ZERO),
    };
    let r = all_methods()[0]
        .minimize(&Sphere, &bounds, &budget, 0, None)
        .unwrap();
    assert_eq!(r.stop_reason, StopReason::TimeBudget);
    assert_eq!(r.evaluations, 0);
    assert!(r.best_x.is_empty());
}

#[test]
fn the_progress_callback_sees_every_record_in_order() {
    let bounds = Bounds::uniform(2, -1.0, 1.0).unwrap();
    let acor = AcoR::new(AcoRSettings::published()).unwrap();
    let mut seen: Vec<IterationRecord> = Vec::new();
    let mut progress = |r: &IterationRecord| seen.push(r.clone());
    let r = acor
        .minimize(
            &Sphere,
            &bounds,
            &Budget::evaluations(80),
            0,
            Some(&mut progress),
        )
        .unwrap();
    assert_eq!(seen, r.history);
    // Iteration 0 is the archive (50 evaluations), then 15 iterations of 2 ants.
    assert_eq!(seen[0].iteration, 0);
    assert_eq!(seen[0].evaluations, 50);
    assert_eq!(seen.len(), 16);
}
