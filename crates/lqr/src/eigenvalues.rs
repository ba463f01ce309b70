//! Eigenvalues of a small dense matrix through its real Schur form, in the order documented on
//! [`crate::RiccatiSolution`]: how the solvers compute the closed-loop spectrum they check.

use num_complex::Complex64;

use crate::LqrError;
use crate::dense::Dense;
use crate::schur::{real_schur, schur_eigenvalues};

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
/// `values` (cleared first), with the caller's scratch.
pub(crate) fn eigenvalues_into(
    m: &Dense,
    scratch: &mut EigenScratch,
    values: &mut Vec<Complex64>,
) -> Result<(), LqrError> {
    let t = &mut scratch.t;
    t.copy_from(m);
    real_schur(t, None, &mut scratch.schur).map_err(|e| LqrError::SchurDidNotConverge {
        iterations: e.iterations,
    })?;
    schur_eigenvalues(t, &mut scratch.pairs);
    values.clear();
    values.extend(scratch.pairs.iter().map(|&(re, im)| Complex64::new(re, im)));
    sort_eigenvalues(values);
    Ok(())
}
