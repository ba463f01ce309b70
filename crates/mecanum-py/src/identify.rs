//! `mecanum.identify(logs, robot, fix=None)`: the fit of `mecanum identify`, returned as a dict
//! (the content of `identify.json`) with the texts of `robot.toml` and `study.toml` beside it,
//! instead of written to files.

use std::path::PathBuf;

use mecanum::identify::report::{identify_json, robot_toml, study_toml};
use mecanum::identify::{Fixes, IdentificationLog, identify as fit};
use mecanum::scenario::robot_file::{RobotKeys, read_robot};
use mecanum_cli::CliError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{py_err, to_py, value_error};
use crate::tune::{Paths, json_loads};

/// A `fix` value: one number, or the two of `mass_center_offset`.
#[derive(FromPyObject)]
enum FixValue {
    /// A scalar parameter.
    One(f64),
    /// `mass_center_offset`'s (h1, h2).
    Many(Vec<f64>),
}

/// The `fix` dict as the command line's `--fix KEY=VALUE` arguments (numbers in their
/// shortest round-trip form, so the values are the same bits), so that the checks and their
/// messages are the command line's.
fn fix_arguments(fix: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<String>> {
    let Some(fix) = fix else {
        return Ok(Vec::new());
    };
    let mut arguments = Vec::with_capacity(fix.len());
    for (key, value) in fix.iter() {
        let key: String = key
            .extract()
            .map_err(|_| value_error("fix: expected a dict with str keys"))?;
        let value: FixValue = value.extract().map_err(|_| {
            value_error(format!(
                "fix[{key:?}]: expected a number, or two numbers for mass_center_offset"
            ))
        })?;
        let text = match value {
            FixValue::One(x) => format!("{x:?}"),
            FixValue::Many(xs) => xs
                .iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(","),
        };
        arguments.push(format!("{key}={text}"));
    }
    Ok(arguments)
}

/// Fits the dynamic parameters of the robot in `robot` (a scenario or robot-only file: its
/// measured keys) to the logged runs `logs` (one path or a list), holding the parameters in
/// `fix` (`{"platform_mass": 10.2}`), as `mecanum identify` does. Returns `identify.json` as a
/// dict, plus `"robot_toml"` and `"study_toml"`: the texts of the files the command writes.
/// The fit runs without the GIL.
#[pyfunction]
#[pyo3(signature = (logs, robot, *, fix = None))]
pub(crate) fn identify<'py>(
    py: Python<'py>,
    logs: Paths,
    robot: PathBuf,
    fix: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let fixes = Fixes::parse(&fix_arguments(fix.as_ref())?).map_err(py_err)?;
    let (given, _source) = read_robot(&robot, RobotKeys::Measurable).map_err(py_err)?;
    let paths = match logs {
        Paths::One(path) => vec![path],
        Paths::Many(paths) => paths,
    };
    let logs = paths
        .iter()
        .map(|path| IdentificationLog::from_csv_path(path))
        .collect::<Result<Vec<_>, _>>()
        .map_err(py_err)?;
    let result = py.detach(|| fit(&logs, &given, &fixes)).map_err(py_err)?;
    let sources: Vec<String> = logs.iter().map(|log| log.source().to_owned()).collect();
    let json = identify_json(&result).map_err(|e| to_py(CliError::runtime(e)))?;
    let dict = json_loads(py, &json)?;
    dict.set_item("robot_toml", robot_toml(&result, &sources))?;
    dict.set_item("study_toml", study_toml(&result))?;
    Ok(dict)
}
