//! The discrete-time algebraic Riccati equation
//! AᵀPA − P − AᵀPB(R + BᵀPB)⁻¹BᵀPA + Q = 0, for sampled-data controllers.

use faer::MatRef;

use crate::LqrError;
use crate::accept::{Diagnostics, accept};
use crate::balance::Scaled;
use crate::control_weight::gain_matrix;
use crate::dense::{Dense, Lu};
use crate::extended_pencil::extended_pencil_subspace;
use crate::refine::{refine_dare, refine_target};
use crate::solution::{
    RiccatiSolution, dare_residual_dense, dare_rounding_amplification, solve_symmetric_in_place,
};
use crate::stabilizable::explain;
use crate::subspace::{Stability, Subspace, off_diagonal_balance, stable_subspace};
use crate::tolerance::MIN_RECIPROCAL_CONDITION;
use crate::validate::{Validated, factor_r, validate_data_into};

/// Below this reciprocal condition number of A the symplectic matrix (which needs A⁻¹) is not
/// formed and the Cayley-transformed pencil is used instead.
const SYMPLECTIC_MIN_RECIPROCAL_CONDITION: f64 = 1e-6;

/// The stable subspace of the symplectic matrix Z = `[[A + GA⁻ᵀQ, −GA⁻ᵀ], [−A⁻ᵀQ, A⁻ᵀ]]`, with
/// its off-diagonal blocks balanced by a power of two β; returns the subspace and β.
fn symplectic_route(
    (a, q, g): (&Dense, &Dense, &Dense),
    lu: &Lu,
) -> Result<(Subspace, f64), LqrError> {
    let n = a.rows();
    let a_inv_t = lu.inverse().transpose();
    let z21 = a_inv_t.mul(q); // A⁻ᵀQ (sign applied below)
    let z12 = g.mul(&a_inv_t); // GA⁻ᵀ
    let z11 = a.add_scaled(1.0, &g.mul(&z21));
    let beta = off_diagonal_balance(z12.norm_fro(), z21.norm_fro());
    let mut z = Dense::zeros(2 * n, 2 * n);
    for j in 0..n {
        for i in 0..n {
            z.set(i, j, z11.get(i, j));
            z.set(i, n + j, -beta * z12.get(i, j));
            z.set(n + i, j, -z21.get(i, j) / beta);
            z.set(n + i, n + j, a_inv_t.get(i, j));
        }
    }
    stable_subspace(&mut z, n, Stability::UnitDisc).map(|s| (s, beta))
}

/// The stable deflating subspace of the symplectic pencil M − λN, M = `[[A, 0], [−Q, I]]`,
/// N = `[[I, G], [0, Aᵀ]]`, through the Cayley transform C = (M − N)⁻¹(M + N): an eigenvalue
/// λ of the pencil becomes μ = (λ + 1)/(λ − 1) of C, |λ| < 1 ⇔ Re μ < 0, and the subspaces
/// coincide. M − N is invertible exactly when 1 is not an eigenvalue of the pencil, which
/// a stabilizing solution requires anyway; A may be singular. With G, Q balanced as βG, Q/β
/// (a similarity diag(I, βI) of the pencil), P = β·U₂₁U₁₁⁻¹.
///
/// M − N singular (λ = 1 an eigenvalue of the pencil, to working accuracy) fails this route
/// with [`LqrError::IllConditioned`]; [`solve_dare`] then tries the extended pencil, whose
/// eigenvalues give the reason it reports.
fn cayley_route((a, q, g): (&Dense, &Dense, &Dense)) -> Result<(Subspace, f64), LqrError> {
    let n = a.rows();
    let beta = off_diagonal_balance(g.norm_fro(), q.norm_fro());
    let mut minus = Dense::zeros(2 * n, 2 * n);
    let mut plus = Dense::zeros(2 * n, 2 * n);
    for j in 0..n {
        for i in 0..n {
            let id = if i == j { 1.0 } else { 0.0 };
            let (aij, at) = (a.get(i, j), a.get(j, i));
            let (gb, qb) = (beta * g.get(i, j), q.get(i, j) / beta);
            minus.set(i, j, aij - id);
            minus.set(i, n + j, -gb);
            minus.set(n + i, j, -qb);
            minus.set(n + i, n + j, id - at);
            plus.set(i, j, aij + id);
            plus.set(i, n + j, gb);
            plus.set(n + i, j, -qb);
            plus.set(n + i, n + j, id + at);
        }
    }
    let lu = Lu::new(&minus).ok_or(LqrError::IllConditioned {
        matrix: "m − n",
        reciprocal_condition: 0.0,
        tolerance: MIN_RECIPROCAL_CONDITION,
    })?;
    lu.solve_in_place(&mut plus);
    // An ill-conditioned M − N (badly scaled weights beside a nearly singular A make its 1-norm
    // condition number huge without λ = 1 being near the spectrum) does not refuse by itself:
    // the subspace it gives is refined by Newton steps and must pass the residual and
    // closed-loop checks of `accept` like any other.
    stable_subspace(&mut plus, n, Stability::CayleyOfUnitDisc).map(|s| (s, beta))
}

/// Solves the discrete-time algebraic Riccati equation
///
/// AᵀPA − P − AᵀPB(R + BᵀPB)⁻¹BᵀPA + Q = 0
///
/// for its stabilizing solution P, with the gain K = (R + BᵀPB)⁻¹BᵀPA of u_k = −Kx_k and the
/// eigenvalues of A − BK (all inside the unit circle).
///
/// Method: the Schur method (Laub 1979) on the symplectic matrix
/// Z = `[[A + GA⁻ᵀQ, −GA⁻ᵀ], [−A⁻ᵀQ, A⁻ᵀ]]`, G = BR⁻¹Bᵀ, whose n eigenvalues inside the unit
/// circle span `[I; P]`; the same real Schur decomposition and block-swap reordering as
/// [`crate::solve_care`] (selecting |λ| < 1), and the same power-of-two balancing of the
/// off-diagonal blocks, after the same symplectic balancing of the data and the same
/// power-of-four scaling of (Q, R). Working with A⁻¹ costs accuracy when A is
/// ill-conditioned, and tiny weights cost relative accuracy, so a scale-free residual (see
/// [`crate::dare_residual`]) above 10·n·ε is refined by up to six Newton (Hewer) steps
/// (n ≤ 32), on the scaled data and then, if needed, on the caller's.
///
/// When A is singular or its reciprocal condition number is below 10⁻⁶, Z is not formed:
/// the stable deflating subspace of the symplectic pencil `[[A, 0], [−Q, I]]` − λ`[[I, G], [0, Aᵀ]]`
/// is computed instead from the Cayley transform C = (M − N)⁻¹(M + N) of the pencil, whose
/// eigenvalues μ = (λ + 1)/(λ − 1) have Re μ < 0 exactly when |λ| < 1 (same Schur method,
/// selecting Re μ < 0). That route is not the default because for sampled fast systems
/// (A = e^{A_c·dt} ≈ I) the pencil's eigenvalues crowd around 1, where the transform is
/// ill-conditioned.
///
/// Both routes need R⁻¹. When R is not positive definite relative to its diagonal, or its
/// relative Cholesky pivots spread by more than 10⁸ (so that G would lose half its digits), or
/// when both routes fail their checks, the extended pencil is solved instead (see the module
/// `extended_pencil`): the (2n + m)-order pencil `[[A, 0, B], [−Q, I, 0], [0, 0, R]]` −
/// λ`[[I, 0, 0], [0, Aᵀ, 0], [0, −Bᵀ, 0]]`, compressed to order 2n, balanced by exact powers
/// of two, and brought to an ordered generalized Schur form by faer's QZ iteration and our own
/// reordering, as SLICOT and scipy do. It needs neither R⁻¹ nor A⁻¹: a singular R (even
/// R = 0) is solved as long as R + BᵀPB is nonsingular. Its answer is refined and checked
/// like the others.
///
/// Q and R must be symmetric; either may be indefinite (as MATLAB's `idare` accepts), the
/// checks of the answer decide, and P is then the stabilizing solution but not necessarily
/// positive semidefinite.
///
/// `imaginary_axis_distance` of the result is min ||λ| − 1| over the eigenvalues of the
/// route's matrix or pencil.
///
/// # Errors
/// As [`crate::solve_care`] (but R need not be positive definite), with
/// [`LqrError::EigenvaluesNearUnitCircle`] in place of the imaginary-axis error, and
/// [`LqrError::IllConditioned`] for `r + bᵀpb` when R + BᵀPB is singular. When every route
/// fails, the reason reported is the extended pencil's: its eigenvalues are those of a pencil
/// that holds the data unchanged, so the distance it states is true to the eigenvalues'
/// sensitivity.
///
/// # Example
/// Scalar x_{k+1} = x_k + u_k, Q = R = 1: P² − P − 1 = 0, so P is the golden ratio.
/// ```
/// use faer::mat;
/// let one = mat![[1.0]];
/// let sol = mecanum_lqr::solve_dare(one.as_ref(), one.as_ref(), one.as_ref(), one.as_ref())?;
/// let golden = (1.0 + 5.0_f64.sqrt()) / 2.0;
/// assert!((sol.p[(0, 0)] - golden).abs() < 1e-14);
/// # Ok::<(), mecanum_lqr::LqrError>(())
/// ```
pub fn solve_dare(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
) -> Result<RiccatiSolution, LqrError> {
    let mut v = Validated::empty();
    validate_data_into(&mut v, a, b, q, r)?;
    // R⁻¹ is formed only for an R positive definite relative to its diagonal and not too
    // ill-conditioned for G = BR⁻¹Bᵀ to be accurate; otherwise the extended pencil, which
    // never inverts R, is the only route.
    let standard = factor_r(&mut v).is_ok() && r_is_well_conditioned(&v);
    if let Some(Ok(solution)) = standard.then(|| symplectic_routes(&v)) {
        return Ok(solution);
    }
    // Every answer passes `accept` whichever route gave it; when all fail, the extended
    // pencil's reason is reported: its eigenvalues are computed by the QZ iteration of a
    // pencil that contains the data unchanged (no inverse), so the distance it states is true.
    extended_route(&v)
}

/// Whether R is conditioned well enough for G = BR⁻¹Bᵀ to be formed: the smallest over the
/// largest Cholesky pivot of D⁻¹RD⁻¹ (D² = diag R) is at least [`R_CONDITION_LIMIT`]. A cheap
/// estimate of 1/cond(D⁻¹RD⁻¹), exact for a diagonal R (which scales to I).
fn r_is_well_conditioned(v: &Validated) -> bool {
    v.r_chol.relative_pivot_ratio(&v.r) >= R_CONDITION_LIMIT
}

/// Smallest accepted min_j d_j/r_jj over max_j d_j/r_jj of the Cholesky pivots of R
/// (relative to its diagonal) for the routes that form R⁻¹: about 1/cond(D⁻¹RD⁻¹). Below it
/// G = BR⁻¹Bᵀ loses more than half the digits, and the extended pencil is used instead.
const R_CONDITION_LIMIT: f64 = 1e-8;

/// The routes through the symplectic matrix (or its Cayley-transformed pencil), which need R⁻¹.
fn symplectic_routes(v: &Validated) -> Result<RiccatiSolution, LqrError> {
    let g = gain_matrix(v);

    // Symplectic balancing (an exact power-of-two change of state coordinates) and the
    // power-of-four scaling σ of (Q, R), as in the continuous solver.
    let s = Scaled::new(v, &g);
    let (ab, qb, gb) = (&s.v.a, &s.v.q, &s.g);
    let a_rcond = Lu::new(ab).map(|lu| {
        let rcond = lu.reciprocal_condition(ab.norm_one());
        (rcond, lu)
    });
    let symplectic = || {
        let (_, lu) = a_rcond.as_ref()?;
        Some(
            symplectic_route((ab, qb, gb), lu)
                .and_then(|(subspace, beta)| finish(v, &s, subspace, beta)),
        )
    };
    let cayley = || {
        let (subspace, beta) = cayley_route((ab, qb, gb))?;
        finish(v, &s, subspace, beta)
    };
    // The route whose matrices are better conditioned first; when its answer fails the checks,
    // the other route is tried.
    let well_conditioned_a = a_rcond
        .as_ref()
        .is_some_and(|(rcond, _)| *rcond >= SYMPLECTIC_MIN_RECIPROCAL_CONDITION);
    if well_conditioned_a {
        match symplectic() {
            Some(Ok(solution)) => Ok(solution),
            Some(Err(first)) => cayley().map_err(|_| first),
            None => cayley(),
        }
    } else {
        cayley().or_else(|first| symplectic().map_or(Err(first.clone()), |r| r.map_err(|_| first)))
    }
}

/// The extended pencil (see [`crate::extended_pencil`]): P from its stable deflating subspace,
/// refined and checked on the caller's data; the pencil as it is first, then balanced. The
/// error reported is the first one's.
fn extended_route(v: &Validated) -> Result<RiccatiSolution, LqrError> {
    extended_route_with(v, false).or_else(|first| extended_route_with(v, true).map_err(|_| first))
}

/// [`extended_route`] on the pencil as it is or `balanced`.
fn extended_route_with(v: &Validated, balanced: bool) -> Result<RiccatiSolution, LqrError> {
    let s = Scaled::identity(v);
    let subspace = extended_pencil_subspace(v, balanced)
        .map_err(|e| explain((v, v), Stability::UnitDisc, e))?;
    let mut diagnostics = Diagnostics::of(&subspace, 1.0);
    let mut p = subspace.p;
    let n = v.a.rows();
    let base = refine_target(n, 1.0);
    let amplification =
        |p: &Dense| dare_rounding_amplification(&v.a, &v.b, &v.q, &v.r, p).unwrap_or(f64::NAN);
    let mut residual = dare_residual_dense(&v.a, &v.b, &v.q, &v.r, &p).unwrap_or(f64::INFINITY);
    if residual > base {
        let target = refine_target(n, amplification(&p));
        diagnostics.newton_steps =
            refine_dare(&v.a, &v.b, &v.q, &v.r, &mut p, &mut residual, target);
        diagnostics.amplification = amplification(&p);
    }
    let k = gain(v, &p)?;
    accept((v, &s), Stability::UnitDisc, p, k, residual, diagnostics)
}

/// K = (R + BᵀPB)⁻¹BᵀPA.
///
/// # Errors
/// [`LqrError::IllConditioned`] when R + BᵀPB is singular.
fn gain(v: &Validated, p: &Dense) -> Result<Dense, LqrError> {
    let bt_p = v.b.tr_mul(p);
    let mut rs = v.r.add_scaled(1.0, &bt_p.mul(&v.b));
    rs.symmetrize();
    let mut k = bt_p.mul(&v.a);
    if !solve_symmetric_in_place(&rs, &mut k) {
        return Err(LqrError::IllConditioned {
            matrix: "r + bᵀpb",
            reciprocal_condition: 0.0,
            tolerance: 0.0,
        });
    }
    Ok(k)
}

/// From the stable subspace to the checked solution: P unscaled, Newton refinement, K, and
/// `accept`.
fn finish(
    v: &Validated,
    s: &Scaled,
    subspace: Subspace,
    beta: f64,
) -> Result<RiccatiSolution, LqrError> {
    let (ab, qb) = (&s.v.a, &s.v.q);
    let mut diagnostics = Diagnostics::of(&subspace, beta / s.sigma());
    let mut p = subspace.p;
    p.scale(beta);
    let (bb, rb) = (&s.v.b, &s.v.r);
    let n = ab.rows();
    let base = refine_target(n, 1.0);
    let amplification =
        |a, b, q, r, p: &Dense| dare_rounding_amplification(a, b, q, r, p).unwrap_or(f64::NAN);
    let mut scaled_residual = dare_residual_dense(ab, bb, qb, rb, &p).unwrap_or(f64::INFINITY);
    let mut steps = 0;
    if scaled_residual > base {
        let target = refine_target(n, amplification(ab, bb, qb, rb, &p));
        steps += refine_dare(ab, bb, qb, rb, &mut p, &mut scaled_residual, target);
    }
    s.unscale_solution(&mut p);
    let mut residual = dare_residual_dense(&v.a, &v.b, &v.q, &v.r, &p).unwrap_or(f64::INFINITY);
    if residual > base {
        let target = refine_target(n, amplification(&v.a, &v.b, &v.q, &v.r, &p));
        steps += refine_dare(&v.a, &v.b, &v.q, &v.r, &mut p, &mut residual, target);
        diagnostics.amplification = amplification(&v.a, &v.b, &v.q, &v.r, &p);
    }
    diagnostics.newton_steps = steps;

    let k = gain(v, &p)?;

    accept((v, s), Stability::UnitDisc, p, k, residual, diagnostics)
}
