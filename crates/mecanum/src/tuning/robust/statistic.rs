//! The statistic a robust tuning minimizes over the per-robot objectives of a family, and the
//! finite cost a diverged robot counts as.

use std::fmt;

/// The cost of a robot whose run diverged, in the objective's unit (m for the paper's
/// objective): ten metres of RMS tracking error, above any run that tracks a scenario of a few
/// metres at all. Finite, so that one diverged robot does not make every candidate equal (a
/// candidate that loses two robots is worse than one that loses one); large, so that no finite
/// tracking error makes up for a divergence.
pub const DIVERGED_ROBOT_COST: f64 = 10.0;

/// How the per-robot objectives of a family become one cost (`--robust-statistic`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RobustStatistic {
    /// The mean over the robots, summed in robot order.
    Mean,
    /// The conditional value at risk at 90 %: the mean of the worst ⌈0.1 N⌉ of the N values
    /// (summed from the worst down).
    Cvar90,
    /// The largest value.
    Worst,
}

/// The names `--robust-statistic` accepts, in the order of [`RobustStatistic::ALL`].
pub const ROBUST_STATISTIC_NAMES: [&str; 3] = ["mean", "cvar90", "worst"];

impl RobustStatistic {
    /// Every statistic, in the order of [`ROBUST_STATISTIC_NAMES`].
    pub const ALL: [RobustStatistic; 3] = [Self::Mean, Self::Cvar90, Self::Worst];

    /// The statistic's name on the command line and in `best.json`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Mean => "mean",
            Self::Cvar90 => "cvar90",
            Self::Worst => "worst",
        }
    }

    /// The statistic named `name`, if it is one of [`ROBUST_STATISTIC_NAMES`].
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The statistic of `values` (finite, at least one; a diverged robot is already
    /// [`DIVERGED_ROBOT_COST`]). Deterministic: the mean sums in the given order, the tail
    /// sorts by [`f64::total_cmp`] and sums from the largest down. An empty slice gives NaN.
    ///
    /// ```
    /// use mecanum::tuning::RobustStatistic;
    /// let values: Vec<f64> = (1..=20).map(f64::from).collect();
    /// assert_eq!(RobustStatistic::Mean.of(&values), 10.5);
    /// // ⌈0.1 · 20⌉ = 2 worst values: (20 + 19) / 2.
    /// assert_eq!(RobustStatistic::Cvar90.of(&values), 19.5);
    /// assert_eq!(RobustStatistic::Worst.of(&values), 20.0);
    /// ```
    pub fn of(self, values: &[f64]) -> f64 {
        if values.is_empty() {
            return f64::NAN;
        }
        match self {
            Self::Mean => values.iter().sum::<f64>() / values.len() as f64,
            Self::Cvar90 => {
                let tail = cvar90_count(values.len());
                let mut sorted = values.to_vec();
                sorted.sort_by(|a, b| b.total_cmp(a));
                sorted[..tail].iter().sum::<f64>() / tail as f64
            }
            Self::Worst => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

impl fmt::Display for RobustStatistic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// ⌈0.1 n⌉ in integers (no rounding of 0.1 · n), at least 1 for n ≥ 1.
pub fn cvar90_count(n: usize) -> usize {
    n.div_ceil(10)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_by_hand() {
        // Seven values: ⌈0.7⌉ = 1, so CVaR90 is the worst.
        let seven = [0.3, 0.1, 0.7, 0.2, 0.5, 0.4, 0.6];
        assert_eq!(RobustStatistic::Cvar90.of(&seven), 0.7);
        assert_eq!(RobustStatistic::Worst.of(&seven), 0.7);
        assert_eq!(
            RobustStatistic::Mean.of(&seven),
            (((((0.3 + 0.1) + 0.7) + 0.2) + 0.5) + 0.4 + 0.6) / 7.0
        );
        // Eleven values: ⌈1.1⌉ = 2 worst, one of them a diverged robot's penalty.
        let mut eleven = vec![1.0; 9];
        eleven.push(DIVERGED_ROBOT_COST);
        eleven.push(3.0);
        assert_eq!(
            RobustStatistic::Cvar90.of(&eleven),
            (DIVERGED_ROBOT_COST + 3.0) / 2.0
        );
        // 32 robots: the worst 4.
        let values: Vec<f64> = (0..32).map(f64::from).collect();
        assert_eq!(cvar90_count(32), 4);
        assert_eq!(
            RobustStatistic::Cvar90.of(&values),
            (31.0 + 30.0 + 29.0 + 28.0) / 4.0
        );
        assert_eq!(cvar90_count(10), 1);
        assert_eq!(cvar90_count(1), 1);
        assert_eq!(cvar90_count(256), 26);
        assert!(RobustStatistic::Mean.of(&[]).is_nan());
        for name in ROBUST_STATISTIC_NAMES {
            assert_eq!(RobustStatistic::parse(name).map(|s| s.name()), Some(name));
        }
        assert_eq!(RobustStatistic::parse("cvar"), None);
    }
}
