//! How a tuning run is configured: the method, the colony size, the iterations and the seed,
//! what is minimized, which parameters are searched and over what horizon, and how each method
//! of `mecanum-aco` is built from them.

use mecanum_aco::{Budget, Method, Optimizer};

use super::{Objective, TuningError};

/// The seed used when none is given (`mecanum tune` without `--seed`). Any fixed value would
/// do; a fixed default makes a run without options reproducible.
pub const DEFAULT_SEED: u64 = 2024;

/// The methods `mecanum tune --method` offers: the paper's graph ACO and the crate's two
/// references to it. The particle swarm (`pso`) is compared in `mecanum compare-tuners`
/// only; through the library [`TuningSettings::method`] may be any [`Method`].
pub const TUNING_METHODS: [Method; 3] = [Method::Graph, Method::AcoR, Method::Random];

/// The settings of a tuning run. [`TuningSettings::paper`] is the paper's colony: graph ACO,
/// 30 ants × 100 iterations (section 4), on the paper's objective, over Q and R only, on the
/// scenarios' full duration.
///
/// Every method spends at most `ants × iterations` evaluations of the cost (an exact budget;
/// one evaluation is one closed-loop run per scenario), so methods compared at the same
/// settings get the same budget:
/// each method is [`Method::optimizer`] with these `ants` and `iterations`:
/// - `graph`: `GraphAcoSettings::paper` with these `ants` and `iterations`;
/// - `random`: `ants` uniform samples per iteration for `iterations` iterations;
/// - `acor`: `AcoRSettings::published` (archive of k = 50, q = 10⁻⁴, ξ = 0.85) with
///   m = `ants` ants per iteration instead of the published 2, so that an iteration's ants are
///   evaluated in parallel like the other methods'. The k = 50 archive is evaluated first (its
///   iteration 0 in the history) and counts towards the budget, so ACO_R runs
///   ⌈(ants × iterations − 50) / ants⌉ iterations after it, the last one possibly partial;
///   it needs a budget of at least 50;
/// - `pso` (library only): `ants` particles, the swarm's initialization first (iteration 0),
///   so the budget ends it during its last iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TuningSettings {
    /// The optimizer (`--method`).
    pub method: Method,
    /// Ants (candidates evaluated in parallel) per iteration, ≥ 1 (`--ants`).
    pub ants: usize,
    /// Iterations, ≥ 1 (`--iterations`).
    pub iterations: usize,
    /// Seed of every random draw (`--seed`): same seed, same result, whatever the thread count.
    pub seed: u64,
    /// What is minimized (`--objective`, `--effort-weight`, `--torque-bound`): the mean over
    /// the scenarios of [`Objective::cost`]; [`Objective::Paper`] by default.
    pub objective: Objective,
    /// Whether the kinematic gain K_p (one value for x, y and θ) is searched as a ninth
    /// parameter, between [`crate::tuning::KINEMATIC_GAIN_LOWER_BOUND`] and
    /// [`crate::tuning::KINEMATIC_GAIN_UPPER_BOUND`] (`--tune-kinematic-gain`); `false` keeps
    /// each scenario's own `controller.kinematic_gain` and searches the eight weights only.
    pub tune_kinematic_gain: bool,
    /// Simulate only the first `horizon` seconds of each scenario (`--horizon`), see
    /// [`crate::tuning::with_horizon`]; `None` runs each scenario's full `simulation.duration`.
    pub horizon: Option<f64>,
}

impl TuningSettings {
    /// The paper's colony: graph ACO, 30 ants, 100 iterations, [`DEFAULT_SEED`].
    pub fn paper() -> Self {
        Self {
            method: Method::Graph,
            ants: 30,
            iterations: 100,
            seed: DEFAULT_SEED,
            objective: Objective::Paper,
            tune_kinematic_gain: false,
            horizon: None,
        }
    }

    /// Checks every setting that does not depend on the scenarios: the budget
    /// ([`TuningSettings::evaluation_budget`]), the objective's parameter
    /// ([`Objective::validate`]) and that a horizon is a finite number > 0 (whether it fits
    /// each scenario is checked by [`crate::tuning::with_horizon`]).
    ///
    /// # Errors
    /// [`TuningError::InvalidSetting`] naming the setting.
    pub fn validate(&self) -> Result<(), TuningError> {
        self.evaluation_budget()?;
        self.objective.validate()?;
        if let Some(horizon) = self.horizon
            && !(horizon.is_finite() && horizon > 0.0)
        {
            return Err(TuningError::InvalidSetting {
                name: "horizon",
                value: horizon.to_string(),
                expected: "a finite time > 0, in s".to_owned(),
            });
        }
        Ok(())
    }

    /// The evaluation budget, `ants × iterations` cost evaluations.
    ///
    /// # Errors
    /// [`TuningError::InvalidSetting`] when `ants` or `iterations` is 0 or their product
    /// overflows.
    pub fn evaluation_budget(&self) -> Result<usize, TuningError> {
        for (name, value) in [("ants", self.ants), ("iterations", self.iterations)] {
            if value == 0 {
                return Err(TuningError::InvalidSetting {
                    name,
                    value: value.to_string(),
                    expected: "an integer >= 1".to_owned(),
                });
            }
        }
        self.ants
            .checked_mul(self.iterations)
            .ok_or_else(|| TuningError::InvalidSetting {
                name: "iterations",
                value: self.iterations.to_string(),
                expected: "a number such that ants × iterations fits in a machine word".to_owned(),
            })
    }

    /// The optimizer these settings describe, with its budget.
    ///
    /// # Errors
    /// As [`TuningSettings::evaluation_budget`], or [`TuningError::Optimizer`] when the
    /// method rejects its settings.
    pub fn optimizer(&self) -> Result<(Box<dyn Optimizer>, Budget), TuningError> {
        let budget = Budget::evaluations(self.evaluation_budget()?);
        // The budget, not the iteration count, ends ACO_R's and PSO's runs (their archive or
        // swarm comes first).
        let optimizer = self.method.optimizer(self.ants, self.iterations)?;
        Ok((optimizer, budget))
    }
}

impl Default for TuningSettings {
    /// Same as [`TuningSettings::paper`].
    fn default() -> Self {
        Self::paper()
    }
}
