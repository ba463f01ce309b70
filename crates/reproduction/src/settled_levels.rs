//! Where the paper's error levels after settling could come from: for each single change of
//! the sweep (an ablation), how many of the paper's `ErrorAfter` levels it reproduces within a
//! factor of 3. The report's table and the README's sentence both read it from here.

use crate::paper::{self, Band};
use crate::results::Results;
use crate::runs::Ablation;

/// The paper's error levels after settling (the `ErrorAfter` rows): the sweep rows, and for
/// each ablation how many of them agree (within a factor of 3), best first.
pub(crate) fn settled_levels(results: &Results) -> (usize, usize, Vec<(Ablation, usize)>) {
    let numbers = paper::numbers();
    let rows: Vec<_> = results
        .sweep
        .iter()
        .filter(|r| {
            numbers
                .iter()
                .any(|n| n.key == r.key && matches!(n.measure, paper::Measure::ErrorAfter { .. }))
        })
        .collect();
    let baseline = rows.iter().filter(|r| r.baseline == Band::Agrees).count();
    let mut per_ablation: Vec<(Ablation, usize)> = Ablation::ALL
        .into_iter()
        .filter(|a| *a != Ablation::Baseline)
        .map(|a| {
            let agree = rows
                .iter()
                .filter(|r| {
                    r.cells
                        .iter()
                        .any(|c| c.ablation == a.key() && c.band == Band::Agrees)
                })
                .count();
            (a, agree)
        })
        .collect();
    // Stable: ties keep table order.
    per_ablation.sort_by_key(|&(_, agree)| std::cmp::Reverse(agree));
    (baseline, rows.len(), per_ablation)
}

/// One sentence on the settled levels, for the README and the report: counts only, and the
/// strength the evidence allows.
pub(crate) fn settled_levels_sentence(results: &Results) -> String {
    let (baseline, total, per_ablation) = settled_levels(results);
    let best: Vec<String> = per_ablation
        .iter()
        .take(3)
        .map(|(a, n)| format!("{}: {n} of {total}", a.label()))
        .collect();
    format!(
        "Of the paper's {total} error levels after settling, the paper's method on our plant reproduces {baseline} within a factor of 3; the single changes that reproduce the most are: {} (report: \"Where the paper's error levels after settling could come from\"). Agreement of a few levels is consistent with such a change, not a proof of how the paper's numbers were produced.",
        best.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{fixed_runs, outcome, scenarios, summary, tuned_runs, tuned_set};

    /// The paper's seven error levels after settling, against a baseline at 1e-4 (one level
    /// within ×3: the conclusion's circle e_y, 7.382e-5) and a feed-forward run at 2e-4 (five:
    /// all but the abstract's circle errors, 3.218e-5 and 2.224e-5, ×6.2 and ×9.0).
    #[test]
    fn levels_within_a_factor_of_3_per_ablation() {
        let mut fixed = fixed_runs(1e-4);
        for (a, o) in fixed.ablations.iter_mut() {
            if *a == Ablation::WithFeedforward {
                *o = outcome(&o.key, o.track, Ok(summary(2e-4)));
            }
        }
        let tuned = tuned_set();
        let results = Results::assemble(
            &scenarios(),
            &fixed,
            &tuned,
            &tuned_runs(&tuned),
            crate::robustness::sample_record(),
        )
        .expect("assembles");
        let (baseline, total, per_ablation) = settled_levels(&results);
        assert_eq!((baseline, total), (1, 7));
        assert_eq!(per_ablation[0], (Ablation::WithFeedforward, 5));
        // The rest have no run here: none agree, and they keep the table's order.
        assert!(per_ablation[1..].iter().all(|(_, n)| *n == 0));
        assert_eq!(per_ablation[1].0, Ablation::StartOnSpeed);
        assert_eq!(per_ablation.len(), Ablation::ALL.len() - 1);
        let sentence = settled_levels_sentence(&results);
        assert!(sentence.starts_with(
            "Of the paper's 7 error levels after settling, the paper's method on our plant reproduces 1 within a factor of 3; the single changes that reproduce the most are: + feed-forward (ours): 5 of 7, on speed: 0 of 7, on speed, h/2: 0 of 7"
        ), "{sentence}");
    }
}
