//! `lqr`, `dlqr`, `care`, `dare` and `riccati_report`: mecanum-lqr's Schur-method solvers with
//! python-control's names and return orders. Every refusal of the solver (invalid weights, no
//! stabilizing solution, an answer that fails its checks) raises `ValueError`, as the command
//! line's `mecanum lqr` reports it as bad input.

use faer::Mat;
use mecanum_lqr::{LqrError, RiccatiSolution, solve_care, solve_dare};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{from_complex, from_mat, matrix};
use crate::errors::value_error;

/// The four matrices of a problem, converted and named.
struct Problem {
    a: Mat<f64>,
    b: Mat<f64>,
    q: Mat<f64>,
    r: Mat<f64>,
}

impl Problem {
    fn read(
        a: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
        q: &Bound<'_, PyAny>,
        r: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        Self::read_default_r(a, b, q, Some(r))
    }

    /// As [`Problem::read`], R = I (of B's column count) when it is not given, as
    /// python-control's `care` does.
    fn read_default_r(
        a: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
        q: &Bound<'_, PyAny>,
        r: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        // B and R first, then A and Q: the order in which several bad arguments are named.
        let b = matrix(b, "B")?;
        let r = match r {
            Some(r) => matrix(r, "R")?,
            None => Mat::identity(b.ncols(), b.ncols()),
        };
        Ok(Self {
            a: matrix(a, "A")?,
            b,
            q: matrix(q, "Q")?,
            r,
        })
    }

    /// Solves the continuous or the discrete equation, without the GIL.
    fn solve(&self, py: Python<'_>, discrete: bool) -> PyResult<RiccatiSolution> {
        let solve = if discrete { solve_dare } else { solve_care };
        py.detach(|| {
            solve(
                self.a.as_ref(),
                self.b.as_ref(),
                self.q.as_ref(),
                self.r.as_ref(),
            )
        })
        .map_err(solver_error)
    }
}

/// A refusal of the solver: bad input, as `mecanum lqr` classifies it.
fn solver_error(error: LqrError) -> PyErr {
    value_error(error.to_string())
}

/// `(K, S, E)` of a solution: the gain, the Riccati solution, the closed-loop eigenvalues.
fn gain_first<'py>(py: Python<'py>, s: &RiccatiSolution) -> PyResult<Bound<'py, PyAny>> {
    let tuple = (
        from_mat(py, &s.k),
        from_mat(py, &s.p),
        from_complex(py, &s.closed_loop_eigenvalues),
    );
    Ok(tuple.into_pyobject(py)?.into_any())
}

/// `(X, L, G)` of a solution: the Riccati solution, the closed-loop eigenvalues, the gain.
fn solution_first<'py>(py: Python<'py>, s: &RiccatiSolution) -> PyResult<Bound<'py, PyAny>> {
    let tuple = (
        from_mat(py, &s.p),
        from_complex(py, &s.closed_loop_eigenvalues),
        from_mat(py, &s.k),
    );
    Ok(tuple.into_pyobject(py)?.into_any())
}

/// The continuous-time LQR gain of ẋ = Ax + Bu for the cost ∫ xᵀQx + uᵀRu dt.
#[pyfunction]
#[pyo3(name = "lqr", signature = (A, B, Q, R))]
#[allow(non_snake_case)]
pub(crate) fn lqr<'py>(
    py: Python<'py>,
    A: &Bound<'py, PyAny>,
    B: &Bound<'py, PyAny>,
    Q: &Bound<'py, PyAny>,
    R: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let solution = Problem::read(A, B, Q, R)?.solve(py, false)?;
    gain_first(py, &solution)
}

/// The discrete-time LQR gain of x[k+1] = Ax[k] + Bu[k] for the cost Σ xᵀQx + uᵀRu.
#[pyfunction]
#[pyo3(name = "dlqr", signature = (A, B, Q, R))]
#[allow(non_snake_case)]
pub(crate) fn dlqr<'py>(
    py: Python<'py>,
    A: &Bound<'py, PyAny>,
    B: &Bound<'py, PyAny>,
    Q: &Bound<'py, PyAny>,
    R: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let solution = Problem::read(A, B, Q, R)?.solve(py, true)?;
    gain_first(py, &solution)
}

/// The stabilizing solution of the continuous algebraic Riccati equation.
#[pyfunction]
#[pyo3(name = "care", signature = (A, B, Q, R = None))]
#[allow(non_snake_case)]
pub(crate) fn care<'py>(
    py: Python<'py>,
    A: &Bound<'py, PyAny>,
    B: &Bound<'py, PyAny>,
    Q: &Bound<'py, PyAny>,
    R: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let solution = Problem::read_default_r(A, B, Q, R)?.solve(py, false)?;
    solution_first(py, &solution)
}

/// The stabilizing solution of the discrete algebraic Riccati equation.
#[pyfunction]
#[pyo3(name = "dare", signature = (A, B, Q, R))]
#[allow(non_snake_case)]
pub(crate) fn dare<'py>(
    py: Python<'py>,
    A: &Bound<'py, PyAny>,
    B: &Bound<'py, PyAny>,
    Q: &Bound<'py, PyAny>,
    R: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let solution = Problem::read(A, B, Q, R)?.solve(py, true)?;
    solution_first(py, &solution)
}

/// The solver's diagnostics of one solve, with the solution and the gain.
#[pyfunction]
#[pyo3(name = "riccati_report", signature = (A, B, Q, R, *, discrete = false))]
#[allow(non_snake_case)]
pub(crate) fn riccati_report<'py>(
    py: Python<'py>,
    A: &Bound<'py, PyAny>,
    B: &Bound<'py, PyAny>,
    Q: &Bound<'py, PyAny>,
    R: &Bound<'py, PyAny>,
    discrete: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let s = Problem::read(A, B, Q, R)?.solve(py, discrete)?;
    let report = PyDict::new(py);
    report.set_item("discrete", discrete)?;
    report.set_item("residual", s.residual)?;
    report.set_item("residual_bound", s.residual_bound)?;
    report.set_item("u11_reciprocal_condition", s.u11_reciprocal_condition)?;
    report.set_item("imaginary_axis_distance", s.imaginary_axis_distance)?;
    report.set_item("newton_steps", s.newton_steps)?;
    report.set_item("schur_sweeps", s.schur_sweeps)?;
    report.set_item("scaling", s.scaling)?;
    report.set_item("X", from_mat(py, &s.p))?;
    report.set_item("K", from_mat(py, &s.k))?;
    report.set_item("E", from_complex(py, &s.closed_loop_eigenvalues))?;
    Ok(report)
}
