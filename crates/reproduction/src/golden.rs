//! The regression check: `fixtures/golden/reproduction.json` holds the reproduction's numbers
//! as a flat, sorted map from readable keys to values; `--check` recomputes them and lists
//! every difference beyond the tolerance; `--bless` rewrites the file.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::results::Results;
use crate::robustness::{RobustnessRecord, period_key};

/// A tolerance class: |now − golden| ≤ max(relative·|golden|, absolute).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Tolerance {
    /// Relative part.
    pub(crate) relative: f64,
    /// Absolute floor (the same unit as the value).
    pub(crate) absolute: f64,
}

/// Closed-loop runs with fixed weights. The same binary on the same platform gives the same
/// bits (serial RK4, fixed summation order, no thread-dependent reduction); the tolerance
/// only absorbs last-bit changes from another compiler or libm (sin, cos, tanh), which
/// accumulate over ~30 000 RK4 steps to far less than 1e-9 relative. The absolute floor keeps
/// round-off-level numbers (settled errors of 1e-9 m and below) from failing on such noise.
pub(crate) const FIXED: Tolerance = Tolerance {
    relative: 1e-9,
    absolute: 1e-12,
};

/// Tuned results (keys with `tuning.` or `tuned`). A tuner compares 3000 costs: a last-bit
/// difference can reorder two nearly equal candidates and move the rest of its path, so the
/// tolerance is looser; a change beyond it means the tuner took another path, which has to be
/// looked at and re-blessed with a reason.
pub(crate) const TUNED: Tolerance = Tolerance {
    relative: 1e-6,
    absolute: 1e-9,
};

/// The robustness study (`robustness.*`) and the sampled-data comparison (`sampled_data.*`)
/// fall in the [`FIXED`] class: every run is a closed-loop simulation with fixed weights whose
/// perturbations, noise and delays come from ChaCha8 streams keyed by (seed, configuration,
/// run), so nothing in them depends on the platform's entropy or on the thread count (the
/// results are collected in run order; checked with 1 and 2 rayon threads: identical bits).
/// What can move is the same last-bit libm noise as in the other fixed-weight runs, and the
/// reported values are order statistics of those runs (a median is one run's objective, not a
/// sum), so they inherit that run's 1e-9. The breakdown period T* is bisected to a relative
/// width of 1e-12 on the eigenvalues of a 4 × 4 matrix, well inside 1e-9. A diverged
/// sampled-data run is pinned by its divergence time, a multiple of the step that last-bit
/// noise does not move. A run on the edge of divergence could in principle flip on such noise
/// (none of the Monte Carlo runs diverges); a flip shows up as a new or missing key, which is
/// what should then be looked at.
fn put_robustness(record: &RobustnessRecord, put: &mut impl FnMut(String, f64)) {
    for c in &record.configurations {
        let prefix = format!("robustness.{}", c.name);
        put(format!("{prefix}.diverged_share"), c.diverged_share);
        if let Some(o) = &c.objective {
            put(format!("{prefix}.objective_median"), o.median);
            put(format!("{prefix}.objective_worst"), o.worst);
        }
    }
    if let Some(t) = record.continuous_breakdown_period {
        put("sampled_data.continuous_breakdown_period".to_owned(), t);
    }
    for row in &record.sampled_data {
        let prefix = format!("sampled_data.{}", period_key(row.period));
        for (design, outcome) in [("continuous", &row.continuous), ("discrete", &row.discrete)] {
            match (outcome.objective, outcome.diverged_at) {
                (Some(objective), _) => put(format!("{prefix}.{design}.objective"), objective),
                (None, Some(time)) => put(format!("{prefix}.{design}.diverged_at"), time),
                (None, None) => put(format!("{prefix}.{design}.failed"), 1.0),
            }
        }
    }
}

/// The tolerance of a key.
pub(crate) fn tolerance(key: &str) -> Tolerance {
    if key.starts_with("tuning.") || key.contains("tuned") {
        TUNED
    } else {
        FIXED
    }
}

/// The golden file's contents.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Golden {
    /// What the file is and how to update it.
    pub(crate) about: String,
    /// The tolerances `--check` applies (a copy of the constants in `crates/reproduction/src/golden.rs`,
    /// for readers of the file; the code's values are the ones used).
    pub(crate) tolerances: BTreeMap<String, Tolerance>,
    /// Key → value, sorted by key.
    pub(crate) values: BTreeMap<String, f64>,
}

/// One difference found by [`Golden::compare`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Difference {
    /// The key.
    pub(crate) key: String,
    /// The golden value, if the key is in the golden file.
    pub(crate) golden: Option<f64>,
    /// This run's value, if this run has the key.
    pub(crate) now: Option<f64>,
    /// The tolerance that was exceeded.
    pub(crate) tolerance: Tolerance,
}

const AXES: [&str; 3] = ["x", "y", "theta"];

impl Golden {
    /// The numbers of `results` that the golden file pins.
    pub(crate) fn from_results(results: &Results) -> Self {
        let mut values = BTreeMap::new();
        let mut put = |key: String, value: f64| {
            values.insert(key, value);
        };
        for run in &results.runs {
            let prefix = format!("runs.{}", run.key);
            let Some(s) = &run.summary else {
                put(format!("{prefix}.failed"), 1.0);
                continue;
            };
            put(format!("{prefix}.objective"), s.objective);
            put(format!("{prefix}.torque_max"), s.torque_range[1]);
            put(format!("{prefix}.torque_min"), s.torque_range[0]);
            if run.key.starts_with("sensitivity.") {
                continue;
            }
            for (axis, name) in AXES.iter().enumerate() {
                put(
                    format!("{prefix}.max_abs_error.{name}"),
                    s.max_abs_error[axis],
                );
                put(
                    format!("{prefix}.settled_max_abs_error.{name}"),
                    s.settled_max_abs_error[axis],
                );
            }
        }
        for row in &results.comparison {
            for cell in &row.cells {
                if let Some(v) = cell.ours {
                    put(format!("comparison.{}.{}", row.key, cell.column), v);
                }
            }
        }
        for t in &results.tuning {
            let prefix = format!("tuning.{}", t.method);
            for (i, q) in t.q.iter().enumerate() {
                put(format!("{prefix}.q{}", i + 1), *q);
            }
            for (i, r) in t.r.iter().enumerate() {
                put(format!("{prefix}.r{}", i + 1), *r);
            }
            put(
                format!("{prefix}.objective_tuning_horizon"),
                t.objective_tuning_horizon,
            );
            put(format!("{prefix}.evaluations"), t.evaluations as f64);
            put(
                format!("{prefix}.failed_evaluations"),
                t.failed_evaluations as f64,
            );
            if let Some(mean) = t.objective_full_mean {
                put(format!("{prefix}.objective_full_mean"), mean);
            }
        }
        put_robustness(&results.robustness, &mut put);
        for record in &results.sensed {
            let prefix = format!("sensed.{}", record.track);
            for (axis, name) in AXES.iter().enumerate() {
                put(
                    format!("{prefix}.ideal_settled_max_abs_error.{name}"),
                    record.ideal_settled_max_abs_error[axis],
                );
                put(
                    format!("{prefix}.sensed_settled_max_abs_error.{name}"),
                    record.sensed_settled_max_abs_error[axis],
                );
                put(
                    format!("{prefix}.estimation_settled_max_abs_error.{name}"),
                    record.estimation_settled_max_abs_error[axis],
                );
            }
            if let Some(nees) = record.mean_nees {
                put(format!("{prefix}.mean_nees"), nees);
            }
        }
        let tolerances = BTreeMap::from([
            ("fixed weights (every other key)".to_owned(), FIXED),
            ("tuned (keys with `tuning.` or `tuned`)".to_owned(), TUNED),
        ]);
        Self {
            about: "Golden numbers of `cargo xtask reproduce` (see docs/reproduction.md). \
                    `cargo xtask reproduce --check` fails when a value moves beyond its \
                    tolerance, |now - golden| <= max(relative * |golden|, absolute); \
                    `cargo xtask reproduce --bless` rewrites this file, and the commit that \
                    does so says why."
                .to_owned(),
            tolerances,
            values,
        }
    }

    /// Number of pinned values.
    pub(crate) fn len(&self) -> usize {
        self.values.len()
    }

    /// Reads a golden file.
    pub(crate) fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).with_context(|| {
            format!(
                "reading the golden file {} (create it with `cargo xtask reproduce --bless`)",
                path.display()
            )
        })?;
        serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))
    }

    /// Writes the file (pretty JSON, sorted keys, final newline).
    pub(crate) fn write(&self, path: &Path) -> Result<()> {
        let text = serde_json::to_string_pretty(self)? + "\n";
        mecanum_output::write_atomically(path, text.as_bytes())
            .with_context(|| format!("writing {}", path.display()))
    }

    /// Every key whose value differs beyond its tolerance, is missing or is new, in key order.
    pub(crate) fn compare(&self, now: &Golden) -> Vec<Difference> {
        let mut keys: Vec<&String> = self.values.keys().chain(now.values.keys()).collect();
        keys.sort();
        keys.dedup();
        keys.into_iter()
            .filter_map(|key| {
                let golden = self.values.get(key).copied();
                let current = now.values.get(key).copied();
                let tolerance = tolerance(key);
                let same = match (golden, current) {
                    (Some(g), Some(c)) => within(g, c, tolerance),
                    _ => false,
                };
                (!same).then(|| Difference {
                    key: key.clone(),
                    golden,
                    now: current,
                    tolerance,
                })
            })
            .collect()
    }
}

/// |now − golden| ≤ max(relative·|golden|, absolute); equal values (infinities included) pass.
pub(crate) fn within(golden: f64, now: f64, tolerance: Tolerance) -> bool {
    golden == now
        || (now - golden).abs() <= (tolerance.relative * golden.abs()).max(tolerance.absolute)
}

/// The differences as a table a person can read.
pub(crate) fn format_differences(differences: &[Difference], path: &Path) -> String {
    let show = |v: Option<f64>| v.map_or_else(|| "(missing)".to_owned(), |v| format!("{v:.10e}"));
    let mut out = format!(
        "golden check: {} value(s) differ from {}\n{:<60} {:>18} {:>18} {:>10} {:>16}\n",
        differences.len(),
        path.display(),
        "key",
        "golden",
        "now",
        "rel. diff",
        "tolerance (rel)"
    );
    for d in differences {
        let relative = match (d.golden, d.now) {
            (Some(g), Some(n)) if g != 0.0 => format!("{:.2e}", ((n - g) / g).abs()),
            (Some(_), Some(_)) => "inf".to_owned(),
            _ => "-".to_owned(),
        };
        out.push_str(&format!(
            "{:<60} {:>18} {:>18} {:>10} {:>16}\n",
            d.key,
            show(d.golden),
            show(d.now),
            relative,
            format!("{:.0e}", d.tolerance.relative)
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn golden(values: &[(&str, f64)]) -> Golden {
        Golden {
            about: String::new(),
            tolerances: BTreeMap::new(),
            values: values.iter().map(|(k, v)| ((*k).to_owned(), *v)).collect(),
        }
    }

    #[test]
    fn tolerances_apply_per_key() {
        let old = golden(&[
            ("runs.a.objective", 1.0),
            ("tuning.graph.q1", 10.0),
            ("gone", 1.0),
        ]);
        let new = golden(&[
            ("runs.a.objective", 1.0 + 5e-10),
            ("tuning.graph.q1", 10.0 + 2e-4),
            ("new", 2.0),
        ]);
        let keys: Vec<_> = old.compare(&new).into_iter().map(|d| d.key).collect();
        // 5e-10 relative passes the fixed class; 2e-5 relative fails the tuned class (1e-6).
        assert_eq!(keys, ["gone", "new", "tuning.graph.q1"]);
    }

    #[test]
    fn robustness_keys_pin_medians_worst_cases_shares_and_the_breakdown() {
        let mut values = BTreeMap::new();
        put_robustness(&crate::robustness::sample_record(), &mut |k, v| {
            values.insert(k, v);
        });
        let keys: Vec<&str> = values.keys().map(String::as_str).collect();
        assert_eq!(
            keys,
            [
                "robustness.nominal.diverged_share",
                "robustness.nominal.objective_median",
                "robustness.nominal.objective_worst",
                "robustness.wild.diverged_share",
                "sampled_data.10ms.continuous.objective",
                "sampled_data.10ms.discrete.objective",
                "sampled_data.97ms.continuous.diverged_at",
                "sampled_data.97ms.discrete.objective",
                "sampled_data.continuous_breakdown_period",
            ]
        );
        assert_eq!(values["robustness.wild.diverged_share"], 1.0);
        assert_eq!(values["sampled_data.97ms.continuous.diverged_at"], 2.261);
        // None of them is in the tuned class.
        assert!(values.keys().all(|k| tolerance(k) == FIXED));
    }

    #[test]
    fn absolute_floor_covers_round_off_levels() {
        assert!(within(1e-15, 3e-15, FIXED));
        assert!(!within(1e-3, 1e-3 * (1.0 + 1e-8), FIXED));
        assert!(within(f64::INFINITY, f64::INFINITY, FIXED));
    }

    #[test]
    fn the_table_names_key_values_and_tolerance() {
        let d = Difference {
            key: "runs.a.objective".to_owned(),
            golden: Some(1.0),
            now: Some(1.5),
            tolerance: FIXED,
        };
        let text = format_differences(&[d], Path::new("g.json"));
        assert!(text.contains("runs.a.objective"));
        assert!(text.contains("5.00e-1"));
        assert!(text.contains("1e-9"));
    }

    /// Tolerance classes by key: anything tuned is looser, the rest (robustness included) is
    /// the fixed-weight class.
    #[test]
    fn keys_choose_their_tolerance_class() {
        assert_eq!(tolerance("tuning.graph.q1"), TUNED);
        assert_eq!(tolerance("comparison.circle.torque.tuned-saturated"), TUNED);
        assert_eq!(tolerance("runs.tuned-graph.circle.objective"), TUNED);
        assert_eq!(tolerance("runs.baseline.circle.objective"), FIXED);
        assert_eq!(tolerance("robustness.nominal.objective_median"), FIXED);
    }

    /// Moves just inside and just outside each class's relative tolerance, and the absolute
    /// floor for values near zero; missing and new keys are always reported, with the side
    /// that has them.
    #[test]
    fn a_moved_value_fails_only_beyond_its_tolerance() {
        let old = golden(&[
            ("runs.a.objective", 2.0),
            ("runs.b.objective", 2.0),
            ("tuning.graph.q1", 10.0),
            ("tuning.graph.q2", 10.0),
            ("runs.c.settled", 1e-13),
            ("gone", 1.0),
        ]);
        let new = golden(&[
            ("runs.a.objective", 2.0 * (1.0 + 0.9e-9)),
            ("runs.b.objective", 2.0 * (1.0 + 1.1e-9)),
            ("tuning.graph.q1", 10.0 * (1.0 - 0.9e-6)),
            ("tuning.graph.q2", 10.0 * (1.0 - 1.1e-6)),
            ("runs.c.settled", 1e-13 + 0.9e-12),
            ("new", 2.0),
        ]);
        let differences = old.compare(&new);
        let keys: Vec<&str> = differences.iter().map(|d| d.key.as_str()).collect();
        assert_eq!(keys, ["gone", "new", "runs.b.objective", "tuning.graph.q2"]);
        assert_eq!(
            (differences[0].golden, differences[0].now),
            (Some(1.0), None)
        );
        assert_eq!(
            (differences[1].golden, differences[1].now),
            (None, Some(2.0))
        );
        assert_eq!(differences[3].tolerance, TUNED);
        assert!(old.compare(&old).is_empty());
        let table = format_differences(&differences, Path::new("golden.json"));
        assert!(table.starts_with("golden check: 4 value(s) differ from golden.json"));
        assert!(
            table
                .lines()
                .any(|l| l.starts_with("gone") && l.contains("(missing)"))
        );
        assert!(
            table
                .lines()
                .any(|l| l.starts_with("new") && l.contains("(missing)"))
        );
    }

    /// A NaN never equals its golden value, so a result that turned into NaN is reported.
    #[test]
    fn nan_is_a_difference() {
        assert!(!within(1.0, f64::NAN, FIXED));
        assert!(!within(f64::NAN, f64::NAN, TUNED));
    }

    /// Written and read back, the file is the same; a missing or malformed file is an error
    /// that names it (and how to create it).
    #[test]
    fn the_file_round_trips_and_bad_files_are_named() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let path = dir.path().join("reproduction.json");
        let g = golden(&[("runs.a.objective", 0.1 + 0.2), ("z", -3e-300)]);
        g.write(&path).expect("written");
        assert_eq!(Golden::read(&path).expect("read back"), g);
        let text = std::fs::read_to_string(&path).expect("readable");
        assert!(text.ends_with("}\n"));

        let missing = dir.path().join("none.json");
        let error = format!("{:#}", Golden::read(&missing).expect_err("missing"));
        assert!(
            error.contains("none.json") && error.contains("--bless"),
            "{error}"
        );
        std::fs::write(&path, "{\"values\": 3}").expect("written");
        let error = format!("{:#}", Golden::read(&path).expect_err("malformed"));
        assert!(
            error.contains("parsing") && error.contains("reproduction.json"),
            "{error}"
        );
    }

    /// The keys pinned from a results set: every run's objective and torques, the error maxima
    /// of all but the sensitivity runs, a failed run as `.failed`, every comparison cell with a
    /// value, every tuner's weights and budget.
    #[test]
    fn results_pin_runs_cells_and_tuners() {
        let results = crate::test_support::assembled_results();
        let g = Golden::from_results(&results);
        let v = &g.values;
        assert_eq!(v["runs.kp-2.circle.failed"], 1.0);
        assert!(!v.contains_key("runs.kp-2.circle.objective"));
        assert_eq!(v["runs.baseline.circle.objective"], 1e-4);
        assert_eq!(v["runs.baseline.circle.torque_max"], 2.0);
        assert!(v.contains_key("runs.baseline.infinity.settled_max_abs_error.theta"));
        let sensitivity: Vec<&String> = v
            .keys()
            .filter(|k| k.starts_with("runs.sensitivity.") && k.ends_with(".circle.objective"))
            .collect();
        assert_eq!(sensitivity.len(), 1);
        assert!(
            !v.keys()
                .any(|k| k.starts_with("runs.sensitivity.") && k.contains("max_abs"))
        );
        assert_eq!(v["comparison.circle.ex_after_2s.paper-method"], 1e-4);
        assert_eq!(v["comparison.weights.q1.tuned-saturated"], 15.0);
        assert_eq!(v["tuning.graph-effort.q4"], 5.0);
        assert_eq!(v["tuning.graph.evaluations"], 3000.0);
        assert_eq!(v["tuning.graph.objective_full_mean"], 1e-5);
        // A golden file made from these results passes its own check; one moved cell fails.
        let mut moved = g.clone();
        if let Some(x) = moved
            .values
            .get_mut("comparison.circle.ex_after_2s.paper-method")
        {
            *x *= 1.0 + 1e-6;
        }
        let keys: Vec<String> = g.compare(&moved).into_iter().map(|d| d.key).collect();
        assert_eq!(keys, ["comparison.circle.ex_after_2s.paper-method"]);
    }
}
