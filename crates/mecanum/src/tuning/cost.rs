//! The cost of a candidate (Q, R) or (Q, R, K_p): an objective of a closed-loop simulation
//! (the paper's by default), averaged over the scenarios.

use mecanum_aco::{Bounds, CostError, CostFunction};
use mecanum_sim::{HybridLqrSettings, Recording};

use super::bounds::{Candidate, parameter_names, search_bounds};
use super::{Objective, RunMeasures, TuningError};
use crate::scenario::{ControllerSpec, Scenario};

/// The tuner's cost function over x = (Q₁..Q₄, R₁..R₄) (see
/// [`crate::tuning::PARAMETER_NAMES`]): each scenario is run with these diagonals of Q and R
/// in place of its own ([`Scenario::with_weights`]), and the cost is the mean of the runs'
/// objectives, √(1/N Σ (e_x² + e_y² + e_θ²)) over each run's N logged steps (the paper's
/// objective, section 3.2).
///
/// [`ControllerCost::with_options`] generalizes both: the per-run cost can be another
/// [`Objective`] (the mean is then of [`Objective::cost`]), and the kinematic gain K_p can be
/// a ninth parameter, x = (Q₁..Q₄, R₁..R₄, K_p), set on the three axes of every scenario.
/// [`ControllerCost::new`] is `with_options(scenarios, Objective::Paper, false)`.
///
/// The mean is summed in scenario order, so it is the same number whatever the thread that
/// computes it. With one scenario it is exactly that scenario's objective.
///
/// A candidate the scenarios reject (wrong length, a negative Q or non-positive R entry), whose
/// LQR design fails or whose run diverges gives a [`CostError`] naming the scenario file;
/// the optimizers count it as +∞.
///
/// ```
/// use std::path::Path;
/// use mecanum::scenario::Scenario;
/// use mecanum::tuning::{ControllerCost, join_parameters};
/// use mecanum_aco::CostFunction;
/// use mecanum_sim::Recording;
///
/// let text = "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nduration = 0.2\n";
/// let scenario = Scenario::from_toml_str(text, "short.toml", Path::new("."))?;
/// let scenarios = [scenario];
/// let cost = ControllerCost::new(&scenarios)?;
/// let paper_q = [12.59, 27.35, 18.22, 14.87];
/// let paper_r = [4.36, 5.88, 7.21, 7.28];
/// let direct = scenarios[0].run(Recording::MetricsOnly)?.metrics.objective;
/// assert_eq!(cost.cost(&join_parameters(paper_q, paper_r))?, direct);
/// assert!(cost.cost(&[1.0; 7]).is_err()); // seven parameters: not a (Q, R) pair
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct ControllerCost<'a> {
    scenarios: &'a [Scenario],
    objective: Objective,
    tune_kinematic_gain: bool,
}

impl<'a> ControllerCost<'a> {
    /// The cost over `scenarios`: the paper's objective, over the eight weights.
    ///
    /// # Errors
    /// [`TuningError::NoScenarios`] for an empty slice, [`TuningError::NotHybridLqr`] naming
    /// the first scenario whose controller is not the hybrid LQR (only it has a Q and an R).
    pub fn new(scenarios: &'a [Scenario]) -> Result<Self, TuningError> {
        Self::with_options(scenarios, Objective::Paper, false)
    }

    /// The cost over `scenarios` with `objective` per run, over (Q, R) or, when
    /// `tune_kinematic_gain`, over (Q, R, K_p).
    ///
    /// # Errors
    /// As [`ControllerCost::new`], or [`TuningError::InvalidSetting`] when the objective's
    /// parameter is invalid ([`Objective::validate`]).
    pub fn with_options(
        scenarios: &'a [Scenario],
        objective: Objective,
        tune_kinematic_gain: bool,
    ) -> Result<Self, TuningError> {
        if scenarios.is_empty() {
            return Err(TuningError::NoScenarios);
        }
        if let Some(scenario) = scenarios
            .iter()
            .find(|s| !matches!(s.controller(), ControllerSpec::HybridLqr(_)))
        {
            return Err(TuningError::NotHybridLqr {
                file: scenario.source().to_owned(),
                kind: scenario.controller().kind(),
            });
        }
        objective.validate()?;
        Ok(Self {
            scenarios,
            objective,
            tune_kinematic_gain,
        })
    }

    /// The scenarios the cost averages over.
    pub fn scenarios(&self) -> &'a [Scenario] {
        self.scenarios
    }

    /// The per-run objective.
    pub fn objective(&self) -> Objective {
        self.objective
    }

    /// Whether K_p is the ninth parameter.
    pub fn tunes_kinematic_gain(&self) -> bool {
        self.tune_kinematic_gain
    }

    /// The search box of the parameters ([`search_bounds`]).
    pub fn bounds(&self) -> Bounds {
        search_bounds(self.tune_kinematic_gain)
    }

    /// The names of the parameters, in order ([`parameter_names`]).
    pub fn parameter_names(&self) -> &'static [&'static str] {
        parameter_names(self.tune_kinematic_gain)
    }

    /// The candidate of a parameter vector of this cost's length.
    ///
    /// # Errors
    /// A [`CostError`] for a vector of another length.
    pub fn candidate(&self, x: &[f64]) -> Result<Candidate, CostError> {
        Candidate::from_parameters(x, self.tune_kinematic_gain).ok_or_else(|| {
            let names = self.parameter_names();
            CostError::new(format!(
                "expected {} parameters ({}), got {}",
                names.len(),
                names.join(", "),
                x.len()
            ))
        })
    }

    /// What each scenario's run with `candidate` measured, in scenario order.
    ///
    /// # Errors
    /// A [`CostError`] naming the scenario whose weights or gain are rejected, whose design
    /// fails or whose run diverges (the first one, in scenario order).
    pub fn measures(&self, candidate: &Candidate) -> Result<Vec<RunMeasures>, CostError> {
        self.scenarios
            .iter()
            .map(|scenario| {
                let tuned = candidate_scenario(scenario, candidate)?;
                let output = tuned
                    .run(Recording::MetricsOnly)
                    .map_err(|e| CostError::new(e.to_string()))?;
                Ok(RunMeasures::from_metrics(
                    &output.metrics,
                    tuned.simulation().duration,
                ))
            })
            .collect()
    }

    /// [`Objective::cost`] of each of `measures`, in order.
    pub fn costs(&self, measures: &[RunMeasures]) -> Vec<f64> {
        measures.iter().map(|m| self.objective.cost(m)).collect()
    }

    /// The mean of `costs`, summed in order: the cost of a candidate.
    pub fn mean(costs: &[f64]) -> f64 {
        costs.iter().sum::<f64>() / costs.len() as f64
    }

    /// The paper's objective of each scenario run with the diagonals `q` and `r` (and each
    /// scenario's own K_p), in scenario order, whatever this cost's [`Objective`].
    ///
    /// # Errors
    /// A [`CostError`] naming the scenario whose weights are rejected, whose design fails or
    /// whose run diverges (the first one, in scenario order).
    pub fn objectives(&self, q: [f64; 4], r: [f64; 4]) -> Result<Vec<f64>, CostError> {
        let candidate = Candidate {
            q,
            r,
            kinematic_gain: None,
        };
        Ok(self
            .measures(&candidate)?
            .iter()
            .map(|m| m.tracking)
            .collect())
    }

    /// The mean of [`ControllerCost::objectives`], summed in scenario order: the cost of the
    /// candidate (Q, R) under the paper's objective.
    ///
    /// # Errors
    /// As [`ControllerCost::objectives`].
    pub fn mean_objective(&self, q: [f64; 4], r: [f64; 4]) -> Result<f64, CostError> {
        Ok(Self::mean(&self.objectives(q, r)?))
    }
}

/// `scenario` with the weights of `candidate` (and its K_p, when it has one).
///
/// # Errors
/// A [`CostError`] naming the scenario whose weights or gain are rejected.
pub(crate) fn candidate_scenario(
    scenario: &Scenario,
    candidate: &Candidate,
) -> Result<Scenario, CostError> {
    let mut tuned = scenario
        .with_weights(candidate.q, candidate.r)
        .map_err(|e| CostError::new(e.to_string()))?;
    if let (Some(kp), Some(settings)) = (candidate.kinematic_gain, tuned.hybrid_lqr()) {
        let settings = HybridLqrSettings {
            kinematic_gain: [kp; 3],
            ..*settings
        };
        let refused = |e: &dyn std::fmt::Display| {
            CostError::new(format!(
                "{}: kinematic gain K_p = {kp}: {e}",
                scenario.source()
            ))
        };
        settings.validate().map_err(|e| refused(&e))?;
        tuned = tuned.with_hybrid_lqr(settings).map_err(|e| refused(&e))?;
    }
    Ok(tuned)
}

impl CostFunction for ControllerCost<'_> {
    fn cost(&self, x: &[f64]) -> Result<f64, CostError> {
        let candidate = self.candidate(x)?;
        let measures = self.measures(&candidate)?;
        Ok(Self::mean(&self.costs(&measures)))
    }
}
