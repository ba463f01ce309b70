//! The continuous-time algebraic Riccati equation AᵀP + PA + Q − PBR⁻¹BᵀP = 0 (equation 27)
//! by the Schur method of Laub (1979) on the Hamiltonian H = `[[A, −G], [−Q, −Aᵀ]]`.

use faer::MatRef;
use num_complex::Complex64;

use crate::LqrError;
use crate::accept::{Diagnostics, accept};
use crate::balance::Scaled;
use crate::dense::Dense;
use crate::refine::{refine_care, refine_target};
use crate::schur::{real_schur, schur_eigenvalues};
use crate::solution::{
    RiccatiSolution, care_residual_dense, care_rounding_amplification, sort_eigenvalues,
};
use crate::stabilizable::explain;
use crate::subspace::{Stability, off_diagonal_balance, stable_subspace};
use crate::validate::{Validated, validate};

/// G = BR⁻¹Bᵀ = WᵀW with W = L⁻¹Bᵀ, R = LLᵀ: symmetric positive semidefinite by construction.
pub(crate) fn gain_matrix(v: &Validated) -> Dense {
    let mut w = v.b.transpose();
    v.r_chol.solve_lower_in_place(&mut w);
    let mut g = w.tr_mul(&w);
    g.symmetrize();
    g
}

/// Solves the continuous-time algebraic Riccati equation (equation 27 of the paper)
///
/// AᵀP + PA + Q − PBR⁻¹BᵀP = 0
///
/// for its stabilizing solution P, and returns it with the optimal gain K = R⁻¹BᵀP of
/// equation 26, the closed-loop eigenvalues of A − BK and the checks described on
/// [`RiccatiSolution`].
///
/// Method: the Schur method (Laub 1979). The data are first balanced by an exact power-of-two
/// change of state coordinates that balances the Hamiltonian's rows and columns while keeping
/// its structure (Benner 1997, as scipy's `balanced=True`), and Q and R are both multiplied
/// by an exact power of four σ that makes ‖σQ‖ and ‖BR⁻¹Bᵀ‖/σ equal (the solution is then
/// σP, scaled back exactly), so that weights of any magnitude lose no relative accuracy to
/// underflow or overflow. The Hamiltonian of the scaled
/// data, with its off-diagonal blocks balanced
/// by an exact power of two β ≈ √(‖Q‖/‖G‖) (a similarity diag(I, βI) that leaves the
/// eigenvalues alone and gives P = β·U₂₁U₁₁⁻¹),
/// H = `[[A, −βG], [−Q/β, −Aᵀ]]`, G = BR⁻¹Bᵀ,
/// is brought to real Schur form UᵀHU = T (Householder Hessenberg reduction and Francis
/// double-shift QR), reordered so that the n eigenvalues with Re λ < 0 come first, and
/// P = β·U₂₁U₁₁⁻¹ is symmetrized. When its scale-free relative residual (see
/// [`crate::care_residual`]) is above 10·n·ε (and n ≤ 32), up to six Newton (Kleinman) steps
/// refine it, each kept only if it halves the residual: first on the scaled data, then, if
/// the residual of the caller's data still asks for it, on those. This is what makes a P far
/// below the size of the Hamiltonian (Q tiny against A and BR⁻¹Bᵀ) accurate to relative
/// precision, not merely to ε·‖H‖. The answer is then checked on the caller's data.
///
/// Shapes: A is n×n, B n×m, Q n×n symmetric positive semidefinite, R m×m symmetric positive
/// definite, with n, m ≥ 1.
///
/// # Errors
/// Invalid input ([`LqrError::ShapeMismatch`], [`LqrError::Empty`], [`LqrError::NonFinite`],
/// [`LqrError::NotSymmetric`], [`LqrError::NotPositiveSemidefinite`],
/// [`LqrError::NotPositiveDefinite`]); no stabilizing solution
/// ([`LqrError::NotStabilizable`], [`LqrError::EigenvaluesNearImaginaryAxis`],
/// [`LqrError::WrongStableCount`]); or an answer that could not be trusted
/// ([`LqrError::IllConditioned`], [`LqrError::SchurDidNotConverge`],
/// [`LqrError::ReorderingFailed`], [`LqrError::SolutionNotSymmetric`],
/// [`LqrError::ClosedLoopUnstable`], [`LqrError::ResidualTooLarge`]).
///
/// # Example
/// The double integrator ẍ = u with Q = I, R = 1 has P = `[[√3, 1], [1, √3]]`:
/// ```
/// use faer::mat;
/// let a = mat![[0.0, 1.0], [0.0, 0.0]];
/// let b = mat![[0.0], [1.0]];
/// let q = mat![[1.0, 0.0], [0.0, 1.0]];
/// let r = mat![[1.0]];
/// let sol = mecanum_lqr::solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref())?;
/// let s3 = 3.0_f64.sqrt();
/// assert!((sol.p[(0, 0)] - s3).abs() < 1e-13 && (sol.p[(0, 1)] - 1.0).abs() < 1e-13);
/// assert!((sol.k[(0, 0)] - 1.0).abs() < 1e-13 && (sol.k[(0, 1)] - s3).abs() < 1e-13);
/// assert!(sol.closed_loop_eigenvalues.iter().all(|l| l.re < 0.0));
/// # Ok::<(), mecanum_lqr::LqrError>(())
/// ```
pub fn solve_care(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
) -> Result<RiccatiSolution, LqrError> {
    let v = validate(a, b, q, r)?;
    let n = v.a.rows();
    let g = gain_matrix(&v);

    // Symplectic balancing (an exact power-of-two change of state coordinates) and the
    // power-of-four scaling σ of (Q, R), then the power-of-two balance β of the off-diagonal
    // blocks (≈ 1 after σ; it stays for the case of a zero block).
    let s = Scaled::new(&v, &g);
    let (ab, qb, gb) = (&s.v.a, &s.v.q, &s.g);
    let beta = off_diagonal_balance(gb.norm_fro(), qb.norm_fro());
    let mut h = Dense::zeros(2 * n, 2 * n);
    for j in 0..n {
        for i in 0..n {
            h.set(i, j, ab.get(i, j));
            h.set(i, n + j, -beta * gb.get(i, j));
            h.set(n + i, j, -qb.get(i, j) / beta);
            h.set(n + i, n + j, -ab.get(j, i));
        }
    }
    let subspace = match stable_subspace(&mut h, n, Stability::LeftHalfPlane) {
        Ok(sub) => sub,
        Err(e) => return Err(explain(&s.v, Stability::LeftHalfPlane, e)),
    };
    let mut diagnostics = Diagnostics::of(&subspace, beta / s.sigma());
    let mut p = subspace.p;
    p.scale(beta);
    // Newton refinement on the scaled data (all of size one), then the check, and if need be
    // more refinement, on the caller's data.
    // The rounding amplification (see `tolerance::residual_bound_measured`) is measured only
    // when the residual is above the plain target, i.e. when it matters.
    let base = refine_target(n, 1.0);
    let mut scaled_residual = care_residual_dense(ab, gb, qb, &p);
    let mut steps = 0;
    if scaled_residual > base {
        let target = refine_target(n, care_rounding_amplification(ab, gb, qb, &p));
        steps += refine_care(ab, gb, qb, &mut p, &mut scaled_residual, target);
    }
    s.unscale_solution(&mut p);
    let mut residual = care_residual_dense(&v.a, &g, &v.q, &p);
    if residual > base {
        let target = refine_target(n, care_rounding_amplification(&v.a, &g, &v.q, &p));
        steps += refine_care(&v.a, &g, &v.q, &mut p, &mut residual, target);
        diagnostics.amplification = care_rounding_amplification(&v.a, &g, &v.q, &p);
    }
    diagnostics.newton_steps = steps;

    // K = R⁻¹BᵀP (equation 26).
    let mut k = v.b.tr_mul(&p);
    v.r_chol.solve_in_place(&mut k);

    let kb = s.balanced_gain(&k);
    accept(
        (&v, &s.v),
        Stability::LeftHalfPlane,
        p,
        (k, &kb),
        residual,
        diagnostics,
    )
}

/// Eigenvalues of a small matrix through the real Schur form, sorted by (re, im).
pub(crate) fn eigenvalues_of(m: &Dense) -> Result<Vec<Complex64>, LqrError> {
    let mut t = m.clone();
    let mut scratch = Vec::new();
    real_schur(&mut t, None, &mut scratch).map_err(|e| LqrError::SchurDidNotConverge {
        iterations: e.iterations,
    })?;
    let mut pairs = Vec::with_capacity(m.rows());
    schur_eigenvalues(&t, &mut pairs);
    let mut values: Vec<Complex64> = pairs
        .into_iter()
        .map(|(re, im)| Complex64::new(re, im))
        .collect();
    sort_eigenvalues(&mut values);
    Ok(values)
}
