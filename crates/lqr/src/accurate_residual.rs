//! The continuous equation's residual in double-double arithmetic, for an ill-conditioned R.
//!
//! The solver's residual AᵀP + PA + Q − PGP uses the G = BR⁻¹Bᵀ it solved with. When R is
//! ill-conditioned (relative to its diagonal) G carries an error of up to cond(R)·ε, and the
//! residual measured with the same G does not see it: it can understate the residual of the
//! caller's equation by orders of magnitude. Here the residual matrix is formed from the
//! caller's A, B, Q, R and P (all exact floating-point numbers) in faer's double-double type
//! `fx128` (qd's `Quad`, about 32 digits), with R⁻¹BᵀP from an LU solve in that precision, so
//! that its error stays far below the acceptance bound for any cond(R) < 10¹⁶; it is then
//! rounded.
//!
//! It costs tens of times the plain residual and is computed only when R's Cholesky pivots
//! show an ill-conditioned R ([`NEEDS_ACCURATE_RESIDUAL`]): the common solve does not pay.

use faer::fx128;

use crate::dense::Dense;

/// Below this spread of R's relative Cholesky pivots (min over max of d_j/r_jj, about
/// 1/cond(D⁻¹RD⁻¹)) the continuous solver's residual is recomputed here: above it the error of
/// G, at most about ε/spread relative, stays below 10⁻¹² and cannot move the residual across
/// its bound (10⁵·n·ε).
pub(crate) const NEEDS_ACCURATE_RESIDUAL: f64 = 1e-4;

/// A column-major matrix of double-double numbers (faer's own kernels are for native floats
/// only, so the few products needed here are written out).
struct Extended {
    rows: usize,
    data: Vec<fx128>,
}

impl Extended {
    fn of(d: &Dense) -> Self {
        Self {
            rows: d.rows(),
            data: d.data().iter().map(|&x| fx128::from(x)).collect(),
        }
    }

    fn get(&self, i: usize, j: usize) -> fx128 {
        self.data[i + j * self.rows]
    }
}

fn zero() -> fx128 {
    fx128::from(0.0)
}

/// (Xᵀ or X)·Y for n×n results: `entry(i, j)` sums k of x(i, k)·y(k, j) as the caller maps.
fn square(n: usize, depth: usize, term: impl Fn(usize, usize, usize) -> fx128) -> Vec<fx128> {
    let mut out = vec![zero(); n * n];
    for j in 0..n {
        for i in 0..n {
            let mut s = zero();
            for k in 0..depth {
                s += term(i, j, k);
            }
            out[i + j * n] = s;
        }
    }
    out
}

/// Solves R·X = Y (R m×m, Y m×n, column-major) by Gaussian elimination with partial pivoting
/// in double-double; None when a pivot is zero.
fn solve(r: &Extended, mut y: Vec<fx128>, n: usize) -> Option<Vec<fx128>> {
    let m = r.rows;
    let mut lu = r.data.clone();
    for col in 0..m {
        let pivot = (col..m)
            .max_by(|&i, &k| lu[i + col * m].0.abs().total_cmp(&lu[k + col * m].0.abs()))?;
        if lu[pivot + col * m].0 == 0.0 {
            return None;
        }
        for c in 0..m {
            lu.swap(col + c * m, pivot + c * m);
        }
        for c in 0..n {
            y.swap(col + c * m, pivot + c * m);
        }
        for row in col + 1..m {
            let f = lu[row + col * m] / lu[col + col * m];
            for c in col..m {
                let x = lu[col + c * m];
                lu[row + c * m] -= f * x;
            }
            for c in 0..n {
                let x = y[col + c * m];
                y[row + c * m] -= f * x;
            }
        }
    }
    for c in 0..n {
        for row in (0..m).rev() {
            let mut s = y[row + c * m];
            for k in row + 1..m {
                s -= lu[row + k * m] * y[k + c * m];
            }
            y[row + c * m] = s / lu[row + row * m];
        }
    }
    Some(y)
}

fn fro(values: &[fx128]) -> f64 {
    values.iter().fold(0.0_f64, |s, x| s.hypot(x.0 + x.1))
}

/// The scale-free residual ‖AᵀP + PA + Q − PBR⁻¹BᵀP‖_F / (‖AᵀP‖_F + ‖PA‖_F + ‖Q‖_F +
/// ‖PBR⁻¹BᵀP‖_F) of the caller's data, every term in double-double arithmetic. None when R is
/// singular to that precision or the result is not finite.
pub(crate) fn care_residual_accurate(
    a: &Dense,
    b: &Dense,
    q: &Dense,
    r: &Dense,
    p: &Dense,
) -> Option<f64> {
    let n = a.rows();
    let m = b.cols();
    let (a, b, q, r, p) = (
        Extended::of(a),
        Extended::of(b),
        Extended::of(q),
        Extended::of(r),
        Extended::of(p),
    );
    // Y = BᵀP (m×n), X = R⁻¹Y.
    let mut y = vec![zero(); m * n];
    for j in 0..n {
        for i in 0..m {
            let mut s = zero();
            for k in 0..n {
                s += b.get(k, i) * p.get(k, j);
            }
            y[i + j * m] = s;
        }
    }
    let x = solve(&r, y.clone(), n)?;
    let atp = square(n, n, |i, j, k| a.get(k, i) * p.get(k, j));
    let pa = square(n, n, |i, j, k| p.get(i, k) * a.get(k, j));
    let pgp = square(n, m, |i, j, k| y[k + i * m] * x[k + j * m]);
    let res: Vec<fx128> = (0..n * n)
        .map(|k| atp[k] + pa[k] + q.data[k] - pgp[k])
        .collect();
    let numerator = fro(&res);
    let denominator = fro(&atp) + fro(&pa) + fro(&q.data) + fro(&pgp);
    let relative = if numerator == 0.0 {
        0.0
    } else {
        numerator / denominator
    };
    relative.is_finite().then_some(relative)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense(rows: usize, cols: usize, f: impl Fn(usize, usize) -> f64) -> Dense {
        let mut m = Dense::zeros(rows, cols);
        for j in 0..cols {
            for i in 0..rows {
                m.set(i, j, f(i, j));
            }
        }
        m
    }

    /// Where the plain residual is accurate (R = 1, a perturbed solution with residual about
    /// 10⁻⁸) the two agree.
    #[test]
    fn agrees_with_the_plain_residual_when_both_are_accurate() {
        let a = dense(2, 2, |i, j| [[0.0, 1.0], [0.0, 0.0]][i][j]);
        let b = dense(2, 1, |i, _| [0.0, 1.0][i]);
        let q = dense(2, 2, |i, j| if i == j { 1.0 } else { 0.0 });
        let r = dense(1, 1, |_, _| 1.0);
        let s3 = 3.0_f64.sqrt();
        let p = dense(2, 2, |i, j| [[s3 * (1.0 + 1e-8), 1.0], [1.0, s3]][i][j]);
        let g = b.mul(&b.transpose());
        let plain = crate::solution::care_residual_dense(&a, &g, &q, &p);
        let accurate = care_residual_accurate(&a, &b, &q, &r, &p).expect("nonsingular");
        assert!(
            (accurate / plain - 1.0).abs() < 1e-6,
            "{accurate:e} vs {plain:e}"
        );
    }

    /// The exact residual of the exact solution's rounding is a few ε; the accurate residual
    /// of the double-precision P = √3-based solution of the double integrator sees that level
    /// (not 0, not 10⁻⁸).
    #[test]
    fn sees_the_rounding_level_of_an_exact_answer() {
        let a = dense(2, 2, |i, j| [[0.0, 1.0], [0.0, 0.0]][i][j]);
        let b = dense(2, 1, |i, _| [0.0, 1.0][i]);
        let q = dense(2, 2, |i, j| if i == j { 1.0 } else { 0.0 });
        let r = dense(1, 1, |_, _| 1.0);
        let s3 = 3.0_f64.sqrt();
        let p = dense(2, 2, |i, j| [[s3, 1.0], [1.0, s3]][i][j]);
        let accurate = care_residual_accurate(&a, &b, &q, &r, &p).expect("nonsingular");
        assert!(accurate > 0.0 && accurate < 1e-15, "{accurate:e}");
    }
}
