//! Planning an excitation run for a robot: the limits of the program from the floor area and
//! the `[actuator]` table, and a closed-loop check on the robot file's (nominal) robot that
//! scales the program down until the run stays inside the floor and the limits.

use std::path::PathBuf;
use std::sync::Arc;

use mecanum_model::RobotParams;
use mecanum_sim::{ActuatorLimits, Recording};
use mecanum_trajectories::TwistTrajectory;

use super::files::{excitation_csv, excitation_toml};
use super::program::{Excitation, ExcitationSettings};
use crate::scenario::{Scenario, TrajectorySpec};

/// The default floor area, m.
pub const DEFAULT_SPACE: [f64; 2] = [3.0, 3.0];

/// The default duration, s.
pub const DEFAULT_DURATION: f64 = 30.0;

/// Top speeds without `[actuator] max_wheel_speed`, m/s and rad/s.
pub const DEFAULT_MAX_SPEED: f64 = 1.0;
/// See [`DEFAULT_MAX_SPEED`].
pub const DEFAULT_MAX_RATE: f64 = 3.0;
/// Top accelerations without `[actuator] max_torque`, m/s² and rad/s².
pub const DEFAULT_MAX_ACCELERATION: f64 = 3.0;
/// See [`DEFAULT_MAX_ACCELERATION`].
pub const DEFAULT_MAX_ANGULAR_ACCELERATION: f64 = 10.0;

/// The share of an actuator limit the program may use (the controller's corrections need the
/// rest).
pub const LIMIT_SHARE: f64 = 0.5;

/// Spacing of the twist samples in `excitation.csv`, s.
pub const SAMPLE_SPACING: f64 = 0.005;

/// Time after the program in the scenario, s (the robot comes to rest).
pub const SETTLE_TIME: f64 = 1.0;

/// Safety distance to the floor's edge beyond the robot's own footprint, m.
pub const EDGE_MARGIN: f64 = 0.2;

/// How a plan failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExciteError {
    /// An option out of range.
    #[error("{option} = {value}: expected {expected}")]
    BadOption {
        /// The option.
        option: &'static str,
        /// Its value.
        value: String,
        /// What was expected.
        expected: String,
    },
    /// The floor area leaves no room.
    #[error(
        "--space {x},{y}: the robot (footprint radius {footprint:.3} m plus {EDGE_MARGIN} m of margin) leaves no room to move; give a floor area of at least {need:.2} m on each side"
    )]
    FloorTooSmall {
        /// Floor x, m.
        x: f64,
        /// Floor y, m.
        y: f64,
        /// The robot's footprint radius, m.
        footprint: f64,
        /// The side needed, m.
        need: f64,
    },
    /// The check run failed (the design, or a diverging run).
    #[error("the closed-loop check of the excitation failed: {0}")]
    CheckRun(String),
}

/// A planned excitation with the files that carry it and what its check run measured.
#[derive(Debug, Clone)]
pub struct ExcitePlan {
    /// The program.
    pub excitation: Excitation,
    /// `excitation.csv`.
    pub csv: String,
    /// `excitation.toml`.
    pub toml: String,
    /// The amplitude factor the check run settled on (1 = the planned limits).
    pub amplitude: f64,
    /// The check run's peak |τ|, N m.
    pub peak_torque: f64,
    /// Its peak |φ̇|, rad/s.
    pub peak_wheel_speed: f64,
    /// Its farthest distance from the start, m.
    pub farthest: f64,
    /// The distance allowed, m.
    pub reach: f64,
}

/// Plans the excitation of `robot` inside `space` (m × m) for `duration` s, within `actuator`.
///
/// # Errors
/// [`ExciteError`] for bad options, a floor too small for the robot, or a failed check run.
pub fn plan(
    robot: &RobotParams,
    actuator: Option<&ActuatorLimits>,
    space: [f64; 2],
    duration: f64,
) -> Result<ExcitePlan, ExciteError> {
    if !(duration.is_finite() && (5.0..=3600.0).contains(&duration)) {
        return Err(ExciteError::BadOption {
            option: "--duration",
            value: format!("{duration}"),
            expected: "a duration in [5, 3600] s".to_owned(),
        });
    }
    if !space.iter().all(|s| s.is_finite() && *s > 0.0) {
        return Err(ExciteError::BadOption {
            option: "--space",
            value: format!("{},{}", space[0], space[1]),
            expected: "two lengths > 0, m".to_owned(),
        });
    }
    let footprint =
        (robot.half_length + robot.wheel_radius).hypot(robot.half_width + robot.wheel_radius);
    let reach = space[0].min(space[1]) / 2.0 - footprint - EDGE_MARGIN;
    if reach < 0.2 {
        return Err(ExciteError::FloorTooSmall {
            x: space[0],
            y: space[1],
            footprint,
            need: 2.0 * (footprint + EDGE_MARGIN + 0.2),
        });
    }
    let l = robot.half_length + robot.half_width;
    let r = robot.wheel_radius;
    let m = robot.platform_mass + 4.0 * robot.wheel_mass + 4.0 * robot.wheel_inertia / (r * r);
    let [h1, h2] = robot.mass_center_offset;
    let i_c = robot.platform_inertia
        + robot.platform_mass * (h1 * h1 + h2 * h2)
        + 4.0 * robot.wheel_mass * (robot.half_length.powi(2) + robot.half_width.powi(2))
        + 4.0 * robot.wheel_inertia * l * l / (r * r);
    let mut settings = ExcitationSettings {
        duration,
        reach,
        max_speed: DEFAULT_MAX_SPEED,
        max_rate: DEFAULT_MAX_RATE,
        max_acceleration: DEFAULT_MAX_ACCELERATION,
        max_angular_acceleration: DEFAULT_MAX_ANGULAR_ACCELERATION,
    };
    if let Some(limits) = actuator {
        if let Some(speed) = limits.max_wheel_speed {
            // |φ̇| ≤ (|v_x| + |v_y| + L |ω|) / r: half the wheel speed for the translation,
            // half for the rotation.
            settings.max_speed = settings.max_speed.min(LIMIT_SHARE * speed * r);
            settings.max_rate = settings.max_rate.min(LIMIT_SHARE * speed * r / l);
        }
        // Four wheels push m a = 4 τ / r and turn I_C ω̇ = 4 L τ / r (the stall torque
        // bounds the torque too; without either, the default accelerations stand).
        let largest = match (limits.max_torque, limits.torque_speed) {
            (Some(max), Some(line)) => Some(max.min(line.stall_torque)),
            (Some(max), None) => Some(max),
            (None, Some(line)) => Some(line.stall_torque),
            (None, None) => None,
        };
        if let Some(largest) = largest {
            let torque = LIMIT_SHARE * largest;
            settings.max_acceleration = settings.max_acceleration.min(4.0 * torque / (r * m));
            settings.max_angular_acceleration = settings
                .max_angular_acceleration
                .min(4.0 * l * torque / (r * i_c));
        }
    }
    let base = Excitation::plan(&settings);
    let mut amplitude = 1.0;
    for _ in 0..8 {
        let excitation = base.scaled(amplitude);
        let csv = excitation_csv(&excitation, SAMPLE_SPACING);
        let toml = excitation_toml(robot, actuator, duration + SETTLE_TIME, "excitation.csv");
        let (peak_torque, peak_wheel_speed, farthest) = check_run(&toml, &csv)?;
        let torque_ratio = actuator
            .and_then(|a| a.max_torque)
            .map_or(0.0, |max| peak_torque / (0.9 * max));
        let speed_ratio = actuator
            .and_then(|a| a.max_wheel_speed)
            .map_or(0.0, |s| peak_wheel_speed / (0.9 * s));
        let reach_ratio = farthest / reach;
        let worst = torque_ratio.max(speed_ratio).max(reach_ratio);
        if worst <= 1.0 {
            return Ok(ExcitePlan {
                excitation,
                csv,
                toml,
                amplitude,
                peak_torque,
                peak_wheel_speed,
                farthest,
                reach,
            });
        }
        amplitude *= 0.95 / worst;
    }
    Err(ExciteError::CheckRun(
        "the run stays beyond the floor or the actuator limits even at a small amplitude"
            .to_owned(),
    ))
}

/// Simulates the excitation scenario on its robot; returns peak |τ|, peak |φ̇| and the
/// farthest distance from the start.
fn check_run(toml: &str, csv: &str) -> Result<(f64, f64, f64), ExciteError> {
    let fail = |e: &dyn std::fmt::Display| ExciteError::CheckRun(e.to_string());
    // The scenario as written, with its twist file given from memory: parse it with a
    // stand-in trajectory at rest at the start, then put the twists in.
    let stand_in = toml.replace(
        "kind = \"twist\"\nfile = \"excitation.csv\"",
        "kind = \"line\"\nvelocity = [0.0, 0.0]",
    );
    let scenario = Scenario::from_toml_str(&stand_in, "excitation.toml", std::path::Path::new(""))
        .map_err(|e| fail(&e))?;
    let twist = TwistTrajectory::from_csv_str(csv, [0.0, 0.0, 0.0]).map_err(|e| fail(&e))?;
    let scenario = scenario
        .with_trajectory(TrajectorySpec::Twist {
            file: PathBuf::from("excitation.csv"),
            twist: Arc::new(twist),
        })
        .map_err(|e| fail(&e))?;
    let output = scenario.run(Recording::FullLog).map_err(|e| fail(&e))?;
    let mut peaks = (0.0f64, 0.0f64, 0.0f64);
    for row in &output.log {
        peaks.0 = peaks.0.max(row.torques.amax());
        peaks.1 = peaks.1.max(row.wheel_speeds.amax());
        peaks.2 = peaks.2.max(row.state.q[0].hypot(row.state.q[1]));
    }
    Ok(peaks)
}
