//! The scenario file exactly as written: one serde struct per TOML table, every key optional
//! (defaults are applied during validation, in one place each), unknown keys rejected.
//!
//! Numbers stay `f64` and arrays stay `Vec<f64>` here, so that a wrong length or an
//! out-of-range value is reported by validation with the key path and the expectation rather
//! than by serde's generic "invalid length".

use serde::Deserialize;

/// The whole file.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScenario {
    /// Name used in outputs; default: the file name without extension.
    pub(crate) name: Option<String>,
    /// `[robot]`: a preset or the physical parameters; required (no robot is assumed).
    pub(crate) robot: Option<RawRobot>,
    /// `[trajectory]`: the desired motion; required.
    pub(crate) trajectory: Option<RawTrajectory>,
    /// `[initial]`: the plant's initial state; default: the desired pose at t = 0, at rest.
    #[serde(default)]
    pub(crate) initial: RawInitial,
    /// `[controller]`: the controller and its weights.
    #[serde(default)]
    pub(crate) controller: RawController,
    /// `[simulation]`: integration settings.
    #[serde(default)]
    pub(crate) simulation: RawSimulation,
    /// `[actuator]`: per-wheel torque limits; absent: unlimited.
    pub(crate) actuator: Option<RawActuator>,
    /// `[sensors]`: what the controller measures; absent: the true state.
    pub(crate) sensors: Option<RawSensors>,
}

/// `[sensors]` (see `sensors::build`); every key optional.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSensors {
    /// Counts per wheel revolution after quadrature decoding (an integer >= 1).
    pub(crate) encoder_counts: Option<toml::Value>,
    /// Per-wheel relative error of the effective radius, 4 numbers.
    pub(crate) encoder_scale_error: Option<Vec<f64>>,
    /// Relative standard deviation of each wheel increment.
    pub(crate) wheel_slip_std: Option<f64>,
    /// "difference" | "filtered".
    pub(crate) wheel_speed_estimate: Option<String>,
    /// filtered: cutoff, Hz.
    pub(crate) wheel_speed_cutoff: Option<f64>,
    /// rad/s/√Hz.
    pub(crate) gyro_noise_density: Option<f64>,
    /// rad/s (standard deviation of the turn-on bias).
    pub(crate) gyro_bias: Option<f64>,
    /// rad/s/√s.
    pub(crate) gyro_bias_walk: Option<f64>,
    /// Control periods, an integer in [0, 16].
    pub(crate) latency: Option<toml::Value>,
    /// s.
    pub(crate) pose_fix_period: Option<f64>,
    /// (m, m, rad).
    pub(crate) pose_fix_std: Option<Vec<f64>>,
    /// s.
    pub(crate) pose_fix_latency: Option<f64>,
    /// The sensor stream's seed, an integer >= 0.
    pub(crate) seed: Option<toml::Value>,
}

/// `[actuator]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawActuator {
    /// Largest torque per wheel, N m (required).
    pub(crate) max_torque: Option<f64>,
    /// DC-motor stall torque, N m (with `free_speed`).
    pub(crate) stall_torque: Option<f64>,
    /// DC-motor free speed, rad/s (with `stall_torque`).
    pub(crate) free_speed: Option<f64>,
    /// "clamp" | "scale"; default "clamp".
    pub(crate) desaturate: Option<String>,
    /// Largest wheel speed, rad/s (optional).
    pub(crate) max_wheel_speed: Option<f64>,
}

/// `[robot]`: `preset` and overrides, or every parameter (see `robot::build`).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRobot {
    /// "paper": start from `RobotParams::paper()`; the other keys override it.
    pub(crate) preset: Option<String>,
    /// "nonholonomic" | "paper-lagrangian" | "as-printed" (which dynamic model, see the model
    /// crate's `ModelVariant`).
    pub(crate) model: Option<String>,
    /// m_r, kg.
    pub(crate) platform_mass: Option<f64>,
    /// m_w, kg.
    pub(crate) wheel_mass: Option<f64>,
    /// I_r, kg m², about D.
    pub(crate) platform_inertia: Option<f64>,
    /// I_w, kg m².
    pub(crate) wheel_inertia: Option<f64>,
    /// r, m.
    pub(crate) wheel_radius: Option<f64>,
    /// a, m.
    pub(crate) half_length: Option<f64>,
    /// b, m.
    pub(crate) half_width: Option<f64>,
    /// (h1, h2), m.
    pub(crate) mass_center_offset: Option<Vec<f64>>,
    /// μ.
    pub(crate) friction_coefficient: Option<f64>,
    /// g, m/s².
    pub(crate) gravity: Option<f64>,
    /// Wheel speed (rad/s) over which the Coulomb friction's sign is smoothed.
    pub(crate) friction_smoothing: Option<f64>,
}

/// `[trajectory]`: the union of all kinds' keys; which ones a kind accepts is checked during
/// validation so that the message can name the kind.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTrajectory {
    /// "circle" | "infinity" | "lissajous" | "line" | "waypoints" | "twist" | "polyline";
    /// default "circle".
    pub(crate) kind: Option<String>,
    /// "tangent" or a fixed angle in rad.
    pub(crate) heading: Option<toml::Value>,
    /// circle: centre (x, y), m. infinity, lissajous: centre, m.
    pub(crate) center: Option<Vec<f64>>,
    /// circle: radius, m.
    pub(crate) radius: Option<f64>,
    /// circle: angular rate of the centre point, rad/s.
    pub(crate) angular_rate: Option<f64>,
    /// circle: a number (rad); infinity, lissajous: an array of two (rad).
    pub(crate) phase: Option<toml::Value>,
    /// infinity, lissajous: (A_x, A_y), m.
    pub(crate) amplitude: Option<Vec<f64>>,
    /// infinity, lissajous: (ω_x, ω_y), rad/s.
    pub(crate) rate: Option<Vec<f64>>,
    /// line: position at t = 0, m.
    pub(crate) start: Option<Vec<f64>>,
    /// line: constant velocity, m/s.
    pub(crate) velocity: Option<Vec<f64>>,
    /// waypoints: CSV file, relative to the scenario file's directory.
    pub(crate) file: Option<String>,
    /// waypoints: "natural" | "rest" (the spline's end conditions); default "natural".
    pub(crate) ends: Option<String>,
    /// polyline: the corners [x, y], m, in driving order.
    pub(crate) points: Option<Vec<Vec<f64>>>,
    /// polyline: largest speed along a segment, m/s.
    pub(crate) max_speed: Option<f64>,
    /// polyline: largest acceleration along a segment, m/s².
    pub(crate) max_acceleration: Option<f64>,
    /// polyline, tangent heading: largest turn rate at a corner, rad/s.
    pub(crate) max_turn_rate: Option<f64>,
    /// polyline, tangent heading: largest angular acceleration at a corner, rad/s².
    pub(crate) max_turn_acceleration: Option<f64>,
}

/// `[initial]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawInitial {
    /// (x, y, θ), m and rad.
    pub(crate) pose: Option<Vec<f64>>,
    /// (ẋ, ẏ, θ̇), global frame, m/s and rad/s.
    pub(crate) velocity: Option<Vec<f64>>,
}

/// `[controller]`: the union of both kinds' keys.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawController {
    /// "hybrid-lqr" | "open-loop"; default "hybrid-lqr".
    pub(crate) kind: Option<String>,
    /// hybrid-lqr: diagonal of Q (equation 35).
    pub(crate) q: Option<Vec<f64>>,
    /// hybrid-lqr: diagonal of R (equation 36).
    pub(crate) r: Option<Vec<f64>>,
    /// hybrid-lqr: K_p of the outer loop, 1/s.
    pub(crate) kinematic_gain: Option<Vec<f64>>,
    /// hybrid-lqr: dynamic-model feed-forward.
    pub(crate) feedforward: Option<bool>,
    /// hybrid-lqr: "continuous" | "discrete".
    pub(crate) design: Option<String>,
    /// open-loop: constant wheel torques, N m.
    pub(crate) torque: Option<Vec<f64>>,
    /// Removed: the per-wheel saturation is `actuator.max_torque` now; accepted by the parser
    /// only to be refused with a message naming the new key.
    pub(crate) torque_limit: Option<toml::Value>,
}

/// `[simulation]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSimulation {
    /// s.
    pub(crate) duration: Option<f64>,
    /// RK4 step, s.
    pub(crate) step: Option<f64>,
    /// Controller sample period, s, a whole multiple of `step`.
    pub(crate) control_period: Option<f64>,
    /// Start of the "settled" window of the metrics, s.
    pub(crate) settling_time: Option<f64>,
    /// "rk4" | "dormand-prince"; default "rk4".
    pub(crate) integrator: Option<String>,
    /// dormand-prince only: relative tolerance.
    pub(crate) rel_tol: Option<f64>,
    /// dormand-prince only: absolute tolerance.
    pub(crate) abs_tol: Option<f64>,
    /// dormand-prince only: largest step, s.
    pub(crate) max_step: Option<f64>,
}
