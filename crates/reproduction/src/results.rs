//! Every number of the report, gathered in one serializable structure: `results.json` is
//! this, and the golden file, the report and the README block are views of it. Nothing here
//! depends on timing or on the number of threads.

use anyhow::{Result, bail};
use serde::Serialize;

use crate::analysis::{
    PAPER_TORQUE_BOUND, RunSummary, SETTLING_THRESHOLD, VELOCITY_WINDOW_START, WINDOW_STARTS,
};
use crate::paper::{self, Band, Measure};
use crate::robustness::RobustnessRecord;
use crate::runs::{Ablation, AblationGroup, ClosedLoopRun, FixedRuns};
use crate::tracks::{Scenarios, Track};
use crate::tuning::{EFFORT_ACO, SATURATED_ACO, SEED, TUNING_HORIZON, TunedMethod, TunedSet};

/// The choices behind the numbers.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct Setup {
    /// a, m.
    pub(crate) half_length: f64,
    /// b, m.
    pub(crate) half_width: f64,
    /// m_w, kg.
    pub(crate) wheel_mass: f64,
    /// K_p of the outer loop, 1/s.
    pub(crate) kinematic_gain: [f64; 3],
    /// RK4 step, s.
    pub(crate) step: f64,
    /// Durations of the circle and figure-eight runs, s.
    pub(crate) durations: [f64; 2],
    /// Initial states (pose, velocity) of the circle and figure-eight runs.
    pub(crate) initial: [[[f64; 3]; 2]; 2],
    /// Settling threshold, m or rad.
    pub(crate) settling_threshold: f64,
    /// Starts of the error windows, s.
    pub(crate) error_windows: [f64; 3],
    /// Start of the settled velocity window, s.
    pub(crate) velocity_window: f64,
    /// The paper's torque bound, N m.
    pub(crate) torque_bound: f64,
    /// The plant (and design) model of the paper's-method runs.
    pub(crate) model: &'static str,
    /// Whether the paper's-method runs add our feed-forward (they do not: the paper's law).
    pub(crate) feedforward: bool,
    /// Simulated time per trajectory of a tuner evaluation, s.
    pub(crate) tuning_horizon: f64,
    /// The tuners' seed.
    pub(crate) seed: u64,
}

/// One run: its summary or why it failed.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct RunRecord {
    /// e.g. `baseline.circle`.
    pub(crate) key: String,
    /// `circle` or `infinity`.
    pub(crate) trajectory: &'static str,
    /// The summary, when the run succeeded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) summary: Option<RunSummary>,
    /// The error, when it failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) error: Option<String>,
}

impl RunRecord {
    fn from_outcome(outcome: &ClosedLoopRun) -> Self {
        Self {
            key: outcome.key.clone(),
            trajectory: outcome.track.key(),
            summary: outcome.summary.as_ref().ok().cloned(),
            error: outcome.summary.as_ref().err().cloned(),
        }
    }
}

/// The columns of the paper-versus-ours table: (key, short label, title).
pub(crate) const COLUMNS: [(&str, &str, &str); 5] = [
    (
        "paper-method",
        "paper's method",
        "the paper's method (its Q/R, U = −KX + V Y_d, no feed-forward)",
    ),
    (
        "feedforward",
        "+ our feed-forward",
        "ours: the paper's Q/R plus our dynamic feed-forward",
    ),
    (
        "tuned",
        "ACO-tuned",
        "the paper's method with the Q/R tuned by the paper's ACO",
    ),
    (
        "tuned-saturated",
        "ACO-tuned, ±1.5 N m",
        "the paper's method with the Q/R tuned by the paper's ACO, torques saturated at ±1.5 N m (tuning and run)",
    ),
    (
        "tuned-effort",
        "ACO-tuned, effort objective",
        "the paper's method with the Q/R tuned by the paper's ACO against our effort-aware objective J + w·√(∫‖τ‖²dt / T)",
    ),
];

/// One of our numbers beside the paper's.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct ComparisonCell {
    /// Column key, one of [`COLUMNS`].
    pub(crate) column: &'static str,
    /// Our value (for the weights: the weights used).
    pub(crate) ours: Option<f64>,
    /// ours / paper.
    pub(crate) ratio: Option<f64>,
    /// The verdict, with its reason.
    pub(crate) verdict: String,
    /// Its band; `by-construction` and `not-applicable` cells are not counted.
    pub(crate) band: Band,
}

/// One row of the paper-versus-ours table.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct ComparisonRow {
    /// Stable key.
    pub(crate) key: &'static str,
    /// `circle`, `infinity` or `weights`.
    pub(crate) trajectory: &'static str,
    /// What it is.
    pub(crate) quantity: &'static str,
    /// Unit.
    pub(crate) unit: &'static str,
    /// Where the paper states it.
    pub(crate) source: &'static str,
    /// The paper's value.
    pub(crate) paper: f64,
    /// Ours, one cell per column of [`COLUMNS`], in that order.
    pub(crate) cells: Vec<ComparisonCell>,
}

impl ComparisonRow {
    /// The cell of column `index` of [`COLUMNS`].
    pub(crate) fn cell(&self, index: usize) -> Option<&ComparisonCell> {
        self.cells.get(index)
    }
}

/// One paper number under one ablation (the paper's Q/R).
#[derive(Debug, Clone, Serialize)]
pub(crate) struct SweepCell {
    /// Ablation key.
    pub(crate) ablation: &'static str,
    /// Our value.
    pub(crate) ours: Option<f64>,
    /// ours / paper.
    pub(crate) ratio: Option<f64>,
    /// Its band.
    pub(crate) band: Band,
}

/// One paper number across the open choices, plant models and extensions: which of them
/// move its verdict across a band.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct SweepRow {
    /// The comparison row's key.
    pub(crate) key: &'static str,
    /// The baseline's (the paper's method's) band.
    pub(crate) baseline: Band,
    /// One cell per ablation that applies to the row's trajectory, in [`Ablation::ALL`] order
    /// (the baseline left out).
    pub(crate) cells: Vec<SweepCell>,
}

impl SweepRow {
    /// The ablations whose band differs from the baseline's (counted bands only).
    pub(crate) fn movers(&self) -> Vec<&'static str> {
        self.cells
            .iter()
            .filter(|c| c.band != self.baseline && c.band.counted() && self.baseline.counted())
            .map(|c| c.ablation)
            .collect()
    }
}

/// One tuner.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct TuningRecord {
    /// `graph`, `acor`, `random`.
    pub(crate) method: &'static str,
    /// For people.
    pub(crate) title: &'static str,
    /// Best diagonal of Q.
    pub(crate) q: [f64; 4],
    /// Best diagonal of R.
    pub(crate) r: [f64; 4],
    /// Best cost on the shortened runs (mean objective of both).
    pub(crate) objective_tuning_horizon: f64,
    /// The paper's Q/R on the shortened runs.
    pub(crate) paper_objective_tuning_horizon: Option<f64>,
    /// Objective of the full circle and figure-eight runs with these weights.
    pub(crate) objective_full: [Option<f64>; 2],
    /// Mean of `objective_full`.
    pub(crate) objective_full_mean: Option<f64>,
    /// Evaluations spent.
    pub(crate) evaluations: usize,
    /// Failed evaluations.
    pub(crate) failed_evaluations: usize,
    /// (evaluations, best cost) after every iteration.
    pub(crate) history: Vec<(usize, f64)>,
    /// Per-wheel torque saturation during the tuning and the tuned runs, N m (`null`: none).
    pub(crate) torque_limit: Option<f64>,
    /// What the tuner minimized (`paper`, `effort`), as `mecanum tune --objective` names it.
    pub(crate) objective: &'static str,
    /// Its formula.
    pub(crate) objective_formula: &'static str,
}

/// One row of the ablation table.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct AblationRow {
    /// Ablation key.
    pub(crate) variant: &'static str,
    /// Which part of the report it belongs to.
    pub(crate) group: AblationGroup,
    /// What it changes.
    pub(crate) description: &'static str,
    /// Trajectory.
    pub(crate) trajectory: &'static str,
    /// Run key in `runs`.
    pub(crate) run: String,
}

/// One row of the sensitivity table.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct SensitivityRow {
    /// a, m.
    pub(crate) half_length: f64,
    /// b, m.
    pub(crate) half_width: f64,
    /// m_w, kg.
    pub(crate) wheel_mass: f64,
    /// Run keys of the circle and the figure-eight.
    pub(crate) runs: [String; 2],
}

/// Everything.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct Results {
    /// The choices behind the numbers.
    pub(crate) setup: Setup,
    /// The paper-versus-ours table.
    pub(crate) comparison: Vec<ComparisonRow>,
    /// The tuners.
    pub(crate) tuning: Vec<TuningRecord>,
    /// The ablation table.
    pub(crate) ablations: Vec<AblationRow>,
    /// The sensitivity table.
    pub(crate) sensitivity: Vec<SensitivityRow>,
    /// Every comparable paper number across the ablations.
    pub(crate) sweep: Vec<SweepRow>,
    /// The loop-gain sweep: (factor s, run keys of the circle and the figure-eight), R / s.
    pub(crate) gain_sweep: Vec<(f64, [String; 2])>,
    /// Every run.
    pub(crate) runs: Vec<RunRecord>,
    /// The robustness study and the sampled-data comparison on the circle.
    pub(crate) robustness: RobustnessRecord,
    /// The paper's two runs with a realistic sensor set (filled after assembly).
    pub(crate) sensed: Vec<crate::sensed::SensedRecord>,
}

impl Results {
    /// Gathers the results; fails when a baseline or tuned run failed (the tables would be
    /// meaningless), while a failed ablation or sensitivity run is reported in its row.
    pub(crate) fn assemble(
        base: &Scenarios,
        fixed: &FixedRuns,
        tuned: &TunedSet,
        tuned_runs: &[(String, ClosedLoopRun)],
        robustness: RobustnessRecord,
    ) -> Result<Results> {
        let circle = &base.circle;
        let hybrid = match circle.controller() {
            mecanum::scenario::ControllerSpec::HybridLqr(s) => *s,
            other => bail!(
                "the circle scenario's controller is {:?}, expected hybrid-lqr",
                other.kind()
            ),
        };
        let setup = Setup {
            half_length: circle.robot().half_length,
            half_width: circle.robot().half_width,
            wheel_mass: circle.robot().wheel_mass,
            kinematic_gain: hybrid.kinematic_gain,
            step: circle.simulation().step,
            durations: [
                circle.simulation().duration,
                base.infinity.simulation().duration,
            ],
            initial: Track::BOTH.map(|t| {
                let s = base.get(t);
                [s.initial().q.into(), s.initial().q_dot.into()]
            }),
            settling_threshold: SETTLING_THRESHOLD,
            error_windows: WINDOW_STARTS,
            velocity_window: VELOCITY_WINDOW_START,
            torque_bound: PAPER_TORQUE_BOUND,
            model: circle.robot().variant.as_str(),
            feedforward: hybrid.feedforward,
            tuning_horizon: TUNING_HORIZON,
            seed: SEED,
        };

        let mut runs: Vec<RunRecord> = Vec::new();
        runs.extend(
            fixed
                .ablations
                .iter()
                .map(|(_, o)| RunRecord::from_outcome(o)),
        );
        runs.extend(
            fixed
                .sensitivity
                .iter()
                .map(|(_, o)| RunRecord::from_outcome(o)),
        );
        runs.extend(
            fixed
                .gain_sweep
                .iter()
                .map(|(_, o)| RunRecord::from_outcome(o)),
        );
        runs.extend(tuned_runs.iter().map(|(_, o)| RunRecord::from_outcome(o)));

        let baseline = |track| -> Result<&RunSummary> {
            match fixed
                .ablation(Ablation::Baseline, track)
                .map(|o| &o.summary)
            {
                Some(Ok(s)) => Ok(s),
                Some(Err(e)) => bail!("the baseline {} run failed: {e}", track.key()),
                None => bail!("no baseline {} run", track.key()),
            }
        };
        let paper_aco = tuned.paper_aco();
        let tuned_run = |method: &str, track: Track| -> Option<&RunSummary> {
            tuned_runs
                .iter()
                .find(|(m, o)| m == method && o.track == track)
                .and_then(|(_, o)| o.summary.as_ref().ok())
        };

        let with_ff = |track: Track| {
            fixed
                .ablation(Ablation::WithFeedforward, track)
                .and_then(|o| o.summary.as_ref().ok())
        };
        let saturated_aco = tuned.methods.iter().find(|m| m.name == SATURATED_ACO);
        let effort_aco = tuned.methods.iter().find(|m| m.name == EFFORT_ACO);
        let mut comparison = Vec::new();
        for number in paper::numbers() {
            let cells = match (number.measure, number.track) {
                (Measure::Weight { index }, _) => {
                    let weight = |m: &TunedMethod| {
                        if index < 4 {
                            m.q[index]
                        } else {
                            m.r[index - 4]
                        }
                    };
                    let given = || Some(number.value);
                    [
                        given(),
                        given(),
                        paper_aco.map(weight),
                        saturated_aco.map(weight),
                        effort_aco.map(weight),
                    ]
                    .into_iter()
                    .zip(COLUMNS)
                    .enumerate()
                    .map(|(i, (ours, (column, _, _)))| ComparisonCell {
                        column,
                        ours,
                        ratio: None,
                        verdict: if i < 2 {
                            "— (used as given)".to_owned()
                        } else {
                            "n/a".to_owned()
                        },
                        band: Band::NotApplicable,
                    })
                    .collect()
                }
                (measure, Some(track)) => {
                    let ours_of = |m: Option<&TunedMethod>| {
                        m.and_then(|m| tuned_run(m.name, track))
                            .and_then(|run| paper::ours(measure, run))
                    };
                    let values = [
                        paper::ours(measure, baseline(track)?),
                        with_ff(track).and_then(|r| paper::ours(measure, r)),
                        ours_of(paper_aco),
                        ours_of(saturated_aco),
                        ours_of(effort_aco),
                    ];
                    values
                        .into_iter()
                        .zip(COLUMNS)
                        .map(|(ours, (column, _, _))| {
                            let saturated = column == "tuned-saturated";
                            let verdict = paper::verdict(&number, ours);
                            let clipped = paper::by_construction(&number, saturated);
                            ComparisonCell {
                                column,
                                ours,
                                ratio: paper::ratio(&number, ours),
                                band: Band::of(&verdict, clipped),
                                verdict,
                            }
                        })
                        .collect()
                }
                (_, None) => Vec::new(),
            };
            comparison.push(ComparisonRow {
                key: number.key,
                trajectory: number.track.map_or("weights", Track::key),
                quantity: number.quantity,
                unit: number.unit,
                source: number.source,
                paper: number.value,
                cells,
            });
        }

        let mut sweep = Vec::new();
        for number in paper::numbers() {
            let Some(track) = number.track else {
                continue;
            };
            let band_of = |ablation: Ablation| {
                let run = fixed
                    .ablation(ablation, track)
                    .and_then(|o| o.summary.as_ref().ok());
                let ours = run.and_then(|r| paper::ours(number.measure, r));
                let saturated = ablation == Ablation::Saturated;
                let band = Band::of(
                    &paper::verdict(&number, ours),
                    paper::by_construction(&number, saturated),
                );
                SweepCell {
                    ablation: ablation.key(),
                    ours,
                    ratio: paper::ratio(&number, ours),
                    band,
                }
            };
            sweep.push(SweepRow {
                key: number.key,
                baseline: band_of(Ablation::Baseline).band,
                cells: Ablation::ALL
                    .into_iter()
                    .filter(|a| *a != Ablation::Baseline && a.applies_to(track))
                    .map(band_of)
                    .collect(),
            });
        }

        let tuning = tuned
            .methods
            .iter()
            .map(|m| {
                let full = Track::BOTH.map(|t| tuned_run(m.name, t).map(|s| s.objective));
                let mean = full[0].zip(full[1]).map(|(a, b)| (a + b) / 2.0);
                TuningRecord {
                    method: m.name,
                    title: m.title,
                    q: m.q,
                    r: m.r,
                    objective_tuning_horizon: m.objective,
                    paper_objective_tuning_horizon: m.paper_objective,
                    objective_full: full,
                    objective_full_mean: mean,
                    evaluations: m.evaluations,
                    failed_evaluations: m.failed_evaluations,
                    history: m.history.clone(),
                    torque_limit: m.torque_limit,
                    objective: m.objective_name,
                    objective_formula: m.objective_formula,
                }
            })
            .collect();

        let ablations = fixed
            .ablations
            .iter()
            .map(|(a, o)| AblationRow {
                variant: a.key(),
                group: a.group(),
                description: a.description(),
                trajectory: o.track.key(),
                run: o.key.clone(),
            })
            .collect();
        let sensitivity = fixed
            .sensitivity
            .chunks(2)
            .filter_map(|pair| match pair {
                [(p, c), (_, i)] => Some(SensitivityRow {
                    half_length: p.half_length,
                    half_width: p.half_width,
                    wheel_mass: p.wheel_mass,
                    runs: [c.key.clone(), i.key.clone()],
                }),
                _ => None,
            })
            .collect();
        let gain_sweep = fixed
            .gain_sweep
            .chunks(2)
            .filter_map(|pair| match pair {
                [(f, c), (_, i)] => Some((*f, [c.key.clone(), i.key.clone()])),
                _ => None,
            })
            .collect();
        Ok(Results {
            setup,
            comparison,
            tuning,
            ablations,
            sensitivity,
            sweep,
            gain_sweep,
            runs,
            robustness,
            sensed: Vec::new(),
        })
    }

    /// The run with this key.
    pub(crate) fn run(&self, key: &str) -> Option<&RunRecord> {
        self.runs.iter().find(|r| r.key == key)
    }

    /// The summary of the run with this key, if it succeeded.
    pub(crate) fn summary(&self, key: &str) -> Option<&RunSummary> {
        self.run(key).and_then(|r| r.summary.as_ref())
    }

    /// How many of `rows` got each counted band (agrees, same order, differs) in column
    /// `index` of [`COLUMNS`]; by-construction and n/a cells are left out.
    pub(crate) fn verdict_counts<'a>(
        rows: impl IntoIterator<Item = &'a ComparisonRow>,
        index: usize,
    ) -> [usize; 3] {
        let mut counts = [0; 3];
        for cell in rows.into_iter().filter_map(|r| r.cell(index)) {
            match cell.band {
                Band::Agrees => counts[0] += 1,
                Band::SameOrder => counts[1] += 1,
                Band::Differs => counts[2] += 1,
                Band::ByConstruction | Band::NotApplicable => {}
            }
        }
        counts
    }

    /// Rows true by construction in column `index`.
    pub(crate) fn by_construction_count(&self, index: usize) -> usize {
        self.comparison
            .iter()
            .filter_map(|r| r.cell(index))
            .filter(|c| c.band == Band::ByConstruction)
            .count()
    }

    /// One sentence: the verdict counts of every column over all comparison rows (the ones the
    /// README and the report both show).
    pub(crate) fn verdict_summary(&self) -> String {
        let part = |index: usize| {
            let [agree, same, differ] = Results::verdict_counts(&self.comparison, index);
            let verb = |n: usize, one: &str, many: &str| {
                format!("{n} {}", if n == 1 { one } else { many })
            };
            format!(
                "{} {}: {}, {} of the same order, {}",
                COLUMNS[index].1,
                agree + same + differ,
                verb(agree, "agrees", "agree"),
                verb(same, "is", "are"),
                verb(differ, "differs", "differ")
            )
        };
        let (comparable, constructed) = (
            self.comparison
                .iter()
                .filter(|r| r.trajectory != "weights")
                .count(),
            self.by_construction_count(0),
        );
        format!(
            "Of the paper's {comparable} comparable numbers, {constructed} hold by construction (the reference's own speeds) and are not counted; under ±1.5 N m saturation {} more (a clipped peak torque) are not counted either. Counted, of the rows left: {}.",
            self.by_construction_count(3) - constructed,
            (0..COLUMNS.len()).map(part).collect::<Vec<_>>().join("; ")
        )
    }

    /// Pretty JSON with a final newline.
    pub(crate) fn to_json(&self) -> Result<String> {
        Ok(serde_json::to_string_pretty(self)? + "\n")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robustness::sample_record;
    use crate::test_support::{
        assembled_results, fixed_runs, outcome, scenarios, tuned_runs, tuned_set,
    };

    fn row<'a>(results: &'a Results, key: &str) -> &'a ComparisonRow {
        results
            .comparison
            .iter()
            .find(|r| r.key == key)
            .expect("a comparison row of that key")
    }

    /// One row per paper number in the paper's order, one cell per column in column order;
    /// each cell's ratio and band follow from its value by the paper's rule.
    #[test]
    fn one_row_per_paper_number_and_one_cell_per_column() {
        let results = assembled_results();
        let keys: Vec<&str> = results.comparison.iter().map(|r| r.key).collect();
        let expected: Vec<&str> = paper::numbers().iter().map(|n| n.key).collect();
        assert_eq!(keys, expected);
        let columns: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
        for r in &results.comparison {
            let cells: Vec<&str> = r.cells.iter().map(|c| c.column).collect();
            assert_eq!(cells, columns, "{}", r.key);
        }
        let ex = row(&results, "circle.ex_after_2s");
        let [paper_method, feedforward, tuned, ..] = &ex.cells[..] else {
            panic!("five cells");
        };
        assert_eq!(paper_method.ours, Some(1e-4));
        assert_eq!(paper_method.ratio, Some(1e-4 / 3.218e-5));
        assert_eq!(paper_method.band, Band::SameOrder); // ×3.1
        assert_eq!(feedforward.ours, Some(1e-7));
        assert_eq!(feedforward.band, Band::Differs);
        assert_eq!(tuned.ours, Some(1e-5));
        assert_eq!(tuned.band, Band::SameOrder); // ×0.31, just below 1/3
    }

    /// The reference speeds are by construction in every column, the peak torque only in the
    /// torque-limited one (the hand-made runs peak at 2 N m, which elsewhere differs from the
    /// ±1.5 N m bound); by-construction cells are shown but left out of every count.
    #[test]
    fn rows_true_by_construction_are_excluded_from_the_counts() {
        let results = assembled_results();
        for key in ["circle.speed_x", "circle.speed_y", "circle.rate_theta"] {
            assert!(
                row(&results, key)
                    .cells
                    .iter()
                    .all(|c| c.band == Band::ByConstruction)
            );
        }
        let saturated = COLUMNS
            .iter()
            .position(|c| c.0 == "tuned-saturated")
            .unwrap_or(3);
        for key in ["circle.torque", "infinity.torque"] {
            for (i, c) in row(&results, key).cells.iter().enumerate() {
                let expected = if i == saturated {
                    Band::ByConstruction
                } else {
                    Band::Differs
                };
                assert_eq!(c.band, expected, "{key} {}", c.column);
            }
        }
        assert_eq!(results.by_construction_count(0), 3);
        assert_eq!(results.by_construction_count(saturated), 5);
        let counted =
            |i: usize| -> usize { Results::verdict_counts(&results.comparison, i).iter().sum() };
        assert_eq!(counted(0), 19);
        assert_eq!(counted(saturated), 17);
        let summary = results.verdict_summary();
        assert!(summary.starts_with(
            "Of the paper's 22 comparable numbers, 3 hold by construction (the reference's own speeds) and are not counted; under ±1.5 N m saturation 2 more"
        ), "{summary}");
        assert!(summary.contains("ACO-tuned, ±1.5 N m 17:"), "{summary}");
    }

    /// The weights rows: the paper's columns use the paper's weights as given, the tuned
    /// columns show each tuner's weights; no verdict either way.
    #[test]
    fn weight_rows_show_the_weights_used() {
        let results = assembled_results();
        let q2 = row(&results, "weights.q2");
        let r1 = row(&results, "weights.r1");
        let ours = |r: &ComparisonRow| r.cells.iter().map(|c| c.ours).collect::<Vec<_>>();
        assert_eq!(
            ours(q2),
            [Some(27.35), Some(27.35), Some(30.0), Some(15.0), Some(5.0)]
        );
        assert_eq!(
            ours(r1),
            [Some(4.36), Some(4.36), Some(0.01), Some(0.01), Some(0.01)]
        );
        assert_eq!(q2.cells[0].verdict, "— (used as given)");
        assert_eq!(q2.cells[2].verdict, "n/a");
        assert!(
            q2.cells
                .iter()
                .all(|c| c.band == Band::NotApplicable && c.ratio.is_none())
        );
    }

    /// The tables need the paper's method: a failed baseline run is an error that says which,
    /// while a failed ablation is only a failed row.
    #[test]
    fn a_failed_baseline_is_an_error_and_a_failed_ablation_a_row() {
        let tuned = tuned_set();
        let mut fixed = fixed_runs(1e-4);
        fixed.ablations[0].1 = outcome("baseline.circle", Track::Circle, Err("boom".to_owned()));
        let error = Results::assemble(
            &scenarios(),
            &fixed,
            &tuned,
            &tuned_runs(&tuned),
            sample_record(),
        )
        .err()
        .map(|e| e.to_string());
        assert_eq!(
            error.as_deref(),
            Some("the baseline circle run failed: boom")
        );

        let results = assembled_results();
        let failed = results
            .run("kp-2.circle")
            .expect("the failed run is listed");
        assert!(failed.summary.is_none());
        assert_eq!(failed.error.as_deref(), Some("diverged at t = 1 s"));
        assert!(results.summary("kp-2.circle").is_none());
    }

    /// A tuned run that failed leaves its column empty: no value, no ratio, and a level row
    /// is n/a (a settling time "does not settle").
    #[test]
    fn a_failed_tuned_run_leaves_its_cells_empty() {
        let tuned = tuned_set();
        let mut runs = tuned_runs(&tuned);
        for (_, o) in runs.iter_mut().filter(|(m, _)| m == EFFORT_ACO) {
            o.summary = Err("diverged".to_owned());
        }
        let results = Results::assemble(
            &scenarios(),
            &fixed_runs(1e-4),
            &tuned,
            &runs,
            sample_record(),
        )
        .expect("assembles");
        let effort = COLUMNS
            .iter()
            .position(|c| c.0 == "tuned-effort")
            .unwrap_or(4);
        let ex = &row(&results, "infinity.ex_after_15s").cells[effort];
        assert_eq!(
            (ex.ours, ex.ratio, ex.band),
            (None, None, Band::NotApplicable)
        );
        let settle = &row(&results, "infinity.settle_x").cells[effort];
        assert_eq!(settle.verdict, "differs (does not settle)");
        let record = results.tuning.iter().find(|t| t.method == EFFORT_ACO);
        assert_eq!(record.map(|t| t.objective_full_mean), Some(None));
    }

    /// Every run is listed once, in the order ablations, sensitivity, gain sweep, tuned; the
    /// sensitivity and gain rows pair the circle with the figure-eight.
    #[test]
    fn runs_and_paired_tables() {
        let results = assembled_results();
        let keys: Vec<&str> = results.runs.iter().map(|r| r.key.as_str()).collect();
        assert_eq!(keys.len(), 5 + 2 + 2 + 6);
        assert_eq!(&keys[..2], ["baseline.circle", "feedforward.circle"]);
        assert_eq!(keys[5], "sensitivity.a0.15-b0.1-mw0.5.circle");
        assert_eq!(keys[7], "gain.x10.circle");
        assert_eq!(keys[14], "tuned-graph-effort.infinity");
        assert_eq!(results.sensitivity.len(), 1);
        assert_eq!(
            results.sensitivity[0].runs,
            [
                "sensitivity.a0.15-b0.1-mw0.5.circle".to_owned(),
                "sensitivity.a0.15-b0.1-mw0.5.infinity".to_owned()
            ]
        );
        assert_eq!(results.gain_sweep[0].0, 10.0);
        assert_eq!(results.ablations.len(), 5);
        assert_eq!(results.setup.tuning_horizon, crate::tuning::TUNING_HORIZON);
    }

    /// The sweep: one row per comparable number, one cell per ablation that applies to its
    /// trajectory; the movers are the ablations that change a counted band.
    #[test]
    fn the_sweep_lists_the_ablations_that_move_a_band() {
        let results = assembled_results();
        assert_eq!(results.sweep.len(), 22);
        let ex = results
            .sweep
            .iter()
            .find(|r| r.key == "circle.ex_after_2s")
            .expect("a sweep row");
        let circle_ablations = Ablation::ALL
            .iter()
            .filter(|a| **a != Ablation::Baseline && a.applies_to(Track::Circle))
            .count();
        assert_eq!(ex.cells.len(), circle_ablations);
        assert_eq!(ex.baseline, Band::SameOrder);
        // The feed-forward run (1e-7) differs; the failed K_p = 2 run is n/a, not a mover; the
        // ablations without a run are n/a too.
        assert_eq!(ex.movers(), ["feedforward"]);
        let speed = results.sweep.iter().find(|r| r.key == "circle.speed_x");
        assert_eq!(speed.map(|r| r.movers().len()), Some(0));
    }

    /// results.json: pretty JSON with a final newline that reads back as the same tree.
    #[test]
    fn json_reads_back() {
        let json = assembled_results().to_json().expect("serializes");
        assert!(json.ends_with("}\n"));
        let value: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
        assert_eq!(
            value["comparison"][8]["cells"][0]["band"],
            "by-construction"
        );
        assert_eq!(value["runs"][4]["error"], "diverged at t = 1 s");
        assert!(value["runs"][4].get("summary").is_none());
    }
}
