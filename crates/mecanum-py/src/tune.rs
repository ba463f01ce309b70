//! `mecanum.tune(...)` and `mecanum.design(...)`: the tuner of `mecanum tune` and the gains of
//! `mecanum design`, returned as dicts (the content of `best.json` and `gains.json`) with
//! numpy arrays beside them, instead of written to files.

use std::path::PathBuf;

use mecanum::design::GainsFile;
use mecanum::design::design_gains;
use mecanum::scenario::Scenario;
use mecanum::tuning::report::best_json;
use mecanum::tuning::{
    DEFAULT_EFFORT_WEIGHT, DEFAULT_SEED, Objective, TUNING_METHODS, TuningError, TuningSettings,
    tune as tune_scenarios, with_horizon,
};
use mecanum_aco::Method;
use mecanum_cli::CliError;
use mecanum_cli::commands::tune::{MAX_ANTS, MAX_EVALUATIONS, MAX_ITERATIONS};
use nalgebra::Vector3;
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::from_svector;
use crate::errors::{py_err, to_py, value_error};

/// One path or a list of paths.
#[derive(FromPyObject)]
pub(crate) enum Paths {
    /// A single scenario file.
    One(PathBuf),
    /// Several, whose objectives are averaged.
    Many(Vec<PathBuf>),
}

/// A matrix given as its rows, as a numpy array.
fn from_rows<'py>(py: Python<'py>, rows: &[[f64; 4]; 4]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((4, 4), |(i, j)| rows[i][j]).into_pyarray(py)
}

/// A text as a Python object parsed by `json.loads`.
pub(crate) fn json_loads<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyDict>> {
    Ok(py
        .import("json")?
        .call_method1("loads", (text,))?
        .cast_into::<PyDict>()?)
}

/// A tuning setting as a keyword argument (`horizon = 6: expected …`); other errors as the
/// command line classifies them.
fn setting_error(error: TuningError) -> PyErr {
    match error {
        TuningError::InvalidSetting {
            name,
            value,
            expected,
        } => value_error(format!(
            "{} = {value}: expected {expected}",
            name.replace('-', "_")
        )),
        other => py_err(other),
    }
}

/// The objective named `name` with its parameter, refusing a parameter of another objective.
fn objective(
    name: &str,
    effort_weight: Option<f64>,
    torque_bound: Option<f64>,
) -> PyResult<Objective> {
    let unused = |keyword: &str, value: f64, wanted: &str| {
        value_error(format!(
            "{keyword} = {value}: only used with objective = {wanted:?} (given: objective = \
             {name:?})"
        ))
    };
    if let Some(weight) = effort_weight
        && name != "effort"
    {
        return Err(unused("effort_weight", weight, "effort"));
    }
    if let Some(bound) = torque_bound
        && name != "torque-bound"
    {
        return Err(unused("torque_bound", bound, "torque-bound"));
    }
    let positive = |keyword: &str, value: f64, strict: bool| {
        if value.is_finite() && (value > 0.0 || (!strict && value == 0.0)) {
            Ok(value)
        } else {
            Err(value_error(format!(
                "{keyword} = {value}: expected a finite number {}",
                if strict { "> 0" } else { ">= 0" }
            )))
        }
    };
    match name {
        "paper" => Ok(Objective::Paper),
        "effort" => Ok(Objective::Effort {
            weight: positive(
                "effort_weight",
                effort_weight.unwrap_or(DEFAULT_EFFORT_WEIGHT),
                false,
            )?,
        }),
        "torque-bound" => match torque_bound {
            Some(bound) => Ok(Objective::TorqueBound {
                bound: positive("torque_bound", bound, true)?,
            }),
            None => Err(value_error(
                "objective = \"torque-bound\": requires torque_bound = B, the peak wheel torque \
                 in N m above which the cost grows",
            )),
        },
        other => Err(value_error(format!(
            "objective = {other:?}: expected one of \"paper\", \"effort\", \"torque-bound\""
        ))),
    }
}

/// Checks the colony's size as `mecanum tune` does.
fn check_budget(ants: usize, iterations: usize) -> PyResult<()> {
    if !(1..=MAX_ANTS).contains(&ants) {
        return Err(value_error(format!(
            "ants = {ants}: expected 1 to {MAX_ANTS}"
        )));
    }
    if !(1..=MAX_ITERATIONS).contains(&iterations) {
        return Err(value_error(format!(
            "iterations = {iterations}: expected 1 to {MAX_ITERATIONS}"
        )));
    }
    match ants.checked_mul(iterations) {
        Some(budget) if budget <= MAX_EVALUATIONS => Ok(()),
        _ => Err(value_error(format!(
            "ants = {ants} × iterations = {iterations}: expected at most {MAX_EVALUATIONS:e} \
             cost evaluations in all"
        ))),
    }
}

/// Tunes the diagonals of Q and R (and optionally K_p) of the scenarios' hybrid LQR
/// controller, as `mecanum tune` does; the result is `best.json` as a dict, with the
/// per-iteration history as numpy arrays under `"history"`.
#[pyfunction]
#[pyo3(signature = (
    scenarios, *, method = "graph", ants = 30, iterations = 100, seed = DEFAULT_SEED,
    objective = "paper", effort_weight = None, torque_bound = None,
    tune_kinematic_gain = false, horizon = None
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn tune<'py>(
    py: Python<'py>,
    scenarios: Paths,
    method: &str,
    ants: usize,
    iterations: usize,
    seed: u64,
    objective: &str,
    effort_weight: Option<f64>,
    torque_bound: Option<f64>,
    tune_kinematic_gain: bool,
    horizon: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    check_budget(ants, iterations)?;
    let method = Method::parse_among(method, &TUNING_METHODS)
        .map_err(|e| value_error(format!("method = {method:?}: {e}")))?;
    let paths = match scenarios {
        Paths::One(path) => vec![path],
        Paths::Many(paths) => paths,
    };
    let scenarios = paths
        .iter()
        .map(|path| Scenario::from_toml_path(path))
        .collect::<Result<Vec<_>, _>>()
        .map_err(py_err)?;
    let settings = TuningSettings {
        method,
        ants,
        iterations,
        seed,
        objective: self::objective(objective, effort_weight, torque_bound)?,
        tune_kinematic_gain,
        horizon,
    };
    settings.validate().map_err(setting_error)?;
    if let Some(horizon) = settings.horizon {
        for scenario in &scenarios {
            with_horizon(scenario, horizon).map_err(setting_error)?;
        }
    }
    let result = py
        .detach(|| tune_scenarios(&scenarios, &settings, None))
        .map_err(setting_error)?;
    py.check_signals()?;
    let text = best_json(&result)
        .map_err(|e| to_py(CliError::runtime(format!("cannot encode best.json: {e}"))))?;
    let best = json_loads(py, &text)?;
    let history = PyDict::new(py);
    let records = &result.optimization.history;
    let column = |f: &dyn Fn(&mecanum_aco::IterationRecord) -> f64| {
        Array1::from_iter(records.iter().map(f)).into_pyarray(py)
    };
    history.set_item("iteration", column(&|r| r.iteration as f64))?;
    history.set_item("evaluations", column(&|r| r.evaluations as f64))?;
    history.set_item("best_objective", column(&|r| r.best_cost))?;
    history.set_item("iteration_best", column(&|r| r.iteration_best))?;
    history.set_item(
        "iteration_mean",
        column(&|r| r.iteration_mean.unwrap_or(f64::NAN)),
    )?;
    history.set_item("spread", column(&|r| r.spread))?;
    history.set_item("failures", column(&|r| r.failures as f64))?;
    best.set_item("history", history)?;
    Ok(best)
}

/// The gains of a scenario's hybrid LQR controller, as `mecanum design` computes them.
#[pyfunction]
#[pyo3(signature = (scenario))]
pub(crate) fn design<'py>(py: Python<'py>, scenario: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let scenario = Scenario::from_toml_path(&scenario).map_err(py_err)?;
    let gains = py
        .detach(|| design_gains(&scenario))
        .map_err(|e| to_py(e.into()))?;
    let text = GainsFile::new(gains, scenario.source(), scenario.name())
        .to_json()
        .map_err(|e| to_py(CliError::runtime(format!("cannot encode the gains: {e}"))))?;
    let out = PyDict::new(py);
    out.set_item("K", from_rows(py, &gains.k))?;
    out.set_item("V", from_rows(py, &gains.v))?;
    out.set_item(
        "kinematic_gain",
        from_svector(py, &Vector3::from(gains.kinematic_gain)),
    )?;
    out.set_item("feedforward", gains.feedforward)?;
    out.set_item("sample_period", gains.sample_period)?;
    out.set_item("gains", json_loads(py, &text)?)?;
    Ok(out)
}
