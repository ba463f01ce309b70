//! numpy arrays in and out: every argument is converted by `numpy.asarray(x, dtype=float)`
//! (lists, integer arrays and scalars are accepted, as python-control accepts them), and its
//! shape is checked with a message naming the argument.

use faer::Mat;
use nalgebra::{SMatrix, SVector};
use numpy::ndarray::{Array1, Array2};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;

use crate::errors::value_error;

/// `x` as a float64 numpy array of any dimension.
fn as_float_array<'py>(x: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let numpy = x.py().import("numpy")?;
    let kwargs = pyo3::types::PyDict::new(x.py());
    kwargs.set_item("dtype", numpy.getattr("float64")?)?;
    let array = numpy
        .call_method("asarray", (x,), Some(&kwargs))
        .map_err(|e| value_error(format!("{name}: expected an array of real numbers ({e})")))?;
    array
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| value_error(format!("{name}: expected an array of real numbers")))
}

/// A matrix argument as python-control reads one: a scalar is 1×1, a 1-D array one row.
pub(crate) fn matrix(x: &Bound<'_, PyAny>, name: &str) -> PyResult<Mat<f64>> {
    let array = as_float_array(x, name)?;
    let view = array.readonly();
    let view = view.as_array();
    let (rows, cols) = match *view.shape() {
        [] => (1, 1),
        [n] => (1, n),
        [n, m] => (n, m),
        ref shape => {
            return Err(value_error(format!(
                "{name}: expected a matrix (a 2-D array), found an array of shape {shape:?}"
            )));
        }
    };
    // In logical (row-major) order, whatever the array's memory layout.
    let values: Vec<f64> = view.iter().copied().collect();
    Ok(Mat::from_fn(rows, cols, |i, j| values[i * cols + j]))
}

/// A vector argument of exactly `N` finite entries (units in `what`).
pub(crate) fn vector<const N: usize>(
    x: &Bound<'_, PyAny>,
    name: &str,
    what: &str,
) -> PyResult<SVector<f64, N>> {
    let rows = vectors::<N>(x, name, what)?;
    match rows {
        Vectors::One(v) => Ok(v),
        Vectors::Many(_) => Err(value_error(format!(
            "{name}: expected {N} numbers ({what}), found a 2-D array"
        ))),
    }
}

/// One vector, or a batch of them (one per row).
pub(crate) enum Vectors<const N: usize> {
    /// A 1-D argument of `N` entries.
    One(SVector<f64, N>),
    /// A 2-D argument of shape (k, `N`).
    Many(Vec<SVector<f64, N>>),
}

/// A vector argument of `N` finite entries, or a 2-D array of shape (k, `N`), one per row.
pub(crate) fn vectors<const N: usize>(
    x: &Bound<'_, PyAny>,
    name: &str,
    what: &str,
) -> PyResult<Vectors<N>> {
    let array = as_float_array(x, name)?;
    let view = array.readonly();
    let view = view.as_array();
    let wrong = || {
        value_error(format!(
            "{name}: expected {N} numbers ({what}) or an array of shape (k, {N}), found shape {:?}",
            view.shape()
        ))
    };
    let values: Vec<f64> = view.iter().copied().collect();
    let out: Vectors<N> = match *view.shape() {
        [n] if n == N => Vectors::One(SVector::from_fn(|i, _| values[i])),
        [k, n] if n == N => Vectors::Many(
            (0..k)
                .map(|row| SVector::from_fn(|i, _| values[row * N + i]))
                .collect(),
        ),
        _ => return Err(wrong()),
    };
    let finite = match &out {
        Vectors::One(v) => v.iter().all(|x| x.is_finite()),
        Vectors::Many(rows) => rows.iter().flatten().all(|x| x.is_finite()),
    };
    if !finite {
        return Err(value_error(format!(
            "{name}: expected finite numbers ({what}), found NaN or infinity"
        )));
    }
    Ok(out)
}

/// A faer matrix as a new numpy array.
pub(crate) fn from_mat<'py>(py: Python<'py>, m: &Mat<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// A fixed-size nalgebra matrix as a new numpy array.
pub(crate) fn from_smatrix<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &SMatrix<f64, R, C>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((R, C), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// One vector or a batch as a numpy array of shape (`N`,) or (k, `N`).
pub(crate) fn from_vectors<'py, const N: usize>(
    py: Python<'py>,
    v: &Vectors<N>,
) -> Bound<'py, PyAny> {
    match v {
        Vectors::One(v) => from_svector(py, v).into_any(),
        Vectors::Many(rows) => Array2::from_shape_fn((rows.len(), N), |(k, i)| rows[k][i])
            .into_pyarray(py)
            .into_any(),
    }
}

/// A fixed-size nalgebra vector as a new numpy array.
pub(crate) fn from_svector<'py, const N: usize>(
    py: Python<'py>,
    v: &SVector<f64, N>,
) -> Bound<'py, PyArray1<f64>> {
    Array1::from_iter(v.iter().copied()).into_pyarray(py)
}

/// Complex numbers as a new numpy array (complex128).
pub(crate) fn from_complex<'py>(
    py: Python<'py>,
    values: &[num_complex::Complex64],
) -> Bound<'py, PyArray1<Complex64>> {
    Array1::from_iter(values.iter().map(|z| Complex64::new(z.re, z.im))).into_pyarray(py)
}
