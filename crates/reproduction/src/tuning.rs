//! The paper's tuning (section 3.2): Q and R chosen by the graph ACO with 30 ants × 100
//! iterations and a fixed seed, beside ACO_R and random search with the same 3000-evaluation
//! budget, all through `mecanum::tuning::tune`. The cost is the mean of the paper's objective
//! over both trajectories (the paper uses one Q, R for both).
//!
//! Horizon: a tuner evaluation simulates both trajectories; at full length (15.7 s and
//! 31.4 s) that is about 40 ms, i.e. about 2 minutes of two cores per tuner. The tuners
//! therefore simulate the first [`TUNING_HORIZON`] seconds of each trajectory, where the
//! start-up transient the weights act on happens (the errors are at round-off level after
//! about 2 s); the tuned weights are then run on the full trajectories.

use anyhow::{Context, Result};
use mecanum::tuning::{Objective, TuningSettings, tune};
use mecanum_aco::Method;

use crate::analysis::PAPER_TORQUE_BOUND;
use crate::timings::Timings;
use crate::tracks::{Scenarios, Track};

/// Simulated time per trajectory of a tuner evaluation, s.
pub(crate) const TUNING_HORIZON: f64 = 5.0;

/// The seed of every tuner (fixed, so that the reproduction is repeatable).
pub(crate) const SEED: u64 = mecanum::tuning::DEFAULT_SEED;

/// Key of the paper's ACO tuned with the wheel torques saturated at the paper's bound (the
/// "ACO-tuned, ±1.5 N m" column).
pub(crate) const SATURATED_ACO: &str = "graph-saturated";

/// Key of the paper's ACO tuned against our effort-aware objective (the "ACO-tuned, effort
/// objective" column).
pub(crate) const EFFORT_ACO: &str = "graph-effort";

/// One tuning run: a method, and whether the wheel torques are saturated during it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TuningCase {
    /// Key: `graph`, `acor`, `random`, `graph-saturated`.
    name: &'static str,
    /// For people.
    title: &'static str,
    /// The optimizer.
    method: Method,
    /// Per-wheel torque saturation during the tuning and the tuned runs, N m.
    torque_limit: Option<f64>,
    /// What the tuner minimizes.
    objective: Objective,
}

/// The tuning runs, the paper's ACO first. The last one asks whether the paper's interior
/// optimum (equations 35–36) could come from actuators limited to the ±1.5 N m it reports:
/// the paper's ACO again, with the torques saturated at that bound. The effort case asks the
/// same with an objective that prices the torques (J + w·√(∫‖τ‖²dt / T), ours, not the
/// paper's): the paper's objective alone is minimized at the box's high-gain corner.
const CASES: [TuningCase; 5] = [
    TuningCase {
        name: "graph",
        title: "graph ACO (the paper's)",
        method: Method::Graph,
        torque_limit: None,
        objective: Objective::Paper,
    },
    TuningCase {
        name: "acor",
        title: "ACO_R",
        method: Method::AcoR,
        torque_limit: None,
        objective: Objective::Paper,
    },
    TuningCase {
        name: "random",
        title: "random search",
        method: Method::Random,
        torque_limit: None,
        objective: Objective::Paper,
    },
    TuningCase {
        name: SATURATED_ACO,
        title: "graph ACO, torques saturated at ±1.5 N m",
        method: Method::Graph,
        torque_limit: Some(PAPER_TORQUE_BOUND),
        objective: Objective::Paper,
    },
    TuningCase {
        name: EFFORT_ACO,
        title: "graph ACO, effort-aware objective (ours)",
        method: Method::Graph,
        torque_limit: None,
        objective: Objective::Effort {
            weight: mecanum::tuning::DEFAULT_EFFORT_WEIGHT,
        },
    },
];

/// One tuner's outcome.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TunedMethod {
    /// `graph`, `acor`, `random` or `graph-saturated`.
    pub(crate) name: &'static str,
    /// Name for people.
    pub(crate) title: &'static str,
    /// Best diagonal of Q.
    pub(crate) q: [f64; 4],
    /// Best diagonal of R.
    pub(crate) r: [f64; 4],
    /// Best cost: mean objective over the shortened runs.
    pub(crate) objective: f64,
    /// The paper's Q/R on the same shortened runs (the tuners' starting point to beat).
    pub(crate) paper_objective: Option<f64>,
    /// Cost evaluations spent.
    pub(crate) evaluations: usize,
    /// Evaluations that failed (design failure or divergence), counted as +∞.
    pub(crate) failed_evaluations: usize,
    /// (evaluations so far, best cost so far) after every iteration.
    pub(crate) history: Vec<(usize, f64)>,
    /// Per-wheel torque saturation during the tuning (and the tuned runs), N m.
    pub(crate) torque_limit: Option<f64>,
    /// What the tuner minimized, as `mecanum tune --objective` names it, and its formula.
    pub(crate) objective_name: &'static str,
    /// The formula of the objective.
    pub(crate) objective_formula: &'static str,
}

/// The tuners' outcomes, the paper's ACO first.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TunedSet {
    /// In the order of [`CASES`].
    pub(crate) methods: Vec<TunedMethod>,
}

impl TunedSet {
    /// The paper's ACO (the first method).
    pub(crate) fn paper_aco(&self) -> Option<&TunedMethod> {
        self.methods.first()
    }
}

/// Runs the tuners one after the other (each evaluates its ants in parallel).
pub(crate) fn run_all(base: &Scenarios, timings: &mut Timings) -> Result<TunedSet> {
    let mut methods = Vec::new();
    for case in CASES {
        let shortened: Vec<_> = Track::BOTH
            .iter()
            .map(|&track| {
                let s = base.get(track);
                s.with_simulation(mecanum_sim::SimulationSettings {
                    duration: TUNING_HORIZON,
                    actuator: case.torque_limit.map(mecanum_sim::ActuatorLimits::clamp),
                    ..*s.simulation()
                })
            })
            .collect::<Result<_, _>>()?;
        let settings = TuningSettings {
            method: case.method,
            seed: SEED,
            objective: case.objective,
            ..TuningSettings::paper()
        };
        let start = std::time::Instant::now();
        let result = tune(&shortened, &settings, None)
            .with_context(|| format!("tuning with {}", case.name))?;
        timings.record(
            &format!(
                "tuning: {} ({} evaluations, {} s horizon)",
                case.name, result.evaluations, TUNING_HORIZON
            ),
            start.elapsed().as_secs_f64(),
        );
        methods.push(TunedMethod {
            name: case.name,
            title: case.title,
            q: result.q,
            r: result.r,
            objective: result.objective,
            paper_objective: result.baseline_objective,
            evaluations: result.evaluations,
            failed_evaluations: result.failed_evaluations,
            history: result
                .optimization
                .history
                .iter()
                .map(|h| (h.evaluations, h.best_cost))
                .collect(),
            torque_limit: case.torque_limit,
            objective_name: case.objective.name(),
            objective_formula: case.objective.formula(),
        });
    }
    Ok(TunedSet { methods })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tables find the tuned columns by these keys and take the paper's ACO as the first
    /// case: the cases must match them.
    #[test]
    fn the_cases_are_the_ones_the_tables_name() {
        let names: Vec<&str> = CASES.iter().map(|c| c.name).collect();
        let mut unique = names.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), names.len());
        let first = CASES[0];
        assert_eq!(
            (first.method, first.torque_limit, first.objective),
            (Method::Graph, None, Objective::Paper)
        );
        let case = |name: &str| CASES.iter().find(|c| c.name == name).copied();
        let saturated = case(SATURATED_ACO).expect("the saturated case");
        assert_eq!(saturated.method, Method::Graph);
        assert_eq!(saturated.torque_limit, Some(PAPER_TORQUE_BOUND));
        let effort = case(EFFORT_ACO).expect("the effort case");
        assert!(matches!(effort.objective, Objective::Effort { .. }));
        assert_eq!(effort.torque_limit, None);
    }
}
