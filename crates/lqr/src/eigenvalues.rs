//! Eigenvalues of a small dense matrix through its real Schur form, in the order documented on
//! [`crate::RiccatiSolution`]: how the solvers compute the closed-loop spectrum they check.

use num_complex::Complex64;

use crate::LqrError;
use crate::dense::Dense;
use crate::schur::{NoConvergence, real_schur, schur_eigenvalues};
use crate::square::{Fixed, Square};

/// Sorts eigenvalues by (re, im), the order documented on [`crate::RiccatiSolution`].
pub(crate) fn sort_eigenvalues(values: &mut [Complex64]) {
    values.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
}

/// Storage for [`eigenvalues_into`]: the Schur form, its scratch and the (re, im) pairs.
#[derive(Debug)]
pub(crate) struct EigenScratch {
    t: Dense,
    schur: Vec<f64>,
    pairs: Vec<(f64, f64)>,
}

impl EigenScratch {
    pub(crate) fn new() -> Self {
        Self {
            t: Dense::zeros(0, 0),
            schur: Vec::new(),
            pairs: Vec::new(),
        }
    }
}

/// The eigenvalues of a small matrix through the real Schur form, sorted by (re, im), into
/// `values` (cleared first), with the caller's scratch. Orders up to 4 run on a stack copy of
/// compile-time order ([`Fixed`]): the same arithmetic, so the same bits, with fewer bounds
/// checks (see [`crate::square`]).
pub(crate) fn eigenvalues_into(
    m: &Dense,
    scratch: &mut EigenScratch,
    values: &mut Vec<Complex64>,
) -> Result<(), LqrError> {
    match m.rows() {
        1 => schur_pairs(&mut Fixed::<1>::from_dense(m), scratch),
        2 => schur_pairs(&mut Fixed::<2>::from_dense(m), scratch),
        3 => schur_pairs(&mut Fixed::<3>::from_dense(m), scratch),
        4 => schur_pairs(&mut Fixed::<4>::from_dense(m), scratch),
        _ => {
            let mut t = std::mem::replace(&mut scratch.t, Dense::zeros(0, 0));
            t.copy_from(m);
            let pairs = schur_pairs(&mut t, scratch);
            scratch.t = t;
            pairs
        }
    }
    .map_err(|e| LqrError::SchurDidNotConverge {
        iterations: e.iterations,
    })?;
    values.clear();
    values.extend(scratch.pairs.iter().map(|&(re, im)| Complex64::new(re, im)));
    sort_eigenvalues(values);
    Ok(())
}

/// Brings `t` to real Schur form (no Schur vectors) and leaves its eigenvalues, in diagonal
/// order, in `scratch.pairs`.
fn schur_pairs<M: Square>(t: &mut M, scratch: &mut EigenScratch) -> Result<(), NoConvergence> {
    real_schur(t, None, &mut scratch.schur)?;
    schur_eigenvalues(t, &mut scratch.pairs);
    Ok(())
}
