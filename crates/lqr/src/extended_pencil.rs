//! The discrete-time equation through the extended symplectic pencil, which needs neither
//! R⁻¹ nor A⁻¹: the route for a singular or ill-conditioned R (and the fallback when the
//! symplectic-matrix routes fail), as in SLICOT's SB02OD and scipy's `solve_discrete_are`.
//!
//! The (2n + m)-order pencil
//!
//! ```text
//!     [  A  0  B ]       [ I   0  0 ]
//! H = [ −Q  I  0 ],  J = [ 0  Aᵀ  0 ]
//!     [  0  0  R ]       [ 0 −Bᵀ  0 ]
//! ```
//!
//! has, besides m infinite eigenvalues, those of the symplectic pencil: its stable deflating
//! subspace of dimension n is spanned by `[I; P; −K]` for the stabilizing solution P whenever
//! R + BᵀPB is nonsingular, whatever R itself is. The m input columns are compressed away by
//! an orthogonal transformation (the complement of the range of `[B; 0; R]`), which leaves a
//! 2n-order pencil with the same finite spectrum; its ordered generalized Schur form
//! ([`crate::qz`]) gives the subspace, and P = U₂₁U₁₁⁻¹.
//!
//! The pencil is solved as it is first. If that fails, it is balanced by an exact power-of-two
//! diagonal similarity that keeps its structure and solved again (balancing first was measured
//! to be worse: on 8 of the 160 discrete problems of the random campaign, with weights over
//! sixteen decades and n from 17 to 29, faer's QZ iteration then returned forms that do not
//! reproduce the balanced pencil): Parlett–Reinsch balancing of |H| + |J| (as scipy's `balanced=True`), with
//! the state and costate factors tied together as diag(E, E⁻¹) so that the balanced pencil is
//! that of the state coordinates x = E·x_b; then P = E⁻¹P_bE⁻¹ exactly.

use faer::Mat;
use faer::linalg::solvers::Solve;
use num_complex::Complex64;

use crate::LqrError;
use crate::balance::{balance_sweeps, power_of_two, times_power_of_two};
use crate::dense::Dense;
use crate::qz::ordered_schur;
use crate::subspace::Subspace;
use crate::tolerance::{MIN_RECIPROCAL_CONDITION, boundary_tolerance};
use crate::validate::Validated;

/// Largest |t| of a state balancing factor 2^t (as in [`crate::balance`]).
const MAX_EXPONENT: i32 = 510;

/// P (in the caller's coordinates) from the stable deflating subspace of the extended pencil,
/// `balanced` or as it is, with the same diagnostics as the other routes.
///
/// # Errors
/// [`LqrError::EigenvaluesNearUnitCircle`] when a finite eigenvalue is within
/// [`boundary_tolerance`] of the unit circle (the distance given is that computed
/// eigenvalue's), [`LqrError::WrongStableCount`] when not n of them lie inside;
/// [`LqrError::IllConditioned`] for an exactly singular U₁₁; the errors of the QZ step.
pub(crate) fn extended_pencil_subspace(
    v: &Validated,
    balanced: bool,
) -> Result<Subspace, LqrError> {
    let n = v.a.rows();
    let m = v.b.cols();
    let size = 2 * n + m;
    let mut h = Dense::zeros(size, size);
    let mut j = Dense::zeros(size, size);
    for c in 0..n {
        for r in 0..n {
            h.set(r, c, v.a.get(r, c));
            h.set(n + r, c, -v.q.get(r, c));
            j.set(n + r, n + c, v.a.get(c, r));
        }
        h.set(n + c, n + c, 1.0);
        j.set(c, c, 1.0);
        for k in 0..m {
            h.set(c, 2 * n + k, v.b.get(c, k));
            j.set(2 * n + k, n + c, -v.b.get(c, k));
        }
    }
    for c in 0..m {
        for r in 0..m {
            h.set(2 * n + r, 2 * n + c, v.r.get(r, c));
        }
    }
    let e = if balanced {
        balance(&mut h, &mut j, n)
    } else {
        vec![1.0; n]
    };

    // The orthogonal complement of the range of the last m columns [B; 0; R] of H: the last
    // 2n columns of the full Q of their QR factorization.
    let w = Mat::<f64>::from_fn(size, m, |r, c| h.get(r, 2 * n + c));
    let q = w.qr().compute_Q();
    let mut mm = Dense::zeros(2 * n, 2 * n);
    let mut nn = Dense::zeros(2 * n, 2 * n);
    for c in 0..2 * n {
        for r in 0..2 * n {
            let (mut x, mut y) = (0.0, 0.0);
            for k in 0..size {
                let qk = q[(k, m + r)];
                x += qk * h.get(k, c);
                y += qk * j.get(k, c);
            }
            mm.set(r, c, x);
            nn.set(r, c, y);
        }
    }

    let inside = |s: Complex64, t: Complex64| s.norm() < t.norm();
    let schur = ordered_schur(&mm, &nn, inside)?;
    let boundary_distance = schur
        .eigenvalues
        .iter()
        .filter(|(_, t)| t.norm() > 0.0)
        .map(|&(s, t)| (s.norm() / t.norm() - 1.0).abs())
        .fold(f64::INFINITY, f64::min);
    // As on the other routes, an eigenvalue this close to the circle cannot be classified
    // from a backward-stable computation: the answer could not be trusted to be stabilizing.
    let tolerance = boundary_tolerance(n);
    if !(boundary_distance >= tolerance) {
        return Err(LqrError::EigenvaluesNearUnitCircle {
            distance: boundary_distance,
            tolerance,
        });
    }
    if schur.selected != n {
        return Err(LqrError::WrongStableCount {
            stable: schur.selected,
            expected: n,
        });
    }

    // P U₁₁ = U₂₁ ⇔ U₁₁ᵀ Pᵀ = U₂₁ᵀ, in complex arithmetic; the subspace of a real pencil's
    // eigenvalues inside the circle is real, so P is real to round-off.
    let z = &schur.z;
    let u11t = Mat::<Complex64>::from_fn(n, n, |r, c| z[(c, r)]);
    let u21t = Mat::<Complex64>::from_fn(n, n, |r, c| z[(n + c, r)]);
    let lu = u11t.partial_piv_lu();
    let inverse = lu.solve(Mat::<Complex64>::identity(n, n));
    let norm_one = |x: &Mat<Complex64>| {
        (0..x.ncols())
            .map(|c| (0..x.nrows()).map(|r| x[(r, c)].norm()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    let rcond = 1.0 / (norm_one(&u11t) * norm_one(&inverse));
    let u11_reciprocal_condition = if rcond.is_finite() { rcond } else { 0.0 };
    if !(u11_reciprocal_condition > 0.0) {
        return Err(LqrError::IllConditioned {
            matrix: "u11",
            reciprocal_condition: u11_reciprocal_condition,
            tolerance: MIN_RECIPROCAL_CONDITION,
        });
    }
    let pt = lu.solve(&u21t);
    let mut p = Dense::zeros(n, n);
    for c in 0..n {
        for r in 0..n {
            // Pᵀ(c, r) = P(r, c); P_b → P = E⁻¹·P_b·E⁻¹ (exact powers of two).
            let value = pt[(c, r)].re / e[r] / e[c];
            p.set(r, c, value);
        }
    }
    if !p.data().iter().all(|x| x.is_finite()) {
        return Err(LqrError::IllConditioned {
            matrix: "u11",
            reciprocal_condition: 0.0,
            tolerance: MIN_RECIPROCAL_CONDITION,
        });
    }
    let asymmetry = p.relative_asymmetry();
    p.symmetrize();
    Ok(Subspace {
        p,
        u11_reciprocal_condition,
        sweeps: 0,
        boundary_distance,
        asymmetry,
    })
}

/// Balances the extended pencil (H, J) in place by D⁻¹(·)D with D = diag(E, E⁻¹, F), powers
/// of two, and returns the state factors e (E = diag(e)). P_b of the balanced pencil is
/// E·P·E, so P = E⁻¹P_bE⁻¹.
fn balance(h: &mut Dense, j: &mut Dense, n: usize) -> Vec<f64> {
    let size = h.rows();
    let mut m = Dense::zeros(size, size);
    for c in 0..size {
        for r in 0..size {
            if r != c {
                m.set(r, c, h.get(r, c).abs() + j.get(r, c).abs());
            }
        }
    }
    let mut log_d = vec![0_i32; size];
    balance_sweeps(size, m.data_mut(), &mut log_d);
    // The state factor e_i and the costate factor 1/e_i: the geometric mean of what the two
    // rows asked for. The input factors are free.
    let t: Vec<i32> = (0..n)
        .map(|i| {
            let half = f64::from(log_d[i] - log_d[n + i]) / 2.0;
            half.round()
                .clamp(f64::from(-MAX_EXPONENT), f64::from(MAX_EXPONENT)) as i32
        })
        .collect();
    let exponent = |i: usize| -> i32 {
        if i < n {
            t[i]
        } else if i < 2 * n {
            -t[i - n]
        } else {
            log_d[i].clamp(-2 * MAX_EXPONENT, 2 * MAX_EXPONENT)
        }
    };
    for c in 0..size {
        for r in 0..size {
            // (D⁻¹XD)_rc = x_rc·d_c/d_r, as two exact power-of-two factors.
            let (er, ec) = (exponent(r), exponent(c));
            for x in [&mut *h, &mut *j] {
                let value = x.get(r, c);
                if value != 0.0 {
                    x.set(r, c, times_power_of_two(value, ec - er));
                }
            }
        }
    }
    // H v = λJv ⇔ (D⁻¹HD)(D⁻¹v) = λ(D⁻¹JD)(D⁻¹v): the state part of the subspace becomes
    // E⁻¹U₁ and the costate part E·U₂, so P_b = E·P·E.
    t.iter().map(|&k| power_of_two(k)).collect()
}
