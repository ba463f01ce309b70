//! `[simulation]`: duration, integrator (RK4 step and controller sampling, or Dormand–Prince
//! tolerances) and the settled-metrics window.

use mecanum_sim::{DormandPrinceSettings, Integrator, SimError, SimulationSettings};

use super::ScenarioError;
use super::check::{Checker, Range, toml_number};
use super::raw::RawSimulation;
use super::trajectory::quoted_list;

/// Default `simulation.settling_time`, s, for runs of at least twice its length: the paper
/// quotes its errors "after two seconds" (circle) and "after three seconds" (figure-eight); the
/// settled metrics start at 3 s. Shorter runs default to half their duration
/// ([`default_settling_time`]).
pub const DEFAULT_SETTLING_TIME: f64 = 3.0;

/// The settling time of a run of `duration` s that does not set one: min(3 s, duration / 2).
/// Every run of 6 s or more (the paper's two) keeps the paper's 3 s; a shorter run still has a
/// settled window, its second half, instead of being refused for a default it never asked for.
pub fn default_settling_time(duration: f64) -> f64 {
    DEFAULT_SETTLING_TIME.min(0.5 * duration)
}

/// Relative tolerance of "a whole multiple of the step" (absorbs decimal round-off such as
/// 0.003 / 0.001 = 2.9999999999999996); the same rule as the simulator's.
const MULTIPLE_TOLERANCE: f64 = mecanum_sim::MULTIPLE_TOLERANCE;

/// The accepted values of `simulation.integrator`.
pub const INTEGRATORS: [&str; 2] = ["rk4", "dormand-prince"];

/// `simulation.integrator` and the keys that only the Dormand–Prince integrator takes
/// (`rel_tol`, `abs_tol`, `max_step`); `step` and `control_period` are RK4's only.
fn integrator(raw: &RawSimulation, check: Checker<'_>) -> Result<Integrator, ScenarioError> {
    let kind = raw.integrator.as_deref().unwrap_or("rk4");
    match kind {
        "rk4" => {
            let dp_only = [
                ("simulation.rel_tol", raw.rel_tol),
                ("simulation.abs_tol", raw.abs_tol),
                ("simulation.max_step", raw.max_step),
            ];
            if let Some((key, Some(value))) = dp_only.iter().find(|(_, v)| v.is_some()) {
                return Err(check.invalid(
                    key,
                    toml_number(*value),
                    "no value with simulation.integrator = \"rk4\" (the default): this key \
                     is only accepted with integrator = \"dormand-prince\"",
                ));
            }
            Ok(Integrator::Rk4)
        }
        "dormand-prince" => {
            let rk4_only = [
                ("simulation.step", raw.step),
                ("simulation.control_period", raw.control_period),
            ];
            if let Some((key, Some(value))) = rk4_only.iter().find(|(_, v)| v.is_some()) {
                return Err(check.invalid(
                    key,
                    toml_number(*value),
                    "no value with simulation.integrator = \"dormand-prince\": its step is \
                     adaptive (see max_step) and its controller is evaluated in continuous \
                     time, at every stage, without a sample period",
                ));
            }
            let ode45 = DormandPrinceSettings::ode45();
            let rel_tol = check.number_or(
                "simulation.rel_tol",
                raw.rel_tol,
                ode45.rel_tol,
                Range::Positive,
            )?;
            let abs_tol = check.number_or(
                "simulation.abs_tol",
                raw.abs_tol,
                ode45.abs_tol,
                Range::Positive,
            )?;
            let max_step = match raw.max_step {
                None => None,
                Some(m) => Some(check.number("simulation.max_step", m, Range::Positive)?),
            };
            Ok(Integrator::DormandPrince(DormandPrinceSettings {
                rel_tol,
                abs_tol,
                max_step,
                ..ode45
            }))
        }
        other => Err(check.invalid(
            "simulation.integrator",
            format!("{other:?}"),
            format!("one of {}", quoted_list(&INTEGRATORS)),
        )),
    }
}

/// Validates `[simulation]`; `actuator` comes from `[actuator]`.
pub(crate) fn build(
    raw: &RawSimulation,
    actuator: Option<mecanum_sim::ActuatorLimits>,
    check: Checker<'_>,
) -> Result<SimulationSettings, ScenarioError> {
    let integrator = integrator(raw, check)?;
    let paper = SimulationSettings::paper_circle();
    let duration = check.number_or(
        "simulation.duration",
        raw.duration,
        paper.duration,
        Range::Positive,
    )?;
    let step = check.number_or("simulation.step", raw.step, paper.step, Range::Positive)?;
    if step > duration {
        return Err(check.invalid(
            "simulation.step",
            toml_number(step),
            format!(
                "a step no longer than simulation.duration = {}",
                toml_number(duration)
            ),
        ));
    }
    // Too many steps: the key the file gave is at fault (the duration when it gave both).
    if matches!(integrator, Integrator::Rk4) && duration / step > mecanum_sim::MAX_STEPS {
        let (key, value) = if raw.duration.is_none() {
            ("simulation.step", step)
        } else {
            ("simulation.duration", duration)
        };
        return Err(check.invalid(
            key,
            toml_number(value),
            format!(
                "at most 1e9 steps: simulation.duration / simulation.step = {} / {} = {:e}",
                toml_number(duration),
                toml_number(step),
                duration / step
            ),
        ));
    }
    let control_period = match raw.control_period {
        None => None,
        Some(period) => {
            let period = check.number("simulation.control_period", period, Range::Positive)?;
            let ratio = period / step;
            let whole = ratio.round();
            if whole < 1.0 || (ratio - whole).abs() > MULTIPLE_TOLERANCE * whole {
                return Err(check.invalid(
                    "simulation.control_period",
                    toml_number(period),
                    format!(
                        "a whole multiple (1, 2, 3, ...) of simulation.step = {}",
                        toml_number(step)
                    ),
                ));
            }
            Some(period)
        }
    };
    let settling_time = check.number_or(
        "simulation.settling_time",
        raw.settling_time,
        default_settling_time(duration),
        Range::NonNegative,
    )?;
    // Only a value the file gives can reach the duration (the default is half of it at most).
    if settling_time >= duration {
        return Err(check.invalid(
            "simulation.settling_time",
            toml_number(settling_time),
            format!(
                "a time in [0, simulation.duration = {}) s (omitted, it defaults to min({} s, \
                 duration / 2))",
                toml_number(duration),
                toml_number(DEFAULT_SETTLING_TIME)
            ),
        ));
    }
    let settings = SimulationSettings {
        duration,
        step,
        control_period,
        actuator,
        settling_time,
        integrator,
    };
    // The simulator's own rules (for example its cap on the number of steps) have the last word.
    settings
        .validate()
        .map_err(|e| sim_setting_error(check, e))?;
    Ok(settings)
}

/// Maps the simulator's rejection of a setting to the scenario key.
pub(crate) fn sim_setting_error(check: Checker<'_>, error: SimError) -> ScenarioError {
    match error {
        SimError::InvalidSetting {
            name,
            value,
            expected,
        } => {
            // Controller settings are named `q[2]`, `kinematic_gain[0]`, `design.period`, ...
            let controller_keys = ["q[", "r[", "kinematic_gain", "design"];
            let actuator_keys = [
                "max_torque",
                "stall_torque",
                "free_speed",
                "max_wheel_speed",
            ];
            let key = if actuator_keys.contains(&name) {
                format!("actuator.{name}")
            } else if controller_keys.iter().any(|k| name.starts_with(k)) {
                // The design period is the sample period the file's `design` asked for.
                let name = if name.starts_with("design") {
                    "design"
                } else {
                    name
                };
                format!("controller.{name}")
            } else {
                format!("simulation.{name}")
            };
            check.invalid(&key, toml_number(value), expected)
        }
        other => check.invalid(
            "simulation",
            "(this table)",
            format!("settings the simulator accepts: {other}"),
        ),
    }
}
