//! The last checks every Riccati solution passes before it is returned, shared by the
//! continuous and the discrete equation: A − BK must be stable in the equation's sense and the
//! residual within its bound. Nothing leaves the solver unchecked.

use crate::LqrError;
use crate::care::eigenvalues_of;
use crate::dense::Dense;
use crate::solution::RiccatiSolution;
use crate::stabilizable::explain;
use crate::subspace::{Stability, Subspace};
use crate::tolerance::{
    MIN_RECIPROCAL_CONDITION, residual_bound_measured, solution_symmetry_tolerance,
};
use crate::validate::Validated;

/// How the solve went, reported with the answer.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Diagnostics {
    /// Distance of the spectrum from the stability boundary (see [`Subspace`]).
    boundary_distance: f64,
    /// Reciprocal condition number of U₁₁.
    u11_reciprocal_condition: f64,
    /// QR sweeps of the Schur iteration.
    sweeps: usize,
    /// The power-of-two balance of the off-diagonal blocks (relative to the caller's weights).
    beta: f64,
    /// Relative asymmetry of U₂₁U₁₁⁻¹ before symmetrization.
    asymmetry: f64,
    /// Newton refinement steps taken after the Schur solution.
    pub(crate) newton_steps: usize,
    /// Measured rounding amplification of the residual (1 when not measured: the residual
    /// was already at the plain refinement target).
    pub(crate) amplification: f64,
}

impl Diagnostics {
    /// The diagnostics of `subspace`, before any refinement step.
    pub(crate) fn of(subspace: &Subspace, beta: f64) -> Self {
        Self {
            boundary_distance: subspace.boundary_distance,
            u11_reciprocal_condition: subspace.u11_reciprocal_condition,
            sweeps: subspace.sweeps,
            beta,
            asymmetry: subspace.asymmetry,
            newton_steps: 0,
            amplification: 1.0,
        }
    }
}

/// Checks the candidate (P, K) of the equation whose stable region is `region`
/// ([`Stability::LeftHalfPlane`] for the CARE, [`Stability::UnitDisc`] for the DARE) and
/// returns it as a [`RiccatiSolution`]. `v` is the caller's data (P, K and the residual
/// refer to it), `balanced` the scaled copy the solver worked on, used to explain a failure
/// (the stabilizability test is better posed in balanced coordinates).
///
/// # Errors
/// [`LqrError::ClosedLoopUnstable`] (or the stabilizability explanation of it) when A − BK is
/// not stable, [`LqrError::SchurDidNotConverge`] when its eigenvalues cannot be computed,
/// [`LqrError::SolutionNotSymmetric`] or [`LqrError::ResidualTooLarge`] when the residual
/// exceeds [`residual_bound_measured`] (the former when U₂₁U₁₁⁻¹ was more asymmetric than the
/// conditioning of U₁₁ explains, see [`solution_symmetry_tolerance`]).
pub(crate) fn accept(
    (v, balanced): (&Validated, &Validated),
    region: Stability,
    p: Dense,
    (k, k_balanced): (Dense, &Dense),
    residual: f64,
    diagnostics: Diagnostics,
) -> Result<RiccatiSolution, LqrError> {
    // The eigenvalues of A − BK are computed in balanced coordinates, E⁻¹(A − BK)E: the same
    // spectrum, but a QR iteration on the caller's matrix fails when its entries span 10^±300.
    let closed_loop = balanced.a.add_scaled(-1.0, &balanced.b.mul(k_balanced));
    let eigenvalues = eigenvalues_of(&closed_loop).map_err(|e| explain(balanced, region, e))?;
    // The largest real part (continuous) or modulus (discrete); the comparisons are written
    // `!(x < bound)` so that NaN is refused too.
    let (worst, stable) = match region {
        Stability::UnitDisc | Stability::CayleyOfUnitDisc => {
            let worst = eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max);
            (worst, worst < 1.0)
        }
        Stability::LeftHalfPlane => {
            let worst = eigenvalues
                .iter()
                .map(|l| l.re)
                .fold(f64::NEG_INFINITY, f64::max);
            (worst, worst < 0.0)
        }
    };
    let ill_conditioned = LqrError::IllConditioned {
        matrix: "u11",
        reciprocal_condition: diagnostics.u11_reciprocal_condition,
        tolerance: MIN_RECIPROCAL_CONDITION,
    };
    let well_conditioned = diagnostics.u11_reciprocal_condition >= MIN_RECIPROCAL_CONDITION;
    if !stable {
        let error = if well_conditioned {
            LqrError::ClosedLoopUnstable { worst }
        } else {
            ill_conditioned
        };
        return Err(explain(balanced, region, error));
    }
    let n = v.a.rows();
    let bound = residual_bound_measured(n, diagnostics.amplification);
    if !(residual <= bound) && !well_conditioned {
        return Err(explain(balanced, region, ill_conditioned));
    }
    if !(residual <= bound) {
        let tolerance = solution_symmetry_tolerance(n, diagnostics.u11_reciprocal_condition);
        if !(diagnostics.asymmetry <= tolerance) {
            return Err(LqrError::SolutionNotSymmetric {
                asymmetry: diagnostics.asymmetry,
                tolerance,
            });
        }
        return Err(LqrError::ResidualTooLarge { residual, bound });
    }
    Ok(RiccatiSolution {
        p: p.to_faer(),
        k: k.to_faer(),
        closed_loop_eigenvalues: eigenvalues,
        residual,
        imaginary_axis_distance: diagnostics.boundary_distance,
        u11_reciprocal_condition: diagnostics.u11_reciprocal_condition,
        residual_bound: bound,
        schur_sweeps: diagnostics.sweeps,
        scaling: diagnostics.beta,
        newton_steps: diagnostics.newton_steps,
    })
}
