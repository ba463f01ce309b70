//! # mecanum-py
//!
//! The Python package `mecanum` (module `mecanum._mecanum`, re-exported by
//! `python/mecanum/__init__.py`): the toolkit with numpy arrays in and out, following
//! python-control's names and return orders where they overlap.
//!
//! - [`riccati`]: `lqr`, `dlqr` → `(K, S, E)`; `care`, `dare` → `(X, L, G)`;
//!   `riccati_report` → the solver's diagnostics (mecanum-lqr).
//! - [`robot`]: `Robot` (mecanum-model): kinematics, mass matrix, forward and inverse dynamics.
//! - [`simulate`]: `simulate(path)`, `simulate_toml(text, name)` → `Simulation` (the columns of
//!   `log.csv` as arrays, `summary.json` as a dict), stopped by Ctrl-C ([`interrupt`]).
//! - [`tune`]: `tune(...)` (`best.json` as a dict) and `design(...)` (the gains).
//!
//! Errors go through the command line's policy ([`errors`]): bad input raises `ValueError`,
//! a failure at run time `RuntimeError`, each with the command line's message. Long calls
//! release the GIL. The Python-facing documentation is `docs/python.md` and the stubs in
//! `python/mecanum/__init__.pyi`.

mod arrays;
mod errors;
mod identify;
mod interrupt;
mod riccati;
mod robot;
mod simulate;
mod tune;

use pyo3::prelude::*;

/// The extension module `mecanum._mecanum`.
#[pymodule]
fn _mecanum(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(riccati::lqr, m)?)?;
    m.add_function(wrap_pyfunction!(riccati::dlqr, m)?)?;
    m.add_function(wrap_pyfunction!(riccati::care, m)?)?;
    m.add_function(wrap_pyfunction!(riccati::dare, m)?)?;
    m.add_function(wrap_pyfunction!(riccati::riccati_report, m)?)?;
    m.add_class::<robot::PyRobot>()?;
    m.add_class::<simulate::Simulation>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate_path, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate_toml, m)?)?;
    m.add_function(wrap_pyfunction!(tune::tune, m)?)?;
    m.add_function(wrap_pyfunction!(tune::design, m)?)?;
    m.add_function(wrap_pyfunction!(identify::identify, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
