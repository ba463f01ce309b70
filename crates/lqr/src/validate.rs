//! Input validation shared by the solvers: shapes, finiteness, symmetry, and the definiteness
//! of R where the route needs R⁻¹.

use faer::{MatRef, Side};

use crate::LqrError;
use crate::dense::{Cholesky, Dense, with_size};
use crate::tolerance::{INPUT_SYMMETRY, PD_FACTOR};

/// The validated data of a Riccati equation, copied into the solver's own storage.
#[derive(Debug)]
pub(crate) struct Validated {
    pub(crate) a: Dense,
    pub(crate) b: Dense,
    /// Q replaced by its symmetric part.
    pub(crate) q: Dense,
    /// R replaced by its symmetric part.
    pub(crate) r: Dense,
    /// Cholesky factor of R, filled by [`factor_r`] (every route but the discrete solver's
    /// extended pencil, which never reads it, needs R positive definite).
    pub(crate) r_chol: Cholesky,
}

/// Checks that `m` is `rows × cols` (any of them may be `None`: not yet known) and nonempty.
pub(crate) fn check_shape(
    m: MatRef<'_, f64>,
    name: &'static str,
    rows: usize,
    cols: usize,
) -> Result<(), LqrError> {
    if (m.nrows(), m.ncols()) != (rows, cols) {
        return Err(LqrError::ShapeMismatch {
            matrix: name,
            expected: (rows, cols),
            found: (m.nrows(), m.ncols()),
        });
    }
    Ok(())
}

/// Checks that `m` has at least one row and one column.
pub(crate) fn check_nonempty(m: MatRef<'_, f64>, name: &'static str) -> Result<(), LqrError> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return Err(LqrError::Empty {
            matrix: name,
            found: (m.nrows(), m.ncols()),
        });
    }
    Ok(())
}

/// Checks that every entry is finite.
pub(crate) fn check_finite(m: MatRef<'_, f64>, name: &'static str) -> Result<(), LqrError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let value = m[(i, j)];
            if !value.is_finite() {
                return Err(LqrError::NonFinite {
                    matrix: name,
                    row: i,
                    col: j,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// [`check_finite`] on a copy in the solver's storage: the same first non-finite entry in
/// column-major order, the same error.
fn check_finite_copy(d: &Dense, name: &'static str) -> Result<(), LqrError> {
    // x·0 is ±0 for finite x and NaN for ±∞ and NaN, so the sum is 0 exactly when every
    // entry is finite: one multiply-add per entry, the search only on the error path.
    if d.data().iter().fold(0.0, |s, x| s + x * 0.0) == 0.0 {
        return Ok(());
    }
    match d.data().iter().position(|x| !x.is_finite()) {
        Some(index) => Err(LqrError::NonFinite {
            matrix: name,
            row: index % d.rows(),
            col: index / d.rows(),
            value: d.data()[index],
        }),
        None => Ok(()),
    }
}

/// Checks the symmetry of `d` with a tolerance relative to its largest entry and replaces it
/// by its symmetric part, in one pass: each pair is compared and averaged as it is read (on
/// refusal the averaged copy is simply dropped).
fn symmetrize_checked(d: &mut Dense, name: &'static str) -> Result<(), LqrError> {
    let tolerance = INPUT_SYMMETRY * d.norm_max();
    let (mut worst, mut at) = (0.0_f64, (0, 0));
    with_size!(d.rows(), |n| {
        let data = d.data_mut();
        for j in 0..n {
            for i in 0..j {
                let (x, y) = (data[i + j * n], data[j + i * n]);
                let diff = (x - y).abs();
                if diff > worst {
                    worst = diff;
                    at = (i, j);
                }
                let m = 0.5 * (x + y);
                data[i + j * n] = m;
                data[j + i * n] = m;
            }
        }
    });
    if worst > tolerance {
        return Err(LqrError::NotSymmetric {
            matrix: name,
            row: at.0,
            col: at.1,
            difference: worst,
            tolerance,
        });
    }
    Ok(())
}

/// The smallest eigenvalue of a symmetric matrix scaled to a unit diagonal, D⁻¹MD⁻¹ with
/// D = diag(√|m_ii|) (1 where m_ii = 0), for the refusal of a matrix that is not positive
/// definite. By Sylvester's law of inertia its sign is that of M's smallest eigenvalue, and
/// unlike M's it does not depend on the units of the inputs: diag(1, 10¹⁶) scales to I.
/// Accurate to a few m·ε·‖D⁻¹MD⁻¹‖₂ (backward-stable symmetric eigenvalues).
pub(crate) fn min_scaled_eigenvalue(d: &Dense) -> f64 {
    let m = d.rows();
    let scale: Vec<f64> = (0..m)
        .map(|i| {
            let x = d.get(i, i).abs().sqrt();
            if x > 0.0 { x } else { 1.0 }
        })
        .collect();
    let mut s = Dense::zeros(m, m);
    for j in 0..m {
        for i in 0..m {
            s.set(i, j, d.get(i, j) / scale[i] / scale[j]);
        }
    }
    s.to_faer()
        .self_adjoint_eigenvalues(Side::Lower)
        .ok()
        .and_then(|v| v.first().copied())
        .unwrap_or(f64::NAN)
}

/// The tolerance of [`factor_r`] for an m×m R: `PD_FACTOR · m · ε`, relative to the diagonal.
pub(crate) fn r_pivot_tolerance(m: usize) -> f64 {
    PD_FACTOR * m as f64 * f64::EPSILON
}

impl Validated {
    /// Empty storage for [`validate_into`].
    pub(crate) fn empty() -> Self {
        Self {
            a: Dense::zeros(0, 0),
            b: Dense::zeros(0, 0),
            q: Dense::zeros(0, 0),
            r: Dense::zeros(0, 0),
            r_chol: Cholesky::empty(),
        }
    }
}

/// Validates A (n×n), B (n×m), Q (n×n, symmetric), R (m×m, symmetric positive definite).
pub(crate) fn validate(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
) -> Result<Validated, LqrError> {
    let mut v = Validated::empty();
    validate_into(&mut v, a, b, q, r)?;
    Ok(v)
}

/// [`validate`] into the caller's storage `v` (allocations reused).
pub(crate) fn validate_into(
    v: &mut Validated,
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
) -> Result<(), LqrError> {
    validate_data_into(v, a, b, q, r)?;
    factor_r(v)
}

/// Shapes, finiteness and the symmetry of Q and R, into `v` (Q and R replaced by their
/// symmetric parts); `v.r_chol` is left as it was. Q may be indefinite: a stabilizing
/// solution can exist all the same (as MATLAB's `icare`/`idare` accept), and the checks of the
/// answer decide.
pub(crate) fn validate_data_into(
    v: &mut Validated,
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
) -> Result<(), LqrError> {
    check_nonempty(a, "a")?;
    let n = a.nrows();
    check_shape(a, "a", n, n)?;
    check_nonempty(b, "b")?;
    let m = b.ncols();
    check_shape(b, "b", n, m)?;
    check_shape(q, "q", n, n)?;
    check_shape(r, "r", m, m)?;
    // Copied once, then checked on the copies in the order of the checks on the inputs.
    v.a.copy_from_faer(a);
    v.b.copy_from_faer(b);
    v.q.copy_from_faer(q);
    v.r.copy_from_faer(r);
    check_finite_copy(&v.a, "a")?;
    check_finite_copy(&v.b, "b")?;
    check_finite_copy(&v.q, "q")?;
    check_finite_copy(&v.r, "r")?;
    symmetrize_checked(&mut v.q, "q")?;
    symmetrize_checked(&mut v.r, "r")?;
    Ok(())
}

/// The Cholesky factor of R into `v.r_chol`, refusing an R that is not numerically positive
/// definite relative to its own diagonal: every pivot d_j (the Schur complement left for
/// r_jj) must exceed [`r_pivot_tolerance`]·r_jj. Cholesky's pivots scale with the diagonal, so
/// this is the test on D⁻¹RD⁻¹ (unit diagonal): an R of entries 1 and 10¹⁶ is as definite as
/// I, and only a direction in which R is singular to working accuracy is refused.
///
/// # Errors
/// [`LqrError::NotPositiveDefinite`] with the smallest eigenvalue of D⁻¹RD⁻¹ (see
/// [`min_scaled_eigenvalue`]). A failed pivot d_j ≤ tol·r_jj bounds that eigenvalue by tol
/// (d_j/r_jj is a pivot of the scaled matrix, and no pivot is below its smallest
/// eigenvalue), so the reported value is at most the tolerance, up to its own accuracy of a
/// few m·ε.
pub(crate) fn factor_r(v: &mut Validated) -> Result<(), LqrError> {
    let m = v.r.rows();
    let tolerance = r_pivot_tolerance(m);
    if !v.r_chol.factor_relative(&v.r, tolerance) {
        return Err(LqrError::NotPositiveDefinite {
            matrix: "r",
            min_eigenvalue: min_scaled_eigenvalue(&v.r),
            tolerance,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    /// The check on the copy names the same first non-finite entry, with the same value, as
    /// the check on the input (the fast sum of x·0 only decides whether to search).
    #[test]
    fn the_check_on_the_copy_finds_the_same_entry() {
        let values = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1.0,
            -0.0,
            f64::MAX,
        ];
        for n in 1..=5 {
            for first in 0..n * n {
                for (k, &bad) in values.iter().enumerate() {
                    let m = Mat::<f64>::from_fn(n, n, |i, j| {
                        let index = i + j * n;
                        if index == first || (index > first && index % 3 == k % 3) {
                            bad
                        } else {
                            0.5 + index as f64
                        }
                    });
                    let mut d = Dense::zeros(0, 0);
                    d.copy_from_faer(m.as_ref());
                    let (on_input, on_copy) =
                        (check_finite(m.as_ref(), "q"), check_finite_copy(&d, "q"));
                    assert_eq!(format!("{on_input:?}"), format!("{on_copy:?}"));
                    assert_eq!(on_copy.is_err(), !bad.is_finite());
                }
            }
        }
    }
}
