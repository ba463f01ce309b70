//! The robust cost of a candidate: its per-robot objectives over the family, batched four
//! robots at a time ([`mecanum_sim::simulate_batch`]), reduced by the statistic.

use mecanum_aco::{CostError, CostFunction};
use mecanum_sim::{BatchLane, Controller, HybridLqr, SimError, simulate_batch};

use super::family::{FamilyRobot, RobustFamily};
use super::statistic::{DIVERGED_ROBOT_COST, RobustStatistic};
use crate::robustness::PerturbedController;
use crate::scenario::{Scenario, ScenarioController};
use crate::tuning::bounds::{Candidate, parameter_names, search_bounds};
use crate::tuning::cost::candidate_scenario;
use crate::tuning::{Objective, RunMeasures};

/// Which robots of the family a cost runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Robots {
    /// The training robots the search minimizes over.
    Training,
    /// The hold-out robots, drawn from other streams.
    HoldOut,
}

/// The cost of x = (Q, R) or (Q, R, K_p) over a family: for each robot, the mean over the
/// scenarios (in scenario order) of the objective of its run with the candidate designed on
/// the scenario's nominal robot ([`DIVERGED_ROBOT_COST`] for a diverged run); then the
/// statistic of these per-robot values.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RobustCost<'a> {
    pub(crate) family: &'a RobustFamily,
    pub(crate) objective: Objective,
    pub(crate) tune_kinematic_gain: bool,
    pub(crate) statistic: RobustStatistic,
}

impl RobustCost<'_> {
    /// The search box ([`search_bounds`]).
    pub(crate) fn bounds(&self) -> mecanum_aco::Bounds {
        search_bounds(self.tune_kinematic_gain)
    }

    /// The candidate of a parameter vector of this cost's length.
    fn candidate(&self, x: &[f64]) -> Result<Candidate, CostError> {
        Candidate::from_parameters(x, self.tune_kinematic_gain).ok_or_else(|| {
            let names = parameter_names(self.tune_kinematic_gain);
            CostError::new(format!(
                "expected {} parameters ({}), got {}",
                names.len(),
                names.join(", "),
                x.len()
            ))
        })
    }

    /// The per-robot values of `candidate` (`None`: each scenario's own weights) on `robots`,
    /// in robot order.
    ///
    /// # Errors
    /// A [`CostError`] naming the scenario whose weights are rejected, whose design fails, or
    /// whose settings the simulator refuses (a divergence is a robot's value, not an error).
    pub(crate) fn per_robot(
        &self,
        candidate: Option<&Candidate>,
        robots: Robots,
    ) -> Result<Vec<f64>, CostError> {
        let family = self.family;
        let count = match robots {
            Robots::Training => family.samples,
            Robots::HoldOut => super::family::HOLDOUT_ROBOTS,
        };
        let mut sums = vec![0.0; count];
        for (index, scenario) in family.scenarios.iter().enumerate() {
            let tuned = match candidate {
                Some(candidate) => candidate_scenario(scenario, candidate)?,
                None => scenario.clone(),
            };
            let drawn = match robots {
                Robots::Training => &family.robots[index],
                Robots::HoldOut => &family.holdout[index],
            };
            let values = self.scenario_values(&tuned, drawn)?;
            for (sum, value) in sums.iter_mut().zip(values) {
                *sum += value;
            }
        }
        let scenarios = family.scenarios.len() as f64;
        Ok(sums.into_iter().map(|sum| sum / scenarios).collect())
    }

    /// The objective of each robot's run of `scenario` (its controller designed on its own
    /// robot), [`DIVERGED_ROBOT_COST`] for a divergence.
    fn scenario_values(
        &self,
        scenario: &Scenario,
        robots: &[FamilyRobot],
    ) -> Result<Vec<f64>, CostError> {
        let fail = |e: &dyn std::fmt::Display| CostError::new(e.to_string());
        let design = match scenario.controller_for_run().map_err(|e| fail(&e))? {
            ScenarioController::HybridLqr(design) => design,
            ScenarioController::OpenLoop(_) => {
                return Err(CostError::new(format!(
                    "{}: an open-loop scenario has no weights to tune",
                    scenario.source()
                )));
            }
            // `tune_robust` refuses such a scenario before the search.
            ScenarioController::Sensed(_) => {
                return Err(CostError::new(format!(
                    "{}: a scenario with [sensors] is not tuned robustly",
                    scenario.source()
                )));
            }
        };
        let mut controllers: Vec<Box<dyn Controller>> = robots
            .iter()
            .map(|robot| self.controller(&design, robot))
            .collect::<Result<_, _>>()?;
        let mut lanes: Vec<BatchLane<'_>> = robots
            .iter()
            .zip(&mut controllers)
            .map(|(robot, controller)| BatchLane {
                plant: &robot.plant,
                controller: controller.as_mut(),
                initial: *scenario.initial(),
            })
            .collect();
        let duration = scenario.simulation().duration;
        simulate_batch(
            &mut lanes,
            scenario.trajectory().trajectory(),
            scenario.simulation(),
        )
        .into_iter()
        .map(|result| match result {
            Ok(output) => Ok(self
                .objective
                .cost(&RunMeasures::from_metrics(&output.metrics, duration))),
            Err(SimError::Diverged { .. }) => Ok(DIVERGED_ROBOT_COST),
            Err(error) => Err(CostError::new(format!("{}: {error}", scenario.source()))),
        })
        .collect()
    }

    /// The controller of one robot's run: the design itself (batched), or wrapped in the
    /// configuration's noise and delay with the robot's own stream (run alone).
    fn controller(
        &self,
        design: &HybridLqr,
        robot: &FamilyRobot,
    ) -> Result<Box<dyn Controller>, CostError> {
        if !self.family.perturbs_the_controller() {
            return Ok(Box::new(design.clone()));
        }
        let c = &self.family.configuration;
        let perturbed = PerturbedController::new(
            design.clone(),
            design.control_step().model(),
            c.pose_noise,
            c.wheel_speed_noise,
            c.delay,
            robot.noise.clone(),
        )
        .map_err(|e| CostError::new(format!("configuration `{}`: {e}", c.name)))?;
        Ok(Box::new(perturbed))
    }

    /// The statistic of `candidate` (`None`: the scenarios' own weights) on `robots`.
    pub(crate) fn statistic_of(
        &self,
        candidate: Option<&Candidate>,
        robots: Robots,
    ) -> Result<f64, CostError> {
        Ok(self.statistic.of(&self.per_robot(candidate, robots)?))
    }
}

impl CostFunction for RobustCost<'_> {
    fn cost(&self, x: &[f64]) -> Result<f64, CostError> {
        let candidate = self.candidate(x)?;
        self.statistic_of(Some(&candidate), Robots::Training)
    }
}
