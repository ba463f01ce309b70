//! `[sensors]`: encoders, gyro, latency and pose fixes (see `crate::sensors`).

use mecanum_sim::{Integrator, SimulationSettings, WheelSpeedMethod};

use super::ScenarioError;
use super::check::{Checker, Range};
use super::raw::{RawSensors, RawSimulation};
use crate::sensors::{
    GyroConfig, MAX_FIX_LATENCY_SAMPLES, MAX_LATENCY, PoseFixConfig, SensorConfig,
};

/// The accepted values of `sensors.wheel_speed_estimate`.
pub const WHEEL_SPEED_ESTIMATES: [&str; 2] = ["difference", "filtered"];

/// Validates `[sensors]` against the run's settings (`raw_simulation` as written, to tell a
/// given `control_period` from the default).
pub(crate) fn build(
    raw: &RawSensors,
    raw_simulation: &RawSimulation,
    simulation: &SimulationSettings,
    check: Checker<'_>,
) -> Result<SensorConfig, ScenarioError> {
    build_at(
        raw,
        raw_simulation.control_period.is_some(),
        simulation,
        check,
        "sensors",
    )
}

/// Validates a sensor table at key path `table` (`sensors` in a scenario file,
/// `configuration[i].sensors` in a study file) against the run's settings;
/// `control_period_given`: whether the run has a control period of its own (a latency needs
/// one). Every error names `table.<key>`.
pub(crate) fn build_at(
    raw: &RawSensors,
    control_period_given: bool,
    simulation: &SimulationSettings,
    check: Checker<'_>,
    table: &str,
) -> Result<SensorConfig, ScenarioError> {
    let at = |key: &str| format!("{table}.{key}");
    let period = simulation.control_period.unwrap_or(simulation.step);
    let encoder_counts = raw
        .encoder_counts
        .as_ref()
        .map(|v| check.value_integer(&at("encoder_counts"), v, 1, i64::from(u32::MAX)))
        .transpose()?
        .map(|counts| u32::try_from(counts).unwrap_or(u32::MAX));
    let encoder_scale_error = match &raw.encoder_scale_error {
        None => [0.0; 4],
        Some(values) => {
            let scale: [f64; 4] = check.array(&at("encoder_scale_error"), values, Range::Finite)?;
            if let Some(i) = scale.iter().position(|&s| s <= -1.0) {
                return Err(check.invalid(
                    &format!("{table}.encoder_scale_error[{i}]"),
                    super::check::toml_number(scale[i]),
                    "a relative radius error > -1 (the effective radius stays positive)",
                ));
            }
            scale
        }
    };
    let non_negative =
        |key: &str, value: Option<f64>| check.number_or(&at(key), value, 0.0, Range::NonNegative);
    let wheel_slip_std = non_negative("wheel_slip_std", raw.wheel_slip_std)?;
    let wheel_speed_estimate = match raw.wheel_speed_estimate.as_deref() {
        None | Some("difference") => {
            if let Some(cutoff) = raw.wheel_speed_cutoff {
                return Err(check.invalid(
                    &at("wheel_speed_cutoff"),
                    super::check::toml_number(cutoff),
                    "no cutoff with the \"difference\" estimate (give wheel_speed_estimate = \"filtered\")",
                ));
            }
            WheelSpeedMethod::Difference
        }
        Some("filtered") => {
            let Some(cutoff) = raw.wheel_speed_cutoff else {
                return Err(check.missing(
                    &at("wheel_speed_cutoff"),
                    "the filter's cutoff frequency, Hz (> 0), with wheel_speed_estimate = \"filtered\"",
                ));
            };
            WheelSpeedMethod::Filtered {
                cutoff: check.number(&at("wheel_speed_cutoff"), cutoff, Range::Positive)?,
            }
        }
        Some(other) => {
            return Err(check.invalid(
                &at("wheel_speed_estimate"),
                format!("{other:?}"),
                format!(
                    "one of {}",
                    super::trajectory::quoted_list(&WHEEL_SPEED_ESTIMATES)
                ),
            ));
        }
    };
    let gyro_given =
        raw.gyro_noise_density.is_some() || raw.gyro_bias.is_some() || raw.gyro_bias_walk.is_some();
    let gyro = GyroConfig {
        noise_density: non_negative("gyro_noise_density", raw.gyro_noise_density)?,
        bias: non_negative("gyro_bias", raw.gyro_bias)?,
        bias_walk: non_negative("gyro_bias_walk", raw.gyro_bias_walk)?,
    };
    let latency = raw
        .latency
        .as_ref()
        .map(|v| check.value_integer(&at("latency"), v, 0, MAX_LATENCY as i64))
        .transpose()?
        .map_or(0, |k| usize::try_from(k).unwrap_or(0));
    let pose_fix = pose_fix(raw, period, check, &at)?;
    let seed = raw
        .seed
        .as_ref()
        .map(|v| check.value_integer(&at("seed"), v, 0, i64::MAX))
        .transpose()?
        .map_or(0, |s| u64::try_from(s).unwrap_or(0));
    let estimated = encoder_counts.is_some()
        || raw.encoder_scale_error.is_some()
        || raw.wheel_slip_std.is_some()
        || raw.wheel_speed_estimate.is_some()
        || gyro_given
        || pose_fix.is_some();
    if matches!(simulation.integrator, Integrator::DormandPrince(_)) {
        let key = if raw.latency.is_some() {
            at("latency")
        } else {
            table.to_owned()
        };
        return Err(check.invalid(
            &key,
            "given",
            "a sampled run: sensors are read once per control period, which needs \
             simulation.integrator = \"rk4\" (Dormand-Prince evaluates the controller in \
             continuous time)",
        ));
    }
    if latency > 0 && !control_period_given {
        return Err(check.invalid(
            &at("latency"),
            latency.to_string(),
            "a latency in control periods, which needs simulation.control_period \
             (give it, or latency = 0)",
        ));
    }
    Ok(SensorConfig {
        encoder_counts,
        encoder_scale_error,
        wheel_slip_std,
        wheel_speed_estimate,
        gyro: gyro_given.then_some(gyro),
        latency,
        pose_fix,
        seed,
        estimated,
    })
}

/// `pose_fix_period`, `pose_fix_std`, `pose_fix_latency`: all or none but the latency.
fn pose_fix(
    raw: &RawSensors,
    period: f64,
    check: Checker<'_>,
    at: &dyn Fn(&str) -> String,
) -> Result<Option<PoseFixConfig>, ScenarioError> {
    let Some(fix_period) = raw.pose_fix_period else {
        for (key, given) in [
            ("pose_fix_std", raw.pose_fix_std.is_some()),
            ("pose_fix_latency", raw.pose_fix_latency.is_some()),
        ] {
            if given {
                return Err(check.missing(
                    &at("pose_fix_period"),
                    format!("the time between pose fixes, s, with {}", at(key)),
                ));
            }
        }
        return Ok(None);
    };
    let fix_period = check.number(&at("pose_fix_period"), fix_period, Range::Positive)?;
    if fix_period < period * (1.0 - 1e-9) {
        return Err(check.invalid(
            &at("pose_fix_period"),
            super::check::toml_number(fix_period),
            format!("at least the control period ({period} s): fixes are read at control samples"),
        ));
    }
    let Some(std) = &raw.pose_fix_std else {
        return Err(check.missing(
            &at("pose_fix_std"),
            format!(
                "the pose fix's standard deviations [m, m, rad], with {}",
                at("pose_fix_period")
            ),
        ));
    };
    let std = check.array(&at("pose_fix_std"), std, Range::Positive)?;
    let latency = check.number_or(
        &at("pose_fix_latency"),
        raw.pose_fix_latency,
        0.0,
        Range::NonNegative,
    )?;
    let longest = MAX_FIX_LATENCY_SAMPLES as f64 * period;
    if latency > longest * (1.0 + 1e-9) {
        return Err(check.invalid(
            &at("pose_fix_latency"),
            super::check::toml_number(latency),
            format!(
                "at most {MAX_FIX_LATENCY_SAMPLES} control periods ({longest} s): the \
                 estimator replays a late fix from a history of that many samples"
            ),
        ));
    }
    Ok(Some(PoseFixConfig {
        period: fix_period,
        std,
        latency,
    }))
}
