//! What a study compares: the methods, the seeds, the evaluation budget and the colony size,
//! and the common evaluation grid of the convergence curves.

use std::collections::BTreeSet;

use mecanum_aco::Method;

use super::ComparisonError;

/// Candidates every method evaluates per iteration by default: the paper's 30 ants
/// (section 4), so every method keeps the same number of closed-loop runs in flight.
pub const DEFAULT_COLONY: usize = 30;

/// Default evaluation budget of `mecanum compare-tuners`: 50 iterations of 30 candidates,
/// half the paper's 3000 (the study in `docs/tuners.md` explains the choice).
pub const DEFAULT_BUDGET: usize = 1500;

/// Default number of seeds of `mecanum compare-tuners` (seeds 0, 1, …, 9).
pub const DEFAULT_SEEDS: usize = 10;

/// A method of a study by its command-line name (`--methods`): any of [`Method::ALL`].
///
/// # Errors
/// [`ComparisonError::UnknownMethod`] naming it.
pub fn parse_method(name: &str) -> Result<Method, ComparisonError> {
    name.parse::<Method>()
        .map_err(|_| ComparisonError::UnknownMethod {
            name: name.to_owned(),
        })
}

/// The settings of a study: every method in `methods` is run once per seed in `seeds`, each
/// run spending exactly `budget` evaluations of the cost, `colony` at a time.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StudySettings {
    /// The methods, at least two, no repeats; outputs keep this order.
    pub methods: Vec<Method>,
    /// The seeds, at least two (a spread needs two runs), no repeats; outputs keep this
    /// order, and per-seed comparisons pair the runs of equal seed.
    pub seeds: Vec<u64>,
    /// Cost evaluations of every run, at least `colony` and each method's
    /// [`Method::minimum_budget`] for `colony` candidates.
    pub budget: usize,
    /// Candidates evaluated per iteration by every method, ≥ 2.
    pub colony: usize,
}

impl StudySettings {
    /// `methods` × `seeds` at `budget` evaluations, with the [`DEFAULT_COLONY`].
    pub fn new(methods: &[Method], seeds: &[u64], budget: usize) -> Self {
        Self {
            methods: methods.to_vec(),
            seeds: seeds.to_vec(),
            budget,
            colony: DEFAULT_COLONY,
        }
    }

    /// Seeds 0, 1, …, `count` − 1.
    pub fn first_seeds(count: usize) -> Vec<u64> {
        (0..count as u64).collect()
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`ComparisonError::InvalidSetting`] naming the field (as the command line spells it).
    pub fn validate(&self) -> Result<(), ComparisonError> {
        let invalid = |name, value: String, expected: String| ComparisonError::InvalidSetting {
            name,
            value,
            expected,
        };
        let names: Vec<&str> = self.methods.iter().map(|m| m.name()).collect();
        let distinct_methods: BTreeSet<_> = self.methods.iter().collect();
        if self.methods.len() < 2 || distinct_methods.len() != self.methods.len() {
            return Err(invalid(
                "methods",
                names.join(","),
                "at least two different methods of graph, acor, random, pso".to_owned(),
            ));
        }
        let distinct_seeds: BTreeSet<_> = self.seeds.iter().collect();
        if self.seeds.len() < 2 || distinct_seeds.len() != self.seeds.len() {
            return Err(invalid(
                "seeds",
                format!("{:?}", self.seeds),
                "at least two different seeds".to_owned(),
            ));
        }
        if self.colony < 2 {
            return Err(invalid(
                "colony",
                self.colony.to_string(),
                "an integer >= 2".to_owned(),
            ));
        }
        let needed = self
            .methods
            .iter()
            .map(|m| m.minimum_budget(self.colony))
            .chain([self.colony])
            .max()
            .unwrap_or(self.colony);
        if self.budget < needed {
            return Err(invalid(
                "budget",
                self.budget.to_string(),
                format!(
                    "at least {needed} evaluations (one iteration of {} candidates, and ACO_R's \
                     archive of 50 when acor is compared)",
                    self.colony
                ),
            ));
        }
        Ok(())
    }

    /// Iterations every method is given, ⌈budget / colony⌉ (at least 1): enough to spend the
    /// whole budget, which then ends every run exactly (ACO_R's archive and PSO's swarm come
    /// first, so for them the budget ends the run before the iteration count does).
    pub fn iterations(&self) -> usize {
        self.budget.div_ceil(self.colony.max(1)).max(1)
    }

    /// The evaluation counts at which the convergence curves are given: every multiple of
    /// `colony` up to `budget`, then `budget` itself. The graph ACO, random search and PSO
    /// finish an iteration exactly there; ACO_R's iterations end at 50 + k · colony, so its
    /// curve shows the state of its last finished iteration, at most `colony` − 1
    /// evaluations old (the final point, at the budget, is exact for every method).
    pub fn evaluation_grid(&self) -> Vec<usize> {
        let colony = self.colony.max(1);
        let mut grid: Vec<usize> = (1..=self.budget / colony).map(|k| k * colony).collect();
        if grid.last() != Some(&self.budget) {
            grid.push(self.budget);
        }
        grid
    }
}
