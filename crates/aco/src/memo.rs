//! Remembering the cost of a point already evaluated: the paper's graph ACO picks each weight
//! from a grid of levels, so once its pheromone concentrates, many ants of an iteration walk
//! the same path and ask for the same point again. For a deterministic cost (the same `x`
//! always gives the same value, as a closed-loop simulation does), answering from memory
//! changes no result and no count: the optimizer still sees one evaluation per candidate, the
//! budget is spent alike, and the value is the bits it would have computed.

use std::collections::HashMap;
use std::sync::Mutex;

use crate::cost::CostFunction;
use crate::error::CostError;

/// A [`CostFunction`] that computes each distinct point once (keyed by the bits of its
/// coordinates, so that 0.0 and −0.0 are different points and NaN is a point like any other)
/// and answers repeats from memory.
///
/// Only for a deterministic cost: a cost that draws random numbers, or depends on anything
/// but `x`, would be frozen at its first answer. A panic of the inner cost is not remembered
/// (it reaches the caller, as without the memo). Under parallel evaluation two threads may
/// both compute a point that neither has stored yet; both get the same value, so the result
/// does not depend on the thread count.
///
/// ```
/// use std::sync::atomic::{AtomicUsize, Ordering};
/// use mecanum_aco::{CostFunction, Memoized};
///
/// let calls = AtomicUsize::new(0);
/// let cost = Memoized::new(|x: &[f64]| {
///     calls.fetch_add(1, Ordering::Relaxed);
///     Ok(x[0] * x[0])
/// });
/// assert_eq!(cost.cost(&[3.0]), Ok(9.0));
/// assert_eq!(cost.cost(&[3.0]), Ok(9.0));
/// assert_eq!(calls.load(Ordering::Relaxed), 1);
/// assert_eq!(cost.distinct_points(), 1);
/// ```
#[derive(Debug)]
pub struct Memoized<C> {
    inner: C,
    memory: Mutex<HashMap<Vec<u64>, Result<f64, CostError>>>,
}

impl<C: CostFunction> Memoized<C> {
    /// `inner`, remembered.
    pub fn new(inner: C) -> Self {
        Memoized {
            inner,
            memory: Mutex::new(HashMap::new()),
        }
    }

    /// How many distinct points have been computed (and are remembered).
    pub fn distinct_points(&self) -> usize {
        self.memory.lock().map_or(0, |memory| memory.len())
    }

    /// The wrapped cost.
    pub fn inner(&self) -> &C {
        &self.inner
    }
}

impl<C: CostFunction> CostFunction for Memoized<C> {
    fn cost(&self, x: &[f64]) -> Result<f64, CostError> {
        let key: Vec<u64> = x.iter().map(|v| v.to_bits()).collect();
        // The lock is held only to look up and to store, never while the cost runs (a panic
        // there then cannot poison it; a poisoned lock would only mean computing again).
        if let Ok(memory) = self.memory.lock()
            && let Some(known) = memory.get(&key)
        {
            return known.clone();
        }
        let value = self.inner.cost(x);
        if let Ok(mut memory) = self.memory.lock() {
            memory.insert(key, value.clone());
        }
        value
    }
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicUsize, Ordering};

    use super::*;

    #[test]
    fn a_repeated_point_is_computed_once_and_answered_with_the_same_bits() {
        let calls = AtomicUsize::new(0);
        let cost = Memoized::new(|x: &[f64]| {
            calls.fetch_add(1, Ordering::Relaxed);
            if x[0] < 0.0 {
                Err(CostError::new("negative"))
            } else {
                Ok((x[0] + x[1]).sqrt())
            }
        });
        let points = [
            [2.0, 0.1],
            [2.0, 0.1],
            [-1.0, 0.0],
            [-1.0, 0.0],
            [0.0, 0.0],
            [-0.0, 0.0],
        ];
        let first: Vec<_> = points.iter().map(|p| cost.cost(p)).collect();
        let again: Vec<_> = points.iter().map(|p| cost.cost(p)).collect();
        assert_eq!(first, again);
        assert_eq!(
            first[0].as_ref().map(|v| v.to_bits()),
            Ok((2.1f64).sqrt().to_bits())
        );
        assert_eq!(first[2], Err(CostError::new("negative")));
        // 0.0 and −0.0 are distinct keys: four distinct points, each computed once.
        assert_eq!(calls.load(Ordering::Relaxed), 4);
        assert_eq!(cost.distinct_points(), 4);
    }
}
