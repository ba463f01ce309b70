//! The paper's ant colony optimization on a discretized grid (section 3.2, equations 29–33).
//!
//! Parameter `i ∈ [lower_i, upper_i]` is discretized into levels at
//! [`GraphAcoSettings::resolution`] (the paper's values have two decimals, so 0.01: [0, 30]
//! has 3001 levels). The levels of a parameter form one layer of a graph, and an ant's tour
//! visits one node per layer, i.e. picks one level per parameter, with probability
//!
//! ```text
//! P(level j of parameter i) = τ_ij^α η_ij^β / Σ_s τ_is^α η_is^β          (29)
//! ```
//!
//! **Heuristic η (eq. 30, a choice: the paper leaves d_ij undefined for this problem).**
//! η_ij = 1 / (d_ij + 1) with d_ij the distance, in levels, from level j to the level of the
//! best-so-far solution in parameter i (η ≡ 1 until some evaluation succeeds). This is eq. 30's
//! 1/d_ij with the "target" taken as the incumbent, plus one so the incumbent's own level is
//! finite. With β = 1 the step from the incumbent is drawn with probability ∝ 1/(d+1), a
//! heavy-tailed, scale-free neighbourhood search that still reaches the whole range. A uniform
//! η would make β irrelevant and leave only the pheromone, which on 3001 levels amounts to
//! re-sampling the levels already visited.
//!
//! **Pheromone update (eqs. 31–33).** After all ants of an iteration are evaluated,
//! τ_ij ← (1 − ρ) τ_ij + Σ_k Δτ_ij^k with Δτ_ij^k = N / L_k on the levels of ant k's tour.
//! Choices the paper leaves open, documented here:
//! - *Initial pheromone.* τ_0 = N / L̃, with L̃ the median finite cost of the first iteration
//!   that has one (the first iteration samples uniformly). Deposits and trail then have the
//!   same scale, and since eq. 29 is invariant to multiplying every τ by a constant, the
//!   search is invariant to rescaling the cost (and N cancels out; it is kept for eq. 33).
//! - *Costs near zero.* L_k is floored at 10⁻⁶ L̃ (deposit at most 10⁶ τ_0), so a cost of 0
//!   does not divide by zero. Costs are lengths in the paper (≥ 0); a negative cost is also
//!   floored, i.e. treated as the best possible — shift a cost that can be negative.
//! - *Failures.* A failed or non-finite cost (+∞) deposits 0.
//! - *No elitist deposit*: only the ants of the iteration deposit (eq. 32); the best-so-far
//!   acts through η.
//! - *Trail limits (MAX–MIN Ant System, Stützle & Hoos 2000).* Literal eqs. 31–33 stagnate:
//!   the best ant's N / L_k soon dwarfs every other level and all ants repeat one tour (on a
//!   2-D quadratic, 30 × 100 ants stalled at a cost of ~0.1 with zero spread). After each
//!   update every τ_ij is raised to at least τ_min = r τ_max, with τ_max = N / (ρ L_best)
//!   the trail the best ant's level would reach at equilibrium and r =
//!   [`GraphAcoSettings::min_trail_ratio`]; r = 0 gives the literal algorithm.
//!
//! Sampling uses a cumulative sum of the weights, rebuilt once per parameter per iteration
//! (O(levels)), and a binary search per draw (O(log levels)). Should the weights underflow or
//! overflow (sum not finite and positive), that parameter falls back to a uniform draw.

use rand::Rng;

use crate::bounds::Bounds;
use crate::budget::Budget;
use crate::check::{check, check_positive_count};
use crate::cost::CostFunction;
use crate::error::AcoError;
use crate::grid::LevelGrid;
use crate::optimizer::Optimizer;
use crate::record::{IterationRecord, OptimizationResult};
use crate::run::Run;

/// Settings of [`GraphAco`]. The defaults ([`GraphAcoSettings::paper`]) are the paper's
/// 30 ants × 100 iterations at two-decimal resolution; α, β, ρ and N are not given in the paper
/// and take the classic Ant System values (Dorigo, Maniezzo & Colorni 1996: α = 1, ρ = 0.5),
/// with β = 1 for the heuristic of the module docs and MAX–MIN Ant System trail limits
/// (Stützle & Hoos 2000).
#[derive(Debug, Clone, PartialEq)]
pub struct GraphAcoSettings {
    /// Ants per iteration, m in eq. 32 (paper: 30).
    pub ants: usize,
    /// Iterations (paper: 100).
    pub iterations: usize,
    /// Spacing of the levels, in the parameter's units (0.01: the paper's two decimals).
    pub resolution: f64,
    /// Pheromone exponent α of eq. 29 (default 1: probability proportional to the trail).
    pub alpha: f64,
    /// Heuristic exponent β of eq. 29 (default 1: step from the incumbent ∝ 1/(d+1); larger
    /// values search closer to the incumbent).
    pub beta: f64,
    /// Evaporation rate ρ of eq. 31, in (0, 1] (default 0.5, Ant System's value: the trail
    /// follows the improving incumbent quickly; on test problems it beat ρ = 0.1).
    pub evaporation: f64,
    /// Pheromone intensity N of eq. 33, > 0 (default 1; it cancels out of eq. 29 because the
    /// initial trail is scaled with it, see the module docs).
    pub deposit: f64,
    /// Lower trail limit τ_min / τ_max, ≥ 0 (MAX–MIN Ant System, see the module docs); 0
    /// disables the limit, i.e. literal eqs. 31–33, which stagnate within a few iterations.
    /// Default 0.1: every level keeps a tenth of the best trail, so the η-weighted steps away
    /// from the incumbent keep a fair share of the ants. With ρ = 0.5 on a 6-D cone in
    /// [0, 30]⁶ (30 × 100 ants, 5 seeds), 0.1 found the grid optimum every time; 0.03, 0.3
    /// and 0 ended at costs of 0.03–0.06, 0.09–0.19 and 3–10.
    pub min_trail_ratio: f64,
}

impl GraphAcoSettings {
    /// The paper's colony (30 ants, 100 iterations, two decimals) with the defaults above.
    pub fn paper() -> Self {
        Self {
            ants: 30,
            iterations: 100,
            resolution: 0.01,
            alpha: 1.0,
            beta: 1.0,
            evaporation: 0.5,
            deposit: 1.0,
            min_trail_ratio: 0.1,
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), AcoError> {
        check_positive_count("ants", self.ants)?;
        check_positive_count("iterations", self.iterations)?;
        check(
            "resolution",
            self.resolution,
            self.resolution.is_finite() && self.resolution > 0.0,
            "a finite number > 0",
        )?;
        check(
            "alpha",
            self.alpha,
            self.alpha.is_finite() && self.alpha >= 0.0,
            "a finite number >= 0",
        )?;
        check(
            "beta",
            self.beta,
            self.beta.is_finite() && self.beta >= 0.0,
            "a finite number >= 0",
        )?;
        check(
            "evaporation",
            self.evaporation,
            self.evaporation > 0.0 && self.evaporation <= 1.0,
            "a number in (0, 1]",
        )?;
        check(
            "deposit",
            self.deposit,
            self.deposit.is_finite() && self.deposit > 0.0,
            "a finite number > 0",
        )?;
        check(
            "min_trail_ratio",
            self.min_trail_ratio,
            self.min_trail_ratio.is_finite() && self.min_trail_ratio >= 0.0,
            "a finite number >= 0",
        )
    }
}

impl Default for GraphAcoSettings {
    /// Same as [`GraphAcoSettings::paper`].
    fn default() -> Self {
        Self::paper()
    }
}

/// The paper's ACO on a discretized grid (method name `"graph"`); see the module docs.
///
/// ```
/// use mecanum_aco::{Bounds, Budget, CostError, GraphAco, GraphAcoSettings, Optimizer};
/// // Minimum at (1.25, -0.5), on the 0.01 grid.
/// let cost = |x: &[f64]| -> Result<f64, CostError> {
///     Ok((x[0] - 1.25).powi(2) + (x[1] + 0.5).powi(2))
/// };
/// let bounds = Bounds::uniform(2, -5.0, 5.0)?;
/// let aco = GraphAco::new(GraphAcoSettings::paper())?;
/// let result = aco.minimize(&cost, &bounds, &Budget::unlimited(), 42, None)?;
/// assert_eq!(result.evaluations, 3000);
/// assert!(result.best_cost < 1e-3);
/// # Ok::<(), mecanum_aco::AcoError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GraphAco {
    settings: GraphAcoSettings,
}

impl GraphAco {
    /// The method with validated settings.
    pub fn new(settings: GraphAcoSettings) -> Result<Self, AcoError> {
        settings.validate()?;
        Ok(Self { settings })
    }

    /// Its settings.
    pub fn settings(&self) -> &GraphAcoSettings {
        &self.settings
    }
}

impl Optimizer for GraphAco {
    fn name(&self) -> &'static str {
        "graph"
    }

    fn minimize(
        &self,
        cost: &dyn CostFunction,
        bounds: &Bounds,
        budget: &Budget,
        seed: u64,
        progress: Option<&mut dyn FnMut(&IterationRecord)>,
    ) -> Result<OptimizationResult, AcoError> {
        let mut run = Run::new(self.name(), seed, cost, bounds, *budget, progress)?;
        let s = &self.settings;
        let grids = (0..bounds.dimension())
            .map(|i| LevelGrid::new(i, bounds.lower()[i], bounds.upper()[i], s.resolution))
            .collect::<Result<Vec<_>, _>>()?;
        let mut colony = Colony::new(&grids, s.beta);

        for iteration in 1..=s.iterations {
            let ants = run.allowance(s.ants);
            if ants == 0 {
                break;
            }
            colony.rebuild_cumulative(s.alpha);
            let tours: Vec<Vec<usize>> = (0..ants)
                .map(|ant| colony.sample_tour(&mut run.stream(iteration, ant)))
                .collect();
            let points: Vec<Vec<f64>> = tours
                .iter()
                .map(|tour| tour.iter().zip(&grids).map(|(&j, g)| g.value(j)).collect())
                .collect();
            let costs = run.evaluate(iteration, &points);
            colony.update(&tours, &costs, s);
            run.record(iteration, &costs, &points);
        }
        Ok(run.finish())
    }
}

/// Pheromone, incumbent and sampling tables of one run.
struct Colony {
    /// Level counts per parameter.
    counts: Vec<usize>,
    /// τ_ij, per parameter then level.
    tau: Vec<Vec<f64>>,
    /// Cumulative sums of τ^α η^β, per parameter, rebuilt each iteration.
    cumulative: Vec<Vec<f64>>,
    /// Levels of the best-so-far tour, once some cost is finite.
    incumbent: Option<(Vec<usize>, f64)>,
    /// L̃, the cost scale fixing τ_0 = N / L̃, once some cost is finite.
    cost_scale: Option<f64>,
    /// The lower trail limit τ_min (0 until there is an incumbent).
    tau_min: f64,
    /// η^β by level distance d to the incumbent: (1/(d + 1))^β, tabulated once per run.
    eta_power: Vec<f64>,
}

impl Colony {
    fn new(grids: &[LevelGrid], beta: f64) -> Self {
        let counts: Vec<usize> = grids.iter().map(LevelGrid::count).collect();
        let max_count = counts.iter().copied().max().unwrap_or(0);
        Self {
            eta_power: (0..max_count)
                .map(|d| power(1.0 / (d as f64 + 1.0), beta))
                .collect(),
            tau_min: 0.0,
            tau: counts.iter().map(|&n| vec![1.0; n]).collect(),
            cumulative: counts.iter().map(|&n| vec![0.0; n]).collect(),
            counts,
            incumbent: None,
            cost_scale: None,
        }
    }

    /// Applies the lower trail limit, then rebuilds the cumulative weights of eq. 29 from τ
    /// and η (one pass per parameter: this is the serial part of an iteration that grows
    /// with the number of levels).
    fn rebuild_cumulative(&mut self, alpha: f64) {
        let tau_min = self.tau_min;
        for i in 0..self.counts.len() {
            let best = self.incumbent.as_ref().map(|(levels, _)| levels[i]);
            let eta = &self.eta_power;
            let mut sum = 0.0;
            for (j, (t, c)) in self.tau[i]
                .iter_mut()
                .zip(self.cumulative[i].iter_mut())
                .enumerate()
            {
                *t = t.max(tau_min);
                // η^β = (1/(d + 1))^β, eq. 30 with d the level distance to the incumbent.
                let eta_beta = best.map_or(1.0, |b| eta[j.abs_diff(b)]);
                sum += power(*t, alpha) * eta_beta;
                *c = sum;
            }
        }
    }

    /// One tour: a level per parameter, drawn from the cumulative weights.
    fn sample_tour<R: Rng>(&self, rng: &mut R) -> Vec<usize> {
        self.cumulative
            .iter()
            .map(|cum| {
                let n = cum.len();
                let total = cum[n - 1];
                let u: f64 = rng.random();
                if !(total.is_finite() && total > 0.0) {
                    return ((u * n as f64) as usize).min(n - 1);
                }
                let target = u * total;
                // First level whose cumulative weight exceeds the target: level j is drawn
                // with probability w_j / total (levels of weight 0 are never drawn).
                cum.partition_point(|&c| c <= target).min(n - 1)
            })
            .collect()
    }

    /// Evaporation and deposits (eqs. 31–33), then the incumbent, in ant order.
    fn update(&mut self, tours: &[Vec<usize>], costs: &[f64], s: &GraphAcoSettings) {
        let (rho, n) = (s.evaporation, s.deposit);
        if self.cost_scale.is_none() {
            let mut finite: Vec<f64> = costs.iter().copied().filter(|c| c.is_finite()).collect();
            if finite.is_empty() {
                // Nothing learnt yet: keep the uniform trail.
                return;
            }
            finite.sort_by(f64::total_cmp);
            let median = finite[finite.len() / 2];
            let scale = if median > 0.0 { median } else { 1.0 };
            self.cost_scale = Some(scale);
            let tau0 = n / scale;
            for tau in &mut self.tau {
                tau.fill(tau0);
            }
        }
        let floor = 1e-6 * self.cost_scale.unwrap_or(1.0);
        for tau in &mut self.tau {
            for t in tau.iter_mut() {
                *t *= 1.0 - rho; // eq. 31
            }
        }
        for (tour, &l) in tours.iter().zip(costs) {
            if !l.is_finite() {
                continue; // a failure deposits nothing
            }
            let delta = n / l.max(floor); // eq. 33
            for (i, &j) in tour.iter().enumerate() {
                self.tau[i][j] += delta; // eq. 32: the sum over ants
            }
            let better = self.incumbent.as_ref().is_none_or(|(_, best)| l < *best);
            if better {
                self.incumbent = Some((tour.clone(), l));
            }
        }
        if let Some((_, best)) = &self.incumbent {
            // MAX–MIN Ant System's τ_max = N / (ρ L_best), the trail a level would reach if
            // the best ant deposited on it forever. The floor τ_min = r τ_max is applied at the
            // start of the next `rebuild_cumulative`, which reads every τ anyway.
            let tau_max = n / (rho * best.max(floor));
            self.tau_min = s.min_trail_ratio * tau_max;
        }
    }
}

/// `x^p`, skipping `powf` for the common exponents 0 and 1.
fn power(x: f64, p: f64) -> f64 {
    if p == 1.0 {
        x
    } else if p == 0.0 {
        1.0
    } else {
        x.powf(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::ant_rng;

    fn colony(levels: usize, beta: f64) -> (Vec<LevelGrid>, Colony) {
        let grids = vec![LevelGrid::new(0, 0.0, (levels - 1) as f64, 1.0).unwrap()];
        let c = Colony::new(&grids, beta);
        (grids, c)
    }

    #[test]
    fn pheromone_update_follows_equations_31_to_33() {
        let (_, mut c) = colony(5, 1.0);
        let s = GraphAcoSettings {
            evaporation: 0.25,
            deposit: 2.0,
            min_trail_ratio: 0.0,
            ..GraphAcoSettings::paper()
        };
        // Costs 4 (median → τ_0 = N / 4 = 0.5), 1, +∞, 4: ants 0 and 3 share level 1.
        let tours = vec![vec![1], vec![3], vec![4], vec![1]];
        c.update(&tours, &[4.0, 1.0, f64::INFINITY, 4.0], &s);
        let evaporated = 0.75 * 0.5; // eq. 31
        let expected = [
            evaporated,
            evaporated + 2.0 / 4.0 + 2.0 / 4.0, // eq. 32: both ants' N / L_k (eq. 33)
            evaporated,
            evaporated + 2.0 / 1.0,
            evaporated, // the failed ant deposits nothing
        ];
        for (t, e) in c.tau[0].iter().zip(expected) {
            assert!((t - e).abs() < 1e-15, "{t} vs {e}");
        }
        assert_eq!(c.incumbent, Some((vec![3], 1.0)));
        // Second iteration: plain evaporation, deposits on the floored cost.
        c.update(&[vec![0]], &[0.0], &s);
        let floor = 1e-6 * 4.0;
        assert!((c.tau[0][0] - (0.75 * evaporated + 2.0 / floor)).abs() < 1e-9);
    }

    #[test]
    fn sampling_frequencies_follow_equation_29() {
        let (_, mut c) = colony(6, 2.0);
        c.tau[0] = vec![1.0, 3.0, 0.5, 2.0, 1.0, 0.25];
        c.incumbent = Some((vec![2], 1.0));
        let alpha = 1.5;
        c.rebuild_cumulative(alpha);
        let weights: Vec<f64> = (0..6)
            .map(|j| c.tau[0][j].powf(alpha) * (1.0 / (j.abs_diff(2) as f64 + 1.0)).powi(2))
            .collect();
        let total: f64 = weights.iter().sum();
        let n = 60_000;
        let mut counts = [0usize; 6];
        let mut rng = ant_rng(3, 1, 0);
        for _ in 0..n {
            counts[c.sample_tour(&mut rng)[0]] += 1;
        }
        for j in 0..6 {
            let p = weights[j] / total;
            let freq = counts[j] as f64 / n as f64;
            // Binomial standard error √(p(1−p)/n) ≤ 0.002; 5 standard errors.
            let tol = 5.0 * (p * (1.0 - p) / n as f64).sqrt();
            assert!((freq - p).abs() <= tol, "level {j}: {freq} vs {p}");
        }
    }

    #[test]
    fn the_lower_trail_limit_is_applied_before_sampling() {
        let (_, mut c) = colony(3, 1.0);
        let s = GraphAcoSettings {
            evaporation: 0.5,
            min_trail_ratio: 0.1,
            ..GraphAcoSettings::paper()
        };
        c.update(&[vec![0]], &[2.0], &s);
        // τ_max = N / (ρ L_best) = 1 / (0.5 · 2) = 1, so τ_min = 0.1; τ_0 = N / L̃ = 1/2
        // evaporates to 0.25 ≥ 0.1 on the unvisited levels, so the limit does not bite yet.
        c.rebuild_cumulative(1.0);
        assert_eq!(c.tau[0][1], 0.25);
        for _ in 0..5 {
            c.update(&[vec![0]], &[2.0], &s);
        }
        c.rebuild_cumulative(1.0);
        // 0.25 · 0.5⁵ < 0.1: held at τ_min.
        assert_eq!(c.tau[0][1], 0.1);
        assert_eq!(c.tau[0][2], 0.1);
    }
}
