//! Newton refinement of a computed Riccati solution (Kleinman's iteration for the continuous
//! equation, Hewer's for the discrete one), used when the Schur method's residual is above the
//! level a backward-stable method reaches on a well-conditioned problem.
//!
//! One Newton step solves a Lyapunov (continuous) or Stein (discrete) equation in the closed
//! loop A_cl. At the sizes of this crate the n²×n² Kronecker form, factored by LU with partial
//! pivoting (faer's, which is fast enough for n = 30: 900 unknowns, about 10⁸ flops), is the
//! simplest reliable way; its cost grows as n⁶, so refinement is skipped above
//! [`MAX_REFINE_N`].
//!
//! Refinement is what gives tiny or badly balanced weights their relative accuracy: the Schur
//! method is backward stable in the norm of the 2n×2n matrix, so a P much smaller than that
//! norm (Q tiny against A and BR⁻¹Bᵀ) comes out with an absolute, not a relative, error — for
//! a scalar q = 10⁻⁴⁰ even P = 0. The scale-free residual (see [`crate::care_residual`])
//! exposes it, and a Newton step, a linear solve whose right-hand side is the residual, is
//! exact to relative accuracy however small P is.

use faer::Mat;
use faer::linalg::solvers::Solve;

use crate::dense::Dense;
use crate::solution::{care_residual_matrix, dare_residual_matrix};

/// Largest state dimension for which refinement is attempted (n² = 1024 unknowns; a step
/// takes about 10 ms at n = 30, microseconds at n = 4).
pub(crate) const MAX_REFINE_N: usize = 32;
/// Refinement starts when the scale-free relative residual exceeds this multiple of n·ε:
/// a backward-stable answer of a well-conditioned problem is a small multiple of n·ε, so
/// above 10·n·ε a Newton step has digits to win.
pub(crate) const REFINE_ABOVE: f64 = 10.0;
/// At most this many Newton steps (quadratic convergence takes a relative error of 1, P = 0
/// for a tiny Q, to ε in six); each must at least halve the residual to be kept.
const MAX_STEPS: usize = 6;

/// The residual below which refinement stops: [`REFINE_ABOVE`]·n·ε, times the measured
/// rounding amplification γ of the problem (see `tolerance::residual_bound_measured`), since
/// no P in floating point gets below γ·ε.
pub(crate) fn refine_target(n: usize, amplification: f64) -> f64 {
    let gamma = if amplification.is_nan() {
        1.0
    } else {
        amplification.clamp(1.0, crate::tolerance::MAX_AMPLIFICATION)
    };
    REFINE_ABOVE * n as f64 * f64::EPSILON * gamma
}

fn wants_refinement(n: usize, residual: f64, target: f64) -> bool {
    n <= MAX_REFINE_N && residual > target
}

/// Solves the Kronecker system M vec X = −vec R for X (n×n), symmetrized. `entry(i, j, k, l)`
/// is the coefficient of X_kl in equation (i, j). None when the solution is not finite
/// (M singular).
fn kronecker_solve(
    n: usize,
    rhs: &Dense,
    entry: impl Fn(usize, usize, usize, usize) -> f64,
) -> Option<Dense> {
    let size = n * n;
    let m = Mat::<f64>::from_fn(size, size, |row, col| {
        entry(row % n, row / n, col % n, col / n)
    });
    let v = Mat::<f64>::from_fn(size, 1, |row, _| -rhs.get(row % n, row / n));
    let v = m.partial_piv_lu().solve(&v);
    let mut x = Dense::zeros(n, n);
    for j in 0..n {
        for i in 0..n {
            let value = v[(i + j * n, 0)];
            if !value.is_finite() {
                return None;
            }
            x.set(i, j, value);
        }
    }
    x.symmetrize();
    Some(x)
}

/// Kleinman–Newton refinement of P for AᵀP + PA + Q − PGP = 0: (A − GP)ᵀX + X(A − GP) = −Res.
/// Updates `p` and `residual` in place while the residual is above `target`; returns the
/// number of accepted steps.
pub(crate) fn refine_care(
    a: &Dense,
    g: &Dense,
    q: &Dense,
    p: &mut Dense,
    residual: &mut f64,
    target: f64,
) -> usize {
    let n = a.rows();
    let mut steps = 0;
    for _ in 0..MAX_STEPS {
        if !wants_refinement(n, *residual, target) {
            break;
        }
        let acl = a.add_scaled(-1.0, &g.mul(p));
        let (res, _) = care_residual_matrix(a, g, q, p);
        let delta = kronecker_solve(n, &res, |i, j, k, l| {
            // (A_clᵀX)_ij = Σ_k A_cl[k,i] X_kj ; (X A_cl)_ij = Σ_l X_il A_cl[l,j]
            let mut c = 0.0;
            if l == j {
                c += acl.get(k, i);
            }
            if k == i {
                c += acl.get(l, j);
            }
            c
        });
        let Some(delta) = delta else { break };
        let candidate = p.add_scaled(1.0, &delta);
        let (_, r_new) = care_residual_matrix(a, g, q, &candidate);
        if !(r_new <= 0.5 * *residual) {
            break;
        }
        *p = candidate;
        *residual = r_new;
        steps += 1;
    }
    steps
}

/// Hewer–Newton refinement of P for the discrete equation: A_clᵀXA_cl − X = −Res,
/// A_cl = A − BK(P). Updates `p` and `residual`; returns the number of accepted steps.
pub(crate) fn refine_dare(
    a: &Dense,
    b: &Dense,
    q: &Dense,
    r: &Dense,
    p: &mut Dense,
    residual: &mut f64,
    target: f64,
) -> usize {
    let n = a.rows();
    let mut steps = 0;
    for _ in 0..MAX_STEPS {
        if !wants_refinement(n, *residual, target) {
            break;
        }
        let Some((res, _, k)) = dare_residual_matrix(a, b, q, r, p) else {
            break;
        };
        let acl = a.add_scaled(-1.0, &b.mul(&k));
        let delta = kronecker_solve(n, &res, |i, j, k, l| {
            // (A_clᵀXA_cl)_ij = Σ_kl A_cl[k,i] X_kl A_cl[l,j]
            let c = acl.get(k, i) * acl.get(l, j);
            if i == k && j == l { c - 1.0 } else { c }
        });
        let Some(delta) = delta else { break };
        let candidate = p.add_scaled(1.0, &delta);
        let Some((_, r_new, _)) = dare_residual_matrix(a, b, q, r, &candidate) else {
            break;
        };
        if !(r_new <= 0.5 * *residual) {
            break;
        }
        *p = candidate;
        *residual = r_new;
        steps += 1;
    }
    steps
}
