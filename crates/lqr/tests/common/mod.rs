//! Helpers shared by the integration tests: the two solvers on owned matrices.
#![allow(dead_code)]

use faer::Mat;
use mecanum_lqr::{LqrError, RiccatiSolution, solve_care, solve_dare};

/// `solve_care` on owned matrices.
pub(crate) fn care(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
) -> Result<RiccatiSolution, LqrError> {
    solve_care(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref())
}

/// `solve_dare` on owned matrices.
pub(crate) fn dare(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
) -> Result<RiccatiSolution, LqrError> {
    solve_dare(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref())
}
