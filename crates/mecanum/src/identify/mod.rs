//! Identification of a robot's dynamics from logged runs: wheel angles and wheel torques in,
//! the `[robot]` parameters with honest 95 % intervals out (`mecanum identify`).
//!
//! For the `nonholonomic` model with m_w, r, a, b, g and ε known, the dynamics are linear in
//! six base parameters β = (m, m_p, m_r h1, m_r h2, I_C, μ m_p) ([`regressor`]). The fit:
//!
//! 1. [`log`]: read the CSV logs (any column order, checked, 64 MiB at most);
//! 2. [`savgol`]: one zero-lag smoothing kernel for both sides of the equations: the torques,
//!    the accelerations (exactly the kernel's second derivative on the angles), the friction
//!    sign and the speed products;
//! 3. [`regressor`]: three rows per smoothed sample (the body-frame equations of motion);
//! 4. [`fit`]: column-scaled least squares by faer's SVD, with the `--fix` constraints
//!    ([`fix`]), refused when the data are weak, and a batch-means covariance;
//! 5. [`parameters`]: the map to the scenario's parameters and the covariance through its
//!    Jacobian;
//! 6. [`validation`] on the held-out last fifth of each log, and [`slip`] detection.
//!
//! `docs/identification.md` derives the regressor and the identifiability and tells a robot's
//! owner what to log.
//!
//! ```no_run
//! use mecanum::identify::{identify, Fixes, IdentificationLog};
//! use mecanum_model::RobotParams;
//!
//! let log = IdentificationLog::from_csv_path("run.csv".as_ref())?;
//! let mut given = RobotParams::paper(); // r, a, b, m_w, g, ε of the robot
//! given.wheel_radius = 0.076;
//! let result = identify(&[log], &given, &Fixes::parse(&["platform_mass=12.4"])?)?;
//! println!("I_w = {:.3e} ± {:.1e}", result.user[2].value, result.user[2].std_error);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod error;
pub mod figure;
pub mod fit;
pub mod fix;
pub mod log;
pub mod parameters;
pub mod regressor;
pub mod report;
pub mod savgol;
pub mod slip;
pub mod student_t;
pub mod validation;

pub use error::{IdentifyError, LogError};
pub use fix::{FixKey, Fixes};
pub use log::IdentificationLog;
pub use slip::SlipReport;
pub use validation::Validation;

use mecanum_model::{ModelVariant, Robot, RobotParams};

use fit::{Fit, Rows};
use parameters::{Known, USER_COUNT};
use regressor::{BASE_COUNT, Geometry};

/// The covariance is estimated from about this many blocks of the fitted data (fewer when
/// [`MIN_BLOCK`] binds: 53 in a 16 s fit). With 20 blocks the batch-means estimate was noisy
/// enough to undercover I_r in the round-trip test; see `docs/identification.md`.
pub const TARGET_BLOCKS: usize = 60;

/// The shortest block, s (several differentiator windows, so that blocks are nearly
/// independent).
pub const MIN_BLOCK: f64 = 4.0 * savgol::WINDOW;

/// One estimated parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The estimate.
    pub value: f64,
    /// Its standard error (batch means).
    pub std_error: f64,
    /// The 95 % interval, value ± t · std_error.
    pub ci95: [f64; 2],
}

/// One smoothed sample of the fit: the equations' left-hand sides and the fitted ones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitSample {
    /// Time, s.
    pub t: f64,
    /// (1/r)(Σ τ, −τ1+τ2+τ3−τ4, −τ1+τ2−τ3+τ4) as logged (smoothed), N.
    pub measured: [f64; 3],
    /// The same from the fitted model, N.
    pub predicted: [f64; 3],
}

/// The result of [`identify`].
#[derive(Debug, Clone, PartialEq)]
pub struct Identification {
    /// The identified robot: the given values with the fitted ones.
    pub robot: RobotParams,
    /// The base parameters, in [`regressor::BASE_KEYS`] order.
    pub base: [Estimate; BASE_COUNT],
    /// Their covariance.
    pub base_covariance: [[f64; BASE_COUNT]; BASE_COUNT],
    /// The user-facing parameters, in [`parameters::USER_KEYS`] order.
    pub user: [Estimate; USER_COUNT],
    /// Their covariance.
    pub user_covariance: [[f64; USER_COUNT]; USER_COUNT],
    /// Their textbook covariance (from σ² (XᵀX)⁻¹), not calibrated here: for comparison only.
    pub user_ols_covariance: [[f64; USER_COUNT]; USER_COUNT],
    /// The fixed parameters.
    pub fixed: Vec<FixKey>,
    /// The fit's statistics.
    pub fit: Fit,
    /// The t quantile of the intervals.
    pub t_quantile: f64,
    /// Per log, the held-out validation (`None` when the held-out part is too short).
    pub validation: Vec<Option<Validation>>,
    /// Per log, the slip found.
    pub slip: Vec<SlipReport>,
    /// The ignored columns of all logs (each once, in order of appearance).
    pub ignored_columns: Vec<String>,
    /// The first log's fitted samples.
    pub fit_series: Vec<FitSample>,
}

/// Why only the `nonholonomic` model is identified.
pub const UNIDENTIFIABLE_REASON: &str = "its equations have no gyroscopic term, so the mass \
    carrying momentum equals the translational inertia (m_p = m) and m_r, I_w, (h1, h2), μ and \
    I_r cannot be separated; identify with model = \"nonholonomic\" (the physically correct \
    dynamics)";

/// Fits the robot of `given` (its r, a, b, m_w, g, ε and model are used; its other values are
/// ignored) to `logs`, with the parameters of `fixes` held.
///
/// # Errors
/// [`IdentifyError::UnidentifiableModel`] for `paper-lagrangian` and `as-printed`;
/// [`IdentifyError::WeakData`] when the logs cannot separate a parameter (a robot at rest);
/// [`IdentifyError::OutOfDomain`] when the fitted values give no valid robot;
/// [`IdentifyError::Numerical`]; a [`LogError`] (as [`IdentifyError::Log`]) for a log too
/// sparse for the differentiator.
pub fn identify(
    logs: &[IdentificationLog],
    given: &RobotParams,
    fixes: &Fixes,
) -> Result<Identification, IdentifyError> {
    if given.variant != ModelVariant::Nonholonomic {
        return Err(IdentifyError::UnidentifiableModel {
            model: given.variant.as_str().to_owned(),
            reason: UNIDENTIFIABLE_REASON.to_owned(),
        });
    }
    let geometry = Geometry {
        wheel_radius: given.wheel_radius,
        half_sum: given.half_length + given.half_width,
        gravity: given.gravity,
        friction_smoothing: given.friction_smoothing,
    };
    let known = Known::of(given);
    let mut fitted = Vec::with_capacity(logs.len());
    let mut held_out = Vec::with_capacity(logs.len());
    for log in logs {
        let n = log.len();
        let split = n - held_out_count(n);
        fitted.push(
            savgol::smooth(log, 0..split, given.friction_smoothing).map_err(IdentifyError::Log)?,
        );
        held_out.push(
            savgol::smooth(log, split..n, given.friction_smoothing).map_err(IdentifyError::Log)?,
        );
    }
    let total: f64 = fitted
        .iter()
        .filter_map(|s| Some(s.t.last()? - s.t.first()?))
        .sum();
    let block_length = (total / TARGET_BLOCKS as f64).max(MIN_BLOCK);
    let mut rows = Rows::default();
    let mut first_block = 0usize;
    for smoothed in &fitted {
        let Some(&start) = smoothed.t.first() else {
            continue;
        };
        let mut last_block = first_block;
        for k in 0..smoothed.t.len() {
            let block = first_block + ((smoothed.t[k] - start) / block_length) as usize;
            last_block = block;
            let x = geometry.smoothed_rows(
                &smoothed.phi_ddot[k],
                &smoothed.friction_sign[k],
                &smoothed.speed_products[k],
            );
            let y = geometry.torque_rows(&smoothed.tau[k]);
            for e in 0..3 {
                rows.x.push(x[e]);
                rows.y.push(y[e]);
                rows.block.push(block);
            }
        }
        first_block = last_block + 1;
    }
    let fit = fit::fit(&rows, fixes, &known)?;
    let t_quantile = student_t::t_quantile(0.975, (fit.blocks.max(2) - 1) as f64);
    let estimate = |value: f64, variance: f64| {
        let std_error = variance.max(0.0).sqrt();
        Estimate {
            value,
            std_error,
            ci95: [
                value - t_quantile * std_error,
                value + t_quantile * std_error,
            ],
        }
    };
    let base = std::array::from_fn(|i| estimate(fit.beta[i], fit.covariance[i][i]));
    let user_values = known.user_parameters(&fit.beta);
    let user_covariance = known.user_covariance(&fit.beta, &fit.covariance);
    let user_ols_covariance = known.user_covariance(&fit.beta, &fit.ols_covariance);
    let fixed_values = fixes.user_values();
    let user: [Estimate; USER_COUNT] = std::array::from_fn(|i| match fixed_values[i] {
        Some(v) => Estimate {
            value: v,
            std_error: 0.0,
            ci95: [v, v],
        },
        None => estimate(user_values[i], user_covariance[i][i]),
    });
    let robot = identified_robot(given, &user)?;
    let model = Robot::new(robot).map_err(|e| IdentifyError::Numerical(e.to_string()))?;
    let validation = logs
        .iter()
        .zip(&held_out)
        .map(|(log, smoothed)| validation::validate(&model, log, smoothed, &geometry))
        .collect();
    let slip = logs
        .iter()
        .map(|log| slip::detect(log, &geometry))
        .collect();
    let mut ignored_columns: Vec<String> = Vec::new();
    for log in logs {
        for column in log.ignored_columns() {
            if !ignored_columns.contains(column) {
                ignored_columns.push(column.clone());
            }
        }
    }
    let fit_series = fitted
        .first()
        .map(|s| {
            (0..s.t.len())
                .map(|k| {
                    let x = geometry.smoothed_rows(
                        &s.phi_ddot[k],
                        &s.friction_sign[k],
                        &s.speed_products[k],
                    );
                    let predicted =
                        x.map(|row| row.iter().zip(&fit.beta).map(|(a, b)| a * b).sum());
                    FitSample {
                        t: s.t[k],
                        measured: geometry.torque_rows(&s.tau[k]),
                        predicted,
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    Ok(Identification {
        robot,
        base,
        base_covariance: fit.covariance,
        user,
        user_covariance,
        user_ols_covariance,
        fixed: fixes.keys(),
        fit,
        t_quantile,
        validation,
        slip,
        ignored_columns,
        fit_series,
    })
}

impl Identification {
    /// The textbook standard error of user-facing parameter `index` (0 for a fixed one).
    pub fn user_ols_std_error(&self, index: usize) -> f64 {
        self.user_ols_covariance[index][index].max(0.0).sqrt()
    }
}

/// The number of a log's `n` samples held out for the validation.
fn held_out_count(n: usize) -> usize {
    (n as f64 * validation::HELD_OUT_FRACTION).round() as usize
}

/// The given parameters with the fitted ones, checked against the model's domains.
fn identified_robot(
    given: &RobotParams,
    user: &[Estimate; USER_COUNT],
) -> Result<RobotParams, IdentifyError> {
    let advice = |what: &str| {
        format!(
            "the log does not determine {what} well enough; excite it more (`mecanum excite`) \
             or hold a known value with --fix"
        )
    };
    for (index, name, what) in [
        (
            0,
            "platform_mass",
            "the mass (accelerate along x and y, turn while translating)",
        ),
        (
            1,
            "platform_inertia",
            "the yaw inertia (accelerate the rotation in both directions)",
        ),
        (
            2,
            "wheel_inertia",
            "m − m_p (translate while rotating, both signs)",
        ),
    ] {
        if user[index].value.is_nan() || user[index].value <= 0.0 {
            return Err(IdentifyError::OutOfDomain {
                parameter: name,
                value: user[index].value,
                std_error: user[index].std_error,
                advice: advice(what),
            });
        }
    }
    let mut robot = *given;
    robot.platform_mass = user[0].value;
    robot.platform_inertia = user[1].value;
    robot.wheel_inertia = user[2].value;
    robot.mass_center_offset = [user[3].value, user[4].value];
    // A friction coefficient indistinguishable from zero can come out slightly negative; the
    // robot file gets the nearest valid value, and the interval says what the data say.
    robot.friction_coefficient = user[5].value.max(0.0);
    Ok(robot)
}
