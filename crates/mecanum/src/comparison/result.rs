//! What a study gives: every run, the per-method statistics and curves, the pairwise
//! comparisons and the verdict. Everything here is a deterministic function of the runs, in
//! the order of the settings; no wall-clock time is kept, so files written from a
//! [`Comparison`] are byte-identical whatever the number of threads.

use mecanum_aco::{IterationRecord, Method, OptimizationResult};
use serde::Serialize;

use super::statistics::{PValueMethod, RankSumTest, Summary, format_p_value, rank_sum_test};

/// Significance level of the plain statement (two-sided rank-sum test).
pub const SIGNIFICANCE_LEVEL: f64 = 0.05;

/// One run of one method with one seed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TunerRun {
    /// The method.
    pub method: Method,
    /// The seed.
    pub seed: u64,
    /// The best objective found (finite: a run without any success is an error).
    pub best_objective: f64,
    /// Where: the parameters (for the controller cost, Q₁..Q₄, R₁..R₄).
    pub best_x: Vec<f64>,
    /// Evaluations spent (the budget).
    pub evaluations: usize,
    /// Evaluations that failed and counted as +∞ (LQR design failure, divergence).
    pub failed_evaluations: usize,
    /// Iterations, including ACO_R's and PSO's initialization (iteration 0).
    pub iterations: usize,
    /// Why the first failed evaluation failed, if any did.
    pub first_failure: Option<String>,
    /// Best objective so far at each point of [`Comparison::evaluation_grid`]: that of the
    /// last iteration finished at or before it, `None` before the first finished iteration
    /// (or while every evaluation has failed).
    pub best_so_far: Vec<Option<f64>>,
}

impl TunerRun {
    /// The outcome of `result` with its best-so-far sampled on `grid`.
    pub(crate) fn new(method: Method, result: &OptimizationResult, grid: &[usize]) -> Self {
        Self {
            method,
            seed: result.seed,
            best_objective: result.best_cost,
            best_x: result.best_x.clone(),
            evaluations: result.evaluations,
            failed_evaluations: result.failed_evaluations,
            iterations: result.history.len(),
            first_failure: result.failures.first().map(|f| f.reason.to_string()),
            best_so_far: grid
                .iter()
                .map(|&e| best_so_far_at(&result.history, e))
                .collect(),
        }
    }
}

/// The best cost of the last record with at most `evaluations` evaluations, if finite.
pub(crate) fn best_so_far_at(history: &[IterationRecord], evaluations: usize) -> Option<f64> {
    history
        .iter()
        .take_while(|r| r.evaluations <= evaluations)
        .last()
        .map(|r| r.best_cost)
        .filter(|c| c.is_finite())
}

/// The spread of the runs' best-so-far at one point of the evaluation grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CurvePoint {
    /// Evaluations.
    pub evaluations: usize,
    /// Runs that have a best-so-far here.
    pub runs: usize,
    /// Its statistics over the runs, `None` unless every run has one.
    pub summary: Option<Summary>,
}

/// Everything about one method.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodResult {
    /// The method.
    pub method: Method,
    /// Its label in tables and figures.
    pub label: &'static str,
    /// Statistics of the final best objective over the seeds.
    pub final_objective: Summary,
    /// Mean number of failed evaluations per run.
    pub mean_failed_evaluations: f64,
    /// Best-so-far statistics on the evaluation grid.
    pub curve: Vec<CurvePoint>,
    /// The runs, in seed order.
    pub runs: Vec<TunerRun>,
}

impl MethodResult {
    /// The statistics of `runs` (all of `method`, in seed order, finite best objectives).
    pub(crate) fn new(method: Method, runs: Vec<TunerRun>, grid: &[usize]) -> Option<Self> {
        let finals: Vec<f64> = runs.iter().map(|r| r.best_objective).collect();
        let final_objective = Summary::of(&finals)?;
        let curve = grid
            .iter()
            .enumerate()
            .map(|(k, &evaluations)| {
                let values: Vec<f64> = runs.iter().filter_map(|r| r.best_so_far[k]).collect();
                CurvePoint {
                    evaluations,
                    runs: values.len(),
                    summary: if values.len() == runs.len() {
                        Summary::of(&values)
                    } else {
                        None
                    },
                }
            })
            .collect();
        let mean_failed_evaluations = runs
            .iter()
            .map(|r| r.failed_evaluations as f64)
            .sum::<f64>()
            / runs.len() as f64;
        Some(Self {
            method,
            label: method.label(),
            final_objective,
            mean_failed_evaluations,
            curve,
            runs,
        })
    }

    /// The final best objective of each run, in seed order.
    pub fn finals(&self) -> Vec<f64> {
        self.runs.iter().map(|r| r.best_objective).collect()
    }
}

/// Two methods' final best objectives compared; `a` is the one with the lower mean.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairwiseComparison {
    /// The method with the lower mean final objective.
    pub a: Method,
    /// The other.
    pub b: Method,
    /// Mean final best objective of `a`.
    pub mean_a: f64,
    /// Mean final best objective of `b`.
    pub mean_b: f64,
    /// (mean_a − mean_b) / mean_b, ≤ 0.
    pub relative_difference: f64,
    /// Seeds on which `a`'s run ended strictly lower than `b`'s run of the same seed.
    pub a_lower_on_seeds: usize,
    /// Seeds on which both ended equal.
    pub equal_on_seeds: usize,
    /// Seeds compared.
    pub seeds: usize,
    /// Mann–Whitney U test of `a`'s final objectives against `b`'s (independent samples).
    pub rank_sum: RankSumTest,
}

impl PairwiseComparison {
    /// Compares two methods' results (the same seeds in the same order).
    pub(crate) fn new(x: &MethodResult, y: &MethodResult) -> Self {
        let (a, b) = if x.final_objective.mean <= y.final_objective.mean {
            (x, y)
        } else {
            (y, x)
        };
        let (fa, fb) = (a.finals(), b.finals());
        let a_lower_on_seeds = fa.iter().zip(&fb).filter(|(p, q)| p < q).count();
        let equal_on_seeds = fa.iter().zip(&fb).filter(|(p, q)| p == q).count();
        let (mean_a, mean_b) = (a.final_objective.mean, b.final_objective.mean);
        Self {
            a: a.method,
            b: b.method,
            mean_a,
            mean_b,
            relative_difference: (mean_a - mean_b) / mean_b,
            a_lower_on_seeds,
            equal_on_seeds,
            seeds: fa.len(),
            // Both samples are finite and non-empty (MethodResult guarantees it).
            rank_sum: rank_sum_test(&fa, &fb).unwrap_or(RankSumTest {
                u: f64::NAN,
                probability_lower: f64::NAN,
                p_value: 1.0,
                p_value_method: PValueMethod::NormalApproximation,
            }),
        }
    }

    /// Whether the rank-sum test rejects "same distribution" at [`SIGNIFICANCE_LEVEL`].
    pub fn significant(&self) -> bool {
        self.rank_sum.p_value < SIGNIFICANCE_LEVEL
    }

    /// One sentence: "A: mean … vs … for B (−N %), lower on k of n seeds; rank-sum p = …".
    pub fn sentence(&self) -> String {
        let method = match self.rank_sum.p_value_method {
            PValueMethod::Exact => "exact",
            PValueMethod::NormalApproximation => "normal approximation",
        };
        let verdict = if self.significant() {
            "significant"
        } else {
            "not significant"
        };
        format!(
            "mean best objective {:.4e} vs {:.4e} for {} ({:+.1} %), lower on {} of {} seeds \
             (runs paired by seed{}); two-sided Mann–Whitney rank-sum test p = {} ({method}), \
             {verdict} at the {} % level; P(a run of {} ends lower than a run of {}) = {:.2}",
            self.mean_a,
            self.mean_b,
            self.b.label(),
            100.0 * self.relative_difference,
            self.a_lower_on_seeds,
            self.seeds,
            if self.equal_on_seeds > 0 {
                format!(", {} equal", self.equal_on_seeds)
            } else {
                String::new()
            },
            format_p_value(self.rank_sum.p_value),
            100.0 * SIGNIFICANCE_LEVEL,
            self.a.label(),
            self.b.label(),
            self.rank_sum.probability_lower,
        )
    }
}

/// Which method wins, by the mean final best objective, and by how much.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// The methods from the lowest mean final best objective to the highest (ties: lower
    /// median first, then the order of the settings).
    pub ranking: Vec<Method>,
    /// The first of `ranking`.
    pub winner: Method,
    /// The second.
    pub runner_up: Method,
    /// The winner against the runner-up.
    pub versus_runner_up: PairwiseComparison,
    /// The plain statement: "X wins: mean best objective A vs B for Y (−N %), …".
    pub statement: String,
}

impl Verdict {
    /// The verdict over `methods` (at least two).
    pub(crate) fn new(methods: &[MethodResult]) -> Option<Self> {
        let mut order: Vec<usize> = (0..methods.len()).collect();
        order.sort_by(|&i, &j| {
            let (x, y) = (&methods[i].final_objective, &methods[j].final_objective);
            x.mean
                .total_cmp(&y.mean)
                .then(x.median.total_cmp(&y.median))
                .then(i.cmp(&j))
        });
        let (first, second) = (*order.first()?, *order.get(1)?);
        let versus_runner_up = PairwiseComparison::new(&methods[first], &methods[second]);
        let winner = methods[first].method;
        let statement = if versus_runner_up.significant() {
            format!("{} wins: {}.", winner.label(), versus_runner_up.sentence())
        } else {
            format!(
                "{} has the lowest mean, but its lead over {} is not significant: {}.",
                winner.label(),
                methods[second].method.label(),
                versus_runner_up.sentence()
            )
        };
        Some(Self {
            ranking: order.iter().map(|&i| methods[i].method).collect(),
            winner,
            runner_up: methods[second].method,
            versus_runner_up,
            statement,
        })
    }
}

/// A scenario of the controller cost, as listed in the outputs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioEntry {
    /// Its name.
    pub name: String,
    /// Its file.
    pub source: String,
    /// Simulated horizon, s.
    pub duration: f64,
    /// RK4 step, s.
    pub step: f64,
}

/// The result of a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Evaluations per run.
    pub budget: usize,
    /// Candidates per iteration of every method.
    pub colony: usize,
    /// The seeds, in order.
    pub seeds: Vec<u64>,
    /// Lower bounds of the search box.
    pub lower: Vec<f64>,
    /// Upper bounds of the search box.
    pub upper: Vec<f64>,
    /// The scenarios whose mean objective is minimized (empty for another cost function).
    pub scenarios: Vec<ScenarioEntry>,
    /// Where the curves are sampled ([`super::StudySettings::evaluation_grid`]).
    pub evaluation_grid: Vec<usize>,
    /// Per method, in the order of the settings.
    pub methods: Vec<MethodResult>,
    /// Every pair of methods, in the order of the settings.
    pub pairwise: Vec<PairwiseComparison>,
    /// Which wins.
    pub verdict: Verdict,
}

impl Comparison {
    /// The result of `method`, if it was compared.
    pub fn method(&self, method: Method) -> Option<&MethodResult> {
        self.methods.iter().find(|m| m.method == method)
    }
}
