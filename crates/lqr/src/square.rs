//! The square column-major storage the Schur routines (Hessenberg reduction, QR iteration,
//! block reordering) are written against, with two implementations: the heap-allocated
//! [`Dense`] of any order, and [`Fixed`], an array of compile-time order N on the stack.
//!
//! Why two: at the paper's size the Schur decomposition of the 8×8 Hamiltonian is most of a
//! Riccati solve, and its loops run over 3 to 8 entries. With the order a constant, the
//! compiler drops the bounds checks of those loops and unrolls them; the arithmetic is the
//! same generic code in the same order, so both storages give the same bits (tested in
//! `tests_schur`).

use std::ops::Range;

use crate::dense::Dense;

/// A square matrix stored by columns, as the Schur routines see it.
pub(crate) trait Square {
    /// The order (number of rows, equal to the number of columns).
    fn rows(&self) -> usize;
    /// Entry (i, j).
    fn get(&self, i: usize, j: usize) -> f64;
    /// Sets entry (i, j).
    fn set(&mut self, i: usize, j: usize, v: f64);
    /// Column `j`.
    fn col(&self, j: usize) -> &[f64];
    /// Column `j`, mutable.
    fn col_mut(&mut self, j: usize) -> &mut [f64];
    /// The columns in `range`, in order.
    fn columns_mut(&mut self, range: Range<usize>) -> impl Iterator<Item = &mut [f64]>;
    /// Columns j and j + 1.
    fn cols2_mut(&mut self, j: usize) -> (&mut [f64], &mut [f64]);
    /// Columns j, j + 1 and j + 2.
    fn cols3_mut(&mut self, j: usize) -> (&mut [f64], &mut [f64], &mut [f64]);
}

impl Square for Dense {
    #[inline(always)]
    fn rows(&self) -> usize {
        Dense::rows(self)
    }
    #[inline(always)]
    fn get(&self, i: usize, j: usize) -> f64 {
        Dense::get(self, i, j)
    }
    #[inline(always)]
    fn set(&mut self, i: usize, j: usize, v: f64) {
        Dense::set(self, i, j, v)
    }
    #[inline(always)]
    fn col(&self, j: usize) -> &[f64] {
        Dense::col(self, j)
    }
    #[inline(always)]
    fn col_mut(&mut self, j: usize) -> &mut [f64] {
        Dense::col_mut(self, j)
    }
    #[inline(always)]
    fn columns_mut(&mut self, range: Range<usize>) -> impl Iterator<Item = &mut [f64]> {
        Dense::columns_mut(self, range)
    }
    #[inline(always)]
    fn cols2_mut(&mut self, j: usize) -> (&mut [f64], &mut [f64]) {
        Dense::cols2_mut(self, j)
    }
    #[inline(always)]
    fn cols3_mut(&mut self, j: usize) -> (&mut [f64], &mut [f64], &mut [f64]) {
        Dense::cols3_mut(self, j)
    }
}

/// An N×N matrix on the stack, stored by columns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Fixed<const N: usize> {
    cols: [[f64; N]; N],
}

impl<const N: usize> Fixed<N> {
    /// The N×N identity.
    pub(crate) fn identity() -> Self {
        let mut cols = [[0.0; N]; N];
        for (j, col) in cols.iter_mut().enumerate() {
            col[j] = 1.0;
        }
        Self { cols }
    }

    /// A copy of `m`, which must be N×N.
    pub(crate) fn from_dense(m: &Dense) -> Self {
        debug_assert!(m.rows() == N && m.cols() == N);
        let mut cols = [[0.0; N]; N];
        for (j, col) in cols.iter_mut().enumerate() {
            col.copy_from_slice(m.col(j));
        }
        Self { cols }
    }

    /// Writes `self` into `m` (resized to N×N, its allocation reused).
    #[cfg(test)]
    pub(crate) fn copy_into(&self, m: &mut Dense) {
        m.reset_zeros(N, N);
        for (j, col) in self.cols.iter().enumerate() {
            m.col_mut(j).copy_from_slice(col);
        }
    }
}

impl<const N: usize> Square for Fixed<N> {
    #[inline(always)]
    fn rows(&self) -> usize {
        N
    }
    #[inline(always)]
    fn get(&self, i: usize, j: usize) -> f64 {
        self.cols[j][i]
    }
    #[inline(always)]
    fn set(&mut self, i: usize, j: usize, v: f64) {
        self.cols[j][i] = v;
    }
    #[inline(always)]
    fn col(&self, j: usize) -> &[f64] {
        &self.cols[j]
    }
    #[inline(always)]
    fn col_mut(&mut self, j: usize) -> &mut [f64] {
        &mut self.cols[j]
    }
    #[inline(always)]
    fn columns_mut(&mut self, range: Range<usize>) -> impl Iterator<Item = &mut [f64]> {
        self.cols[range].iter_mut().map(|c| c.as_mut_slice())
    }
    #[inline(always)]
    fn cols2_mut(&mut self, j: usize) -> (&mut [f64], &mut [f64]) {
        let (x, rest) = self.cols[j..].split_at_mut(1);
        (&mut x[0], &mut rest[0])
    }
    #[inline(always)]
    fn cols3_mut(&mut self, j: usize) -> (&mut [f64], &mut [f64], &mut [f64]) {
        let (x, rest) = self.cols[j..].split_at_mut(1);
        let (y, rest) = rest.split_at_mut(1);
        (&mut x[0], &mut y[0], &mut rest[0])
    }
}
