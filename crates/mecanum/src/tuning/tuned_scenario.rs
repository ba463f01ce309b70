//! A tuned scenario file: the scenario's own text with the tuned `controller.q`, `controller.r`
//! and (when tuned) `controller.kinematic_gain` written in, every other line (comments
//! included) kept as it was. `mecanum tune --write-scenarios DIR` writes one per scenario.

use std::path::Path;

use toml_edit::{Array, DocumentMut, Item, Value};

use mecanum_sim::HybridLqrSettings;

use crate::scenario::{Scenario, ScenarioError, TrajectorySpec};

/// Why a tuned scenario cannot be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TunedScenarioError {
    /// The scenario text is not a TOML document `toml_edit` can edit (it was read as a
    /// scenario, so this would be a disagreement between the two TOML parsers).
    #[error("{file}: cannot edit the scenario text: {message}")]
    Edit {
        /// The scenario's source name.
        file: String,
        /// The parser's message.
        message: String,
    },
    /// `controller` is not a table.
    #[error("{file}: key `controller`: expected a table to write the tuned weights into")]
    ControllerNotATable {
        /// The scenario's source name.
        file: String,
    },
    /// The written text does not read back as the scenario with the tuned weights.
    #[error("{file}: the tuned scenario does not read back: {source}")]
    ReadBack {
        /// The scenario's source name.
        file: String,
        /// Why.
        #[source]
        source: Box<ScenarioError>,
    },
}

/// The tuned weights that go into a scenario file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TunedWeights {
    /// diag(Q).
    pub q: [f64; 4],
    /// diag(R).
    pub r: [f64; 4],
    /// K_p, one value for x, y and θ, when it was tuned; otherwise the scenario's own stays.
    pub kinematic_gain: Option<f64>,
}

/// `text`, the scenario `scenario` was read from (named `file` in messages), with the tuned
/// weights written in. A relative waypoint or twist file is rewritten as the path the scenario
/// resolved it to, made absolute, so that the tuned file reads the same trajectory from
/// wherever it is written. The result is read back and checked to be `scenario` with the tuned
/// weights.
///
/// # Errors
/// [`TunedScenarioError`] when the text cannot be edited or the result does not read back.
///
/// ```
/// use std::path::Path;
/// use mecanum::scenario::Scenario;
/// use mecanum::tuning::tuned_scenario::{TunedWeights, tuned_scenario_text};
///
/// let text = "[robot]\npreset = \"paper\"\n\n[trajectory]\nkind = \"circle\"\n\n\
///             [controller]\nq = [1.0, 2.0, 3.0, 4.0]   # diag(Q)\nr = [1.0, 1.0, 1.0, 1.0]\n";
/// let scenario = Scenario::from_toml_str(text, "circle.toml", Path::new(""))?;
/// let weights = TunedWeights { q: [12.5, 27.0, 18.0, 14.5], r: [4.0, 6.0, 7.0, 7.5],
///                              kinematic_gain: Some(3.5) };
/// let tuned = tuned_scenario_text(text, "circle.toml", &scenario, &weights)?;
/// assert!(tuned.contains("q = [12.5, 27.0, 18.0, 14.5]   # diag(Q)"));
/// assert!(tuned.contains("kinematic_gain = [3.5, 3.5, 3.5]"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn tuned_scenario_text(
    text: &str,
    file: &str,
    scenario: &Scenario,
    weights: &TunedWeights,
) -> Result<String, TunedScenarioError> {
    let mut document: DocumentMut =
        text.parse()
            .map_err(|e: toml_edit::TomlError| TunedScenarioError::Edit {
                file: file.to_owned(),
                message: e.message().to_owned(),
            })?;
    let controller = document
        .entry("controller")
        .or_insert_with(toml_edit::table)
        .as_table_like_mut()
        .ok_or_else(|| TunedScenarioError::ControllerNotATable {
            file: file.to_owned(),
        })?;
    replace_array(controller, "q", &weights.q);
    replace_array(controller, "r", &weights.r);
    if let Some(gain) = weights.kinematic_gain {
        replace_array(controller, "kinematic_gain", &[gain; 3]);
    }
    if let Some(resolved) = trajectory_file(scenario)
        && let Some(trajectory) = document
            .get_mut("trajectory")
            .and_then(Item::as_table_like_mut)
        && trajectory.contains_key("file")
    {
        let absolute = std::path::absolute(resolved).unwrap_or_else(|_| resolved.to_path_buf());
        replace_value(
            trajectory,
            "file",
            Value::from(absolute.display().to_string()),
        );
    }
    let tuned = document.to_string();
    check_read_back(&tuned, file, scenario, weights)?;
    Ok(tuned)
}

/// The trajectory file a scenario read, as it resolved it.
fn trajectory_file(scenario: &Scenario) -> Option<&Path> {
    match scenario.trajectory() {
        TrajectorySpec::Waypoints { file, .. } | TrajectorySpec::Twist { file, .. } => {
            Some(file.as_path())
        }
        _ => None,
    }
}

/// Sets `key` to the array `values`, keeping the old value's surrounding whitespace and
/// trailing comment.
fn replace_array(table: &mut dyn toml_edit::TableLike, key: &str, values: &[f64]) {
    let array: Array = values.iter().copied().collect();
    replace_value(table, key, Value::Array(array));
}

/// Sets `key` to `value`, with the old value's decor (the spaces around it and the comment
/// after it) when there was one.
fn replace_value(table: &mut dyn toml_edit::TableLike, key: &str, mut value: Value) {
    if let Some(old) = table.get(key).and_then(Item::as_value) {
        *value.decor_mut() = old.decor().clone();
    } else {
        value.decor_mut().set_prefix(" ");
    }
    table.insert(key, Item::Value(value));
}

/// The tuned text must read as a scenario with the same name, robot, simulation settings and
/// controller as `scenario`, but for the tuned weights.
fn check_read_back(
    tuned: &str,
    file: &str,
    scenario: &Scenario,
    weights: &TunedWeights,
) -> Result<(), TunedScenarioError> {
    let read_back = |source: ScenarioError| TunedScenarioError::ReadBack {
        file: file.to_owned(),
        source: Box::new(source),
    };
    let reread = Scenario::from_toml_str(tuned, file, Path::new("")).map_err(read_back)?;
    let mut expected = scenario
        .with_weights(weights.q, weights.r)
        .map_err(read_back)?;
    if let (Some(gain), Some(settings)) = (weights.kinematic_gain, expected.hybrid_lqr()) {
        expected = expected
            .with_hybrid_lqr(HybridLqrSettings {
                kinematic_gain: [gain; 3],
                ..*settings
            })
            .map_err(read_back)?;
    }
    let same = reread.name() == expected.name()
        && reread.robot() == expected.robot()
        && reread.simulation() == expected.simulation()
        && reread.hybrid_lqr() == expected.hybrid_lqr();
    if same {
        return Ok(());
    }
    Err(read_back(ScenarioError::InvalidValue {
        file: file.to_owned(),
        key: "controller".to_owned(),
        value: format!("{:?}", reread.hybrid_lqr()),
        expected: format!("the tuned settings {:?}", expected.hybrid_lqr()),
    }))
}
