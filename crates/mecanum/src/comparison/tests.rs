//! Unit tests of the comparison: the statistics on known data, and whole studies on analytic
//! costs (the particle swarm adapter's own tests are in `mecanum-aco`).

use mecanum_aco::test_functions::Rosenbrock;
use mecanum_aco::{Bounds, CostError, CostFunction, IterationRecord, Method};

use super::statistics::{PValueMethod, normal_upper_tail, rank_sum_test, u_distribution};
use super::*;

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
}

#[test]
fn summary_of_known_data() {
    let s = Summary::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).expect("finite data");
    assert_eq!(
        (s.count, s.mean, s.median, s.min, s.max),
        (8, 5.0, 4.5, 2.0, 9.0)
    );
    // Σ (v − 5)² = 32, n − 1 = 7.
    assert!((s.std - (32.0f64 / 7.0).sqrt()).abs() < 1e-15);
    let odd = Summary::of(&[3.0, 1.0, 2.0]).expect("finite data");
    assert_eq!((odd.median, odd.std), (2.0, 1.0));
    assert_eq!(Summary::of(&[1.0]).map(|s| s.std), Some(0.0));
    assert_eq!(Summary::of(&[]), None);
    assert_eq!(Summary::of(&[1.0, f64::INFINITY]), None);
}

#[test]
fn rank_sum_distribution_matches_the_tables() {
    // C(20, 10) arrangements, symmetric about n_a n_b / 2.
    let counts = u_distribution(10, 10);
    assert_eq!(counts.len(), 101);
    assert_eq!(counts.iter().sum::<f64>(), 184_756.0);
    assert!((0..=100).all(|u| counts[u] == counts[100 - u]));
    // Published critical value for n_a = n_b = 10, two-sided 5 %: U ≤ 23.
    let lower_tail = |u: usize| counts[..=u].iter().sum::<f64>() / 184_756.0;
    assert!(lower_tail(23) <= 0.025 && lower_tail(24) > 0.025);
    // n = 3, 3: complete separation has probability 1 / C(6, 3) per side.
    let a = [1.0, 2.0, 3.0];
    let b = [4.0, 5.0, 6.0];
    let test = rank_sum_test(&a, &b).expect("finite");
    assert_eq!((test.u, test.probability_lower), (9.0, 1.0));
    assert!((test.p_value - 0.1).abs() < 1e-15);
    assert_eq!(test.p_value_method, PValueMethod::Exact);
    assert_eq!(rank_sum_test(&b, &a).map(|t| t.u), Some(0.0));
}

#[test]
fn rank_sum_with_ties_uses_the_normal_approximation() {
    let a = [1.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];
    let b = [1.0, 3.0, 5.0, 8.0, 9.0, 10.0, 11.0, 12.0];
    let test = rank_sum_test(&a, &b).expect("finite");
    let mirrored = rank_sum_test(&b, &a).expect("finite");
    assert_eq!(test.u + mirrored.u, 64.0);
    assert_eq!(test.p_value_method, PValueMethod::NormalApproximation);
    assert!((test.p_value - mirrored.p_value).abs() < 1e-12);
    // P(Z > 1.959964) = 0.025 to the approximation's 1.2e-7 relative accuracy.
    assert!((normal_upper_tail(1.959_964) - 0.025).abs() < 1e-8);
    // Ties within one sample only also rule out the exact table.
    let within = rank_sum_test(&[1.0, 1.0, 2.0], &[3.0, 4.0, 5.0]).expect("finite");
    assert_eq!(within.p_value_method, PValueMethod::NormalApproximation);
    // Identical samples: no evidence at all.
    assert_eq!(
        rank_sum_test(&[2.0; 4], &[2.0; 4]).map(|t| t.p_value),
        Some(1.0)
    );
}

#[test]
fn normal_approximation_is_close_to_the_exact_p_value_without_ties() {
    let a: Vec<f64> = (0..10).map(|i| f64::from(i) * 1.3).collect();
    let b: Vec<f64> = (0..10).map(|i| f64::from(i) * 1.1 + 4.05).collect();
    let exact = rank_sum_test(&a, &b).expect("finite");
    assert_eq!(exact.p_value_method, PValueMethod::Exact);
    // One tie forces the normal approximation on nearly the same data.
    let mut tied = b.clone();
    tied[9] = a[9];
    let approximate = rank_sum_test(&a, &tied).expect("finite");
    assert_eq!(
        approximate.p_value_method,
        PValueMethod::NormalApproximation
    );
    // The tie moves U by at most one unit; with the continuity correction the normal
    // approximation is within about 0.01 of the exact p-value for 10 + 10 values.
    assert!(
        (exact.p_value - approximate.p_value).abs() < 0.05,
        "{exact:?} {approximate:?}"
    );
}

#[test]
fn best_so_far_is_that_of_the_last_finished_iteration() {
    let record = |evaluations, best_cost| IterationRecord {
        iteration: 0,
        evaluations,
        best_cost,
        iteration_best: best_cost,
        iteration_mean: None,
        spread: 0.0,
        failures: 0,
    };
    let history = [record(50, f64::INFINITY), record(80, 3.0), record(110, 2.0)];
    let at = |e| result::best_so_far_at(&history, e);
    assert_eq!(
        [at(49), at(50), at(79), at(80), at(109), at(110), at(500)],
        [None, None, None, Some(3.0), Some(3.0), Some(2.0), Some(2.0)]
    );
}

#[test]
fn evaluation_grid_and_validation() {
    let mut settings = StudySettings::new(&Method::ALL, &[0, 1], 100);
    assert_eq!(settings.evaluation_grid(), vec![30, 60, 90, 100]);
    settings.budget = 90;
    assert_eq!(settings.evaluation_grid(), vec![30, 60, 90]);
    assert!(settings.validate().is_ok());
    let field = |s: &StudySettings| match s.validate() {
        Err(ComparisonError::InvalidSetting { name, .. }) => name,
        other => panic!("expected an invalid setting, got {other:?}"),
    };
    let bad = [
        StudySettings::new(&[Method::Graph], &[0, 1], 100),
        StudySettings::new(&[Method::Graph, Method::Graph], &[0, 1], 100),
        StudySettings::new(&Method::ALL, &[0], 100),
        StudySettings::new(&Method::ALL, &[3, 3], 100),
        StudySettings::new(&Method::ALL, &[0, 1], 49),
        StudySettings::new(&[Method::Graph, Method::Random], &[0, 1], 29),
        StudySettings {
            colony: 1,
            ..StudySettings::new(&Method::ALL, &[0, 1], 100)
        },
    ];
    let names: Vec<&str> = bad.iter().map(field).collect();
    assert_eq!(
        names,
        [
            "methods", "methods", "seeds", "seeds", "budget", "budget", "colony"
        ]
    );
    assert_eq!(parse_method("pso"), Ok(Method::ParticleSwarm));
    let unknown = parse_method("cmaes").expect_err("not a tuner");
    assert_eq!(
        unknown.to_string(),
        "unknown tuner `cmaes`; expected one of graph, acor, random, pso"
    );
}

#[test]
fn whole_comparison_is_identical_with_one_and_two_threads() {
    let bounds = Bounds::uniform(4, -2.0, 2.0).expect("bounds");
    let settings = StudySettings {
        colony: 10,
        ..StudySettings::new(&Method::ALL, &[0, 1, 2, 3], 300)
    };
    let study = |threads| {
        pool(threads)
            .install(|| compare_cost(&Rosenbrock, &bounds, &settings, None))
            .expect("study")
    };
    let (one, two) = (study(1), study(2));
    assert_eq!(one, two);
    let files = |c: &Comparison| {
        (
            report::comparison_json(c).expect("json"),
            report::comparison_markdown(c),
            report::convergence_csv(c),
            figure::convergence_svg(c).expect("svg"),
        )
    };
    assert_eq!(files(&one), files(&two));
    // Every run spent the budget; the grid is every 10 evaluations.
    assert_eq!(one.evaluation_grid.len(), 30);
    for method in &one.methods {
        assert_eq!(method.runs.len(), 4);
        for run in &method.runs {
            assert_eq!(run.evaluations, 300);
            assert_eq!(run.best_so_far.last(), Some(&Some(run.best_objective)));
            assert_eq!(Rosenbrock.cost(&run.best_x), Ok(run.best_objective));
        }
        let last = method
            .curve
            .last()
            .and_then(|p| p.summary)
            .expect("final point");
        assert_eq!(last, method.final_objective);
    }
    assert_eq!(one.pairwise.len(), 6);
    let v = &one.verdict;
    assert_eq!(v.ranking[0], v.winner);
    assert_eq!(v.ranking[1], v.runner_up);
    let winner = one.method(v.winner).expect("winner").final_objective.mean;
    assert!(one.methods.iter().all(|m| m.final_objective.mean >= winner));
    assert!(v.statement.starts_with(v.winner.label()), "{}", v.statement);
}

#[test]
fn a_run_without_any_success_is_an_error_naming_it() {
    let never = |_: &[f64]| -> Result<f64, CostError> { Err(CostError::new("always unstable")) };
    let bounds = Bounds::uniform(2, 0.0, 1.0).expect("bounds");
    let settings = StudySettings::new(&[Method::Graph, Method::Random], &[4, 5], 60);
    let error = compare_cost(&never, &bounds, &settings, None).expect_err("no success");
    assert!(
        matches!(error, ComparisonError::AllCandidatesFailed { method: "graph", seed: 4, evaluations: 60, ref first_failure } if first_failure.contains("always unstable")),
        "{error}"
    );
}

#[test]
fn horizon_shortens_the_run_and_keeps_the_settling_time_inside() {
    let text = "[robot]\npreset = \"paper\"\n[trajectory]\n\
                [simulation]\nduration = 2.0\nstep = 0.01\nsettling_time = 1.5\n";
    let scenario =
        crate::scenario::Scenario::from_toml_str(text, "short.toml", std::path::Path::new("."))
            .expect("scenario");
    let short = with_horizon(&scenario, 1.0).expect("valid horizon");
    assert_eq!(short.simulation().duration, 1.0);
    assert_eq!(short.simulation().settling_time, 0.5);
    let longer = with_horizon(&scenario, 1.8).expect("valid horizon");
    assert_eq!(longer.simulation().settling_time, 1.5);
    for bad in [0.0, 0.001, f64::NAN, -1.0] {
        assert!(
            matches!(
                with_horizon(&scenario, bad),
                Err(ComparisonError::InvalidSetting {
                    name: "horizon",
                    ..
                })
            ),
            "{bad}"
        );
    }
}

#[test]
fn objective_axis_uses_whole_decades_or_a_tight_range() {
    // 1.1e-4 .. 4.6e-3 spans more than a decade: 1e-4 .. 1e-2, labels at every half decade.
    let (bottom, top, labels) = figure::objective_axis(1.1e-4, 4.6e-3);
    assert_eq!((bottom, top, labels), (-4.0, -2.0, 5));
    // 7.3e-2 .. 8.7e-2: less than a decade, a 5 % margin of the log span on each side.
    let (bottom, top, labels) = figure::objective_axis(7.3e-2, 8.7e-2);
    let span = 8.7e-2f64.log10() - 7.3e-2f64.log10();
    assert!((bottom - (7.3e-2f64.log10() - 0.05 * span)).abs() < 1e-12);
    assert!((top - (8.7e-2f64.log10() + 0.05 * span)).abs() < 1e-12);
    assert_eq!(labels, 8);
    // A single value still gets a non-empty range.
    let (bottom, top, _) = figure::objective_axis(2.0, 2.0);
    assert!(top > bottom);
}
