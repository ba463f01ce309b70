//! Standard test functions with known minima, to check and benchmark the optimizers.

use crate::cost::CostFunction;
use crate::error::CostError;

/// Sphere Σ x_i², minimum 0 at the origin.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sphere;

impl CostFunction for Sphere {
    fn cost(&self, x: &[f64]) -> Result<f64, CostError> {
        Ok(x.iter().map(|v| v * v).sum())
    }
}

/// Rosenbrock Σ 100 (x_{i+1} − x_i²)² + (1 − x_i)², minimum 0 at (1, …, 1); a curved,
/// badly conditioned valley.
#[derive(Debug, Clone, Copy, Default)]
pub struct Rosenbrock;

impl CostFunction for Rosenbrock {
    fn cost(&self, x: &[f64]) -> Result<f64, CostError> {
        Ok(x.windows(2)
            .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
            .sum())
    }
}

/// Rastrigin 10 n + Σ (x_i² − 10 cos 2π x_i), minimum 0 at the origin, with a local minimum
/// near every integer point.
#[derive(Debug, Clone, Copy, Default)]
pub struct Rastrigin;

impl CostFunction for Rastrigin {
    fn cost(&self, x: &[f64]) -> Result<f64, CostError> {
        Ok(10.0 * x.len() as f64
            + x.iter()
                .map(|v| v * v - 10.0 * (std::f64::consts::TAU * v).cos())
                .sum::<f64>())
    }
}
