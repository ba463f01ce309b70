//! Order statistics by the nearest-rank definition: the p-th percentile of n sorted values
//! x₍₁₎ ≤ … ≤ x₍ₙ₎ is x₍ₖ₎ with k = ⌈p·n / 100⌉ (and k = 1 for p = 0). It is always one of
//! the data (no interpolation), so a reported worst case or percentile is a run that happened.

use serde::Serialize;

/// The nearest-rank `percent`-th percentile (0 ..= 100) of `sorted` (ascending), or `None` for
/// no data. The rank is computed in integers, so that 95 % of 100 values is exactly the 95th.
pub fn nearest_rank(sorted: &[f64], percent: u32) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let percent = percent.min(100) as usize;
    let rank = (percent * n).div_ceil(100).max(1);
    sorted.get(rank - 1).copied()
}

/// The values sorted ascending (total order; NaN is never passed in: diverged runs carry no
/// metrics).
pub(super) fn sorted(mut values: Vec<f64>) -> Vec<f64> {
    values.sort_by(f64::total_cmp);
    values
}

/// The distribution of one figure of merit over the completed runs of a configuration
/// (nearest-rank percentiles).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Percentiles {
    /// Number of values (completed runs).
    pub count: usize,
    /// 5th percentile.
    pub p5: f64,
    /// 25th percentile (lower quartile).
    pub p25: f64,
    /// Median (50th percentile; the lower median for an even count).
    pub median: f64,
    /// 75th percentile (upper quartile).
    pub p75: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest value (the worst run).
    pub worst: f64,
}

impl Percentiles {
    /// The summary of `values`, or `None` when there are none.
    pub fn of(values: Vec<f64>) -> Option<Percentiles> {
        let s = sorted(values);
        Some(Percentiles {
            count: s.len(),
            p5: nearest_rank(&s, 5)?,
            p25: nearest_rank(&s, 25)?,
            median: nearest_rank(&s, 50)?,
            p75: nearest_rank(&s, 75)?,
            p95: nearest_rank(&s, 95)?,
            worst: nearest_rank(&s, 100)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_on_known_data() {
        // 1..=100: the p-th percentile is exactly p (k = p).
        let hundred: Vec<f64> = (1..=100).map(f64::from).collect();
        for p in [1, 5, 25, 50, 75, 95, 100] {
            assert_eq!(nearest_rank(&hundred, p), Some(f64::from(p)));
        }
        assert_eq!(nearest_rank(&hundred, 0), Some(1.0));
        // Five values 15, 20, 35, 40, 50 (the textbook example): 30th → 20, 40th → 20,
        // 50th → 35, 100th → 50.
        let five = [15.0, 20.0, 35.0, 40.0, 50.0];
        assert_eq!(nearest_rank(&five, 30), Some(20.0));
        assert_eq!(nearest_rank(&five, 40), Some(20.0));
        assert_eq!(nearest_rank(&five, 50), Some(35.0));
        assert_eq!(nearest_rank(&five, 100), Some(50.0));
        // Even count: the lower median. 95 % of 10 values: k = ⌈9.5⌉ = 10.
        let ten: Vec<f64> = (1..=10).map(f64::from).collect();
        assert_eq!(nearest_rank(&ten, 50), Some(5.0));
        assert_eq!(nearest_rank(&ten, 95), Some(10.0));
        assert_eq!(nearest_rank(&[], 50), None);
    }

    #[test]
    fn summary_sorts_its_input() {
        let s = Percentiles::of(vec![3.0, 1.0, 2.0]).expect("non-empty");
        assert_eq!((s.count, s.p5, s.median, s.worst), (3, 1.0, 2.0, 3.0));
        assert!(Percentiles::of(Vec::new()).is_none());
    }
}
