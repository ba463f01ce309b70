//! The gains file (`gains.json`) that `mecanum design` writes and a robot's control loop reads:
//! [`mecanum_sim::Gains`] plus what a reader needs to use it correctly (wheel order, units,
//! the control law, the scenario and the version that produced it). See `docs/embedding.md`
//! and `docs/interfaces.md`.
//!
//! ```
//! use mecanum::design::{GainsFile, read_gains_str};
//! use mecanum_model::Robot;
//! use mecanum_sim::{Gains, HybridLqrSettings};
//!
//! let gains = Gains::design(&Robot::paper(), &HybridLqrSettings::paper())?;
//! let file = GainsFile::new(gains, "paper-circle.toml", "paper-circle");
//! let text = file.to_json()?;
//! assert_eq!(read_gains_str(&text, "gains.json")?, gains);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::path::Path;

use mecanum_model::{ModelError, Robot};
use mecanum_sim::{Gains, SimError};
use serde::Serialize;
use serde_json::{Map, Value};

mod error;

pub use error::GainsFileError;

/// The value of the `format` key: the name and the version of this file layout.
pub const GAINS_FORMAT: &str = "mecanum-gains/1";

/// The paper's wheel order (the rows of J, equation 1), which every wheel-indexed entry uses.
pub const PAPER_WHEEL_ORDER: [&str; 4] = ["FL", "FR", "RL", "RR"];

/// ROS 2 `mecanum_drive_controller`'s wheel order, for reference: reorder with
/// `mecanum_model::ros2::ROS2_WHEEL_ORDER` before sending torques to it.
pub const ROS2_WHEEL_ORDER_NAMES: [&str; 4] = ["FL", "FR", "RR", "RL"];

/// The control law the gains are for, in words (the `control_law` key).
pub const CONTROL_LAW: &str = "tau = V * J * R(theta) * (qdot_d + Kp .* e) - K * phi_dot \
     [+ inverse_dynamics(q, qdot, qddot_d + Kp .* (qdot_d - qdot)) if feedforward], \
     e = q_d - q with e_theta wrapped to (-pi, pi]";

/// Every key of a gains file, in the order it is written.
pub const GAINS_KEYS: [&str; 14] = [
    "format",
    "generator",
    "scenario",
    "wheel_order",
    "ros2_wheel_order",
    "units",
    "control_law",
    "k",
    "v",
    "kinematic_gain",
    "feedforward",
    "sample_period",
    "design_model",
    "body_mass_matrix",
];

/// Units of the entries, as written under `units`.
#[derive(Debug, Clone, Serialize)]
pub struct Units {
    /// Of K and V.
    pub k: &'static str,
    /// Of V.
    pub v: &'static str,
    /// Of K_p.
    pub kinematic_gain: &'static str,
    /// Of the sample period.
    pub sample_period: &'static str,
    /// Of the pose q = (x, y, θ).
    pub pose: &'static str,
    /// Of wheel speeds.
    pub wheel_speed: &'static str,
    /// Of torques.
    pub torque: &'static str,
    /// Of the design model's parameters.
    pub design_model: &'static str,
}

const UNITS: Units = Units {
    k: "N m s/rad",
    v: "N m s/rad",
    kinematic_gain: "1/s",
    sample_period: "s",
    pose: "m, m, rad",
    wheel_speed: "rad/s",
    torque: "N m",
    design_model: "SI (kg, kg m^2, m, m/s^2, rad/s)",
};

/// Where the gains came from.
#[derive(Debug, Clone, Serialize)]
pub struct Source {
    /// The scenario file, as given on the command line.
    pub file: String,
    /// The scenario's name.
    pub name: String,
}

/// A gains file: [`Gains`] with its metadata. Field order is the file's key order.
#[derive(Debug, Clone, Serialize)]
pub struct GainsFile {
    /// [`GAINS_FORMAT`].
    pub format: &'static str,
    /// `mecanum <version>`.
    pub generator: String,
    /// The scenario the gains were designed for.
    pub scenario: Source,
    /// [`PAPER_WHEEL_ORDER`].
    pub wheel_order: [&'static str; 4],
    /// [`ROS2_WHEEL_ORDER_NAMES`].
    pub ros2_wheel_order: [&'static str; 4],
    /// The units of every entry.
    pub units: Units,
    /// [`CONTROL_LAW`].
    pub control_law: &'static str,
    /// The gains (k, v, kinematic_gain, feedforward, design_model, sample_period).
    #[serde(flatten)]
    pub gains: Gains,
    /// M_b of the design model (kg, kg m, kg m²), for a reader that implements the
    /// feed-forward itself; informational (the reader recomputes it from `design_model`).
    pub body_mass_matrix: [[f64; 3]; 3],
}

impl GainsFile {
    /// The file for `gains`, designed from the scenario `file` named `name`.
    pub fn new(gains: Gains, file: &str, name: &str) -> Self {
        let body_mass_matrix = match Robot::new(gains.design_model) {
            Ok(robot) => {
                let m = robot.body_mass_matrix();
                std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
            }
            Err(_) => [[f64::NAN; 3]; 3],
        };
        Self {
            format: GAINS_FORMAT,
            generator: format!("mecanum {}", env!("CARGO_PKG_VERSION")),
            scenario: Source {
                file: file.to_owned(),
                name: name.to_owned(),
            },
            wheel_order: PAPER_WHEEL_ORDER,
            ros2_wheel_order: ROS2_WHEEL_ORDER_NAMES,
            units: UNITS,
            control_law: CONTROL_LAW,
            gains,
            body_mass_matrix,
        }
    }

    /// The file's text: pretty-printed JSON, floats in their shortest round-trip form, one
    /// trailing newline.
    ///
    /// # Errors
    /// When serde_json cannot encode the values.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        let mut text = serde_json::to_string_pretty(self)?;
        text.push('\n');
        Ok(text)
    }
}

/// Reads a gains file.
///
/// # Errors
/// [`GainsFileError`] naming the file (and the key at fault) when it cannot be read or is
/// not a valid gains file.
pub fn read_gains_file(path: &Path) -> Result<Gains, GainsFileError> {
    let name = path.display().to_string();
    let text = crate::source_text::read_file(path)
        .map_err(|e| GainsFileError(format!("{name}: cannot read the gains file: {e}")))?;
    read_gains_str(&text, &name)
}

/// Parses the text of a gains file; `source` names it in messages. Metadata keys are checked
/// where a wrong value would mislead (`format`, `wheel_order`), the gains are validated by
/// [`mecanum_sim::FixedGainLqr::from_gains`]'s checks (finite entries, a valid design model).
///
/// # Errors
/// [`GainsFileError`] naming `source` and the key: invalid JSON, an unknown or missing key,
/// a wrong type or shape, a non-finite gain, an invalid design-model parameter.
pub fn read_gains_str(text: &str, source: &str) -> Result<Gains, GainsFileError> {
    let bad = |key: &str, why: String| GainsFileError(format!("{source}: key `{key}`: {why}"));
    let value: Value = serde_json::from_str(text)
        .map_err(|e| GainsFileError(format!("{source}: not valid JSON: {e}")))?;
    let Value::Object(object) = value else {
        return Err(GainsFileError(format!(
            "{source}: expected a JSON object (a gains file written by `mecanum design`)"
        )));
    };
    if let Some(key) = object.keys().find(|k| !GAINS_KEYS.contains(&k.as_str())) {
        return Err(GainsFileError(format!(
            "{source}: unknown key `{key}` (expected {})",
            GAINS_KEYS.join(", ")
        )));
    }
    match object.get("format") {
        Some(Value::String(s)) if s == GAINS_FORMAT => {}
        Some(other) => {
            return Err(bad(
                "format",
                format!("expected \"{GAINS_FORMAT}\", found {other}"),
            ));
        }
        None => return Err(missing(source, "format", "\"mecanum-gains/1\"")),
    }
    if let Some(order) = object.get("wheel_order") {
        let expected = serde_json::json!(PAPER_WHEEL_ORDER);
        if *order != expected {
            return Err(bad(
                "wheel_order",
                format!(
                    "expected {expected} (the gains are in the paper's order; reorder wheels \
                     in the robot's driver, not in this file), found {order}"
                ),
            ));
        }
    }
    let gains = Gains {
        k: field(
            &object,
            source,
            "k",
            "a 4 x 4 matrix (a list of 4 rows of 4 numbers)",
        )?,
        v: field(
            &object,
            source,
            "v",
            "a 4 x 4 matrix (a list of 4 rows of 4 numbers)",
        )?,
        kinematic_gain: field(&object, source, "kinematic_gain", "an array of 3 numbers")?,
        feedforward: field(&object, source, "feedforward", "true or false")?,
        sample_period: field(
            &object,
            source,
            "sample_period",
            "null (continuous design) or a number > 0 (s)",
        )?,
        design_model: field(
            &object,
            source,
            "design_model",
            "the design model's robot parameters (an object)",
        )?,
    };
    gains
        .validate()
        .map_err(|e| sim_error(source, e))
        .and_then(|()| {
            Robot::new(gains.design_model)
                .map(|_| ())
                .map_err(|e| model_error(source, e))
        })?;
    Ok(gains)
}

fn missing(source: &str, key: &str, expected: &str) -> GainsFileError {
    GainsFileError(format!("{source}: missing key `{key}` ({expected})"))
}

/// One required key, deserialized; a missing key (but `sample_period` may be null) and a
/// wrong type are errors naming the key.
fn field<T: serde::de::DeserializeOwned>(
    object: &Map<String, Value>,
    source: &str,
    key: &str,
    expected: &str,
) -> Result<T, GainsFileError> {
    let value = object
        .get(key)
        .ok_or_else(|| missing(source, key, expected))?;
    serde_json::from_value(value.clone()).map_err(|e| {
        GainsFileError(format!(
            "{source}: key `{key}`: expected {expected}, found {}: {e}",
            short(value)
        ))
    })
}

/// A JSON value for messages, cut to 60 characters.
fn short(value: &Value) -> String {
    let text = value.to_string();
    if text.chars().count() > 60 {
        format!("{}…", text.chars().take(60).collect::<String>())
    } else {
        text
    }
}

fn sim_error(source: &str, error: SimError) -> GainsFileError {
    match error {
        SimError::InvalidSetting {
            name,
            value,
            expected,
        } => GainsFileError(format!(
            "{source}: key `{name}` = {value}: expected {expected}"
        )),
        other => GainsFileError(format!("{source}: {other}")),
    }
}

fn model_error(source: &str, error: ModelError) -> GainsFileError {
    match error {
        ModelError::InvalidParameter {
            name,
            value,
            expected,
        } => GainsFileError(format!(
            "{source}: key `design_model.{name}` = {value}: expected {expected}"
        )),
        other => GainsFileError(format!("{source}: key `design_model`: {other}")),
    }
}

#[cfg(test)]
mod tests;
