//! The plain-data types of the ABI (robot parameters, the enums' values) and the checks of the
//! caller's numbers, in safe code.

use mecanum_model::{ModelVariant, Robot, RobotParams};
use mecanum_sim::{Desaturate, WheelSpeedLimit};
use nalgebra::RealField;

use crate::status::Failure;

/// The dynamic model of the robot parameters (`MecanumRobotParams::model`).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MecanumModel {
    /// The rolling constraint's dynamics (Lagrange–d'Alembert), the default.
    Nonholonomic = 0,
    /// The paper's substituted-constraint method, typos fixed.
    PaperLagrangian = 1,
    /// The paper's equations 13–17 as printed.
    AsPrinted = 2,
}

/// How a wheel-speed command beyond the limit is brought within it (the `desaturate`
/// arguments).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MecanumDesaturate {
    /// Each wheel clipped to ±limit (the direction of travel may bend).
    Clamp = 0,
    /// All four scaled by one factor (the direction of travel is kept).
    Scale = 1,
}

/// The robot's physical parameters, SI units: the `[robot]` keys of a scenario file and the
/// `design_model` of gains.json, field for field. `model` is a `MecanumModel` value.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MecanumRobotParams {
    /// m_r, kg (> 0).
    pub platform_mass: f64,
    /// m_w, kg (≥ 0).
    pub wheel_mass: f64,
    /// I_r, kg m² (> 0).
    pub platform_inertia: f64,
    /// I_w, kg m² (> 0).
    pub wheel_inertia: f64,
    /// r, m (> 0).
    pub wheel_radius: f64,
    /// a, m: half the wheelbase (≥ 0).
    pub half_length: f64,
    /// b, m: half the track (≥ 0, a + b > 0).
    pub half_width: f64,
    /// (h1, h2), m: the mass centre relative to C, body frame.
    pub mass_center_offset: [f64; 2],
    /// μ (≥ 0).
    pub friction_coefficient: f64,
    /// g, m/s² (≥ 0).
    pub gravity: f64,
    /// ε, rad/s: the friction's sign smoothing (> 0).
    pub friction_smoothing: f64,
    /// A `MecanumModel` value.
    pub model: u32,
}

impl From<&RobotParams> for MecanumRobotParams {
    fn from(p: &RobotParams) -> Self {
        Self {
            platform_mass: p.platform_mass,
            wheel_mass: p.wheel_mass,
            platform_inertia: p.platform_inertia,
            wheel_inertia: p.wheel_inertia,
            wheel_radius: p.wheel_radius,
            half_length: p.half_length,
            half_width: p.half_width,
            mass_center_offset: p.mass_center_offset,
            friction_coefficient: p.friction_coefficient,
            gravity: p.gravity,
            friction_smoothing: p.friction_smoothing,
            model: match p.variant {
                ModelVariant::Nonholonomic => MecanumModel::Nonholonomic as u32,
                ModelVariant::PaperLagrangian => MecanumModel::PaperLagrangian as u32,
                ModelVariant::AsPrinted => MecanumModel::AsPrinted as u32,
            },
        }
    }
}

/// The parameters of `params`, checked.
pub(crate) fn robot_params(
    params: &MecanumRobotParams,
    name: &str,
) -> Result<RobotParams, Failure> {
    let variant = match params.model {
        0 => ModelVariant::Nonholonomic,
        1 => ModelVariant::PaperLagrangian,
        2 => ModelVariant::AsPrinted,
        other => {
            return Err(Failure::invalid(format!(
                "`{name}.model` = {other}: expected 0 (nonholonomic), 1 (paper-lagrangian) or 2 \
                 (as-printed)"
            )));
        }
    };
    Ok(RobotParams {
        platform_mass: params.platform_mass,
        wheel_mass: params.wheel_mass,
        platform_inertia: params.platform_inertia,
        wheel_inertia: params.wheel_inertia,
        wheel_radius: params.wheel_radius,
        half_length: params.half_length,
        half_width: params.half_width,
        mass_center_offset: params.mass_center_offset,
        friction_coefficient: params.friction_coefficient,
        gravity: params.gravity,
        friction_smoothing: params.friction_smoothing,
        variant,
    })
}

/// The robot of `params`, validated by the model.
pub(crate) fn robot(params: &MecanumRobotParams, name: &str) -> Result<Robot, Failure> {
    Robot::new(robot_params(params, name)?).map_err(|e| Failure::invalid(format!("`{name}`: {e}")))
}

/// `values` if every entry is finite, else an error naming `name[i]`.
pub(crate) fn finite<T: RealField + Copy + Into<f64>, const N: usize>(
    values: [T; N],
    name: &str,
) -> Result<[T; N], Failure> {
    match values.iter().position(|x| !x.is_finite()) {
        None => Ok(values),
        Some(i) => Err(Failure::invalid(format!(
            "`{name}[{i}]` = {}: expected a finite number",
            values[i].into()
        ))),
    }
}

/// The wheel-speed limit of `max_speed` (finite, > 0) and a `MecanumDesaturate` value.
pub(crate) fn wheel_speed_limit<T: RealField + Copy + Into<f64>>(
    max_speed: T,
    desaturate: u32,
) -> Result<WheelSpeedLimit<T>, Failure> {
    if !(max_speed.is_finite() && max_speed > T::zero()) {
        return Err(Failure::invalid(format!(
            "`max_speed` = {}: expected a finite wheel speed > 0 rad/s",
            max_speed.into()
        )));
    }
    let desaturate = match desaturate {
        0 => Desaturate::Clamp,
        1 => Desaturate::Scale,
        other => {
            return Err(Failure::invalid(format!(
                "`desaturate` = {other}: expected 0 (clamp) or 1 (scale)"
            )));
        }
    };
    Ok(WheelSpeedLimit {
        max_speed,
        desaturate,
    })
}
