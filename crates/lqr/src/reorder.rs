//! Reordering of a real Schur form: moves the eigenvalues selected by a predicate to the
//! leading diagonal positions by swaps of adjacent 1×1 / 2×2 blocks, in the manner of LAPACK's
//! `dtrexc`/`dlaexc` (Bai & Demmel, "On swapping diagonal blocks in real Schur form", 1993).
//!
//! Each swap solves a small Sylvester equation T₁₁X − XT₂₂ = T₁₂ for the invariant subspace of
//! the lower block, applies the orthogonal factor of its QR factorization, and is accepted only
//! if the swapped matrix passes both of Bai & Demmel's tests (the new subdiagonal block is
//! negligible, and the block reconstructs the original). A rejected swap is reported, never
//! applied.

use crate::schur::{rotate_cols, rotate_rows, standardize_block};
use crate::square::Square;

/// A block swap failed the stability tests: the two blocks' eigenvalues are too close to be
/// separated reliably.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SwapRejected {
    /// Row of the upper block when the swap was attempted.
    pub(crate) position: usize,
}

/// Size (1 or 2) of the diagonal block starting at row k.
#[inline]
fn block_size<M: Square>(t: &M, k: usize) -> usize {
    if k + 1 < t.rows() && t.get(k + 1, k) != 0.0 {
        2
    } else {
        1
    }
}

/// An eigenvalue (re, im ≥ 0) of the block starting at row k, and the block's size.
#[inline]
fn block_eigenvalue<M: Square>(t: &M, k: usize) -> ((f64, f64), usize) {
    if block_size(t, k) == 2 {
        let im = t.get(k, k + 1).abs().sqrt() * t.get(k + 1, k).abs().sqrt();
        // Standardized blocks have equal diagonal entries; the mean is exact either way.
        ((0.5 * (t.get(k, k) + t.get(k + 1, k + 1)), im), 2)
    } else {
        ((t.get(k, k), 0.0), 1)
    }
}

/// Reorders the real Schur form (t, u) so that the eigenvalues for which `select(re, im)` holds
/// come first. Returns the number of selected eigenvalues (counting both of a complex pair).
///
/// The swap count is bounded by the number of block inversions; a cap (n² + 10) guards against
/// a block that keeps splitting and rejoining, turning it into an error instead of a hang.
pub(crate) fn reorder_schur<M: Square>(
    t: &mut M,
    u: &mut M,
    select: impl Fn(f64, f64) -> bool,
) -> Result<usize, SwapRejected> {
    let n = t.rows();
    let cap = n * n + 10;
    for _ in 0..cap {
        // First unselected block, then the first selected block below it.
        let mut k = 0;
        let mut first_unselected = None;
        let mut to_move = None;
        while k < n {
            let ((re, im), size) = block_eigenvalue(t, k);
            let selected = select(re, im);
            match (first_unselected, selected) {
                (None, false) => first_unselected = Some(k),
                (Some(_), true) => {
                    to_move = Some(k);
                    break;
                }
                _ => {}
            }
            k += size;
        }
        let Some(j) = to_move else {
            // Count the selected eigenvalues.
            let mut count = 0;
            let mut k = 0;
            while k < n {
                let ((re, im), size) = block_eigenvalue(t, k);
                if select(re, im) {
                    count += size;
                }
                k += size;
            }
            return Ok(count);
        };
        // The block just above j (unselected, since everything between is).
        let above = if j >= 2 && block_size(t, j - 2) == 2 && t.get(j - 1, j - 2) != 0.0 {
            j - 2
        } else {
            j - 1
        };
        let n1 = j - above;
        let n2 = block_size(t, j);
        swap_blocks(t, u, above, n1, n2)?;
    }
    Err(SwapRejected { position: 0 })
}

/// Swaps the adjacent diagonal blocks of sizes n1 (at row j1) and n2 (at row j1 + n1).
pub(crate) fn swap_blocks<M: Square>(
    t: &mut M,
    u: &mut M,
    j1: usize,
    n1: usize,
    n2: usize,
) -> Result<(), SwapRejected> {
    let n = t.rows();
    if n1 == 1 && n2 == 1 {
        // Two real eigenvalues: one Givens rotation (dlaexc, case n1 = n2 = 1).
        let j2 = j1 + 1;
        let t11 = t.get(j1, j1);
        let t22 = t.get(j2, j2);
        let (cs, sn) = givens(t.get(j1, j2), t22 - t11);
        if j2 + 1 < n {
            rotate_rows(t, j1, j2, j2 + 1..n, cs, sn);
        }
        rotate_cols(t, j1, j2, 0..j1, cs, sn);
        t.set(j1, j1, t22);
        t.set(j2, j2, t11);
        let rows = u.rows();
        rotate_cols(u, j1, j2, 0..rows, cs, sn);
        return Ok(());
    }
    let nd = n1 + n2;
    // The block D = [[T11, T12], [0, T22]].
    let mut d = [[0.0_f64; 4]; 4];
    for r in 0..nd {
        for c in 0..nd {
            d[r][c] = t.get(j1 + r, j1 + c);
        }
    }
    let dnorm = d.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
    let eps = f64::EPSILON;
    let smlnum = f64::MIN_POSITIVE / eps;
    let thresh = (10.0 * eps * dnorm).max(smlnum);

    // X with T11 X − X T22 = −T12: then [X; I] spans the invariant subspace of T22.
    let x = solve_small_sylvester(&d, n1, n2, thresh);

    // Orthogonal Q whose first n2 columns span the columns of [X; I] (Householder QR).
    let mut m = [[0.0_f64; 2]; 4];
    for r in 0..n1 {
        for c in 0..n2 {
            m[r][c] = x[r][c];
        }
    }
    for c in 0..n2 {
        m[n1 + c][c] = 1.0;
    }
    let mut q = [[0.0_f64; 4]; 4];
    for (r, row) in q.iter_mut().enumerate().take(nd) {
        row[r] = 1.0;
    }
    for c in 0..n2 {
        // Householder vector for m[c.., c].
        let alpha = m[c][c];
        let mut xnorm2 = 0.0;
        for r in c + 1..nd {
            xnorm2 += m[r][c] * m[r][c];
        }
        if xnorm2 == 0.0 {
            continue;
        }
        let beta = -alpha.signum() * (alpha * alpha + xnorm2).sqrt();
        let tau = (beta - alpha) / beta;
        let mut v = [0.0_f64; 4];
        v[c] = 1.0;
        for r in c + 1..nd {
            v[r] = m[r][c] / (alpha - beta);
        }
        // m ← (I − τvvᵀ) m, for the remaining columns.
        for cc in c..n2 {
            let s: f64 = (c..nd).map(|r| v[r] * m[r][cc]).sum::<f64>() * tau;
            for r in c..nd {
                m[r][cc] -= s * v[r];
            }
        }
        // q ← q (I − τvvᵀ).
        for row in q.iter_mut().take(nd) {
            let s: f64 = (c..nd).map(|r| row[r] * v[r]).sum::<f64>() * tau;
            for r in c..nd {
                row[r] -= s * v[r];
            }
        }
    }

    // D' = Qᵀ D Q; test it before touching t.
    let mut dq = [[0.0_f64; 4]; 4];
    for r in 0..nd {
        for c in 0..nd {
            dq[r][c] = (0..nd).map(|k| d[r][k] * q[k][c]).sum();
        }
    }
    let mut dp = [[0.0_f64; 4]; 4];
    for r in 0..nd {
        for c in 0..nd {
            dp[r][c] = (0..nd).map(|k| q[k][r] * dq[k][c]).sum();
        }
    }
    // Weak test: the block below the new leading n2×n2 block must be negligible.
    let mut weak = 0.0_f64;
    for r in n2..nd {
        for c in 0..n2 {
            weak = weak.max(dp[r][c].abs());
        }
    }
    if !(weak <= thresh) {
        return Err(SwapRejected { position: j1 });
    }
    // Strong test: with that block zeroed, Q D' Qᵀ must reproduce D.
    for r in n2..nd {
        for c in 0..n2 {
            dp[r][c] = 0.0;
        }
    }
    let mut strong = 0.0_f64;
    for r in 0..nd {
        for c in 0..nd {
            let mut s = 0.0;
            for a in 0..nd {
                for b in 0..nd {
                    s += q[r][a] * dp[a][b] * q[c][b];
                }
            }
            strong = strong.max((s - d[r][c]).abs());
        }
    }
    // The reconstruction goes through two more 4×4 products than D' itself, each adding a
    // few ε‖D‖ of round-off: the strong test gets a tenfold margin over the weak one.
    if !(strong <= 10.0 * thresh) {
        return Err(SwapRejected { position: j1 });
    }

    // Apply Q to t (rows j1..j1+nd from the left over columns ≥ j1, columns from the right
    // over rows < j1 + nd) and to u.
    let mut buf = [0.0_f64; 4];
    for c in j1..n {
        for r in 0..nd {
            buf[r] = (0..nd).map(|k| q[k][r] * t.get(j1 + k, c)).sum();
        }
        for r in 0..nd {
            t.set(j1 + r, c, buf[r]);
        }
    }
    for r in 0..j1 + nd {
        for c in 0..nd {
            buf[c] = (0..nd).map(|k| t.get(r, j1 + k) * q[k][c]).sum();
        }
        for c in 0..nd {
            t.set(r, j1 + c, buf[c]);
        }
    }
    for r in 0..u.rows() {
        for c in 0..nd {
            buf[c] = (0..nd).map(|k| u.get(r, j1 + k) * q[k][c]).sum();
        }
        for c in 0..nd {
            u.set(r, j1 + c, buf[c]);
        }
    }
    // Exact zeros below the new blocks (they passed the weak test).
    for r in n2..nd {
        for c in 0..n2 {
            t.set(j1 + r, j1 + c, 0.0);
        }
    }
    if n2 == 1 {
        // The moved real eigenvalue: clean the entries below it.
        for r in 1..nd {
            t.set(j1 + r, j1, 0.0);
        }
    }
    if n1 == 1 {
        for c in j1..j1 + nd - 1 {
            t.set(j1 + nd - 1, c, 0.0);
        }
    }
    // Restore the standardized form of any 2×2 block (it may have become a pair of reals).
    if n2 == 2 {
        standardize_block(t, Some(u), j1);
    }
    if n1 == 2 {
        standardize_block(t, Some(u), j1 + n2);
    }
    Ok(())
}

/// Plane rotation (cs, sn) with `[[cs, sn], [−sn, cs]]`·`[f; g]` = `[r; 0]` (LAPACK `dlartg`).
fn givens(f: f64, g: f64) -> (f64, f64) {
    if g == 0.0 {
        (1.0, 0.0)
    } else if f == 0.0 {
        (0.0, 1.0)
    } else {
        let r = crate::schur::norm2(f, g * g);
        (f / r, g / r)
    }
}

/// Solves T11·X − X·T22 = −T12 for X (n1 × n2, sizes 1 or 2), D = `[[T11, T12], [0, T22]]`,
/// through the Kronecker form (I ⊗ T11 − T22ᵀ ⊗ I) vec X = −vec T12 with complete pivoting;
/// pivots smaller than `small` are replaced by `small` (as `dlasy2` does), so that nearly
/// common eigenvalues give a large X that the swap tests then reject.
fn solve_small_sylvester(d: &[[f64; 4]; 4], n1: usize, n2: usize, small: f64) -> [[f64; 2]; 2] {
    let size = n1 * n2;
    let mut a = [[0.0_f64; 4]; 4];
    let mut rhs = [0.0_f64; 4];
    // Unknown index: r + c·n1 for X[r][c].
    for c in 0..n2 {
        for r in 0..n1 {
            let row = r + c * n1;
            rhs[row] = -d[r][n1 + c];
            // (T11 X)[r][c] = Σ_k T11[r][k] X[k][c]
            for k in 0..n1 {
                a[row][k + c * n1] += d[r][k];
            }
            // (X T22)[r][c] = Σ_k X[r][k] T22[k][c]
            for k in 0..n2 {
                a[row][r + k * n1] -= d[n1 + k][n1 + c];
            }
        }
    }
    // Gaussian elimination with complete pivoting.
    let mut col_perm = [0usize, 1, 2, 3];
    for k in 0..size {
        let (mut pr, mut pc, mut best) = (k, k, -1.0);
        for r in k..size {
            for c in k..size {
                if a[r][c].abs() > best {
                    best = a[r][c].abs();
                    pr = r;
                    pc = c;
                }
            }
        }
        a.swap(k, pr);
        rhs.swap(k, pr);
        if pc != k {
            for row in a.iter_mut() {
                row.swap(k, pc);
            }
            col_perm.swap(k, pc);
        }
        if a[k][k].abs() < small {
            a[k][k] = small;
        }
        for r in k + 1..size {
            let f = a[r][k] / a[k][k];
            for c in k..size {
                a[r][c] -= f * a[k][c];
            }
            rhs[r] -= f * rhs[k];
        }
    }
    let mut y = [0.0_f64; 4];
    for k in (0..size).rev() {
        let mut s = rhs[k];
        for c in k + 1..size {
            s -= a[k][c] * y[c];
        }
        y[k] = s / a[k][k];
    }
    let mut vec_x = [0.0_f64; 4];
    for k in 0..size {
        vec_x[col_perm[k]] = y[k];
    }
    let mut x = [[0.0_f64; 2]; 2];
    for c in 0..n2 {
        for r in 0..n1 {
            x[r][c] = vec_x[r + c * n1];
        }
    }
    x
}
