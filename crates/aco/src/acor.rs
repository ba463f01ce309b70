//! ACO_R, ant colony optimization for continuous domains (Socha & Dorigo 2008).
//!
//! K. Socha, M. Dorigo, "Ant colony optimization for continuous domains", European Journal
//! of Operational Research 185(3):1155–1173, 2008, doi:10.1016/j.ejor.2006.06.046.
//!
//! The pheromone is an archive of the k best solutions, sorted by cost. Solution l (rank 1 =
//! best) has weight ω_l = exp(−(l−1)² / (2 q² k²)) / (q k √(2π)). Each ant picks one archive
//! solution l with probability ω_l / Σ ω and samples every parameter from a Gaussian centred
//! on it, σ_i = ξ Σ_e |s_e,i − s_l,i| / (k − 1). After the m ants are evaluated, they join the
//! archive and the m worst solutions are dropped.
//!
//! Choices: the archive is initialized with k uniform samples (the archive evaluation is
//! iteration 0 of the history); samples outside the box are *reflected* back into it
//! (mirror at the bound, repeatedly if needed), which keeps the kernel's mass near a bound
//! instead of piling it onto the bound as clamping would; the rotated-coordinate variant of
//! the paper (for correlated parameters) is not implemented. Failed evaluations (+∞) sort
//! last and are the first to leave the archive. Ties in cost keep the older solution first.

use rand::Rng;

use crate::bounds::Bounds;
use crate::budget::Budget;
use crate::check::{check, check_at_least_two, check_positive_count};
use crate::cost::CostFunction;
use crate::error::AcoError;
use crate::optimizer::Optimizer;
use crate::record::{IterationRecord, OptimizationResult};
use crate::rng::{standard_normal, uniform};
use crate::run::Run;

/// Settings of [`AcoR`]. Defaults ([`AcoRSettings::published`]): the parameter values Socha &
/// Dorigo (2008) use in their benchmark comparison: k = 50, m = 2, q = 10⁻⁴, ξ = 0.85; the
/// iteration count spends the paper's 3000 evaluations (50 + 2 × 1475).
#[derive(Debug, Clone, PartialEq)]
pub struct AcoRSettings {
    /// Archive size k, ≥ 2 (default 50).
    pub archive_size: usize,
    /// Ants m per iteration, ≥ 1 (default 2).
    pub ants: usize,
    /// Iterations after the archive initialization (default 1475).
    pub iterations: usize,
    /// Locality of the search q, > 0 (default 10⁻⁴: practically always the best solution is
    /// chosen, a strongly exploitative setting; larger q, e.g. 0.1, spreads the choice over
    /// the archive's ranks).
    pub locality: f64,
    /// Convergence speed ξ, > 0 (default 0.85): scales the kernel widths; like the
    /// evaporation rate of graph ACO, smaller ξ converges faster.
    pub convergence: f64,
}

impl AcoRSettings {
    /// The published parameter values (see the type's docs).
    pub fn published() -> Self {
        Self {
            archive_size: 50,
            ants: 2,
            iterations: 1475,
            locality: 1e-4,
            convergence: 0.85,
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), AcoError> {
        check_at_least_two("archive_size", self.archive_size)?;
        check_positive_count("ants", self.ants)?;
        check_positive_count("iterations", self.iterations)?;
        check(
            "locality",
            self.locality,
            self.locality.is_finite() && self.locality > 0.0,
            "a finite number > 0",
        )?;
        check(
            "convergence",
            self.convergence,
            self.convergence.is_finite() && self.convergence > 0.0,
            "a finite number > 0",
        )
    }
}

impl Default for AcoRSettings {
    /// Same as [`AcoRSettings::published`].
    fn default() -> Self {
        Self::published()
    }
}

/// ACO_R (method name `"acor"`); see the module docs.
///
/// ```
/// use mecanum_aco::{AcoR, AcoRSettings, Bounds, Budget, Optimizer};
/// use mecanum_aco::test_functions::Rosenbrock;
/// let bounds = Bounds::uniform(2, -2.0, 2.0)?;
/// let acor = AcoR::new(AcoRSettings::published())?;
/// let result = acor.minimize(&Rosenbrock, &bounds, &Budget::unlimited(), 1, None)?;
/// assert_eq!(result.evaluations, 3000);
/// assert!(result.best_cost < 1e-2);
/// # Ok::<(), mecanum_aco::AcoError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct AcoR {
    settings: AcoRSettings,
}

impl AcoR {
    /// The method with validated settings.
    pub fn new(settings: AcoRSettings) -> Result<Self, AcoError> {
        settings.validate()?;
        Ok(Self { settings })
    }

    /// Its settings.
    pub fn settings(&self) -> &AcoRSettings {
        &self.settings
    }
}

impl Optimizer for AcoR {
    fn name(&self) -> &'static str {
        "acor"
    }

    fn minimize(
        &self,
        cost: &dyn CostFunction,
        bounds: &Bounds,
        budget: &Budget,
        seed: u64,
        progress: Option<&mut dyn FnMut(&IterationRecord)>,
    ) -> Result<OptimizationResult, AcoError> {
        let s = &self.settings;
        let k = s.archive_size;
        let mut run = Run::new(self.name(), seed, cost, bounds, *budget, progress)?;
        budget.require_at_least(self.name(), k)?;

        // Iteration 0: k uniform samples.
        let initial: Vec<Vec<f64>> = (0..k)
            .map(|ant| {
                let mut rng = run.stream(0, ant);
                (0..bounds.dimension())
                    .map(|i| uniform(&mut rng, bounds.lower()[i], bounds.upper()[i]))
                    .collect()
            })
            .collect();
        let costs = run.evaluate(0, &initial);
        let mut archive: Vec<(Vec<f64>, f64)> = initial.into_iter().zip(costs.clone()).collect();
        archive.sort_by(|a, b| a.1.total_cmp(&b.1)); // stable: ties keep ant order
        record_archive(&mut run, 0, &costs, &archive);

        let cumulative = rank_cumulative_weights(k, s.locality);
        for iteration in 1..=s.iterations {
            let ants = run.allowance(s.ants);
            if ants == 0 {
                break;
            }
            let points: Vec<Vec<f64>> = (0..ants)
                .map(|ant| {
                    sample(
                        &archive,
                        &cumulative,
                        s.convergence,
                        bounds,
                        &mut run.stream(iteration, ant),
                    )
                })
                .collect();
            let costs = run.evaluate(iteration, &points);
            archive.extend(points.into_iter().zip(costs.iter().copied()));
            archive.sort_by(|a, b| a.1.total_cmp(&b.1));
            archive.truncate(k);
            record_archive(&mut run, iteration, &costs, &archive);
        }
        Ok(run.finish())
    }
}

fn record_archive(
    run: &mut Run<'_, '_>,
    iteration: usize,
    costs: &[f64],
    archive: &[(Vec<f64>, f64)],
) {
    let population: Vec<Vec<f64>> = archive.iter().map(|(x, _)| x.clone()).collect();
    run.record(iteration, costs, &population);
}

/// Cumulative sums of the rank weights ω_1..ω_k (the constant factor 1/(q k √(2π)) cancels
/// in the normalization and is left out; ω_1 = 1 so the sum never underflows to 0).
fn rank_cumulative_weights(k: usize, q: f64) -> Vec<f64> {
    let qk = q * k as f64;
    let mut sum = 0.0;
    (0..k)
        .map(|rank| {
            let r = rank as f64; // l − 1
            sum += (-(r * r) / (2.0 * qk * qk)).exp();
            sum
        })
        .collect()
}

/// One ant: choose a guiding solution by rank weight, then a Gaussian step per parameter.
fn sample<R: Rng>(
    archive: &[(Vec<f64>, f64)],
    cumulative: &[f64],
    xi: f64,
    bounds: &Bounds,
    rng: &mut R,
) -> Vec<f64> {
    let k = archive.len();
    let total = cumulative[k - 1];
    let u: f64 = rng.random();
    let l = cumulative[..k]
        .partition_point(|&c| c <= u * total)
        .min(k - 1);
    let guide = &archive[l].0;
    (0..bounds.dimension())
        .map(|i| {
            let mean_distance = archive
                .iter()
                .map(|(x, _)| (x[i] - guide[i]).abs())
                .sum::<f64>()
                / (k - 1) as f64;
            let sigma = xi * mean_distance;
            let x = guide[i] + sigma * standard_normal(rng);
            reflect(x, bounds.lower()[i], bounds.upper()[i])
        })
        .collect()
}

/// Mirrors `x` into `[lo, hi]` (folding repeatedly for far-out samples).
fn reflect(x: f64, lo: f64, hi: f64) -> f64 {
    if (lo..=hi).contains(&x) {
        return x;
    }
    let w = hi - lo;
    let t = (x - lo).rem_euclid(2.0 * w);
    let folded = if t > w { 2.0 * w - t } else { t };
    (lo + folded).clamp(lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::ant_rng;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn reflection_lands_in_the_box_and_fixes_its_points(
            lo in -1e3f64..1e3, width in 1e-3f64..1e3, x in -1e5f64..1e5,
        ) {
            let hi = lo + width;
            let y = reflect(x, lo, hi);
            prop_assert!((lo..=hi).contains(&y));
            if (lo..=hi).contains(&x) {
                prop_assert_eq!(y, x);
            }
            // Reflection is an isometry of the folded line: a point just past a bound comes
            // back the same distance inside.
            let inside = reflect(hi + 0.25 * width, lo, hi);
            prop_assert!((inside - (hi - 0.25 * width)).abs() <= 1e-9 * (1.0 + hi.abs()));
        }
    }

    #[test]
    fn reflect_mirrors_at_the_bounds() {
        assert_eq!(reflect(0.5, 0.0, 1.0), 0.5);
        assert!((reflect(1.25, 0.0, 1.0) - 0.75).abs() < 1e-15);
        assert!((reflect(-0.25, 0.0, 1.0) - 0.25).abs() < 1e-15);
        // Two widths out: 2.25 → 0.25 after folding twice.
        assert!((reflect(2.25, 0.0, 1.0) - 0.25).abs() < 1e-15);
    }

    #[test]
    fn a_collapsed_archive_samples_its_point_and_samples_stay_in_the_box() {
        let bounds = Bounds::uniform(2, -1.0, 1.0).unwrap();
        let cumulative = rank_cumulative_weights(3, 0.1);
        let collapsed = vec![(vec![0.5, -0.25], 1.0); 3];
        let mut rng = ant_rng(0, 1, 0);
        // σ_i = ξ Σ_e |s_e,i − s_l,i| / (k − 1) = 0: the Gaussian degenerates to its mean.
        assert_eq!(
            sample(&collapsed, &cumulative, 0.85, &bounds, &mut rng),
            vec![0.5, -0.25]
        );
        // A wide archive (σ ≈ ξ · 1 per parameter near the bounds) still samples inside.
        let wide = vec![
            (vec![-1.0, 1.0], 1.0),
            (vec![1.0, -1.0], 2.0),
            (vec![0.9, 0.9], 3.0),
        ];
        for _ in 0..1000 {
            let x = sample(&wide, &cumulative, 5.0, &bounds, &mut rng);
            assert!(bounds.contains(&x), "{x:?}");
        }
    }

    #[test]
    fn published_locality_puts_all_weight_on_the_best_rank() {
        let c = rank_cumulative_weights(50, 1e-4);
        // ω_2/ω_1 = exp(−1/(2·0.005²)) = exp(−20000) underflows to 0.
        assert_eq!(c[0], 1.0);
        assert_eq!(c[49], 1.0);
        let c = rank_cumulative_weights(50, 0.1);
        // q k = 5: ω_2/ω_1 = exp(−1/50).
        assert!((c[1] - 1.0 - (-1.0f64 / 50.0).exp()).abs() < 1e-15);
    }
}
