//! The search box.

use crate::error::AcoError;

/// A validated box `lower[i] <= x[i] <= upper[i]`: finite, `lower[i] < upper[i]`, at least one
/// parameter. In the paper every element of Q and R lies in [0, 30] (section 4).
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl Bounds {
    /// Validated bounds from the lower and upper vectors.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self, AcoError> {
        if lower.len() != upper.len() {
            return Err(AcoError::BoundsLengthMismatch {
                lower: lower.len(),
                upper: upper.len(),
            });
        }
        if lower.is_empty() {
            return Err(AcoError::EmptyBounds);
        }
        for (index, (&lo, &hi)) in lower.iter().zip(&upper).enumerate() {
            // Finite ends (no NaN), then lo < hi and a finite width.
            let valid = lo.is_finite() && hi.is_finite() && lo < hi && (hi - lo).is_finite();
            if !valid {
                return Err(AcoError::InvalidBound {
                    index,
                    lower: lo,
                    upper: hi,
                });
            }
        }
        Ok(Self { lower, upper })
    }

    /// The same interval `[lower, upper]` for each of `dimension` parameters.
    pub fn uniform(dimension: usize, lower: f64, upper: f64) -> Result<Self, AcoError> {
        Self::new(vec![lower; dimension], vec![upper; dimension])
    }

    /// Number of parameters.
    pub fn dimension(&self) -> usize {
        self.lower.len()
    }

    /// Lower bounds.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper bounds.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// Width `upper[i] - lower[i]` of parameter `i` (> 0). Panics if `i` is out of range.
    pub fn width(&self, i: usize) -> f64 {
        self.upper[i] - self.lower[i]
    }

    /// Whether `x` has the right length and lies in the box.
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.dimension()
            && x.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(v, (lo, hi))| lo <= v && v <= hi)
    }
}
