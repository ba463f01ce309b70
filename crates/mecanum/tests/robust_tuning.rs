//! Robust tuning (`tune_robust`) against independent recomputations: the objective in the
//! result is the statistic, computed here by hand, of the per-robot objectives of scalar runs
//! (`Scenario::run_on` on each drawn robot, no batching); the hold-out scores likewise on the
//! 256 hold-out robots; the result is byte-identical for 1 and 2 threads; the family's errors
//! name the option.

#![allow(clippy::unwrap_used)]

use std::path::Path;

use mecanum::robustness::{Study, perturbed_params, run_stream};
use mecanum::scenario::Scenario;
use mecanum::tuning::report::best_json;
use mecanum::tuning::{
    DIVERGED_ROBOT_COST, HOLDOUT_FIRST_RUN, HOLDOUT_ROBOTS, Objective, RobustSettings,
    RobustStatistic, RunMeasures, TuningError, TuningResult, TuningSettings, tune_robust,
};
use mecanum_aco::Method;
use mecanum_sim::{ActuatorLimits, Recording, SimulationSettings};

/// A 0.4 s stretch of the paper's circle from rest, 2 ms steps.
fn scenario() -> Scenario {
    let text = "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nduration = 0.4\n\
                step = 0.002\nsettling_time = 0.2\n";
    Scenario::from_toml_str(text, "short.toml", Path::new(".")).unwrap()
}

const STUDY: &str = "seed = 11\nruns = 12\n\
    [[configuration]]\nname = \"nominal\"\n\
    [[configuration]]\nname = \"spread\"\nparameters = 0.2\ntorque_limit = 1.5\n";

fn robust(statistic: RobustStatistic) -> RobustSettings {
    RobustSettings {
        study: Study::from_toml_str(STUDY, "family.toml").unwrap(),
        configuration: Some("spread".to_owned()),
        samples: None,
        statistic,
    }
}

fn settings() -> TuningSettings {
    TuningSettings {
        method: Method::Random,
        ants: 4,
        iterations: 2,
        seed: 5,
        ..TuningSettings::paper()
    }
}

/// The per-robot objectives of `(q, r)` by scalar runs: run i is robot i of stream
/// (seed 11, configuration 1, run i) under the ±1.5 N m limit, the design on the paper's robot.
fn scalar_values(q: [f64; 4], r: [f64; 4], runs: impl Iterator<Item = u32>) -> Vec<f64> {
    let base = scenario();
    let limited = base
        .with_simulation(SimulationSettings {
            actuator: Some(ActuatorLimits::clamp(1.5)),
            ..*base.simulation()
        })
        .unwrap()
        .with_weights(q, r)
        .unwrap();
    let study = Study::from_toml_str(STUDY, "family.toml").unwrap();
    let spreads = study.configurations[1].parameters;
    runs.map(|run| {
        let mut rng = run_stream(11, 1, run);
        let params = perturbed_params(limited.robot(), &spreads, study.distribution, &mut rng);
        match limited.run_on(&params, Recording::MetricsOnly) {
            Ok(out) => Objective::Paper.cost(&RunMeasures::from_metrics(&out.metrics, 0.4)),
            Err(e) if e.is_divergence() => DIVERGED_ROBOT_COST,
            Err(e) => panic!("{e}"),
        }
    })
    .collect()
}

fn cvar90_by_hand(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(|a, b| b.partial_cmp(a).unwrap());
    let tail = values.len().div_ceil(10);
    sorted[..tail].iter().sum::<f64>() / tail as f64
}

#[test]
fn the_objective_is_the_statistic_of_scalar_runs_and_the_holdout_is_recomputed() {
    let result = tune_robust(
        &[scenario()],
        &settings(),
        &robust(RobustStatistic::Cvar90),
        None,
    )
    .unwrap();
    let report = result.robust.as_ref().unwrap();
    assert_eq!(report.samples, 12);
    assert_eq!(report.configuration, "spread");
    assert_eq!(report.seed, 11);
    let training = scalar_values(result.q, result.r, 0..12);
    // 12 robots: the worst ⌈1.2⌉ = 2.
    assert_eq!(result.objective, cvar90_by_hand(&training));
    let mut sorted = training.clone();
    sorted.sort_by(|a, b| b.partial_cmp(a).unwrap());
    assert_eq!(result.objective, (sorted[0] + sorted[1]) / 2.0);
    // The hold-out: 256 robots from the streams after 2³¹, for both sets of weights.
    let holdout = &report.holdout;
    assert_eq!(holdout.robots, HOLDOUT_ROBOTS);
    let runs = || HOLDOUT_FIRST_RUN..HOLDOUT_FIRST_RUN + HOLDOUT_ROBOTS as u32;
    let robust_values = scalar_values(result.q, result.r, runs());
    assert_eq!(holdout.robust.cvar90, cvar90_by_hand(&robust_values));
    assert_eq!(holdout.robust.statistic, holdout.robust.cvar90);
    assert_eq!(
        holdout.robust.mean,
        robust_values.iter().sum::<f64>() / 256.0
    );
    assert_eq!(
        holdout.robust.worst,
        robust_values.iter().copied().fold(f64::MIN, f64::max)
    );
    let nominal_values = scalar_values(holdout.nominal_q, holdout.nominal_r, runs());
    assert_eq!(holdout.nominal.cvar90, cvar90_by_hand(&nominal_values));
    // The hold-out robots are not the training robots.
    assert_ne!(robust_values[..12], training[..]);
    // best.json carries both.
    let json: serde_json::Value = serde_json::from_str(&best_json(&result).unwrap()).unwrap();
    assert_eq!(json["robust"]["configuration"], "spread");
    assert_eq!(json["robust"]["statistic"], "cvar90");
    assert_eq!(json["robust"]["samples"], 12);
    assert_eq!(json["robust"]["seed"], 11);
    assert_eq!(json["holdout"]["robots"], 256);
    assert_eq!(json["holdout"]["robust"]["cvar90"], holdout.robust.cvar90);
    assert_eq!(json["holdout"]["nominal"]["cvar90"], holdout.nominal.cvar90);
}

#[test]
fn mean_and_worst_and_the_samples_override() {
    for statistic in [RobustStatistic::Mean, RobustStatistic::Worst] {
        let mut family = robust(statistic);
        family.samples = Some(7);
        let result = tune_robust(&[scenario()], &settings(), &family, None).unwrap();
        let values = scalar_values(result.q, result.r, 0..7);
        let expected = match statistic {
            RobustStatistic::Mean => values.iter().sum::<f64>() / 7.0,
            _ => values.iter().copied().fold(f64::MIN, f64::max),
        };
        assert_eq!(result.objective, expected, "{statistic}");
        assert_eq!(result.robust.unwrap().samples, 7);
    }
}

#[test]
fn best_json_is_byte_identical_for_one_and_two_threads() {
    let run = |threads: usize| -> TuningResult {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                tune_robust(
                    &[scenario()],
                    &TuningSettings {
                        method: Method::Graph,
                        ..settings()
                    },
                    &robust(RobustStatistic::Cvar90),
                    None,
                )
                .unwrap()
            })
    };
    // best.json holds no wall-clock time: the whole text must match.
    assert_eq!(best_json(&run(1)).unwrap(), best_json(&run(2)).unwrap());
}

#[test]
fn the_family_errors_name_the_option() {
    let mut unnamed = robust(RobustStatistic::Mean);
    unnamed.configuration = None;
    let error = tune_robust(&[scenario()], &settings(), &unnamed, None).unwrap_err();
    assert!(
        matches!(
            error,
            TuningError::InvalidSetting {
                name: "robust-configuration",
                ..
            }
        ),
        "{error}"
    );
    assert!(error.to_string().contains("nominal, spread"), "{error}");
    let mut unknown = robust(RobustStatistic::Mean);
    unknown.configuration = Some("sprad".to_owned());
    let error = tune_robust(&[scenario()], &settings(), &unknown, None).unwrap_err();
    assert!(error.to_string().contains("sprad"), "{error}");
    let mut none = robust(RobustStatistic::Mean);
    none.samples = Some(0);
    let error = tune_robust(&[scenario()], &settings(), &none, None).unwrap_err();
    assert!(
        matches!(
            error,
            TuningError::InvalidSetting {
                name: "robust-samples",
                ..
            }
        ),
        "{error}"
    );
}
