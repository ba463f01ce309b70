//! Hand-made inputs for the unit tests: log rows, run summaries, finished runs and tuned
//! weights with known values, so that the tables, verdicts and golden keys can be checked
//! without running the reproduction (which takes minutes).

use std::path::{Path, PathBuf};

use mecanum_sim::{LogRow, MetricsAccumulator, PlantState};
use mecanum_trajectories::Reference;
use nalgebra::{Vector3, Vector4};

use crate::analysis::{ErrorWindow, RunSummary, WINDOW_STARTS};
use crate::results::Results;
use crate::robustness::sample_record;
use crate::runs::{Ablation, ClosedLoopRun, FixedRuns, SensitivityPoint};
use crate::tracks::{Scenarios, Track};
use crate::tuning::{EFFORT_ACO, SATURATED_ACO, TunedMethod, TunedSet};

/// The workspace root (for the committed scenario files).
pub(crate) fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("..")
}

/// The paper's two scenario files, as the reproduction loads them.
pub(crate) fn scenarios() -> Scenarios {
    Scenarios::load(&workspace_root()).expect("the committed scenario files load")
}

/// A log row at `t` with pose error `error`, velocity `q_dot` and wheel torques `torques`.
pub(crate) fn row(t: f64, error: [f64; 3], q_dot: [f64; 3], torques: [f64; 4]) -> LogRow {
    let mut state = PlantState::at_rest(Vector3::zeros());
    state.q_dot = Vector3::from(q_dot);
    LogRow {
        t,
        state,
        reference: Reference {
            pose: Vector3::zeros(),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        },
        error: Vector3::from(error),
        wheel_speeds: Vector4::zeros(),
        torques: Vector4::from(torques),
    }
}

/// The summary of `log` with the simulator's own metrics of the same rows (settled window
/// from `settling_time`).
pub(crate) fn summary_of(log: &[LogRow], settling_time: f64) -> RunSummary {
    let mut accumulator = MetricsAccumulator::new(settling_time);
    for r in log {
        accumulator.push(r.t, &r.error, &r.torques, &r.wheel_speeds);
    }
    RunSummary::new(&accumulator.finish(), log)
}

/// A summary whose every error level (after 2, 3 and 15 s) is `level`, whose maxima are
/// 10 × `level`, which settles at 1 s on every axis, runs at the reference's ±0.4 and peaks at
/// ±2 N m (above the paper's ±1.5 N m).
pub(crate) fn summary(level: f64) -> RunSummary {
    RunSummary {
        objective: level,
        max_abs_error: [10.0 * level; 3],
        settled_max_abs_error: [level; 3],
        final_abs_error: [level; 3],
        windows: WINDOW_STARTS
            .iter()
            .map(|&from| ErrorWindow {
                from,
                max_abs_error: [level; 3],
            })
            .collect(),
        settling_time: [Some(1.0); 3],
        torque_range: [-2.0, 2.0],
        time_above_torque_bound: 0.5,
        settled_peak_torque: 1.0,
        velocity_range: [[-0.4, 0.4]; 3],
        settled_velocity_range: [[-0.4, 0.4]; 3],
        wheel_speed_range: [-8.0, 8.0],
        steps: 100,
    }
}

/// A finished run with key `key` on `track`.
pub(crate) fn outcome(
    key: &str,
    track: Track,
    summary: Result<RunSummary, String>,
) -> ClosedLoopRun {
    ClosedLoopRun {
        key: key.to_owned(),
        track,
        summary,
        log: None,
    }
}

/// The fixed-weight runs: the baseline (level `baseline_level`) and the feed-forward on both
/// tracks, a failed `kp-2` circle run, one sensitivity point and one gain factor.
pub(crate) fn fixed_runs(baseline_level: f64) -> FixedRuns {
    let mut ablations = Vec::new();
    for track in Track::BOTH {
        let key = |a: Ablation| format!("{}.{}", a.key(), track.key());
        ablations.push((
            Ablation::Baseline,
            outcome(&key(Ablation::Baseline), track, Ok(summary(baseline_level))),
        ));
        ablations.push((
            Ablation::WithFeedforward,
            outcome(&key(Ablation::WithFeedforward), track, Ok(summary(1e-7))),
        ));
    }
    ablations.push((
        Ablation::KinematicGainLow,
        outcome(
            "kp-2.circle",
            Track::Circle,
            Err("diverged at t = 1 s".into()),
        ),
    ));
    let point = SensitivityPoint {
        half_length: 0.15,
        half_width: 0.1,
        wheel_mass: 0.5,
    };
    let sensitivity = Track::BOTH
        .map(|t| {
            let key = format!("sensitivity.{}.{}", point.key(), t.key());
            (point, outcome(&key, t, Ok(summary(2e-3))))
        })
        .to_vec();
    let gain_sweep = Track::BOTH
        .map(|t| {
            (
                10.0,
                outcome(&format!("gain.x10.{}", t.key()), t, Ok(summary(3e-4))),
            )
        })
        .to_vec();
    FixedRuns {
        ablations,
        sensitivity,
        gain_sweep,
    }
}

/// One tuner's outcome named `name` (Q = `q`·1, R = 0.01·1).
pub(crate) fn tuned_method(name: &'static str, q: f64, torque_limit: Option<f64>) -> TunedMethod {
    TunedMethod {
        name,
        title: name,
        q: [q; 4],
        r: [0.01; 4],
        objective: 1e-3,
        paper_objective: Some(2e-3),
        evaluations: 3000,
        failed_evaluations: 0,
        history: vec![(30, 2e-3), (3000, 1e-3)],
        torque_limit,
        objective_name: "paper",
        objective_formula: "J",
    }
}

/// The three tuned columns' methods: the paper's ACO, its torque-limited and its effort runs.
pub(crate) fn tuned_set() -> TunedSet {
    TunedSet {
        methods: vec![
            tuned_method("graph", 30.0, None),
            tuned_method(SATURATED_ACO, 15.0, Some(1.5)),
            tuned_method(EFFORT_ACO, 5.0, None),
        ],
    }
}

/// Every tuned method's runs on both tracks (error level 1e-5).
pub(crate) fn tuned_runs(set: &TunedSet) -> Vec<(String, ClosedLoopRun)> {
    let mut runs = Vec::new();
    for m in &set.methods {
        for track in Track::BOTH {
            let key = format!("tuned-{}.{}", m.name, track.key());
            runs.push((m.name.to_owned(), outcome(&key, track, Ok(summary(1e-5)))));
        }
    }
    runs
}

/// The results of [`fixed_runs`] (baseline level 1e-4), [`tuned_set`] and [`tuned_runs`] on the
/// committed scenarios, with the hand-made robustness record.
pub(crate) fn assembled_results() -> Results {
    let tuned = tuned_set();
    Results::assemble(
        &scenarios(),
        &fixed_runs(1e-4),
        &tuned,
        &tuned_runs(&tuned),
        sample_record(),
    )
    .expect("the hand-made runs assemble")
}
