//! The study file reader: serde reads the closed tables ([`super::study_raw`]), the scenario
//! layer's TOML locator names the key path and line of an unknown key or a wrong type, and its
//! checker validates every value, as for a scenario file; the errors are the scenario layer's,
//! shown as [`StudyError`]s.

use std::path::Path;

use super::error::StudyError;
use super::study::{
    Configuration, ConfigurationSensors, DEFAULT_SAMPLED_DATA_PERIODS, DEFAULT_STUDY_TOML,
    Distribution, MAX_DELAY, MAX_RUNS, ParameterSpreads, SimulationOverrides, Study,
};
use super::study_raw::{RawConfiguration, RawParameters, RawStudy};
use crate::scenario::ScenarioError;
use crate::scenario::check::{Checker, Range, toml_number};
use crate::scenario::locate;

/// Defaults of the top-level keys (documented in `docs/robustness.md`).
const DEFAULT_SEED: u64 = 1;
const DEFAULT_RUNS: usize = 100;
const DEFAULT_ERROR_BOUND: f64 = 0.05;
const DEFAULT_ENVELOPE_INTERVAL: f64 = 0.05;

impl Study {
    /// Reads and validates a study file; `-` reads it from standard input (`<stdin>` in
    /// messages).
    ///
    /// # Errors
    /// [`StudyError::Read`] when the file cannot be read (or standard input is empty or a
    /// terminal), otherwise as [`Study::from_toml_str`].
    pub fn from_toml_path(path: &Path) -> Result<Study, StudyError> {
        let source = crate::source_text::source_name(path);
        let text =
            crate::source_text::read(path, "a TOML study").map_err(|e| StudyError::Read {
                file: source.clone(),
                kind: e.kind(),
                message: e.to_string(),
            })?;
        Study::from_toml_str(&text, &source)
    }

    /// Parses and validates study text; `source` names the file in messages.
    ///
    /// # Errors
    /// A [`StudyError`] naming `source` and the key path: invalid TOML, an unknown key, a wrong
    /// type, a value out of range, a missing or duplicate configuration name.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Study, StudyError> {
        let raw: RawStudy =
            toml::from_str(text).map_err(|e| locate::toml_error(source, text, &e))?;
        Ok(validate(&raw, Checker { file: source })?)
    }

    /// The built-in default study ([`DEFAULT_STUDY_TOML`], named after its file
    /// `fixtures/robustness/default.toml` in messages).
    ///
    /// # Errors
    /// Never for the shipped file (a test parses it); a [`StudyError`] if it were edited into
    /// an invalid state.
    pub fn builtin() -> Result<Study, StudyError> {
        Study::from_toml_str(DEFAULT_STUDY_TOML, "fixtures/robustness/default.toml")
    }
}

/// Validates the file's values.
fn validate(raw: &RawStudy, check: Checker<'_>) -> Result<Study, ScenarioError> {
    let seed = match &raw.seed {
        // Non-negative by the range check.
        Some(v) => check.value_integer("seed", v, 0, i64::MAX)?.unsigned_abs(),
        None => DEFAULT_SEED,
    };
    let runs = match &raw.runs {
        Some(v) => usize::try_from(check.value_integer("runs", v, 1, MAX_RUNS as i64)?)
            .unwrap_or(DEFAULT_RUNS),
        None => DEFAULT_RUNS,
    };
    let distribution = match &raw.distribution {
        None => Distribution::Uniform,
        Some(v) => match check.value_string("distribution", v)? {
            "uniform" => Distribution::Uniform,
            "normal" => Distribution::Normal,
            other => {
                return Err(check.invalid(
                    "distribution",
                    format!("{other:?}"),
                    "\"uniform\" or \"normal\"",
                ));
            }
        },
    };
    let number = |key: &str, value: &Option<toml::Value>, range| {
        value
            .as_ref()
            .map(|v| check.value_number(key, v, range))
            .transpose()
    };
    let error_bound =
        number("error_bound", &raw.error_bound, Range::Positive)?.unwrap_or(DEFAULT_ERROR_BOUND);
    let envelope_interval = number("envelope_interval", &raw.envelope_interval, Range::Positive)?
        .unwrap_or(DEFAULT_ENVELOPE_INTERVAL);
    let simulation = match &raw.simulation {
        None => SimulationOverrides::default(),
        Some(sim) => SimulationOverrides {
            duration: number("simulation.duration", &sim.duration, Range::Positive)?,
            settling_time: number(
                "simulation.settling_time",
                &sim.settling_time,
                Range::NonNegative,
            )?,
            control_period: number(
                "simulation.control_period",
                &sim.control_period,
                Range::Positive,
            )?,
        },
    };
    let sampled_data_periods = match raw.sampled_data.as_ref().and_then(|s| s.periods.as_ref()) {
        None => DEFAULT_SAMPLED_DATA_PERIODS.to_vec(),
        Some(periods) => check.value_list(
            "sampled_data.periods",
            periods,
            Range::Positive,
            "a non-empty array of finite numbers > 0",
        )?,
    };
    let configurations = configurations(raw, check, distribution)?;
    Ok(Study {
        source: check.file.to_owned(),
        seed,
        runs,
        distribution,
        error_bound,
        envelope_interval,
        simulation,
        sampled_data_periods,
        configurations,
    })
}

/// `[[configuration]]`: at least one, unique valid names.
fn configurations(
    raw: &RawStudy,
    check: Checker<'_>,
    distribution: Distribution,
) -> Result<Vec<Configuration>, ScenarioError> {
    let expected = "an array of tables [[configuration]], at least one";
    let items = match &raw.configuration {
        None => return Err(check.missing("configuration", expected)),
        Some(items) if items.is_empty() => {
            return Err(check.invalid("configuration", "[]", expected));
        }
        Some(items) => items,
    };
    let mut out: Vec<Configuration> = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let path = format!("configuration[{i}]");
        let configuration = configuration(item, &path, check, distribution)?;
        if out.iter().any(|c| c.name == configuration.name) {
            return Err(check.invalid(
                &format!("{path}.name"),
                format!("{:?}", configuration.name),
                "a name no other configuration has",
            ));
        }
        out.push(configuration);
    }
    Ok(out)
}

/// One `[[configuration]]` table at key path `path`.
fn configuration(
    raw: &RawConfiguration,
    path: &str,
    check: Checker<'_>,
    distribution: Distribution,
) -> Result<Configuration, ScenarioError> {
    let key = |name: &str| format!("{path}.{name}");
    let name_expected = "a non-empty name of ASCII letters, digits, '-' and '_'";
    let name = match &raw.name {
        None => return Err(check.missing(&key("name"), name_expected)),
        Some(v) => check.value_string(&key("name"), v)?,
    };
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(check.invalid(&key("name"), format!("{name:?}"), name_expected));
    }
    let parameters = parameter_spreads(
        raw.parameters.as_ref(),
        &key("parameters"),
        check,
        distribution,
    )?;
    let pose_noise = match &raw.pose_noise {
        None => [0.0; 3],
        Some(value) => {
            let list = check.value_list(
                &key("pose_noise"),
                value,
                Range::NonNegative,
                "an array of finite numbers >= 0",
            )?;
            <[f64; 3]>::try_from(list.as_slice()).map_err(|_| {
                check.invalid(
                    &key("pose_noise"),
                    value.to_string(),
                    "an array of 3 standard deviations [x m, y m, theta rad], each >= 0",
                )
            })?
        }
    };
    let wheel_speed_noise = match &raw.wheel_speed_noise {
        None => 0.0,
        Some(v) => check.value_number(&key("wheel_speed_noise"), v, Range::NonNegative)?,
    };
    let delay = match &raw.delay {
        None => 0,
        Some(v) => usize::try_from(check.value_integer(&key("delay"), v, 0, MAX_DELAY as i64)?)
            .unwrap_or(0),
    };
    let torque_limit = raw
        .torque_limit
        .as_ref()
        .map(|v| check.value_number(&key("torque_limit"), v, Range::Positive))
        .transpose()?;
    if let Some(seed) = raw.sensors.as_ref().and_then(|table| table.seed.as_ref()) {
        return Err(check.invalid(
            &key("sensors.seed"),
            seed.to_string(),
            "no seed in a study: each run's sensor stream derives from the study's `seed`, \
             the configuration's index and the run's index",
        ));
    }
    let sensors = raw.sensors.clone().map(|raw| ConfigurationSensors { raw });
    Ok(Configuration {
        name: name.to_owned(),
        parameters,
        pose_noise,
        wheel_speed_noise,
        delay,
        torque_limit,
        sensors,
    })
}

/// `parameters` at key path `key`: one spread for every group, or a table of spreads per
/// group; each spread below 1 / the distribution's bound, so that a parameter keeps its sign.
fn parameter_spreads(
    raw: Option<&RawParameters>,
    key: &str,
    check: Checker<'_>,
    distribution: Distribution,
) -> Result<ParameterSpreads, ScenarioError> {
    let limit = 1.0 / distribution.bound();
    let expected = format!(
        "a relative spread in [0, {limit:.4}) for distribution \"{}\" (a perturbed parameter \
         must keep its sign)",
        distribution.name()
    );
    let spread = |key: &str, value: f64| {
        if value.is_finite() && (0.0..limit).contains(&value) {
            Ok(value)
        } else {
            Err(check.invalid(key, toml_number(value), expected.clone()))
        }
    };
    match raw {
        None => Ok(ParameterSpreads::default()),
        Some(RawParameters::Uniform(value)) => Ok(ParameterSpreads::uniform(spread(key, *value)?)),
        Some(RawParameters::Groups(groups)) => {
            let mut spreads = [0.0; 7];
            for (slot, (name, value)) in spreads.iter_mut().zip(groups.entries()) {
                if let Some(value) = value {
                    let key = format!("{key}.{name}");
                    let number = check.value_number(&key, value, Range::Finite)?;
                    *slot = spread(&key, number)?;
                }
            }
            let [
                platform_mass,
                platform_inertia,
                wheel_inertia,
                wheel_mass,
                mass_center_offset,
                wheel_radius,
                friction_coefficient,
            ] = spreads;
            Ok(ParameterSpreads {
                platform_mass,
                platform_inertia,
                wheel_inertia,
                wheel_mass,
                mass_center_offset,
                wheel_radius,
                friction_coefficient,
            })
        }
    }
}
