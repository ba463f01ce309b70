//! The kernels of `dense` against the plain row-by-row loops they replaced, bit for bit.
//!
//! The kernels iterate by columns and are compiled a second time for n = 4; both claims that
//! make this free (the same operations in the same order, and no dependence on which copy
//! ran) are checked here on random matrices of sizes 1 to 6, with exact zeros (which the
//! product skips) and entries of very different sizes (so that any change of order would
//! round differently and show).

use super::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random(rng: &mut ChaCha8Rng, rows: usize, cols: usize) -> Dense {
    let mut d = Dense::zeros(rows, cols);
    for x in d.data_mut() {
        *x = match rng.random_range(0..8) {
            0 => 0.0,
            1 => -0.0,
            _ => rng.random_range(-1.0..1.0) * 10f64.powi(rng.random_range(-8..8)),
        };
    }
    d
}

/// Diagonally dominant enough to factor, with the pivoting still exercised.
fn random_square_invertible(rng: &mut ChaCha8Rng, n: usize) -> Dense {
    let mut d = random(rng, n, n);
    for i in 0..n {
        d.set(i, i, d.get(i, i) + rng.random_range(0.5..2.0));
    }
    d
}

fn bits(d: &Dense) -> Vec<u64> {
    d.data().iter().map(|x| x.to_bits()).collect()
}

fn mul_reference(a: &Dense, b: &Dense) -> Dense {
    let mut out = Dense::zeros(a.rows(), b.cols());
    for j in 0..b.cols() {
        for k in 0..a.cols() {
            let x = b.get(k, j);
            if x == 0.0 {
                continue;
            }
            for i in 0..a.rows() {
                out.set(i, j, out.get(i, j) + a.get(i, k) * x);
            }
        }
    }
    out
}

fn tr_mul_reference(a: &Dense, b: &Dense) -> Dense {
    let mut out = Dense::zeros(a.cols(), b.cols());
    for j in 0..b.cols() {
        for i in 0..a.cols() {
            let s: f64 = (0..a.rows()).map(|k| a.get(k, i) * b.get(k, j)).sum();
            out.set(i, j, s);
        }
    }
    out
}

/// The former LU factorization: row swaps and updates entry by entry.
fn lu_factor_reference(a: &Dense) -> Option<(Dense, Vec<usize>)> {
    let n = a.rows();
    let mut lu = a.clone();
    let mut perm: Vec<usize> = (0..n).collect();
    for k in 0..n {
        let mut p = k;
        let mut best = lu.get(k, k).abs();
        for i in k + 1..n {
            if lu.get(i, k).abs() > best {
                best = lu.get(i, k).abs();
                p = i;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return None;
        }
        if p != k {
            perm.swap(p, k);
            for j in 0..n {
                let t = lu.get(k, j);
                lu.set(k, j, lu.get(p, j));
                lu.set(p, j, t);
            }
        }
        let pivot = lu.get(k, k);
        for i in k + 1..n {
            lu.set(i, k, lu.get(i, k) / pivot);
        }
        for j in k + 1..n {
            let u = lu.get(k, j);
            if u == 0.0 {
                continue;
            }
            for i in k + 1..n {
                lu.set(i, j, lu.get(i, j) - lu.get(i, k) * u);
            }
        }
    }
    Some((lu, perm))
}

/// The former LU solve: both substitutions row by row.
fn lu_solve_reference(lu: &Dense, perm: &[usize], b: &mut Dense) {
    let n = lu.rows();
    for c in 0..b.cols() {
        let mut y: Vec<f64> = perm.iter().map(|&p| b.get(p, c)).collect();
        for i in 0..n {
            let mut s = y[i];
            for k in 0..i {
                s -= lu.get(i, k) * y[k];
            }
            y[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = y[i];
            for k in i + 1..n {
                s -= lu.get(i, k) * y[k];
            }
            y[i] = s / lu.get(i, i);
        }
        for i in 0..n {
            b.set(i, c, y[i]);
        }
    }
}

/// The former Cholesky factorization (of a positive definite `a`).
fn cholesky_factor_reference(a: &Dense) -> Dense {
    let n = a.rows();
    let mut l = Dense::zeros(n, n);
    for j in 0..n {
        let mut d = a.get(j, j);
        for k in 0..j {
            d -= l.get(j, k) * l.get(j, k);
        }
        let d = d.sqrt();
        l.set(j, j, d);
        for i in j + 1..n {
            let mut s = a.get(i, j);
            for k in 0..j {
                s -= l.get(i, k) * l.get(j, k);
            }
            l.set(i, j, s / d);
        }
    }
    l
}

/// The former Cholesky solves L·X = B and Lᵀ·X = B, row by row.
fn cholesky_solve_reference(l: &Dense, b: &mut Dense, transposed: bool) {
    let n = l.rows();
    for c in 0..b.cols() {
        let rows: Vec<usize> = if transposed {
            (0..n).rev().collect()
        } else {
            (0..n).collect()
        };
        for i in rows {
            let mut s = b.get(i, c);
            let others: Vec<usize> = if transposed {
                (i + 1..n).collect()
            } else {
                (0..i).collect()
            };
            for k in others {
                let l_ik = if transposed { l.get(k, i) } else { l.get(i, k) };
                s -= l_ik * b.get(k, c);
            }
            b.set(i, c, s / l.get(i, i));
        }
    }
}

#[test]
fn products_equal_the_row_by_row_loops_bit_for_bit() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let (mut out, mut out_t) = (Dense::zeros(0, 0), Dense::zeros(0, 0));
    for case in 0..600 {
        let (rows, inner, cols) = (1 + case % 6, 1 + (case / 6) % 6, 1 + (case / 36) % 5);
        let a = random(&mut rng, rows, inner);
        let b = random(&mut rng, inner, cols);
        a.mul_into(&b, &mut out);
        assert_eq!(bits(&out), bits(&mul_reference(&a, &b)), "case {case}");
        let c = random(&mut rng, rows, cols);
        a.tr_mul_into(&c, &mut out_t);
        assert_eq!(bits(&out_t), bits(&tr_mul_reference(&a, &c)), "case {case}");
        let mut t = Dense::zeros(0, 0);
        a.transpose_into(&mut t);
        let mut t_reference = Dense::zeros(inner, rows);
        for j in 0..inner {
            for i in 0..rows {
                t_reference.set(j, i, a.get(i, j));
            }
        }
        assert_eq!(bits(&t), bits(&t_reference), "case {case}");
    }
}

#[test]
fn lu_and_cholesky_equal_the_row_by_row_loops_bit_for_bit() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut lu = Lu::empty();
    let mut tmp = Vec::new();
    for case in 0..400 {
        let n = 1 + case % 6;
        let a = random_square_invertible(&mut rng, n);
        let (lu_reference, perm) = lu_factor_reference(&a).expect("invertible");
        assert!(lu.factor(&a));
        assert_eq!(bits(&lu.lu), bits(&lu_reference), "case {case}");
        assert_eq!(lu.perm, perm, "case {case}");
        let b = random(&mut rng, n, 1 + case % 5);
        let (mut x, mut x_reference) = (b.clone(), b.clone());
        lu.solve_in_place_with(&mut x, &mut tmp);
        lu_solve_reference(&lu_reference, &perm, &mut x_reference);
        assert_eq!(bits(&x), bits(&x_reference), "case {case}");

        // XᵀX + I, X with entries in (−1, 1), is positive definite (eigenvalues ≥ 1).
        let x = Dense::from_faer(
            faer::Mat::<f64>::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0)).as_ref(),
        );
        let mut spd = x.tr_mul(&x).add_scaled(1.0, &Dense::identity(n));
        spd.symmetrize();
        let chol = Cholesky::new(&spd, 0.0).expect("positive definite");
        assert_eq!(bits(&chol.l), bits(&cholesky_factor_reference(&spd)));
        for transposed in [false, true] {
            let (mut x, mut x_reference) = (b.clone(), b.clone());
            if transposed {
                chol.solve_upper_in_place(&mut x);
            } else {
                chol.solve_lower_in_place(&mut x);
            }
            cholesky_solve_reference(&chol.l, &mut x_reference, transposed);
            assert_eq!(bits(&x), bits(&x_reference), "case {case}");
        }
    }
}
