//! Seeded random streams: one independent ChaCha8 stream per (seed, configuration, run), and
//! standard normal draws by the Box–Muller transform.
//!
//! Every run draws from its own stream, so a run's perturbation depends only on the study seed
//! and the run's place in the study, never on which thread ran it or in which order.

use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The random stream of run `run` of configuration `configuration` in a study seeded with `seed`:
/// ChaCha8 keyed by `seed`, with the stream number (configuration << 32) | run. Distinct
/// (configuration, run) pairs get distinct, non-overlapping streams for up to 2³² runs per
/// configuration and 2³² configurations.
pub fn run_stream(seed: u64, configuration: u32, run: u32) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream((u64::from(configuration) << 32) | u64::from(run));
    rng
}

/// The word of a run's stream at which its sensor seed is read: 2⁶⁴ words (2⁶⁰ ChaCha blocks)
/// in, a part of the stream that the run's perturbation and noise draws, a few million words
/// at most, never reach.
const SENSOR_SEED_WORD: u128 = 1 << 64;

/// The sensor seed of run `run` of configuration `configuration` in a study seeded with
/// `seed`: the 64-bit word of that run's [`run_stream`] at word position 2⁶⁴, shifted right
/// by one bit (a scenario's `sensors.seed` is at most 2⁶³ − 1). The run's
/// sensors draw from `run_stream(sensor_seed(..), 0, 0)`, as a scenario with
/// `[sensors] seed = sensor_seed(..)` does, so that a study's run can be rerun alone; the
/// sensor stream is keyed differently from the noise stream and is independent of it.
pub fn sensor_seed(seed: u64, configuration: u32, run: u32) -> u64 {
    let mut rng = run_stream(seed, configuration, run);
    rng.set_word_pos(SENSOR_SEED_WORD);
    rng.next_u64() >> 1
}

/// A uniform draw in [−1, 1).
pub(super) fn symmetric_uniform<R: RngCore>(rng: &mut R) -> f64 {
    2.0 * rng.random::<f64>() - 1.0
}

/// Standard normal draws N(0, 1) by the Box–Muller transform, keeping the second value of
/// each pair for the next call (so that a sequence of draws uses one uniform pair per two
/// normals). Does not allocate.
#[derive(Debug, Clone)]
pub struct StandardNormal<R> {
    rng: R,
    spare: Option<f64>,
}

impl<R: RngCore> StandardNormal<R> {
    /// Draws from `rng` (owned, or borrowed as `&mut rng`) from now on.
    pub fn new(rng: R) -> Self {
        Self { rng, spare: None }
    }

    /// The next N(0, 1) draw: z₀ = √(−2 ln u₁) cos 2πu₂, z₁ = √(−2 ln u₁) sin 2πu₂ with
    /// u₁ ∈ (0, 1] (so the logarithm is finite) and u₂ ∈ [0, 1).
    pub fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let u1 = 1.0 - self.rng.random::<f64>();
        let u2 = self.rng.random::<f64>();
        let radius = (-2.0 * u1.ln()).sqrt();
        let (sin, cos) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(radius * sin);
        radius * cos
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let draw = |c, r| run_stream(7, c, r).random::<u64>();
        assert_eq!(draw(0, 0), draw(0, 0));
        assert_ne!(draw(0, 0), draw(0, 1));
        assert_ne!(draw(0, 1), draw(1, 0));
        assert_ne!(
            run_stream(7, 0, 0).random::<u64>(),
            run_stream(8, 0, 0).random::<u64>()
        );
    }

    #[test]
    fn sensor_seeds_differ_between_runs_and_from_the_noise_stream() {
        let seeds: Vec<u64> = (0..4)
            .flat_map(|c| (0..4).map(move |r| sensor_seed(7, c, r)))
            .collect();
        for (i, a) in seeds.iter().enumerate() {
            assert!(seeds[i + 1..].iter().all(|b| b != a), "seed {i} repeats");
        }
        assert_eq!(sensor_seed(7, 1, 2), sensor_seed(7, 1, 2));
        assert_ne!(sensor_seed(7, 0, 0), sensor_seed(8, 0, 0));
        // Not the first draws of the noise stream.
        let mut noise = run_stream(7, 0, 0);
        let first: Vec<u64> = (0..1000).map(|_| noise.next_u64()).collect();
        assert!(!first.iter().any(|w| w >> 1 == sensor_seed(7, 0, 0)));
    }

    #[test]
    fn uniform_stays_in_range() {
        let mut rng = run_stream(1, 0, 0);
        for _ in 0..10_000 {
            let u = symmetric_uniform(&mut rng);
            assert!((-1.0..1.0).contains(&u), "{u}");
        }
    }

    #[test]
    fn normal_moments() {
        // 200 000 draws: the sample mean has standard error 1/√n ≈ 0.0022 and the sample
        // variance about √(2/n) ≈ 0.0032; 5 standard errors keep the test robust yet able to
        // catch a wrong scale (e.g. a missing √2) or a bias.
        let n = 200_000;
        let mut normal = StandardNormal::new(run_stream(3, 0, 0));
        let draws: Vec<f64> = (0..n).map(|_| normal.sample()).collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        let variance = draws.iter().map(|z| (z - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        assert!(mean.abs() < 5.0 * 0.0023, "mean {mean}");
        assert!((variance - 1.0).abs() < 5.0 * 0.0032, "variance {variance}");
        // P(|z| > 1) = 0.3173 for N(0, 1); standard error √(p(1−p)/n) ≈ 0.001.
        let outside = draws.iter().filter(|z| z.abs() > 1.0).count() as f64 / n as f64;
        assert!((outside - 0.3173).abs() < 0.005, "P(|z|>1) = {outside}");
    }
}
