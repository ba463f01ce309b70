//! The continuous-time algebraic Riccati equation AᵀP + PA + Q − PBR⁻¹BᵀP = 0 (equation 27)
//! by the Schur method of Laub (1979) on the Hamiltonian H = `[[A, −G], [−Q, −Aᵀ]]`.

use faer::MatRef;

use crate::LqrError;
use crate::accept::{AcceptScratch, Diagnostics, Spectrum, accept_into};
use crate::accurate_residual::{NEEDS_ACCURATE_RESIDUAL, care_residual_accurate};
use crate::balance::{BalanceScratch, Scaled};
use crate::control_weight::gain_matrix_into;
use crate::dense::Dense;
use crate::refine::{refine_care, refine_target};
use crate::solution::{
    CareResidualScratch, RiccatiSolution, care_residual_with, care_rounding_amplification,
};
use crate::stabilizable::explain;
use crate::subspace::{Stability, SubspaceScratch, off_diagonal_balance, stable_subspace_with};
use crate::validate::{Validated, validate_into};

/// Reusable storage for [`solve_care_in`]: every matrix and vector the continuous-time solve
/// works with, and the answer itself.
///
/// Once a workspace has solved one problem of a given size (n, m), further solves of that size
/// do not allocate (unless Newton refinement is needed, which solves a Kronecker system with
/// faer, or the solve fails: errors are built as usual). The results are bit for bit those of
/// [`solve_care`], which is this solve with a fresh workspace.
///
/// ```
/// use faer::mat;
/// use mecanum_lqr::{CareWorkspace, solve_care, solve_care_in};
/// let a = mat![[0.0, 1.0], [0.0, 0.0]];
/// let b = mat![[0.0], [1.0]];
/// let q = mat![[1.0, 0.0], [0.0, 1.0]];
/// let r = mat![[1.0]];
/// let mut workspace = CareWorkspace::new(2, 1);
/// for _ in 0..3 {
///     let sol = solve_care_in(&mut workspace, a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref())?;
///     assert!((sol.p[(0, 0)] - 3.0_f64.sqrt()).abs() < 1e-13);
/// }
/// let fresh = solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref())?;
/// assert_eq!(workspace.solution(), Some(&fresh));
/// # Ok::<(), mecanum_lqr::LqrError>(())
/// ```
#[derive(Debug)]
pub struct CareWorkspace {
    v: Validated,
    w: Dense,
    g: Dense,
    scaled: Scaled,
    balance: BalanceScratch,
    h: Dense,
    subspace: SubspaceScratch,
    residual: CareResidualScratch,
    k: Dense,
    accept: AcceptScratch,
    solution: RiccatiSolution,
    /// Whether `solution` holds the answer of the last solve.
    solved: bool,
}

impl CareWorkspace {
    /// A workspace for problems with n states and m inputs. Any size can be solved with it;
    /// the sizes given here only set the initial capacity of its largest buffers.
    pub fn new(n: usize, m: usize) -> Self {
        let size = 2 * n;
        Self {
            v: Validated::empty(),
            w: Dense::zeros(m, n),
            g: Dense::zeros(n, n),
            scaled: Scaled::empty(),
            balance: BalanceScratch::new(),
            h: Dense::zeros(size, size),
            subspace: SubspaceScratch::new(),
            residual: CareResidualScratch::new(),
            k: Dense::zeros(m, n),
            accept: AcceptScratch::new(),
            solution: RiccatiSolution::empty(),
            solved: false,
        }
    }

    /// The answer of the last solve, if it succeeded.
    pub fn solution(&self) -> Option<&RiccatiSolution> {
        self.solved.then_some(&self.solution)
    }

    /// Takes the answer of the last solve out of the workspace (its storage goes with it).
    pub fn take_solution(&mut self) -> Option<RiccatiSolution> {
        let solved = std::mem::replace(&mut self.solved, false);
        solved.then(|| std::mem::replace(&mut self.solution, RiccatiSolution::empty()))
    }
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
/// Shapes: A is n×n, B n×m, Q n×n symmetric, R m×m symmetric positive definite (relative to
/// its diagonal, see [`crate::tolerance::PD_FACTOR`]), with n, m ≥ 1. Q may be indefinite,
/// as MATLAB's `icare` allows: the stabilizing solution is returned when it exists (it need
/// not be positive semidefinite then), and the same checks decide.
///
/// # Errors
/// Invalid input ([`LqrError::ShapeMismatch`], [`LqrError::Empty`], [`LqrError::NonFinite`],
/// [`LqrError::NotSymmetric`], [`LqrError::NotPositiveDefinite`]); no stabilizing solution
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
    let mut workspace = CareWorkspace::new(a.nrows(), b.ncols());
    solve_care_in(&mut workspace, a, b, q, r)?;
    Ok(std::mem::replace(
        &mut workspace.solution,
        RiccatiSolution::empty(),
    ))
}

/// [`solve_care`] in a reusable [`CareWorkspace`]: the same method, the same checks and the
/// same answer bit for bit, returned as a reference into the workspace (valid until its next
/// solve); no allocation once the workspace has solved a problem of the same size (see
/// [`CareWorkspace`]).
///
/// # Errors
/// Those of [`solve_care`].
pub fn solve_care_in<'w>(
    workspace: &'w mut CareWorkspace,
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
) -> Result<&'w RiccatiSolution, LqrError> {
    let CareWorkspace {
        v,
        w,
        g,
        scaled,
        balance,
        h,
        subspace: subspace_scratch,
        residual: residual_scratch,
        k,
        accept: accept_scratch,
        solution,
        solved,
    } = workspace;
    *solved = false;
    validate_into(v, a, b, q, r)?;
    let v = &*v;
    let n = v.a.rows();
    gain_matrix_into(v, w, g);
    let g = &*g;

    // Symplectic balancing (an exact power-of-two change of state coordinates) and the
    // power-of-four scaling σ of (Q, R), then the power-of-two balance β of the off-diagonal
    // blocks (≈ 1 after σ; it stays for the case of a zero block).
    scaled.fill(v, g, balance);
    let s = &*scaled;
    let (ab, qb, gb) = (&s.v.a, &s.v.q, &s.g);
    let beta = off_diagonal_balance(gb.norm_fro(), qb.norm_fro());
    h.reshape_for_overwrite(2 * n, 2 * n);
    // Column by column (the storage order): `[A; −Q/β]` for j < n, `[−βG; −Aᵀ]` after.
    for (j, column) in h.data_mut().chunks_exact_mut(2 * n).enumerate() {
        let (top, bottom) = column.split_at_mut(n);
        if j < n {
            top.copy_from_slice(ab.col(j));
            for (x, &q) in bottom.iter_mut().zip(qb.col(j)) {
                *x = -q / beta;
            }
        } else {
            for (x, &g) in top.iter_mut().zip(gb.col(j - n)) {
                *x = -beta * g;
            }
            for (i, x) in bottom.iter_mut().enumerate() {
                *x = -ab.get(j - n, i);
            }
        }
    }
    let subspace = match stable_subspace_with(h, n, Stability::LeftHalfPlane, subspace_scratch) {
        Ok(sub) => sub,
        Err(e) => return Err(explain((v, &s.v), Stability::LeftHalfPlane, e)),
    };
    let mut diagnostics = Diagnostics::of(&subspace, beta / s.sigma());
    let mut p = subspace.p;
    p.scale(beta);
    // Newton refinement on the scaled data (all of size one), then the check, and if need be
    // more refinement, on the caller's data.
    // The rounding amplification (see `tolerance::residual_bound_measured`) is measured only
    // when the residual is above the plain target, i.e. when it matters.
    let base = refine_target(n, 1.0);
    let mut scaled_residual = care_residual_with(ab, gb, qb, &p, residual_scratch);
    let mut steps = 0;
    if scaled_residual > base {
        let target = refine_target(n, care_rounding_amplification(ab, gb, qb, &p));
        steps += refine_care(ab, gb, qb, &mut p, &mut scaled_residual, target);
    }
    s.unscale_solution(&mut p);
    let mut residual = care_residual_with(&v.a, g, &v.q, &p, residual_scratch);
    if residual > base {
        let target = refine_target(n, care_rounding_amplification(&v.a, g, &v.q, &p));
        steps += refine_care(&v.a, g, &v.q, &mut p, &mut residual, target);
        diagnostics.amplification = care_rounding_amplification(&v.a, g, &v.q, &p);
    }
    diagnostics.newton_steps = steps;
    // With an ill-conditioned R the residual through G can understate that of the caller's
    // equation: the one checked and reported is then formed without G, in double-double.
    if v.r_chol.relative_pivot_ratio(&v.r) < NEEDS_ACCURATE_RESIDUAL {
        residual = care_residual_accurate(&v.a, &v.b, &v.q, &v.r, &p).unwrap_or(f64::INFINITY);
    }

    // K = R⁻¹BᵀP (equation 26).
    v.b.tr_mul_into(&p, k);
    v.r_chol.solve_in_place(k);

    // Before any Newton step, the Hamiltonian's stable eigenvalues are those of A − BK: they
    // are reported if a Lyapunov certificate proves A − BK stable (no second eigenvalue
    // computation). After one, the closed loop's own eigenvalues are computed.
    let spectrum = if steps == 0 {
        Spectrum::Hamiltonian(subspace_scratch.eigenvalues())
    } else {
        Spectrum::FromClosedLoop
    };
    let accepted = accept_into(
        (v, s),
        (Stability::LeftHalfPlane, spectrum),
        (&p, k),
        residual,
        diagnostics,
        accept_scratch,
        solution,
    );
    subspace_scratch.recycle(p);
    accepted?;
    *solved = true;
    Ok(solution)
}

#[cfg(test)]
mod workspace_tests {
    use super::*;
    use faer::Mat;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn bits(m: &Mat<f64>) -> Vec<u64> {
        (0..m.ncols())
            .flat_map(|j| (0..m.nrows()).map(move |i| (i, j)))
            .map(|(i, j)| m[(i, j)].to_bits())
            .collect()
    }

    fn same(x: &RiccatiSolution, y: &RiccatiSolution) -> bool {
        let eig = |s: &RiccatiSolution| -> Vec<(u64, u64)> {
            s.closed_loop_eigenvalues
                .iter()
                .map(|l| (l.re.to_bits(), l.im.to_bits()))
                .collect()
        };
        bits(&x.p) == bits(&y.p)
            && bits(&x.k) == bits(&y.k)
            && eig(x) == eig(y)
            && x.residual.to_bits() == y.residual.to_bits()
            && x.imaginary_axis_distance.to_bits() == y.imaginary_axis_distance.to_bits()
            && x.u11_reciprocal_condition.to_bits() == y.u11_reciprocal_condition.to_bits()
            && x.residual_bound.to_bits() == y.residual_bound.to_bits()
            && x.scaling.to_bits() == y.scaling.to_bits()
            && (x.schur_sweeps, x.newton_steps) == (y.schur_sweeps, y.newton_steps)
    }

    /// One workspace, reused across random problems of changing sizes and weight scales (tiny
    /// weights trigger Newton refinement, an unstabilizable system fails), gives bit for bit
    /// the answers — and the errors — of `solve_care`.
    #[test]
    fn reused_workspace_equals_the_wrapper_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(16);
        let mut workspace = CareWorkspace::new(4, 4);
        let (mut solved, mut refined, mut failed) = (0, 0, 0);
        for case in 0..300 {
            let n = 1 + (case * 7) % 6;
            let m = 1 + (case * 3) % 4;
            let scale = 10f64.powi(rng.random_range(-12..12));
            let mut draw =
                |r: usize, c: usize| Mat::from_fn(r, c, |_, _| rng.random_range(-1.0..1.0));
            let a = draw(n, n);
            let mut b = draw(n, m);
            if case % 37 == 0 {
                // An unstable, uncontrollable first state: no stabilizing solution.
                b.row_mut(0).fill(0.0);
            }
            let (mq, mr) = (draw(n, n), draw(m, m));
            let sym = |x: Mat<f64>, s: f64| {
                Mat::from_fn(x.nrows(), x.ncols(), |i, j| {
                    s * 0.5 * (x[(i, j)] + x[(j, i)])
                })
            };
            let mut a = a;
            if case % 37 == 0 {
                a.row_mut(0).fill(0.0);
                a[(0, 0)] = 1.0;
            }
            let q = sym(mq.transpose() * &mq + Mat::<f64>::identity(n, n), scale);
            let r = sym(mr.transpose() * &mr + Mat::<f64>::identity(m, m), 1.0);
            let fresh = solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref());
            let reused = solve_care_in(
                &mut workspace,
                a.as_ref(),
                b.as_ref(),
                q.as_ref(),
                r.as_ref(),
            );
            match (&fresh, reused) {
                (Ok(x), Ok(y)) => {
                    assert!(same(x, y), "case {case}: {x:?} vs {y:?}");
                    solved += 1;
                    refined += usize::from(x.newton_steps > 0);
                }
                (Err(x), Err(y)) => {
                    assert_eq!(format!("{x:?}"), format!("{y:?}"), "case {case}");
                    assert!(workspace.solution().is_none());
                    failed += 1;
                }
                (x, y) => panic!("case {case}: {x:?} vs {y:?}"),
            }
        }
        // Both paths were exercised.
        assert!(
            solved > 200 && refined > 10 && failed > 3,
            "{solved} {refined} {failed}"
        );
    }
}
