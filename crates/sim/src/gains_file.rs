//! The gains file (`gains.json`) that `mecanum design` writes and a robot's control loop reads:
//! [`Gains`] plus what a reader needs to use it correctly (wheel order, units, the control law,
//! the scenario and the version that produced it). Behind the `gains-file` feature (serde,
//! serde_json), so that a controller reads the file with this crate alone (without the design
//! code: `default-features = false, features = ["gains-file"]`). See `docs/embedding.md` and
//! `docs/interfaces.md`.
//!
//! ```
//! use mecanum_model::Robot;
//! use mecanum_sim::gains_file::{GainsFile, read_gains_str};
//! use mecanum_sim::{Gains, HybridLqrSettings};
//!
//! let gains = Gains::design(&Robot::paper(), &HybridLqrSettings::paper())?;
//! let text = GainsFile::new(gains, "paper-circle.toml", "paper-circle").to_json()?;
//! assert_eq!(read_gains_str(&text, "gains.json")?, gains);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::path::Path;

use mecanum_model::{ModelError, Robot, RobotParams};
use serde::{Deserialize, Serialize};

use crate::controller::Gains;
use crate::error::SimError;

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
    "design_model",
    "sample_period",
    "body_mass_matrix",
];

/// Units of the entries, as written under `units`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Units {
    /// Of K.
    pub k: String,
    /// Of V.
    pub v: String,
    /// Of K_p.
    pub kinematic_gain: String,
    /// Of the sample period.
    pub sample_period: String,
    /// Of the pose q = (x, y, θ).
    pub pose: String,
    /// Of wheel speeds.
    pub wheel_speed: String,
    /// Of torques.
    pub torque: String,
    /// Of the design model's parameters.
    pub design_model: String,
}

impl Units {
    /// The units every gains file uses.
    pub fn si() -> Self {
        let s = str::to_owned;
        Units {
            k: s("N m s/rad"),
            v: s("N m s/rad"),
            kinematic_gain: s("1/s"),
            sample_period: s("s"),
            pose: s("m, m, rad"),
            wheel_speed: s("rad/s"),
            torque: s("N m"),
            design_model: s("SI (kg, kg m^2, m, m/s^2, rad/s)"),
        }
    }
}

/// Where the gains came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Source {
    /// The scenario file, as given on the command line.
    pub file: String,
    /// The scenario's name.
    pub name: String,
}

/// A gains file: [`Gains`] with its metadata. Field order is the file's key order
/// ([`GAINS_KEYS`]).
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
            units: Units::si(),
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

/// A gains file that cannot be read or is not a valid gains file. The message names the file
/// and the key at fault (with its index or sub-key: `k[1]`, `design_model.wheel_radius`) and
/// says what was expected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct GainsFileError(pub String);

/// The file as read: every key the writer writes; the metadata that only informs
/// (`generator`, `scenario`, `ros2_wheel_order`, `control_law`, `body_mass_matrix`) may be
/// left out of a hand-written file, the rest is required (`sample_period` as `null` for a
/// continuous design).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGainsFile {
    format: String,
    #[serde(default, rename = "generator")]
    _generator: Option<String>,
    #[serde(default, rename = "scenario")]
    _scenario: Option<Source>,
    wheel_order: Vec<String>,
    #[serde(default, rename = "ros2_wheel_order")]
    _ros2_wheel_order: Option<[String; 4]>,
    #[serde(default)]
    units: Option<Units>,
    #[serde(default, rename = "control_law")]
    _control_law: Option<String>,
    k: [[f64; 4]; 4],
    v: [[f64; 4]; 4],
    kinematic_gain: [f64; 3],
    feedforward: bool,
    design_model: RobotParams,
    // Required although it may be null: a file that forgets it must not become a
    // continuous design silently.
    #[serde(deserialize_with = "Option::deserialize")]
    sample_period: Option<f64>,
    #[serde(default, rename = "body_mass_matrix")]
    _body_mass_matrix: Option<[[f64; 3]; 3]>,
}

/// What each key holds, for messages.
fn expected(key: &str) -> &'static str {
    match key {
        "format" => "the string \"mecanum-gains/1\"",
        "wheel_order" => "[\"FL\", \"FR\", \"RL\", \"RR\"]",
        "k" | "v" => "a 4 x 4 matrix (a list of 4 rows of 4 numbers)",
        "kinematic_gain" => "an array of 3 numbers",
        "feedforward" => "true or false",
        "sample_period" => "null (continuous design) or a number > 0 (s)",
        "design_model" => {
            "the design model's robot parameters (an object with the `[robot]` keys of a \
             scenario)"
        }
        "units" => "the units object `mecanum design` writes",
        "scenario" => "an object with `file` and `name`",
        "body_mass_matrix" => "a 3 x 3 matrix",
        "ros2_wheel_order" | "generator" | "control_law" => "what `mecanum design` writes",
        _ => "a gains file written by `mecanum design`",
    }
}

/// Reads a gains file.
///
/// # Errors
/// [`GainsFileError`] naming the file (and the key at fault) when it cannot be read or is
/// not a valid gains file.
pub fn read_gains_file(path: &Path) -> Result<Gains, GainsFileError> {
    use std::io::Read as _;
    let name = path.display().to_string();
    let cannot_read =
        |e: std::io::Error| GainsFileError(format!("{name}: cannot read the gains file: {e}"));
    let mut text = String::new();
    std::fs::File::open(path)
        .and_then(|file| {
            file.take(MAX_GAINS_FILE_BYTES + 1)
                .read_to_string(&mut text)
        })
        .map_err(cannot_read)?;
    if text.len() as u64 > MAX_GAINS_FILE_BYTES {
        return Err(GainsFileError(format!(
            "{name}: the gains file is larger than {} MiB: expected a gains file as \
             `mecanum design` writes it (a few kB)",
            MAX_GAINS_FILE_BYTES >> 20
        )));
    }
    read_gains_str(&text, &name)
}

/// The largest gains file read, bytes (64 MiB, the bound of every reader of the project; a
/// gains file is a few kB), so that a wrong path such as `/dev/zero` cannot exhaust memory.
pub const MAX_GAINS_FILE_BYTES: u64 = 64 * 1024 * 1024;

/// Parses the text of a gains file; `source` names it in messages. The metadata is checked
/// where a wrong value would mislead (`format`, `wheel_order`, `units`), the gains are
/// validated as [`crate::FixedGainLqr::from_gains`] does (finite entries, K_p ≥ 0, a
/// positive period, a valid design model). The design model's variant is the key `model`, as in a
/// scenario's `[robot]` (files written before it was named so say `variant`, which is read
/// the same).
///
/// # Errors
/// [`GainsFileError`] naming `source` and the key: invalid JSON, an unknown or missing key,
/// a wrong type or shape (with the index at fault), a non-finite gain, an invalid
/// design-model parameter.
pub fn read_gains_str(text: &str, source: &str) -> Result<Gains, GainsFileError> {
    // serde reads a struct from a JSON array too (by position): a gains file is an object.
    if !text.trim_start().starts_with('{') {
        return Err(GainsFileError(format!(
            "{source}: expected a JSON object (a gains file written by `mecanum design`)"
        )));
    }
    let mut deserializer = serde_json::Deserializer::from_str(text);
    let raw: RawGainsFile =
        serde_path_to_error::deserialize(&mut deserializer).map_err(|e| shape_error(source, &e))?;
    deserializer
        .end()
        .map_err(|e| GainsFileError(format!("{source}: not valid JSON: {e}")))?;
    check_metadata(&raw, source)?;
    let gains = Gains {
        k: raw.k,
        v: raw.v,
        kinematic_gain: raw.kinematic_gain,
        feedforward: raw.feedforward,
        design_model: raw.design_model,
        sample_period: raw.sample_period,
    };
    gains.validate().map_err(|e| sim_error(source, e))?;
    Robot::new(gains.design_model).map_err(|e| model_error(source, e))?;
    Ok(gains)
}

fn check_metadata(raw: &RawGainsFile, source: &str) -> Result<(), GainsFileError> {
    let bad = |key: &str, why: String| GainsFileError(format!("{source}: key `{key}`: {why}"));
    if raw.format != GAINS_FORMAT {
        return Err(bad(
            "format",
            format!("expected \"{GAINS_FORMAT}\", found {:?}", raw.format),
        ));
    }
    if raw.wheel_order != PAPER_WHEEL_ORDER {
        return Err(bad(
            "wheel_order",
            format!(
                "expected {PAPER_WHEEL_ORDER:?} (the gains are in the paper's order; reorder \
                 wheels in the robot's driver, not in this file), found {:?}",
                raw.wheel_order
            ),
        ));
    }
    if let Some(units) = &raw.units {
        let si = Units::si();
        let pairs = [
            ("k", &units.k, &si.k),
            ("v", &units.v, &si.v),
            ("kinematic_gain", &units.kinematic_gain, &si.kinematic_gain),
            ("sample_period", &units.sample_period, &si.sample_period),
            ("pose", &units.pose, &si.pose),
            ("wheel_speed", &units.wheel_speed, &si.wheel_speed),
            ("torque", &units.torque, &si.torque),
            ("design_model", &units.design_model, &si.design_model),
        ];
        if let Some((name, found, wanted)) = pairs.into_iter().find(|(_, a, b)| a != b) {
            return Err(bad(
                &format!("units.{name}"),
                format!("expected {wanted:?} (the units of every gains file), found {found:?}"),
            ));
        }
    }
    Ok(())
}

/// A JSON syntax error, or a value of the wrong shape named by its path (`k[1]`,
/// `design_model.wheel_radius`), with what the key holds.
fn shape_error(
    source: &str,
    error: &serde_path_to_error::Error<serde_json::Error>,
) -> GainsFileError {
    let inner = error.inner();
    if inner.is_syntax() || inner.is_eof() {
        return GainsFileError(format!("{source}: not valid JSON: {inner}"));
    }
    let path = error.path().to_string();
    // serde_json's message without its " at line L column C" (added back in our words).
    let message = inner.to_string();
    let message = message
        .rsplit_once(" at line ")
        .map_or(message.as_str(), |(head, _)| head);
    let at = format!("line {}, column {}", inner.line(), inner.column());
    // An unknown key: serde_path_to_error's path ends with it (`extra`,
    // `design_model.extra`).
    if let Some(key) = quoted_after(message, "unknown field ") {
        let name = if path == "." { key } else { path.as_str() };
        let key_names = if path.contains('.') || key == "variant" || key == "model" {
            String::new()
        } else {
            format!(" (expected {})", GAINS_KEYS.join(", "))
        };
        return GainsFileError(format!("{source}: unknown key `{name}`{key_names}"));
    }
    if path == "." {
        if let Some(key) = quoted_after(message, "missing field ") {
            return GainsFileError(format!(
                "{source}: missing key `{key}` (expected {})",
                expected(key)
            ));
        }
        let found = message.replace(", expected struct RawGainsFile", "");
        return GainsFileError(format!(
            "{source}: expected a JSON object (a gains file written by `mecanum design`), {at}: \
             {found}"
        ));
    }
    let top = path
        .split(['.', '['])
        .next()
        .unwrap_or(path.as_str())
        .to_owned();
    GainsFileError(format!(
        "{source}: key `{path}` ({at}): {message}; `{top}` holds {}",
        expected(&top)
    ))
}

/// The text between the backquotes after `prefix` in `message`, if it starts so.
fn quoted_after<'a>(message: &'a str, prefix: &str) -> Option<&'a str> {
    let rest = message.strip_prefix(prefix)?.strip_prefix('`')?;
    rest.split_once('`').map(|(key, _)| key)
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
