//! Unit tests of the tuning layer: the search box, the cost adapter (against direct runs of the
//! scenario layer), error mapping, determinism across thread counts, and the reports.
//!
//! Scenarios are short (0.2–1 s) to keep the opt-level-1 test build fast; the code path is
//! the one `mecanum tune` runs on the paper's 15.7 s circle.

use std::path::Path;

use mecanum_aco::{CostFunction, Method};
use mecanum_sim::Recording;

use super::report::{HISTORY_HEADER, best_json, history_csv};
use super::*;
use crate::scenario::Scenario;

const PAPER_Q: [f64; 4] = [12.59, 27.35, 18.22, 14.87];
const PAPER_R: [f64; 4] = [4.36, 5.88, 7.21, 7.28];

fn scenario(text: &str, source: &str) -> Scenario {
    let text = crate::scenario::test_support::naming_the_paper_robot(text);
    Scenario::from_toml_str(&text, source, Path::new(".")).expect("valid scenario")
}

/// The paper's circle for 0.2 s, starting on the reference at rest (the default initial
/// state) with the paper's weights (the defaults).
fn short_circle() -> Scenario {
    scenario(
        "[simulation]\nduration = 0.2\nstep = 0.002\nsettling_time = 0.1\n",
        "short-circle.toml",
    )
}

/// The paper's figure-eight for 0.2 s.
fn short_infinity() -> Scenario {
    scenario(
        "[trajectory]\nkind = \"infinity\"\n[simulation]\nduration = 0.2\nstep = 0.002\n\
         settling_time = 0.1\n",
        "short-infinity.toml",
    )
}

fn small(method: Method, seed: u64) -> TuningSettings {
    TuningSettings {
        method,
        ants: 6,
        iterations: 3,
        seed,
        ..TuningSettings::paper()
    }
}

#[test]
fn paper_bounds_are_zero_to_thirty_with_r_kept_positive() {
    let b = paper_bounds();
    assert_eq!(b.dimension(), 8);
    assert_eq!(b.lower(), &[0.0, 0.0, 0.0, 0.0, 0.01, 0.01, 0.01, 0.01]);
    assert_eq!(b.upper(), &[30.0; 8]);
    // The paper's tuned weights (equations 35–36) lie inside the box.
    assert!(b.contains(&join_parameters(PAPER_Q, PAPER_R)));
}

#[test]
fn parameters_split_and_join_in_the_documented_order() {
    let x = join_parameters(PAPER_Q, PAPER_R);
    assert_eq!(x[0], 12.59);
    assert_eq!(x[4], 4.36);
    assert_eq!(split_parameters(&x), Some((PAPER_Q, PAPER_R)));
    assert_eq!(split_parameters(&x[..7]), None);
    assert_eq!(split_parameters(&[0.0; 9]), None);
    assert_eq!(PARAMETER_NAMES[0], "q1");
    assert_eq!(PARAMETER_NAMES[7], "r4");
}

#[test]
fn cost_of_the_files_weights_is_the_scenarios_own_objective() {
    // Same code path (with_weights with the same values, then run), hence the same bits.
    let scenarios = [short_circle()];
    let direct = scenarios[0]
        .run(Recording::MetricsOnly)
        .expect("runs")
        .metrics
        .objective;
    let cost = ControllerCost::new(&scenarios).expect("hybrid LQR");
    let x = join_parameters(PAPER_Q, PAPER_R);
    assert_eq!(cost.cost(&x), Ok(direct));
    assert!(direct > 0.0, "starting at rest, the robot lags: {direct}");
}

#[test]
fn cost_changes_with_the_weights() {
    // The cost really is a function of x: a much stiffer inner loop (Q/R = 3000 instead of
    // about 3) catches up with the reference faster.
    let scenarios = [short_circle()];
    let cost = ControllerCost::new(&scenarios).expect("hybrid LQR");
    let paper = cost.cost(&join_parameters(PAPER_Q, PAPER_R)).expect("runs");
    let stiff = cost
        .cost(&join_parameters([30.0; 4], [0.01; 4]))
        .expect("runs");
    let direct = scenarios[0]
        .with_weights([30.0; 4], [0.01; 4])
        .expect("valid weights")
        .run(Recording::MetricsOnly)
        .expect("runs")
        .metrics
        .objective;
    assert_eq!(stiff, direct);
    assert!(stiff < paper, "stiff {stiff} vs paper {paper}");
}

#[test]
fn cost_of_several_scenarios_is_their_mean_in_order() {
    let scenarios = [short_circle(), short_infinity()];
    let cost = ControllerCost::new(&scenarios).expect("hybrid LQR");
    let q = [3.0, 4.0, 5.0, 6.0];
    let r = [0.5, 1.0, 1.5, 2.0];
    let each: Vec<f64> = scenarios
        .iter()
        .map(|s| {
            s.with_weights(q, r)
                .expect("valid")
                .run(Recording::MetricsOnly)
                .expect("runs")
                .metrics
                .objective
        })
        .collect();
    assert_eq!(cost.objectives(q, r), Ok(each.clone()));
    assert_eq!(
        cost.cost(&join_parameters(q, r)),
        Ok((each[0] + each[1]) / 2.0)
    );
    assert_ne!(each[0], each[1], "two different trajectories");
}

#[test]
fn rejected_weights_are_cost_errors_naming_the_file_and_key() {
    let scenarios = [short_circle()];
    let cost = ControllerCost::new(&scenarios).expect("hybrid LQR");
    // R = 0 is outside the bounds, but a caller may still ask: with_weights refuses it.
    let mut x = join_parameters(PAPER_Q, PAPER_R);
    x[6] = 0.0;
    let e = cost.cost(&x).expect_err("R must be positive definite");
    assert!(
        e.message.contains("short-circle.toml") && e.message.contains("controller.r[2]"),
        "{e}"
    );
    let mut x = join_parameters(PAPER_Q, PAPER_R);
    x[1] = -1.0;
    let e = cost.cost(&x).expect_err("Q must be positive semi-definite");
    assert!(e.message.contains("controller.q[1]"), "{e}");
    let mut x = join_parameters(PAPER_Q, PAPER_R);
    x[3] = f64::NAN;
    assert!(cost.cost(&x).is_err());
    let e = cost.cost(&[1.0; 7]).expect_err("wrong length");
    assert!(e.message.contains("expected 8 parameters"), "{e}");
}

#[test]
fn a_diverging_run_is_a_cost_error() {
    // At a 5 ms RK4 step the stiffest corner of the box (Q/R = 3000) is numerically unstable:
    // the run leaves the simulator's speed bounds within a few steps.
    let scenarios = [scenario(
        "[simulation]\nduration = 0.2\nstep = 0.005\nsettling_time = 0.1\n",
        "coarse.toml",
    )];
    let cost = ControllerCost::new(&scenarios).expect("hybrid LQR");
    let e = cost
        .cost(&join_parameters([30.0; 4], [0.01; 4]))
        .expect_err("diverges");
    assert!(
        e.message.contains("coarse.toml") && e.message.contains("diverged"),
        "{e}"
    );
    // The paper's weights are soft enough for that step.
    assert!(cost.cost(&join_parameters(PAPER_Q, PAPER_R)).is_ok());
}

#[test]
fn only_hybrid_lqr_scenarios_can_be_tuned() {
    let open = scenario(
        "[controller]\nkind = \"open-loop\"\ntorque = [0.0, 0.0, 0.0, 0.0]\n\
         [simulation]\nduration = 0.2\nsettling_time = 0.1\n",
        "open.toml",
    );
    let scenarios = [short_circle(), open];
    let e = ControllerCost::new(&scenarios).expect_err("open loop has no Q, R");
    assert_eq!(
        e,
        TuningError::NotHybridLqr {
            file: "open.toml".to_owned(),
            kind: "open-loop"
        }
    );
    assert!(
        e.to_string()
            .starts_with("open.toml: key `controller.kind`")
    );
    assert_eq!(
        ControllerCost::new(&[]).expect_err("empty"),
        TuningError::NoScenarios
    );
    assert!(matches!(
        tune(&scenarios, &small(Method::Graph, 1), None),
        Err(TuningError::NotHybridLqr { .. })
    ));
}

#[test]
fn invalid_settings_name_the_setting() {
    let scenarios = [short_circle()];
    for (ants, iterations, name) in [(0, 3, "ants"), (3, 0, "iterations")] {
        let settings = TuningSettings {
            ants,
            iterations,
            ..TuningSettings::paper()
        };
        match tune(&scenarios, &settings, None) {
            Err(TuningError::InvalidSetting { name: n, .. }) => assert_eq!(n, name),
            other => panic!("expected an invalid `{name}`, got {other:?}"),
        }
    }
    let overflow = TuningSettings {
        ants: usize::MAX,
        iterations: 2,
        ..TuningSettings::paper()
    };
    assert!(matches!(
        overflow.evaluation_budget(),
        Err(TuningError::InvalidSetting { .. })
    ));
    // ACO_R evaluates its 50-solution archive first: 6 × 3 = 18 evaluations cannot pay for it.
    let e = tune(&scenarios, &small(Method::AcoR, 1), None).expect_err("budget too small");
    assert!(matches!(e, TuningError::Optimizer(_)), "{e:?}");
    assert!(e.to_string().contains("needs at least 50"), "{e}");
}

#[test]
fn every_method_spends_exactly_the_budget() {
    let scenarios = [short_circle()];
    for method in TUNING_METHODS {
        let settings = TuningSettings {
            method,
            ants: 7,
            iterations: 9, // 63 evaluations: enough for ACO_R's archive of 50
            seed: 3,
            ..TuningSettings::paper()
        };
        let result = tune(&scenarios, &settings, None).expect("tunes");
        assert_eq!(result.evaluations, 63, "{method}");
        let last = result.optimization.history.last().expect("history");
        assert_eq!(last.evaluations, 63, "{method}");
        assert_eq!(last.best_cost, result.objective, "{method}");
        assert!(paper_bounds().contains(&join_parameters(result.q, result.r)));
    }
}

#[test]
fn tuning_is_bit_identical_for_one_and_two_threads() {
    let scenarios = [short_circle(), short_infinity()];
    let run = |threads: usize, method: Method| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        let mut seen = Vec::new();
        let mut progress = |r: &mecanum_aco::IterationRecord| seen.push(r.clone());
        let result = pool
            .install(|| tune(&scenarios, &small(method, 11), Some(&mut progress)))
            .expect("tunes");
        assert_eq!(
            seen, result.optimization.history,
            "progress sees every record"
        );
        result
    };
    for method in [Method::Graph, Method::Random] {
        let (one, two) = (run(1, method), run(2, method));
        // Everything but the wall-clock time.
        assert_eq!((one.q, one.r), (two.q, two.r));
        assert_eq!(one.objective.to_bits(), two.objective.to_bits());
        assert_eq!(one.optimization.history, two.optimization.history);
        assert_eq!(one.scenarios, two.scenarios);
        assert_eq!(
            best_json(&one).expect("json"),
            best_json(&two).expect("json")
        );
    }
}

#[test]
fn result_reports_per_scenario_objectives_and_the_baseline() {
    let scenarios = [short_circle(), short_infinity()];
    let result = tune(&scenarios, &small(Method::Graph, 5), None).expect("tunes");
    assert_eq!(result.scenarios.len(), 2);
    // The reported cost is the mean of the tuned weights' objectives, recomputed bit for bit.
    let mean = (result.scenarios[0].tuned + result.scenarios[1].tuned) / 2.0;
    assert_eq!(result.objective, mean);
    // The baseline is each scenario run as written.
    for (entry, s) in result.scenarios.iter().zip(&scenarios) {
        let own = s
            .run(Recording::MetricsOnly)
            .expect("runs")
            .metrics
            .objective;
        assert_eq!(entry.baseline, Some(own));
        assert_eq!(entry.source, s.source());
    }
    let baseline = result.baseline_objective.expect("both run");
    assert_eq!(
        baseline,
        (result.scenarios[0].baseline.expect("runs") + result.scenarios[1].baseline.expect("runs"))
            / 2.0
    );
}

#[test]
fn every_candidate_failing_is_reported_not_hidden() {
    // A reference that runs away at 1e5 m/s: the position-error bound (1e4 m) trips at
    // t ≈ 0.1 s for any weights (no robot covers 1e4 m in 0.1 s without passing the 1e3 m/s
    // speed bound first). A start far from the reference is refused when the file is read.
    let far = scenario(
        "[trajectory]\nkind = \"line\"\nvelocity = [1e5, 0.0]\n\
         [simulation]\nduration = 0.2\nstep = 0.002\nsettling_time = 0.1\n",
        "far.toml",
    );
    let e = tune(&[far], &small(Method::Random, 1), None).expect_err("nothing can be simulated");
    match &e {
        TuningError::AllCandidatesFailed {
            evaluations,
            first_failure,
        } => {
            assert_eq!(*evaluations, 18);
            assert!(first_failure.contains("far.toml"), "{first_failure}");
        }
        other => panic!("expected AllCandidatesFailed, got {other:?}"),
    }
}

#[test]
fn tuned_weights_beat_the_papers_from_rest_without_feed_forward() {
    // Starting at rest on a circle that moves at 0.4 m/s, without the dynamic feed-forward, the
    // inner LQR loop alone must bring the wheels up to speed, so the tracking error depends
    // strongly on Q and R (with feed-forward and a start on the moving reference, every
    // candidate would track to ~1e-16 and the comparison would be empty). The paper's weights
    // (Q/R ≈ 3) were tuned for their own run, and most of the box is worse than them: uniform
    // random search with the same budget and seed only gets to 0.62 of their objective
    // (measured: 6.2e-3 vs 1.0e-2). The paper's ACO must get below half of it, and below random
    // search: a tuner that ignored the cost would be no better than random search.
    let text = "[controller]\nfeedforward = false\n\
                [simulation]\nduration = 1.0\nstep = 0.002\nsettling_time = 0.5\n";
    let scenarios = [scenario(text, "rest.toml")];
    let paper = scenarios[0]
        .run(Recording::MetricsOnly)
        .expect("runs")
        .metrics
        .objective;
    let settings = TuningSettings {
        method: Method::Graph,
        ants: 20,
        iterations: 15,
        seed: DEFAULT_SEED,
        ..TuningSettings::paper()
    };
    let result = tune(&scenarios, &settings, None).expect("tunes");
    let random = tune(
        &scenarios,
        &TuningSettings {
            method: Method::Random,
            ..settings
        },
        None,
    )
    .expect("tunes");
    assert_eq!(result.baseline_objective, Some(paper));
    assert!(
        result.objective < 0.5 * paper && result.objective < random.objective,
        "ACO {} (Q {:?}, R {:?}), random search {}, paper {paper}",
        result.objective,
        result.q,
        result.r,
        random.objective
    );
    // The best-so-far never increases and ends at the reported objective.
    let history = &result.optimization.history;
    assert!(history.windows(2).all(|w| w[1].best_cost <= w[0].best_cost));
    assert!(history.iter().all(|r| r.iteration_best >= result.objective));
    assert_eq!(history.last().map(|r| r.best_cost), Some(result.objective));
}

#[test]
fn history_csv_has_one_row_per_iteration_in_round_trip_form() {
    let scenarios = [short_circle()];
    let result = tune(&scenarios, &small(Method::Graph, 2), None).expect("tunes");
    let csv = history_csv(&result.optimization.history);
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(HISTORY_HEADER));
    assert!(HISTORY_HEADER.starts_with("iteration,evaluations,best_objective,"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3);
    for (row, record) in rows.iter().zip(&result.optimization.history) {
        assert_eq!(row.len(), 7);
        assert_eq!(row[0].parse::<usize>(), Ok(record.iteration));
        assert_eq!(row[1].parse::<usize>(), Ok(record.evaluations));
        // Round trip: the text parses back to the same bits.
        assert_eq!(
            row[2].parse::<f64>().map(f64::to_bits),
            Ok(record.best_cost.to_bits())
        );
        assert_eq!(row[6].parse::<usize>(), Ok(record.failures));
    }
    assert!(csv.ends_with('\n'));
}

#[test]
fn best_json_has_the_contract_keys_and_round_trips() {
    let scenarios = [short_circle()];
    let result = tune(&scenarios, &small(Method::Random, 4), None).expect("tunes");
    let text = best_json(&result).expect("json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    for key in [
        "q",
        "r",
        "objective",
        "evaluations",
        "failed_evaluations",
        "method",
        "seed",
        "ants",
        "iterations",
        "scenarios",
    ] {
        assert!(v.get(key).is_some(), "best.json lacks `{key}`");
    }
    assert_eq!(v["method"], "random");
    assert_eq!(v["seed"], 4);
    assert_eq!(v["evaluations"], 18);
    assert_eq!(v["objective"].as_f64(), Some(result.objective));
    let q: Vec<f64> = serde_json::from_value(v["q"].clone()).expect("q is a list");
    assert_eq!(q, result.q);
    assert_eq!(v["scenarios"][0]["source"], "short-circle.toml");
    assert!(text.ends_with("}\n"));
}

/// From rest without feed-forward, 1 s at a 2 ms step: the weights and K_p matter.
fn rest_circle() -> Scenario {
    scenario(
        "[controller]\nfeedforward = false\n\
         [simulation]\nduration = 1.0\nstep = 0.002\nsettling_time = 0.5\n",
        "rest.toml",
    )
}

#[test]
fn search_bounds_add_the_kinematic_gain_as_a_ninth_parameter() {
    assert_eq!(search_bounds(false), paper_bounds());
    assert_eq!(parameter_names(false), PARAMETER_NAMES.as_slice());
    let b = search_bounds(true);
    assert_eq!(b.dimension(), 9);
    assert_eq!(&b.lower()[..8], paper_bounds().lower());
    assert_eq!(&b.upper()[..8], paper_bounds().upper());
    assert_eq!(
        (b.lower()[8], b.upper()[8]),
        (KINEMATIC_GAIN_LOWER_BOUND, KINEMATIC_GAIN_UPPER_BOUND)
    );
    assert_eq!(
        (KINEMATIC_GAIN_LOWER_BOUND, KINEMATIC_GAIN_UPPER_BOUND),
        (0.5, 20.0)
    );
    assert_eq!(parameter_names(true).len(), 9);
    assert_eq!(parameter_names(true)[8], "kp");
    // The paper's K_p = 5 is inside.
    let paper = Candidate {
        q: PAPER_Q,
        r: PAPER_R,
        kinematic_gain: Some(5.0),
    };
    assert!(b.contains(&paper.parameters()));
    assert_eq!(
        Candidate::from_parameters(&paper.parameters(), true),
        Some(paper)
    );
    let eight = join_parameters(PAPER_Q, PAPER_R);
    assert_eq!(
        Candidate::from_parameters(&eight, false).map(|c| c.kinematic_gain),
        Some(None)
    );
    assert_eq!(Candidate::from_parameters(&eight, true), None);
    assert_eq!(Candidate::from_parameters(&paper.parameters(), false), None);
}

#[test]
fn objectives_are_their_documented_formulas() {
    let run = RunMeasures {
        tracking: 0.003,
        effort: 32.0,
        peak_abs_torque: 6.0,
        duration: 2.0,
    };
    assert_eq!(run.rms_torque(), 4.0);
    assert_eq!(Objective::Paper.cost(&run).to_bits(), 0.003f64.to_bits());
    assert_eq!(Objective::Effort { weight: 0.0 }.cost(&run), 0.003);
    assert_eq!(
        Objective::Effort { weight: 1e-3 }.cost(&run),
        0.003 + 1e-3 * 4.0
    );
    assert_eq!(Objective::effort(), Objective::Effort { weight: 2e-3 });
    // Within the bound, the paper's objective; above it, scaled by peak / bound.
    assert_eq!(Objective::TorqueBound { bound: 6.0 }.cost(&run), 0.003);
    assert_eq!(Objective::TorqueBound { bound: 10.0 }.cost(&run), 0.003);
    assert_eq!(
        Objective::TorqueBound { bound: 1.5 }.cost(&run),
        0.003 * 4.0
    );
    assert_eq!(Objective::default(), Objective::Paper);
    assert_eq!(
        [
            Objective::Paper.name(),
            Objective::effort().name(),
            Objective::TorqueBound { bound: 1.0 }.name()
        ],
        OBJECTIVE_NAMES
    );
    for (bad, name) in [
        (Objective::Effort { weight: -1e-3 }, "effort-weight"),
        (Objective::Effort { weight: f64::NAN }, "effort-weight"),
        (Objective::TorqueBound { bound: 0.0 }, "torque-bound"),
        (
            Objective::TorqueBound {
                bound: f64::INFINITY,
            },
            "torque-bound",
        ),
    ] {
        match bad.validate() {
            Err(TuningError::InvalidSetting { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{bad:?}: expected an invalid `{name}`, got {other:?}"),
        }
        let settings = TuningSettings {
            objective: bad,
            ..small(Method::Graph, 1)
        };
        assert!(matches!(
            tune(&[short_circle()], &settings, None),
            Err(TuningError::InvalidSetting { .. })
        ));
    }
}

#[test]
fn effort_cost_adds_the_weighted_rms_torque_of_the_run() {
    let scenarios = [short_circle(), short_infinity()];
    let x = join_parameters(PAPER_Q, PAPER_R);
    let paper = ControllerCost::new(&scenarios).expect("hybrid LQR");
    let same = ControllerCost::with_options(&scenarios, Objective::Paper, false).expect("valid");
    assert_eq!(
        paper.cost(&x).map(f64::to_bits),
        same.cost(&x).map(f64::to_bits)
    );
    let w = 2e-3;
    let effort = ControllerCost::with_options(&scenarios, Objective::Effort { weight: w }, false)
        .expect("valid");
    let each: Vec<f64> = scenarios
        .iter()
        .map(|s| {
            let m = s.run(Recording::MetricsOnly).expect("runs").metrics;
            assert!(m.effort > 0.0);
            m.objective + w * (m.effort / s.simulation().duration).sqrt()
        })
        .collect();
    assert_eq!(effort.cost(&x), Ok((each[0] + each[1]) / 2.0));
    // A nine-parameter vector is refused by an eight-parameter cost, naming the names.
    let e = effort.cost(&[1.0; 9]).expect_err("wrong length");
    assert!(e.message.contains("expected 8 parameters (q1"), "{e}");
}

#[test]
fn the_kinematic_gain_is_set_on_the_three_axes() {
    let scenarios = [rest_circle()];
    let cost = ControllerCost::with_options(&scenarios, Objective::Paper, true).expect("valid");
    assert_eq!(cost.bounds().dimension(), 9);
    let run_with = |kp: f64| {
        let s = &scenarios[0];
        let settings = mecanum_sim::HybridLqrSettings {
            kinematic_gain: [kp; 3],
            ..*s.hybrid_lqr().expect("hybrid")
        };
        s.with_hybrid_lqr(settings)
            .expect("valid K_p")
            .run(Recording::MetricsOnly)
            .expect("runs")
            .metrics
            .objective
    };
    let mut x = join_parameters(PAPER_Q, PAPER_R).to_vec();
    x.push(12.0);
    assert_eq!(cost.cost(&x), Ok(run_with(12.0)));
    // K_p = 5 is the file's (the default): the eight-parameter cost gives the same bits.
    x[8] = 5.0;
    assert_eq!(
        cost.cost(&x),
        ControllerCost::new(&scenarios)
            .expect("valid")
            .cost(&x[..8])
    );
    assert_ne!(run_with(12.0), run_with(5.0), "K_p matters from rest");
    x[8] = -1.0;
    let e = cost.cost(&x).expect_err("negative gain");
    assert!(
        e.message.contains("rest.toml") && e.message.contains("K_p"),
        "{e}"
    );
    assert!(cost.cost(&x[..8]).is_err(), "eight parameters for nine");
}

#[test]
fn tuned_kinematic_gain_is_in_bounds_and_beats_the_default_gain() {
    let scenarios = [rest_circle()];
    let settings = TuningSettings {
        ants: 10,
        iterations: 8,
        tune_kinematic_gain: true,
        ..TuningSettings::paper()
    };
    let result = tune(&scenarios, &settings, None).expect("tunes");
    let kp = result.kinematic_gain.expect("K_p was tuned");
    assert!(
        (KINEMATIC_GAIN_LOWER_BOUND..=KINEMATIC_GAIN_UPPER_BOUND).contains(&kp),
        "{kp}"
    );
    let cost = ControllerCost::with_options(&scenarios, Objective::Paper, true).expect("valid");
    let tuned = Candidate {
        q: result.q,
        r: result.r,
        kinematic_gain: Some(kp),
    };
    assert_eq!(cost.cost(&tuned.parameters()), Ok(result.objective));
    let default_gain = Candidate {
        kinematic_gain: Some(5.0),
        ..tuned
    };
    let at_five = cost.cost(&default_gain.parameters()).expect("runs");
    assert!(
        result.objective <= at_five,
        "K_p {kp}: {} > {at_five} at K_p = 5",
        result.objective
    );
    // best.json reports it, with the ninth parameter and its bounds.
    let v: serde_json::Value =
        serde_json::from_str(&best_json(&result).expect("json")).expect("valid JSON");
    assert_eq!(v["kinematic_gain"].as_f64(), Some(kp));
    assert_eq!(v["parameters"][8], "kp");
    assert_eq!(v["bounds"]["upper"][8], 20.0);
    // Off by default: the eight-parameter search, K_p null.
    let off = tune(&scenarios, &small(Method::Graph, 1), None).expect("tunes");
    assert_eq!(off.kinematic_gain, None);
    let v: serde_json::Value =
        serde_json::from_str(&best_json(&off).expect("json")).expect("valid JSON");
    assert!(v["kinematic_gain"].is_null());
    assert_eq!(v["parameters"].as_array().map(Vec::len), Some(8));
}

#[test]
fn with_horizon_sets_the_duration_and_keeps_the_settling_time_inside() {
    let s = rest_circle(); // 1 s, settling at 0.5 s, 2 ms step
    let short = with_horizon(&s, 0.8).expect("valid");
    assert_eq!(short.simulation().duration, 0.8);
    assert_eq!(short.simulation().settling_time, 0.5);
    let shorter = with_horizon(&s, 0.4).expect("valid");
    assert_eq!(shorter.simulation().settling_time, 0.2);
    let same = with_horizon(&s, 1.0).expect("the full duration");
    assert_eq!(same.simulation(), s.simulation());
    for (bad, needle) in [
        (1.5, "no longer than simulation.duration = 1 s of rest.toml"),
        (0.001, "at least simulation.step = 0.002 s of rest.toml"),
        (0.0, "> 0"),
        (-1.0, "> 0"),
        (f64::NAN, "> 0"),
    ] {
        match with_horizon(&s, bad) {
            Err(TuningError::InvalidSetting { name, expected, .. }) => {
                assert_eq!(name, "horizon");
                assert!(expected.contains(needle), "{bad}: {expected}");
            }
            other => panic!("{bad}: expected an invalid horizon, got {other:?}"),
        }
    }
}

#[test]
fn a_horizon_tunes_exactly_as_the_shortened_scenarios() {
    let full = [rest_circle(), short_infinity()];
    let horizon = 0.2;
    let settings = TuningSettings {
        horizon: Some(horizon),
        objective: Objective::effort(),
        ..small(Method::Graph, 13)
    };
    let with = tune(&full, &settings, None).expect("tunes");
    let manual: Vec<Scenario> = full
        .iter()
        .map(|s| {
            s.with_duration(horizon, s.simulation().settling_time.min(0.1))
                .expect("a valid horizon")
        })
        .collect();
    let without = tune(
        &manual,
        &TuningSettings {
            horizon: None,
            ..settings
        },
        None,
    )
    .expect("tunes");
    assert_eq!((with.q, with.r), (without.q, without.r));
    assert_eq!(with.objective.to_bits(), without.objective.to_bits());
    assert_eq!(with.optimization.history, without.optimization.history);
    assert_eq!(with.scenarios, without.scenarios);
    assert_eq!(with.scenarios[0].tuned_measures.duration, horizon);
    // A horizon longer than a scenario is refused.
    let long = TuningSettings {
        horizon: Some(0.5),
        ..settings
    };
    assert!(matches!(
        tune(&full, &long, None),
        Err(TuningError::InvalidSetting {
            name: "horizon",
            ..
        })
    ));
}

#[test]
fn the_effort_objective_moves_the_optimum_off_the_corner() {
    let scenarios = [rest_circle()];
    let base = TuningSettings {
        ants: 10,
        iterations: 8,
        ..TuningSettings::paper()
    };
    let paper = tune(&scenarios, &base, None).expect("tunes");
    let effort = tune(
        &scenarios,
        &TuningSettings {
            objective: Objective::effort(),
            ..base
        },
        None,
    )
    .expect("tunes");
    let peak = |r: &TuningResult| r.scenarios[0].tuned_measures.peak_abs_torque;
    let rms = |r: &TuningResult| r.scenarios[0].tuned_measures.rms_torque();
    assert!(
        peak(&effort) < peak(&paper) && rms(&effort) < rms(&paper),
        "effort: Q {:?} R {:?} peak {} rms {}; paper: Q {:?} R {:?} peak {} rms {}",
        effort.q,
        effort.r,
        peak(&effort),
        rms(&effort),
        paper.q,
        paper.r,
        peak(&paper),
        rms(&paper)
    );
    // The paper's objective tracks better, by construction of what each minimizes.
    assert!(
        paper.scenarios[0].tuned_measures.tracking < effort.scenarios[0].tuned_measures.tracking
    );
    // Both costs are reported under their own objective.
    let m = effort.scenarios[0].tuned_measures;
    assert_eq!(effort.objective, m.tracking + 2e-3 * m.rms_torque());
    // A torque bound below the paper-optimum's peak also lowers the peak.
    let bound = 0.5 * peak(&paper);
    let bounded = tune(
        &scenarios,
        &TuningSettings {
            objective: Objective::TorqueBound { bound },
            ..base
        },
        None,
    )
    .expect("tunes");
    assert!(
        peak(&bounded) < peak(&paper),
        "{} vs {}",
        peak(&bounded),
        peak(&paper)
    );
}
