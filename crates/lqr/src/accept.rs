//! The last checks every Riccati solution passes before it is returned, shared by the
//! continuous and the discrete equation: A − BK must be stable in the equation's sense and the
//! residual within its bound. Nothing leaves the solver unchecked.

use crate::LqrError;
use crate::balance::Scaled;
use crate::certificate::{CertificateScratch, certifies_stability};
use crate::dense::Dense;
use crate::eigenvalues::{EigenScratch, eigenvalues_into, sort_eigenvalues};
use crate::solution::{RiccatiSolution, copy_to_faer};
use crate::stabilizable::explain;
use crate::subspace::{Stability, Subspace};
use crate::tolerance::{
    MIN_RECIPROCAL_CONDITION, residual_bound_measured, solution_symmetry_tolerance,
};
use crate::validate::Validated;
use num_complex::Complex64;

/// Where the reported eigenvalues of A − BK come from.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Spectrum<'a> {
    /// Computed from A − BK, which also decides its stability.
    FromClosedLoop,
    /// The eigenvalues (re, im) of the Schur form of the (balanced, scaled) Hamiltonian whose
    /// stable invariant subspace gave P, before any Newton step: its n stable ones are those
    /// of A − GP (similarity invariants of the balancing). Used, sorted, when a Lyapunov
    /// certificate proves A − BK stable (see [`crate::certificate`]); otherwise the
    /// eigenvalues are computed from A − BK as for [`Spectrum::FromClosedLoop`].
    Hamiltonian(&'a [(f64, f64)]),
}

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
    /// Whether U₁₁ is conditioned well enough for a refusal to blame the problem rather than
    /// the basis.
    fn well_conditioned(&self) -> bool {
        self.u11_reciprocal_condition >= MIN_RECIPROCAL_CONDITION
    }

    /// The refusal that blames U₁₁.
    fn ill_conditioned(&self) -> LqrError {
        LqrError::IllConditioned {
            matrix: "u11",
            reciprocal_condition: self.u11_reciprocal_condition,
            tolerance: MIN_RECIPROCAL_CONDITION,
        }
    }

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
/// refer to it), `scaled` the balanced and scaled copy the solver worked on: the closed loop's
/// eigenvalues, when they are computed, are those of its A_b − B_bK_b, and a failure is
/// explained on it (the stabilizability test is better posed in balanced coordinates).
///
/// # Errors
/// [`LqrError::ClosedLoopUnstable`] (or the stabilizability explanation of it) when A − BK is
/// not stable, [`LqrError::SchurDidNotConverge`] when its eigenvalues cannot be computed,
/// [`LqrError::SolutionNotSymmetric`] or [`LqrError::ResidualTooLarge`] when the residual
/// exceeds [`residual_bound_measured`] (the former when U₂₁U₁₁⁻¹ was more asymmetric than the
/// conditioning of U₁₁ explains, see [`solution_symmetry_tolerance`]).
pub(crate) fn accept(
    data: (&Validated, &Scaled),
    region: Stability,
    p: Dense,
    k: Dense,
    residual: f64,
    diagnostics: Diagnostics,
) -> Result<RiccatiSolution, LqrError> {
    let mut out = RiccatiSolution::empty();
    accept_into(
        data,
        (region, Spectrum::FromClosedLoop),
        (&p, &k),
        residual,
        diagnostics,
        &mut AcceptScratch::new(),
        &mut out,
    )?;
    Ok(out)
}

/// Storage for [`accept_into`]: K_b, B_bK_b, the closed loop, its Schur form's scratch and
/// the Lyapunov certificate's.
#[derive(Debug)]
pub(crate) struct AcceptScratch {
    kb: Dense,
    bk: Dense,
    closed_loop: Dense,
    eigen: EigenScratch,
    certificate: CertificateScratch,
}

impl AcceptScratch {
    pub(crate) fn new() -> Self {
        Self {
            kb: Dense::zeros(0, 0),
            bk: Dense::zeros(0, 0),
            closed_loop: Dense::zeros(0, 0),
            eigen: EigenScratch::new(),
            certificate: CertificateScratch::new(),
        }
    }
}

/// [`accept`] into `out` (whose storage is reused), with the caller's scratch; `out` holds
/// the answer only when this returns `Ok`.
pub(crate) fn accept_into(
    (v, scaled): (&Validated, &Scaled),
    (region, spectrum): (Stability, Spectrum<'_>),
    (p, k): (&Dense, &Dense),
    residual: f64,
    diagnostics: Diagnostics,
    scratch: &mut AcceptScratch,
    out: &mut RiccatiSolution,
) -> Result<(), LqrError> {
    let n = v.a.rows();
    let eigenvalues = &mut out.closed_loop_eigenvalues;
    if !certified_spectrum(v, spectrum, (p, k), scratch, eigenvalues) {
        closed_loop_spectrum((v, scaled), region, k, diagnostics, scratch, out)?;
    }
    let bound = residual_bound_measured(n, diagnostics.amplification);
    if !(residual <= bound) && !diagnostics.well_conditioned() {
        return Err(explain(
            (v, &scaled.v),
            region,
            diagnostics.ill_conditioned(),
        ));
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
    copy_to_faer(p, &mut out.p);
    copy_to_faer(k, &mut out.k);
    out.residual = residual;
    out.imaginary_axis_distance = diagnostics.boundary_distance;
    out.u11_reciprocal_condition = diagnostics.u11_reciprocal_condition;
    out.residual_bound = bound;
    out.schur_sweeps = diagnostics.sweeps;
    out.scaling = diagnostics.beta;
    out.newton_steps = diagnostics.newton_steps;
    Ok(())
}

/// The eigenvalues of A − BK from the Hamiltonian's Schur form, into `eigenvalues` (sorted),
/// when `spectrum` offers them and the Lyapunov certificate on the caller's data proves
/// A − BK stable; false (and `eigenvalues` unspecified) otherwise.
fn certified_spectrum(
    v: &Validated,
    spectrum: Spectrum<'_>,
    (p, k): (&Dense, &Dense),
    scratch: &mut AcceptScratch,
    eigenvalues: &mut Vec<Complex64>,
) -> bool {
    let Spectrum::Hamiltonian(pairs) = spectrum else {
        return false;
    };
    eigenvalues.clear();
    eigenvalues.extend(
        pairs
            .iter()
            .filter(|&&(re, im)| Stability::LeftHalfPlane.is_stable(re, im))
            .map(|&(re, im)| Complex64::new(re, im)),
    );
    if eigenvalues.len() != v.a.rows()
        || !certifies_stability(&v.a, &v.b, k, p, &mut scratch.certificate)
    {
        return false;
    }
    sort_eigenvalues(eigenvalues);
    true
}

/// The eigenvalues of A − BK computed from the closed loop, into `out`, and its stability in
/// `region` judged from them.
///
/// # Errors
/// [`LqrError::ClosedLoopUnstable`] (or [`LqrError::IllConditioned`] when U₁₁ explains it, or
/// the stabilizability explanation of either) and [`LqrError::SchurDidNotConverge`].
fn closed_loop_spectrum(
    (v, scaled): (&Validated, &Scaled),
    region: Stability,
    k: &Dense,
    diagnostics: Diagnostics,
    scratch: &mut AcceptScratch,
    out: &mut RiccatiSolution,
) -> Result<(), LqrError> {
    // The eigenvalues of A − BK are computed in balanced coordinates, E⁻¹(A − BK)E: the same
    // spectrum, but a QR iteration on the caller's matrix fails when its entries span 10^±300.
    let balanced = &scaled.v;
    scaled.balanced_gain_into(k, &mut scratch.kb);
    balanced.b.mul_into(&scratch.kb, &mut scratch.bk);
    let closed_loop = &mut scratch.closed_loop;
    closed_loop.copy_from(&balanced.a);
    closed_loop.add_scaled_in_place(-1.0, &scratch.bk);
    let eigenvalues = &mut out.closed_loop_eigenvalues;
    eigenvalues_into(closed_loop, &mut scratch.eigen, eigenvalues)
        .map_err(|e| explain((v, balanced), region, e))?;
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
    if !stable {
        let error = if diagnostics.well_conditioned() {
            LqrError::ClosedLoopUnstable { worst }
        } else {
            diagnostics.ill_conditioned()
        };
        return Err(explain((v, balanced), region, error));
    }
    Ok(())
}
