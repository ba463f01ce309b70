//! What each configuration's runs measure: the configuration's `sensors` table, checked by the
//! scenario's `[sensors]` checker against the study's settings, or else the scenario's own
//! `[sensors]`, or else the true state.

use super::error::RobustnessError;
use super::setup::StudySetup;
use super::study::{Configuration, Study};
use crate::scenario::check::Checker;
use crate::sensors::SensorConfig;

/// The sensors of configuration `index`: its own table replaces the scenario's `[sensors]`
/// as a whole (no key is merged); without one the scenario's apply; `None`: the controller
/// reads the true state. The seed in the result is a placeholder: each run seeds its sensor
/// stream with [`super::sensor_seed`].
///
/// # Errors
/// [`super::StudyError::InvalidValue`] naming `configuration[index].sensors.<key>` of the
/// study file, for the scenario's `[sensors]` rules (counts ≥ 1, noise ≥ 0, a latency in
/// 0 ..= 16 that needs a control period, a 3-element fix std, …).
pub(super) fn configuration_sensors(
    setup: &StudySetup,
    study: &Study,
    index: usize,
    configuration: &Configuration,
) -> Result<Option<SensorConfig>, RobustnessError> {
    let Some(table) = &configuration.sensors else {
        return Ok(setup.scenario.sensors().copied());
    };
    let simulation = setup.simulation();
    let config = crate::scenario::sensors::build_at(
        &table.raw,
        simulation.control_period.is_some(),
        simulation,
        Checker {
            file: &study.source,
        },
        &format!("configuration[{index}].sensors"),
    )
    .map_err(super::StudyError::from)?;
    Ok(Some(config))
}
