//! The discretization of one parameter into levels, the layers of the paper's ant graph.

use crate::error::AcoError;

/// The largest number of levels a single parameter may be discretized into (the pheromone of
/// each level is stored; 10⁷ levels are 80 MB per parameter, beyond any sensible use).
pub const MAX_LEVELS_PER_PARAMETER: usize = 10_000_000;

/// Levels `lower, lower + h, lower + 2h, …` up to `upper` (the last level is `upper` itself,
/// closer than `h` to the one before when the width is not a multiple of `h`).
#[derive(Debug, Clone)]
pub(crate) struct LevelGrid {
    lower: f64,
    upper: f64,
    resolution: f64,
    /// `1 / resolution` when that is an integer (0.01 → 100): the level values are then
    /// computed as `lower + j / inverse`, which is the correctly rounded decimal (0.07, not
    /// 0.07000000000000001), so the paper's two-decimal values come out exactly.
    inverse: Option<f64>,
    /// `lower · inverse` when `lower` is itself a whole number of resolution steps (0.01 → 1):
    /// the level values are then `(lower_steps + j) / inverse`, one correctly rounded division
    /// of two exact integers, so they are the two-decimal values exactly (28.63, not the
    /// 28.630000000000003 that `0.01 + 2862 / 100` rounds to).
    lower_steps: Option<f64>,
    count: usize,
}

impl LevelGrid {
    pub(crate) fn new(
        index: usize,
        lower: f64,
        upper: f64,
        resolution: f64,
    ) -> Result<Self, AcoError> {
        let intervals = (upper - lower) / resolution;
        // The 1e-9 absorbs rounding in the division: 30 / 0.01 = 3000.0000000000005 must give
        // 3000 intervals, i.e. 3001 levels.
        let levels = (intervals - 1e-9).ceil().max(1.0) + 1.0;
        if !levels.is_finite() || levels > MAX_LEVELS_PER_PARAMETER as f64 {
            return Err(AcoError::TooManyLevels {
                index,
                levels,
                resolution,
                max: MAX_LEVELS_PER_PARAMETER,
            });
        }
        let inv = 1.0 / resolution;
        let inverse = ((inv - inv.round()).abs() < 1e-9 * inv).then(|| inv.round());
        // Only when the integer form reproduces `lower` bit for bit, so level 0 stays `lower`.
        let lower_steps = inverse
            .map(|inverse| (lower * inverse).round())
            .filter(|steps| inverse.is_some_and(|inverse| steps / inverse == lower));
        Ok(Self {
            lower,
            upper,
            resolution,
            inverse,
            lower_steps,
            count: levels as usize,
        })
    }

    /// Number of levels.
    pub(crate) fn count(&self) -> usize {
        self.count
    }

    /// The value of level `j` (< count). The last level is `upper` exactly, even when the
    /// width is a multiple of the resolution only to within rounding.
    pub(crate) fn value(&self, j: usize) -> f64 {
        if j + 1 >= self.count {
            return self.upper;
        }
        let v = match (self.inverse, self.lower_steps) {
            (Some(inverse), Some(lower_steps)) => (lower_steps + j as f64) / inverse,
            (Some(inverse), None) => self.lower + j as f64 / inverse,
            (None, _) => self.lower + j as f64 * self.resolution,
        };
        v.min(self.upper)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn levels_increase_from_lower_to_upper_at_the_resolution(
            lo in -100.0f64..100.0, width in 0.01f64..50.0, resolution in 0.01f64..5.0,
        ) {
            let hi = lo + width;
            let g = LevelGrid::new(0, lo, hi, resolution).unwrap();
            let n = g.count();
            prop_assert!(n >= 2);
            prop_assert_eq!(g.value(0), lo);
            prop_assert_eq!(g.value(n - 1), hi);
            for j in 1..n {
                let step = g.value(j) - g.value(j - 1);
                // Every step is the resolution (to rounding) except a shorter last one.
                prop_assert!(step > 0.0 && step <= resolution * (1.0 + 1e-9) + 1e-12);
                if j < n - 1 {
                    prop_assert!((step - resolution).abs() <= 1e-9 * (1.0 + lo.abs() + hi.abs()));
                }
            }
        }
    }

    #[test]
    fn paper_range_has_3001_levels_with_exact_two_decimal_values() {
        let g = LevelGrid::new(0, 0.0, 30.0, 0.01).unwrap();
        assert_eq!(g.count(), 3001);
        assert_eq!(g.value(0), 0.0);
        assert_eq!(g.value(7), 0.07);
        assert_eq!(g.value(1234), 12.34);
        assert_eq!(g.value(3000), 30.0);
    }

    #[test]
    fn every_level_of_the_tuners_r_range_is_an_exact_two_decimal_value() {
        // R's box in the tuner is [0.01, 30]: `0.01 + j / 100` would give 28.630000000000003.
        let g = LevelGrid::new(0, 0.01, 30.0, 0.01).unwrap();
        assert_eq!(g.count(), 3000);
        for j in 0..g.count() {
            let v = g.value(j);
            let decimal: f64 = format!("{v:.2}").parse().unwrap();
            assert_eq!(v, decimal, "level {j}");
        }
        assert_eq!(g.value(2862), 28.63);
    }

    #[test]
    fn width_not_a_multiple_ends_on_the_upper_bound() {
        let g = LevelGrid::new(0, 0.0, 1.005, 0.01).unwrap();
        assert_eq!(g.count(), 102);
        assert_eq!(g.value(100), 1.0);
        assert_eq!(g.value(101), 1.005);
    }

    #[test]
    fn a_resolution_wider_than_the_box_gives_the_two_ends() {
        let g = LevelGrid::new(0, -1.0, 1.0, 5.0).unwrap();
        assert_eq!(g.count(), 2);
        assert_eq!((g.value(0), g.value(1)), (-1.0, 1.0));
    }

    #[test]
    fn too_fine_a_resolution_is_an_error() {
        let e = LevelGrid::new(3, 0.0, 1.0, 1e-9).unwrap_err();
        assert!(matches!(e, AcoError::TooManyLevels { index: 3, .. }));
    }
}
