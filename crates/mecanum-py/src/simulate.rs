//! `mecanum.simulate(path)` and `mecanum.simulate_toml(text, name)`: a scenario run, as
//! `mecanum simulate` runs it, returned as a [`Simulation`] (the log's columns as numpy
//! arrays, the summary as a dict and as the exact text of `summary.json`) instead of written
//! to files. Nothing is written, so the library installs no signal handler; Ctrl-C stops the
//! run ([`crate::interrupt`]).

use std::path::{Path, PathBuf};

use mecanum::scenario::report::summary_json;
use mecanum::scenario::{Scenario, ScenarioRunError};
use mecanum_cli::CliError;
use mecanum_cli::commands::simulate::MAX_LOGGED_STEPS;
use mecanum_model::Robot;
use mecanum_sim::{LogRow, Recording, SimulationOutput, simulate};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{py_err, to_py};
use crate::interrupt::{Interruptible, on_main_thread};

/// The log's columns, in `log.csv`'s order (`mecanum::scenario::report::LOG_HEADER`): their
/// names ([`COLUMN_NAMES`]) and the values of a row ([`row_values`]), from one list.
macro_rules! log_columns {
    (|$row:ident| $($name:literal => $value:expr,)*) => {
        /// The column names, in `log.csv`'s order.
        const COLUMN_NAMES: [&str; 25] = [$($name),*];

        /// A row's values in the order of [`COLUMN_NAMES`], written out (no call per value).
        #[inline]
        fn row_values($row: &LogRow) -> [f64; 25] {
            [$($value),*]
        }
    };
}

log_columns! {
    |r|
    "t" => r.t,
    "x" => r.state.q.x,
    "y" => r.state.q.y,
    "theta" => r.state.q.z,
    "x_dot" => r.state.q_dot.x,
    "y_dot" => r.state.q_dot.y,
    "theta_dot" => r.state.q_dot.z,
    "x_d" => r.reference.pose.x,
    "y_d" => r.reference.pose.y,
    "theta_d" => r.reference.pose.z,
    "e_x" => r.error.x,
    "e_y" => r.error.y,
    "e_theta" => r.error.z,
    "phi_dot_1" => r.wheel_speeds[0],
    "phi_dot_2" => r.wheel_speeds[1],
    "phi_dot_3" => r.wheel_speeds[2],
    "phi_dot_4" => r.wheel_speeds[3],
    "tau_1" => r.torques[0],
    "tau_2" => r.torques[1],
    "tau_3" => r.torques[2],
    "tau_4" => r.torques[3],
    "phi_1" => r.state.phi[0],
    "phi_2" => r.state.phi[1],
    "phi_3" => r.state.phi[2],
    "phi_4" => r.state.phi[3],
}

/// The result of a run: one numpy array (float64) per column of `log.csv`, one entry per
/// integration step (t = 0 included), and the summary.
#[pyclass(name = "Simulation", module = "mecanum", frozen)]
pub(crate) struct Simulation {
    columns: Vec<(&'static str, Py<PyArray1<f64>>)>,
    rows: usize,
    summary_json: String,
    summary: Py<PyDict>,
}

#[pymethods]
impl Simulation {
    /// The column names, in `log.csv`'s order.
    #[getter]
    fn columns(&self) -> Vec<&'static str> {
        self.columns.iter().map(|(name, _)| *name).collect()
    }

    /// `summary.json` as a dict (a new copy each time).
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.summary.bind(py).copy()
    }

    /// The exact text `mecanum simulate` writes as `summary.json`.
    #[getter]
    fn summary_json(&self) -> &str {
        &self.summary_json
    }

    /// The column `name` (`sim["tau_1"]`).
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.column(py, name)
            .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(name.to_owned()))
    }

    /// The column `name` as an attribute (`sim.tau_1`).
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.column(py, name).ok_or_else(|| {
            pyo3::exceptions::PyAttributeError::new_err(format!(
                "'Simulation' object has no attribute or column {name:?}"
            ))
        })
    }

    /// Rows of the log (integration steps + 1).
    fn __len__(&self) -> usize {
        self.rows
    }

    fn __contains__(&self, name: &str) -> bool {
        self.columns.iter().any(|(n, _)| *n == name)
    }

    fn __dir__(&self) -> Vec<&'static str> {
        let mut names = vec!["columns", "summary", "summary_json", "to_dict", "to_pandas"];
        names.extend(self.columns.iter().map(|(name, _)| *name));
        names
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let scenario = self
            .summary
            .bind(py)
            .get_item("scenario")
            .ok()
            .flatten()
            .map_or_else(String::new, |s| s.to_string());
        format!(
            "<mecanum.Simulation of {scenario}: {} rows, columns {}>",
            self.rows,
            self.columns().join(", ")
        )
    }

    /// The columns as a dict of numpy arrays, in `log.csv`'s order.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (name, array) in &self.columns {
            dict.set_item(*name, array.bind(py))?;
        }
        Ok(dict)
    }

    /// The log as a pandas DataFrame (requires pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|e| {
            pyo3::exceptions::PyImportError::new_err(format!(
                "Simulation.to_pandas needs pandas (pip install pandas): {e}"
            ))
        })?;
        pandas.call_method1("DataFrame", (self.to_dict(py)?,))
    }
}

impl Simulation {
    fn column<'py>(&self, py: Python<'py>, name: &str) -> Option<Bound<'py, PyArray1<f64>>> {
        self.columns
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, array)| array.bind(py).clone())
    }

    /// The columns of `log` and the summary of `scenario`'s run.
    fn new(py: Python<'_>, scenario: &Scenario, output: &SimulationOutput) -> PyResult<Self> {
        let text = summary_json(scenario, &output.metrics).map_err(|e| {
            to_py(CliError::runtime(format!(
                "cannot encode summary.json: {e}"
            )))
        })?;
        let summary = py
            .import("json")?
            .call_method1("loads", (&text,))?
            .cast_into::<PyDict>()?
            .unbind();
        let log = &output.log;
        // One pass over the log (about 250 bytes a row, 4 MB for a lap of the paper's circle):
        // each row is read once, while it is in cache, into all 25 columns.
        let mut values: Vec<Vec<f64>> = COLUMN_NAMES
            .iter()
            .map(|_| Vec::with_capacity(log.len()))
            .collect();
        for row in log {
            for (column, value) in values.iter_mut().zip(row_values(row)) {
                column.push(value);
            }
        }
        let columns = COLUMN_NAMES
            .iter()
            .zip(values)
            .map(|(name, column)| (*name, column.into_pyarray(py).unbind()))
            .collect();
        Ok(Self {
            columns,
            rows: log.len(),
            summary_json: text,
            summary,
        })
    }
}

/// Refuses a logged run longer than `mecanum simulate` logs ([`MAX_LOGGED_STEPS`]), before it
/// starts, as bad input.
fn check_log_size(scenario: &Scenario) -> Result<(), CliError> {
    let sim = scenario.simulation();
    let steps = (sim.duration / sim.step).ceil();
    if steps > MAX_LOGGED_STEPS {
        return Err(CliError::input(format!(
            "{}: keys `simulation.duration` = {:?}, `simulation.step` = {:?}: expected at most \
             {MAX_LOGGED_STEPS:e} logged steps (duration / step), found {steps:e}; use a \
             longer step or a shorter duration, or log=False for the summary alone",
            scenario.source(),
            sim.duration,
            sim.step
        )));
    }
    Ok(())
}

/// Runs `scenario` as `Scenario::run` does (the controller designed on the scenario's robot,
/// simulated on the same robot), through [`Interruptible`]: without the GIL, stopped by
/// Ctrl-C.
fn run(py: Python<'_>, scenario: &Scenario, log: bool) -> PyResult<Simulation> {
    if log {
        check_log_size(scenario).map_err(to_py)?;
    }
    let recording = if log {
        Recording::FullLog
    } else {
        Recording::MetricsOnly
    };
    let polls = on_main_thread(py)?;
    let trajectory = Interruptible::new(scenario.trajectory().trajectory(), polls);
    let result = py.detach(|| run_through(scenario, &trajectory, recording));
    if let Some(raised) = trajectory.take_raised() {
        return Err(raised);
    }
    let output = result.map_err(py_err)?;
    // A signal that arrived after the last poll is raised now, as Python would have.
    py.check_signals()?;
    Simulation::new(py, scenario, &output)
}

/// `Scenario::run` with `trajectory` in place of the scenario's own (the same values).
fn run_through(
    scenario: &Scenario,
    trajectory: &Interruptible<'_>,
    recording: Recording,
) -> Result<SimulationOutput, ScenarioRunError> {
    let wrap = |error| ScenarioRunError {
        file: scenario.source().to_owned(),
        error,
    };
    let plant = Robot::new(*scenario.robot()).map_err(|e| wrap(e.into()))?;
    let mut controller = scenario.controller_for_run()?;
    simulate(
        &plant,
        controller.as_controller(),
        trajectory,
        *scenario.initial(),
        scenario.simulation(),
        recording,
    )
    .map_err(wrap)
}

/// Runs the scenario file at `path` (`-` reads standard input), as `mecanum simulate` does.
#[pyfunction]
#[pyo3(name = "simulate", signature = (path, *, log = true))]
pub(crate) fn simulate_path(py: Python<'_>, path: PathBuf, log: bool) -> PyResult<Simulation> {
    let scenario = Scenario::from_toml_path(&path).map_err(py_err)?;
    run(py, &scenario, log)
}

/// Runs the scenario in `text`, named `name` in messages; a relative waypoint file is
/// resolved against `base_dir` (default: the current directory).
#[pyfunction]
#[pyo3(signature = (text, name = "<string>", *, base_dir = None, log = true))]
pub(crate) fn simulate_toml(
    py: Python<'_>,
    text: &str,
    name: &str,
    base_dir: Option<PathBuf>,
    log: bool,
) -> PyResult<Simulation> {
    let base = base_dir.unwrap_or_default();
    let scenario = Scenario::from_toml_str(text, name, Path::new(&base)).map_err(py_err)?;
    run(py, &scenario, log)
}
