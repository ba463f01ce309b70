//! The files of `mecanum identify`: `robot.toml`, `identify.json` and `study.toml` (the
//! figure is [`super::figure`]). Renderers only: no I/O.

use serde::Serialize;

use super::parameters::USER_KEYS;
use super::{Estimate, Identification};

/// The largest relative spread a normal robustness study accepts (its draws are truncated at
/// 3σ and must keep every parameter's sign).
pub const MAX_STUDY_SPREAD: f64 = 0.33;

fn number(v: f64) -> String {
    // Rust's shortest round-trip form is valid TOML for finite numbers.
    format!("{v:?}")
}

fn interval(e: &Estimate, fixed: bool) -> String {
    if fixed {
        "fixed (--fix)".to_owned()
    } else {
        format!(
            "95 % interval [{}, {}], standard error {:.3e}",
            number(e.ci95[0]),
            number(e.ci95[1]),
            e.std_error
        )
    }
}

/// `robot.toml`: a complete `[robot]` table, each fitted value with its 95 % interval as a
/// comment. `sources` are the logs' names.
pub fn robot_toml(result: &Identification, sources: &[String]) -> String {
    let p = &result.robot;
    let fixed = |key: &str| result.fixed.iter().any(|k| key.starts_with(k.as_str()));
    let u = &result.user;
    let mut out = String::new();
    out.push_str(&format!(
        "# Identified by `mecanum identify` from {} ({} smoothed samples).\n\
         # The measured values come from the robot file; the others are fitted, with their 95 %\n\
         # intervals (batch-means standard errors, Student's t with {} blocks) in the comments.\n\
         [robot]\n",
        sources.join(", "),
        result.fit.rows / 3,
        result.fit.blocks
    ));
    out.push_str(&format!("model = \"{}\"\n", p.variant.as_str()));
    for (key, value) in [
        ("wheel_radius", p.wheel_radius),
        ("half_length", p.half_length),
        ("half_width", p.half_width),
        ("wheel_mass", p.wheel_mass),
        ("gravity", p.gravity),
        ("friction_smoothing", p.friction_smoothing),
    ] {
        out.push_str(&format!("{key} = {}    # given\n", number(value)));
    }
    for (index, key, value, unit) in [
        (0, "platform_mass", p.platform_mass, "kg"),
        (
            1,
            "platform_inertia",
            p.platform_inertia,
            "kg m², about the mass centre",
        ),
        (2, "wheel_inertia", p.wheel_inertia, "kg m²"),
        (5, "friction_coefficient", p.friction_coefficient, ""),
    ] {
        out.push_str(&format!(
            "{key} = {}    # {}{}{}\n",
            number(value),
            unit,
            if unit.is_empty() { "" } else { "; " },
            interval(&u[index], fixed(key))
        ));
    }
    out.push_str(&format!(
        "mass_center_offset = [{}, {}]    # m; h1: {}; h2: {}\n",
        number(p.mass_center_offset[0]),
        number(p.mass_center_offset[1]),
        interval(&u[3], fixed("mass_center_offset")),
        interval(&u[4], fixed("mass_center_offset"))
    ));
    out
}

#[derive(Serialize)]
struct Scalar {
    value: f64,
    std_error: f64,
    ci95: [f64; 2],
}

#[derive(Serialize)]
struct Pair {
    value: [f64; 2],
    std_error: [f64; 2],
    ci95: [[f64; 2]; 2],
}

fn scalar(e: &Estimate) -> Scalar {
    Scalar {
        value: e.value,
        std_error: e.std_error,
        ci95: e.ci95,
    }
}

fn pair(a: &Estimate, b: &Estimate) -> Pair {
    Pair {
        value: [a.value, b.value],
        std_error: [a.std_error, b.std_error],
        ci95: [a.ci95, b.ci95],
    }
}

#[derive(Serialize)]
struct Parameters {
    platform_mass: Scalar,
    platform_inertia: Scalar,
    wheel_inertia: Scalar,
    mass_center_offset: Pair,
    friction_coefficient: Scalar,
}

#[derive(Serialize)]
struct BaseParameters {
    translational_mass: Scalar,
    momentum_mass: Scalar,
    first_moment: Pair,
    yaw_inertia: Scalar,
    friction_mass: Scalar,
}

#[derive(Serialize)]
struct Covariance {
    keys: Vec<&'static str>,
    matrix: Vec<Vec<f64>>,
}

#[derive(Serialize)]
struct FitStatistics {
    samples: usize,
    rms_residual: f64,
    r_squared: f64,
    condition_number: f64,
}

#[derive(Serialize)]
struct LogValidation {
    log: String,
    span: [f64; 2],
    rms_wheel_speed_error: [f64; 4],
    rms_wheel_speed_error_all: f64,
    rms_wheel_speed: f64,
}

#[derive(Serialize)]
struct ValidationSummary {
    held_out_fraction: f64,
    rms_wheel_speed_error: Option<[f64; 4]>,
    rms_wheel_speed_error_all: Option<f64>,
    logs: Vec<LogValidation>,
}

#[derive(Serialize)]
struct Slip {
    log: String,
    null_space: Vec<[f64; 2]>,
    largest_null_space_drift: f64,
    gyro: Option<Vec<[f64; 2]>>,
    largest_heading_difference: Option<f64>,
}

#[derive(Serialize)]
struct IdentifyJson {
    parameters: Parameters,
    base_parameters: BaseParameters,
    covariance: Covariance,
    fit: FitStatistics,
    validation: ValidationSummary,
    ignored_columns: Vec<String>,
    slip: Vec<Slip>,
}

/// `identify.json` (pretty-printed, fixed key order, final newline).
///
/// # Errors
/// serde_json's message (never for finite numbers).
pub fn identify_json(result: &Identification) -> Result<String, String> {
    let u = &result.user;
    let b = &result.base;
    let logs: Vec<LogValidation> = result
        .validation
        .iter()
        .flatten()
        .map(|v| LogValidation {
            log: v.source.clone(),
            span: v.span,
            rms_wheel_speed_error: v.rms_wheel_speed_error,
            rms_wheel_speed_error_all: v.rms_wheel_speed_error_all,
            rms_wheel_speed: v.rms_wheel_speed,
        })
        .collect();
    // Over all logs: the root of the mean square, weighted by each log's sample count.
    let weights: Vec<f64> = result
        .validation
        .iter()
        .flatten()
        .map(|v| v.series.len() as f64)
        .collect();
    let total: f64 = weights.iter().sum();
    let (per_wheel, all) = if total > 0.0 {
        let per_wheel: [f64; 4] = std::array::from_fn(|w| {
            (logs
                .iter()
                .zip(&weights)
                .map(|(l, n)| n * l.rms_wheel_speed_error[w].powi(2))
                .sum::<f64>()
                / total)
                .sqrt()
        });
        let all = (per_wheel.iter().map(|v| v * v).sum::<f64>() / 4.0).sqrt();
        (Some(per_wheel), Some(all))
    } else {
        (None, None)
    };
    let json = IdentifyJson {
        parameters: Parameters {
            platform_mass: scalar(&u[0]),
            platform_inertia: scalar(&u[1]),
            wheel_inertia: scalar(&u[2]),
            mass_center_offset: pair(&u[3], &u[4]),
            friction_coefficient: scalar(&u[5]),
        },
        base_parameters: BaseParameters {
            translational_mass: scalar(&b[0]),
            momentum_mass: scalar(&b[1]),
            first_moment: pair(&b[2], &b[3]),
            yaw_inertia: scalar(&b[4]),
            friction_mass: scalar(&b[5]),
        },
        covariance: Covariance {
            keys: USER_KEYS.to_vec(),
            matrix: result.user_covariance.iter().map(|r| r.to_vec()).collect(),
        },
        fit: FitStatistics {
            samples: result.fit.rows / 3,
            rms_residual: result.fit.rms_residual,
            r_squared: result.fit.r_squared,
            condition_number: result.fit.condition_number,
        },
        validation: ValidationSummary {
            held_out_fraction: super::validation::HELD_OUT_FRACTION,
            rms_wheel_speed_error: per_wheel,
            rms_wheel_speed_error_all: all,
            logs,
        },
        ignored_columns: result.ignored_columns.clone(),
        slip: result
            .slip
            .iter()
            .map(|s| Slip {
                log: s.source.clone(),
                null_space: s.null_space.clone(),
                largest_null_space_drift: s.largest_null_space_drift,
                gyro: s.gyro.clone(),
                largest_heading_difference: s.largest_heading_difference,
            })
            .collect(),
    };
    serde_json::to_string_pretty(&json)
        .map(|mut s| {
            s.push('\n');
            s
        })
        .map_err(|e| e.to_string())
}

/// The relative standard deviation of each robustness-study group, capped at
/// [`MAX_STUDY_SPREAD`]: (platform_mass, platform_inertia, wheel_inertia, mass_center_offset,
/// friction_coefficient). The offset's is the larger of its two components'.
pub fn study_spreads(result: &Identification) -> [f64; 5] {
    let relative = |e: &Estimate| {
        if e.value == 0.0 {
            if e.std_error == 0.0 {
                0.0
            } else {
                MAX_STUDY_SPREAD
            }
        } else {
            (e.std_error / e.value.abs()).min(MAX_STUDY_SPREAD)
        }
    };
    let u = &result.user;
    [
        relative(&u[0]),
        relative(&u[1]),
        relative(&u[2]),
        relative(&u[3]).max(relative(&u[4])),
        relative(&u[5]),
    ]
}

/// `study.toml`: a robustness study (`mecanum robustness SCENARIO --study study.toml`) whose
/// normal draws have the identified standard errors as relative spreads.
pub fn study_toml(result: &Identification) -> String {
    let [m, i, w, h, mu] = study_spreads(result);
    format!(
        "# The identified robot's uncertainty as a robustness study:\n\
         #   mecanum robustness SCENARIO.toml --study study.toml --out DIR\n\
         # with SCENARIO.toml's [robot] set to robot.toml's. Each parameter group is drawn\n\
         # normally with its relative standard error from `mecanum identify` as the spread\n\
         # (capped at {MAX_STUDY_SPREAD}, the largest a normal study accepts; the offset takes\n\
         # the larger of its two components'). The draws are independent: the fit's\n\
         # correlations (identify.json's covariance) are not kept, which widens the study.\n\
         seed = 1\n\
         runs = 200\n\
         distribution = \"normal\"\n\
         \n\
         [[configuration]]\n\
         name = \"nominal\"\n\
         \n\
         [[configuration]]\n\
         name = \"identified\"\n\
         parameters = {{ platform_mass = {}, platform_inertia = {}, wheel_inertia = {}, \
         wheel_mass = 0.0, mass_center_offset = {}, wheel_radius = 0.0, \
         friction_coefficient = {} }}\n",
        number(m),
        number(i),
        number(w),
        number(h),
        number(mu)
    )
}
