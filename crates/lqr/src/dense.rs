//! A small column-major dense matrix used inside the solver.
//!
//! The Schur iteration touches every entry of a 2n×2n matrix many times; for the sizes this
//! crate is built for (2n ≤ 40 or so) a plain `Vec<f64>` with explicit indexing is faster than
//! going through a general-purpose matrix view, and keeps the hot loops free of allocation.
//! The kernels iterate over column slices of exact length, and those that the solve at the
//! paper's size (n = m = 4) runs are compiled a second time with the size a constant
//! (`with_size!`), where the compiler unrolls them; both copies perform the same floating-point
//! operations in the same order, so the results do not depend on which one ran.

use faer::{Mat, MatRef};

/// `with_size!(n, |k| body)`: `body` with `k` = n, compiled twice, once with k the constant 4
/// (the paper's size) so that its loops over k are unrolled there: the same source and the
/// same operations either way. `with_size!(n, m, |k, l| body)` does the same for two sizes
/// (both 4, or as given).
macro_rules! with_size {
    ($n:expr, $m:expr, |$k:ident, $l:ident| $body:expr) => {
        if $n == 4 && $m == 4 {
            let ($k, $l) = (4, 4);
            $body
        } else {
            #[allow(clippy::redundant_locals)] // `|n, m|` for the caller's: the same values
            let ($k, $l) = ($n, $m);
            $body
        }
    };
    ($n:expr, |$k:ident| $body:expr) => {
        if $n == 4 {
            let $k = 4;
            $body
        } else {
            #[allow(clippy::redundant_locals)] // `|n|` for an `n` of the caller's: the same value
            let $k = $n;
            $body
        }
    };
}

pub(crate) use with_size;

/// A dense column-major matrix of `f64` owned by the solver (not part of the public API).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Dense {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Dense {
    /// The entries in storage (column-major) order.
    #[inline(always)]
    pub(crate) fn data(&self) -> &[f64] {
        &self.data
    }

    /// The entries in storage (column-major) order, mutable.
    #[inline(always)]
    pub(crate) fn data_mut(&mut self) -> &mut [f64] {
        &mut self.data
    }
}

impl Dense {
    /// The `rows × cols` zero matrix.
    pub(crate) fn zeros(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// The `n × n` identity.
    pub(crate) fn identity(n: usize) -> Self {
        let mut m = Self::zeros(n, n);
        for i in 0..n {
            m.set(i, i, 1.0);
        }
        m
    }

    /// Resizes to `rows × cols` and sets every entry to zero, reusing the allocation.
    pub(crate) fn reset_zeros(&mut self, rows: usize, cols: usize) {
        self.rows = rows;
        self.cols = cols;
        self.data.clear();
        self.data.resize(rows * cols, 0.0);
    }

    /// Resizes to `rows × cols` reusing the allocation, without clearing: the entries keep
    /// stale values, for kernels that overwrite every entry (a zero fill would be wasted).
    #[inline]
    pub(crate) fn reshape_for_overwrite(&mut self, rows: usize, cols: usize) {
        self.rows = rows;
        self.cols = cols;
        self.data.resize(rows * cols, 0.0);
    }

    /// Overwrites `self` with a copy of `other`, reusing the allocation.
    pub(crate) fn copy_from(&mut self, other: &Self) {
        self.rows = other.rows;
        self.cols = other.cols;
        self.data.clear();
        self.data.extend_from_slice(&other.data);
    }

    /// Overwrites `self` with the `n × n` identity, reusing the allocation.
    pub(crate) fn set_identity(&mut self, n: usize) {
        self.reset_zeros(n, n);
        for i in 0..n {
            self.set(i, i, 1.0);
        }
    }

    /// Copies a faer matrix.
    pub(crate) fn from_faer(m: MatRef<'_, f64>) -> Self {
        let mut d = Self::zeros(m.nrows(), m.ncols());
        d.copy_from_faer(m);
        d
    }

    /// Overwrites `self` with a faer matrix, reusing the allocation.
    pub(crate) fn copy_from_faer(&mut self, m: MatRef<'_, f64>) {
        let rows = m.nrows();
        self.reshape_for_overwrite(rows, m.ncols());
        if rows == 0 {
            return;
        }
        let data = &mut self.data;
        with_size!(rows, |rows| {
            for (j, out) in data.chunks_exact_mut(rows).enumerate() {
                match m.col(j).try_as_col_major() {
                    // Contiguous columns (every owned faer matrix): one slice copy each.
                    Some(column) => out.copy_from_slice(&column.as_slice()[..rows]),
                    None => {
                        for (i, o) in out.iter_mut().enumerate() {
                            *o = m[(i, j)];
                        }
                    }
                }
            }
        });
    }

    /// Converts to a faer matrix.
    pub(crate) fn to_faer(&self) -> Mat<f64> {
        Mat::from_fn(self.rows, self.cols, |i, j| self.get(i, j))
    }

    /// Number of rows.
    #[inline]
    pub(crate) fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    #[inline]
    pub(crate) fn cols(&self) -> usize {
        self.cols
    }

    /// Entry (i, j).
    #[inline(always)]
    pub(crate) fn get(&self, i: usize, j: usize) -> f64 {
        self.data[i + j * self.rows]
    }

    /// Sets entry (i, j).
    #[inline(always)]
    pub(crate) fn set(&mut self, i: usize, j: usize, v: f64) {
        self.data[i + j * self.rows] = v;
    }

    /// Column `j` as a slice.
    #[inline(always)]
    pub(crate) fn col(&self, j: usize) -> &[f64] {
        &self.data[j * self.rows..(j + 1) * self.rows]
    }

    /// Column `j` as a mutable slice.
    #[inline(always)]
    pub(crate) fn col_mut(&mut self, j: usize) -> &mut [f64] {
        let r = self.rows;
        &mut self.data[j * r..(j + 1) * r]
    }

    /// The columns in `range` as mutable slices, in order (no per-column bounds check).
    #[inline(always)]
    pub(crate) fn columns_mut(
        &mut self,
        range: std::ops::Range<usize>,
    ) -> std::slice::ChunksExactMut<'_, f64> {
        let r = self.rows;
        self.data[range.start * r..range.end * r].chunks_exact_mut(r.max(1))
    }

    /// Two adjacent columns j, j + 1 as mutable slices.
    #[inline(always)]
    pub(crate) fn cols2_mut(&mut self, j: usize) -> (&mut [f64], &mut [f64]) {
        let r = self.rows;
        let (x, y) = self.data[j * r..(j + 2) * r].split_at_mut(r);
        (x, y)
    }

    /// Three adjacent columns j, j + 1, j + 2 as mutable slices.
    #[inline(always)]
    pub(crate) fn cols3_mut(&mut self, j: usize) -> (&mut [f64], &mut [f64], &mut [f64]) {
        let r = self.rows;
        let (x, rest) = self.data[j * r..(j + 3) * r].split_at_mut(r);
        let (y, z) = rest.split_at_mut(r);
        (x, y, z)
    }

    /// Frobenius norm.
    ///
    /// Overflow- and underflow-safe: the plain sum of squares is used when it lies well inside
    /// the floating-point range (the common case, no division); otherwise the entries are
    /// scaled by the largest |entry| first, so that data of size 10^±180 (squares out of range)
    /// still get an accurate norm.
    pub(crate) fn norm_fro(&self) -> f64 {
        self.norm_fro_from_squares(self.data.iter().map(|x| x * x).sum::<f64>())
    }

    /// [`norm_fro`](Self::norm_fro) given `plain`, the sum of the squared entries in storage
    /// order (a caller that passes over the entries anyway accumulates it on the way).
    pub(crate) fn norm_fro_from_squares(&self, plain: f64) -> f64 {
        if plain.is_finite() && plain > 1e-280 && plain < 1e280 {
            return plain.sqrt();
        }
        let scale = self.norm_max();
        if scale == 0.0 || !scale.is_finite() {
            return scale;
        }
        let inv = 1.0 / scale;
        if !inv.is_finite() {
            // |entries| below 1/f64::MAX: scale up by an exact power of two first.
            let big = 2.0_f64.powi(600);
            let s = self.data.iter().map(|x| (x * big) * (x * big)).sum::<f64>();
            return s.sqrt() / big;
        }
        let s = self.data.iter().map(|x| (x * inv) * (x * inv)).sum::<f64>();
        s.sqrt() * scale
    }

    /// Largest absolute entry.
    pub(crate) fn norm_max(&self) -> f64 {
        self.data.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
    }

    /// 1-norm (largest absolute column sum).
    pub(crate) fn norm_one(&self) -> f64 {
        (0..self.cols)
            .map(|j| self.col(j).iter().map(|x| x.abs()).sum::<f64>())
            .fold(0.0, f64::max)
    }

    /// The transpose.
    pub(crate) fn transpose(&self) -> Self {
        let mut t = Self::zeros(0, 0);
        self.transpose_into(&mut t);
        t
    }

    /// The transpose, into `t` (its allocation reused).
    pub(crate) fn transpose_into(&self, t: &mut Self) {
        let (rows, cols) = (self.rows, self.cols);
        t.reshape_for_overwrite(cols, rows);
        if rows == 0 || cols == 0 {
            return;
        }
        let (data, out) = (&self.data, &mut t.data);
        with_size!(rows, cols, |rows, cols| {
            // Column i of the transpose is row i of `self`.
            for (i, out) in out.chunks_exact_mut(cols).enumerate() {
                for (j, o) in out.iter_mut().enumerate() {
                    *o = data[i + j * rows];
                }
            }
        });
    }

    /// `self · other`.
    pub(crate) fn mul(&self, other: &Self) -> Self {
        let mut out = Self::zeros(0, 0);
        self.mul_into(other, &mut out);
        out
    }

    /// `self · other` into `out` (its allocation reused; the same operations as
    /// [`mul`](Self::mul)).
    ///
    /// Entry (i, j) is accumulated from +0 over k in increasing order, skipping the k where
    /// other(k, j) is zero. The 4-row case (the paper's size) is the same loop with the row
    /// count known to the compiler, which unrolls it.
    pub(crate) fn mul_into(&self, other: &Self, out: &mut Self) {
        debug_assert_eq!(self.cols, other.rows);
        out.reshape_for_overwrite(self.rows, other.cols);
        if self.rows == 0 || other.cols == 0 {
            return;
        }
        if self.cols == 0 {
            out.data.fill(0.0);
            return;
        }
        let out = &mut out.data;
        with_size!(self.rows, self.cols, |rows, inner| {
            mul_columns(rows, &self.data, &other.data, inner, out)
        });
    }

    /// `selfᵀ · other`.
    pub(crate) fn tr_mul(&self, other: &Self) -> Self {
        let mut out = Self::zeros(0, 0);
        self.tr_mul_into(other, &mut out);
        out
    }

    /// `selfᵀ · other` into `out` (its allocation reused).
    ///
    /// Entry (i, j) is the `sum` of self(k, i)·other(k, j) over k in increasing order; the
    /// 4-row case is the same loop with the length known to the compiler.
    pub(crate) fn tr_mul_into(&self, other: &Self, out: &mut Self) {
        debug_assert_eq!(self.rows, other.rows);
        out.reshape_for_overwrite(self.cols, other.cols);
        if self.cols == 0 || other.cols == 0 {
            return;
        }
        if self.rows == 0 {
            // Empty sums (the neutral element of `sum`).
            out.data.fill(std::iter::empty::<f64>().sum());
            return;
        }
        let out = &mut out.data;
        with_size!(self.rows, self.cols, |rows, out_rows| {
            tr_mul_columns(rows, out_rows, &self.data, &other.data, out)
        });
    }

    /// `self + alpha · other`.
    pub(crate) fn add_scaled(&self, alpha: f64, other: &Self) -> Self {
        let mut out = self.clone();
        out.add_scaled_in_place(alpha, other);
        out
    }

    /// `self ← self + alpha · other`.
    pub(crate) fn add_scaled_in_place(&mut self, alpha: f64, other: &Self) {
        debug_assert_eq!((self.rows, self.cols), (other.rows, other.cols));
        for (x, y) in self.data.iter_mut().zip(&other.data) {
            *x += alpha * y;
        }
    }

    /// The matrix of absolute values |a_ij|.
    pub(crate) fn abs(&self) -> Self {
        let mut out = self.clone();
        out.abs_in_place();
        out
    }

    /// `self ← |self|` entrywise.
    pub(crate) fn abs_in_place(&mut self) {
        for x in &mut self.data {
            *x = x.abs();
        }
    }

    /// Multiplies every entry by `alpha`.
    pub(crate) fn scale(&mut self, alpha: f64) {
        for x in &mut self.data {
            *x *= alpha;
        }
    }

    /// Largest |a_ij − a_ji| relative to the largest |a_ij| (square matrices only).
    pub(crate) fn relative_asymmetry(&self) -> f64 {
        let scale = self.norm_max();
        if scale == 0.0 {
            return 0.0;
        }
        debug_assert_eq!(self.rows, self.cols);
        let data = &self.data;
        let mut worst = 0.0_f64;
        with_size!(self.cols, |n| {
            for j in 0..n {
                for i in 0..j {
                    worst = worst.max((data[i + j * n] - data[j + i * n]).abs());
                }
            }
        });
        worst / scale
    }

    /// Replaces the matrix by its symmetric part (A + Aᵀ)/2.
    pub(crate) fn symmetrize(&mut self) {
        debug_assert_eq!(self.rows, self.cols);
        let data = &mut self.data;
        with_size!(self.cols, |n| {
            for j in 0..n {
                for i in 0..j {
                    let m = 0.5 * (data[i + j * n] + data[j + i * n]);
                    data[i + j * n] = m;
                    data[j + i * n] = m;
                }
            }
        });
    }
}

/// Forward substitution L·x = `column` in place, by the columns of the column-major n×n `l`
/// (unit diagonal unless `divide`): x_i receives its subtractions l_ik·x_k in increasing k,
/// then its division by l_ii, the operations of the row-by-row loop in the same order.
#[inline(always)]
fn lower_solve_column(n: usize, l: &[f64], column: &mut [f64], divide: bool) {
    let (l, column) = (&l[..n * n], &mut column[..n]);
    for (k, l_column) in l.chunks_exact(n).enumerate() {
        let (done, rest) = column.split_at_mut(k + 1);
        if divide {
            done[k] /= l_column[k];
        }
        let x = done[k];
        for (t, l) in rest.iter_mut().zip(&l_column[k + 1..]) {
            *t -= l * x;
        }
    }
}

/// Backward substitution Lᵀ·x = `column` in place for the column-major n×n lower triangular
/// `l`: row i of Lᵀ is column i of L, read contiguously.
#[inline(always)]
fn upper_solve_column(n: usize, l: &[f64], column: &mut [f64]) {
    let (l, column) = (&l[..n * n], &mut column[..n]);
    for i in (0..n).rev() {
        let l_column = &l[i * n..(i + 1) * n];
        let mut s = column[i];
        for (l, x) in l_column[i + 1..].iter().zip(&column[i + 1..]) {
            s -= l * x;
        }
        column[i] = s / l_column[i];
    }
}

/// out = left·right for column-major `left` (`rows` × inner) and `right` (inner × cols),
/// `rows` and inner ≥ 1; see [`Dense::mul_into`] for the order of the operations.
#[inline(always)]
fn mul_columns(rows: usize, left: &[f64], right: &[f64], inner: usize, out: &mut [f64]) {
    // Exact lengths: at rows = inner = 4 the compiler sees them all and unrolls.
    let left = &left[..rows * inner];
    for (o, b_column) in out.chunks_exact_mut(rows).zip(right.chunks_exact(inner)) {
        o.fill(0.0);
        for (column, &b) in left.chunks_exact(rows).zip(b_column) {
            if b == 0.0 {
                continue;
            }
            for (o, x) in o.iter_mut().zip(column) {
                *o += x * b;
            }
        }
    }
}

/// out = leftᵀ·right for column-major `left` (`rows` × `out_rows`) and `right` with `rows` ≥ 1
/// rows each; see
/// [`Dense::tr_mul_into`] for the order of the operations.
#[inline(always)]
fn tr_mul_columns(rows: usize, out_rows: usize, left: &[f64], right: &[f64], out: &mut [f64]) {
    let left = &left[..rows * out_rows];
    for (o, y) in out.chunks_exact_mut(out_rows).zip(right.chunks_exact(rows)) {
        for (o, x) in o.iter_mut().zip(left.chunks_exact(rows)) {
            *o = x.iter().zip(y).map(|(x, y)| x * y).sum();
        }
    }
}

/// An LU factorization with partial pivoting of a small square matrix, P·A = L·U.
#[derive(Clone, Debug)]
pub(crate) struct Lu {
    lu: Dense,
    perm: Vec<usize>,
}

impl Lu {
    /// Factors `a`; `None` when a pivot is exactly zero (the matrix is singular).
    pub(crate) fn new(a: &Dense) -> Option<Self> {
        let mut lu = Self::empty();
        lu.factor(a).then_some(lu)
    }

    /// An empty factorization, storage for [`factor`](Self::factor).
    pub(crate) fn empty() -> Self {
        Self {
            lu: Dense::zeros(0, 0),
            perm: Vec::new(),
        }
    }

    /// Factors `a` into `self`, reusing its storage; false when a pivot is exactly zero (the
    /// matrix is singular), as [`new`](Self::new) returns `None`.
    pub(crate) fn factor(&mut self, a: &Dense) -> bool {
        let n = a.rows();
        debug_assert_eq!(n, a.cols());
        let Self { lu, perm } = self;
        lu.copy_from(a);
        perm.clear();
        perm.extend(0..n);
        let data = &mut lu.data;
        with_size!(n, |n| {
            let data = &mut data[..n * n];
            for k in 0..n {
                let column = &data[k * n..(k + 1) * n];
                let mut p = k;
                let mut best = column[k].abs();
                for (i, x) in column.iter().enumerate().skip(k + 1) {
                    let v = x.abs();
                    if v > best {
                        best = v;
                        p = i;
                    }
                }
                if best == 0.0 || !best.is_finite() {
                    return false;
                }
                if p != k {
                    perm.swap(p, k);
                    for column in data.chunks_exact_mut(n) {
                        column.swap(k, p);
                    }
                }
                // Column k (the multipliers) and the columns right of it, updated one by one.
                let (left, right) = data.split_at_mut((k + 1) * n);
                let column = &mut left[k * n..];
                let pivot = column[k];
                for l in &mut column[k + 1..] {
                    *l /= pivot;
                }
                let multipliers = &column[k + 1..];
                for column_j in right.chunks_exact_mut(n) {
                    let u = column_j[k];
                    if u == 0.0 {
                        continue;
                    }
                    for (x, l) in column_j[k + 1..].iter_mut().zip(multipliers) {
                        *x -= l * u;
                    }
                }
            }
            true
        })
    }

    /// Solves A·X = B in place (B has n rows).
    pub(crate) fn solve_in_place(&self, b: &mut Dense) {
        self.solve_in_place_with(b, &mut Vec::new());
    }

    /// [`solve_in_place`](Self::solve_in_place) with the caller's scratch vector.
    ///
    /// The forward substitution runs by columns of L (see `lower_solve_column`), the backward
    /// one by rows of U, subtracting in increasing k as the row-by-row loops do.
    pub(crate) fn solve_in_place_with(&self, b: &mut Dense, tmp: &mut Vec<f64>) {
        let n = self.lu.rows();
        tmp.clear();
        tmp.resize(n, 0.0);
        if n == 0 {
            return;
        }
        debug_assert_eq!(b.rows(), n);
        let (lu, perm, b) = (&self.lu.data, &self.perm, &mut b.data);
        with_size!(n, |n| {
            // Slices of length n: at n = 4 the compiler sees every length and unrolls.
            let (tmp, lu, perm) = (&mut tmp[..n], &lu[..n * n], &perm[..n]);
            for column in b.chunks_exact_mut(n) {
                for (t, &p) in tmp.iter_mut().zip(perm) {
                    *t = column[p];
                }
                lower_solve_column(n, lu, tmp, false);
                for i in (0..n).rev() {
                    let mut s = tmp[i];
                    // Row i of U right of the diagonal: entries (i, k), k > i.
                    for (k, t) in tmp.iter().enumerate().skip(i + 1) {
                        s -= lu[i + k * n] * t;
                    }
                    tmp[i] = s / lu[i + i * n];
                }
                column.copy_from_slice(tmp);
            }
        });
    }

    /// The inverse A⁻¹.
    pub(crate) fn inverse(&self) -> Dense {
        let mut inv = Dense::zeros(0, 0);
        self.inverse_into(&mut inv, &mut Vec::new());
        inv
    }

    /// The inverse into `inv`, with the caller's scratch vector.
    pub(crate) fn inverse_into(&self, inv: &mut Dense, tmp: &mut Vec<f64>) {
        inv.set_identity(self.lu.rows());
        self.solve_in_place_with(inv, tmp);
    }

    /// Reciprocal 1-norm condition number 1 / (‖A‖₁ ‖A⁻¹‖₁), with ‖A⁻¹‖₁ computed exactly
    /// from the explicit inverse (cheap at these sizes, and no estimator can be fooled).
    pub(crate) fn reciprocal_condition(&self, a_norm_one: f64) -> f64 {
        self.reciprocal_condition_with(a_norm_one, &mut Dense::zeros(0, 0), &mut Vec::new())
    }

    /// [`reciprocal_condition`](Self::reciprocal_condition) with the caller's storage for the
    /// inverse and scratch vector.
    pub(crate) fn reciprocal_condition_with(
        &self,
        a_norm_one: f64,
        inv: &mut Dense,
        tmp: &mut Vec<f64>,
    ) -> f64 {
        self.inverse_into(inv, tmp);
        let inv_norm = inv.norm_one();
        if !(inv_norm.is_finite()) || a_norm_one == 0.0 {
            return 0.0;
        }
        1.0 / (a_norm_one * inv_norm)
    }
}

/// A Cholesky factor L (lower triangular) of a symmetric positive definite matrix, A = L·Lᵀ.
#[derive(Clone, Debug)]
pub(crate) struct Cholesky {
    l: Dense,
}

impl Cholesky {
    /// Factors `a` (only its lower triangle is read); `None` when a pivot is not larger than
    /// `pivot_floor` (the matrix is not numerically positive definite).
    pub(crate) fn new(a: &Dense, pivot_floor: f64) -> Option<Self> {
        let mut c = Self::empty();
        c.factor(a, pivot_floor).then_some(c)
    }

    /// An empty factor, storage for [`factor`](Self::factor).
    pub(crate) fn empty() -> Self {
        Self {
            l: Dense::zeros(0, 0),
        }
    }

    /// Factors `a` into `self`, reusing its storage; false where [`new`](Self::new) returns
    /// `None`.
    pub(crate) fn factor(&mut self, a: &Dense, pivot_floor: f64) -> bool {
        let n = a.rows();
        debug_assert_eq!(n, a.cols());
        self.l.reset_zeros(n, n);
        let l = &mut self.l.data;
        with_size!(n, |n| {
            let (a, l) = (&a.data[..n * n], &mut l[..n * n]);
            for j in 0..n {
                let mut d = a[j + j * n];
                for k in 0..j {
                    d -= l[j + k * n] * l[j + k * n];
                }
                if !(d > pivot_floor) {
                    return false;
                }
                let d = d.sqrt();
                l[j + j * n] = d;
                for i in j + 1..n {
                    let mut s = a[i + j * n];
                    for k in 0..j {
                        s -= l[i + k * n] * l[j + k * n];
                    }
                    l[i + j * n] = s / d;
                }
            }
            true
        })
    }

    /// [`factor`](Self::factor) with the pivot floor relative to the diagonal: pivot j must
    /// exceed `relative · a_jj` (and a_jj must be positive), the test on the matrix scaled
    /// to a unit diagonal.
    pub(crate) fn factor_relative(&mut self, a: &Dense, relative: f64) -> bool {
        let n = a.rows();
        debug_assert_eq!(n, a.cols());
        self.l.reset_zeros(n, n);
        let l = &mut self.l.data;
        with_size!(n, |n| {
            let (a, l) = (&a.data[..n * n], &mut l[..n * n]);
            for j in 0..n {
                let diagonal = a[j + j * n];
                let mut d = diagonal;
                for k in 0..j {
                    d -= l[j + k * n] * l[j + k * n];
                }
                if !(d > relative * diagonal && diagonal > 0.0) {
                    return false;
                }
                let d = d.sqrt();
                l[j + j * n] = d;
                for i in j + 1..n {
                    let mut s = a[i + j * n];
                    for k in 0..j {
                        s -= l[i + k * n] * l[j + k * n];
                    }
                    l[i + j * n] = s / d;
                }
            }
            true
        })
    }

    /// min_j (l_jj² / a_jj) over max_j (l_jj² / a_jj) for the factor L of `a`: the spread of
    /// the pivots of the matrix scaled to a unit diagonal, a cheap lower estimate of
    /// 1/cond(D⁻¹AD⁻¹) (1 for a diagonal matrix).
    pub(crate) fn relative_pivot_ratio(&self, a: &Dense) -> f64 {
        let n = a.rows();
        let (mut smallest, mut largest) = (f64::INFINITY, 0.0_f64);
        for j in 0..n {
            let l = self.l.get(j, j);
            let pivot = l * l / a.get(j, j);
            smallest = smallest.min(pivot);
            largest = largest.max(pivot);
        }
        smallest / largest
    }

    /// `self ←` the factor of f²·A, i.e. f·L (exact when f is a power of two), for `other` the factor of A (storage reused).
    pub(crate) fn set_scaled(&mut self, other: &Self, f: f64) {
        self.l.copy_from(&other.l);
        // Multiplying by 1 is exact: f = 1 (σ = 1) leaves the copy as it is.
        if f != 1.0 {
            self.l.scale(f);
        }
    }

    /// Solves L·X = B in place (by columns of L, see `lower_solve_column`).
    pub(crate) fn solve_lower_in_place(&self, b: &mut Dense) {
        self.solve_columns_in_place(b, false);
    }

    /// Solves Lᵀ·X = B in place (row i of Lᵀ is column i of L).
    pub(crate) fn solve_upper_in_place(&self, b: &mut Dense) {
        self.solve_columns_in_place(b, true);
    }

    /// Solves L·x = b (Lᵀ·x = b when `transposed`) for every column b of `b`, in place.
    #[inline(always)]
    fn solve_columns_in_place(&self, b: &mut Dense, transposed: bool) {
        let n = self.l.rows();
        if n == 0 {
            return;
        }
        debug_assert_eq!(b.rows(), n);
        let (l, b) = (&self.l.data, &mut b.data);
        with_size!(n, |n| {
            let l = &l[..n * n];
            for column in b.chunks_exact_mut(n) {
                if transposed {
                    upper_solve_column(n, l, column);
                } else {
                    lower_solve_column(n, l, column, true);
                }
            }
        });
    }

    /// Solves A·X = B in place.
    pub(crate) fn solve_in_place(&self, b: &mut Dense) {
        self.solve_lower_in_place(b);
        self.solve_upper_in_place(b);
    }
}

#[cfg(test)]
#[path = "tests_dense.rs"]
mod tests;
