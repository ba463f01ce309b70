//! `mecanum kinematics (--twist VX,VY,WZ [--center X,Y] | --wheels W1,W2,W3,W4) [SCENARIO.toml]`:
//! the wheel speeds of a body twist (equation 2, φ̇ = J ν; with `--center`, the twist is about
//! that body point, WPILib's centre of rotation), named in the paper's order and in ROS 2's,
//! or the twist of four wheel speeds (equation 5, ν = J⁺ φ̇) with the null-space component
//! n · φ̇ that no rigid motion explains (a wheel wired backwards, or a front and a rear wheel
//! swapped, shows up there). The robot is the scenario's, or the paper's without one.

use std::path::PathBuf;

use mecanum_model::ros2::{ROS2_WHEEL_ORDER, to_ros2_wheel_order};
use mecanum_model::{Robot, body_velocity_about, null_direction};
use nalgebra::{Vector2, Vector3, Vector4};

use crate::CliError;
use mecanum::design::{PAPER_WHEEL_ORDER, ROS2_WHEEL_ORDER_NAMES};
use mecanum::scenario::robot_file::{RobotKeys, read_robot};

/// Arguments of `mecanum kinematics`.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("input").required(true).args(["twist", "wheels"])))]
pub struct Args {
    /// Body twist v_x,v_y,omega (m/s, m/s, rad/s; x forward, y left) → the four wheel speeds.
    #[arg(long, value_name = "VX,VY,WZ", allow_hyphen_values = true)]
    pub twist: Option<String>,
    /// Wheel speeds in the paper's order FL,FR,RL,RR (rad/s) → the body twist.
    #[arg(long, value_name = "W1,W2,W3,W4", allow_hyphen_values = true)]
    pub wheels: Option<String>,
    /// With `--twist`: the centre of rotation x,y (body frame, m, relative to the centre C of
    /// the wheel rectangle): the twist is that point's velocity and the turn rate about it.
    #[arg(
        long,
        value_name = "X,Y",
        allow_hyphen_values = true,
        requires = "twist"
    )]
    pub center: Option<String>,
    /// A scenario file whose `[robot]` to use (default: the paper's robot); `-` reads it from
    /// standard input.
    #[arg(value_name = "SCENARIO.toml")]
    pub scenario: Option<PathBuf>,
}

/// Parses `N` comma-separated finite numbers given to `--option`.
fn numbers<const N: usize>(option: &str, text: &str, what: &str) -> Result<[f64; N], CliError> {
    let bad = || {
        CliError::input(format!(
            "--{option} {text:?}: expected {N} comma-separated finite numbers ({what})"
        ))
    };
    let fields: Vec<&str> = text.split(',').map(str::trim).collect();
    if fields.len() != N {
        return Err(bad());
    }
    let mut out = [0.0; N];
    for (value, field) in out.iter_mut().zip(fields) {
        *value = field
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(bad)?;
    }
    Ok(out)
}

/// Refuses values of `--option` whose results overflow (`--twist 1e308,1e308,1e308`): the
/// numbers are finite, but what they give is not.
fn finite<'a>(
    option: &str,
    text: &str,
    mut results: impl Iterator<Item = &'a f64>,
    what: &str,
) -> Result<(), CliError> {
    if results.all(|x| x.is_finite()) {
        return Ok(());
    }
    Err(CliError::input(format!(
        "--{option} {text:?}: the {what} overflow (are not finite) for this robot; expected \
         values whose {what} are finite numbers"
    )))
}

/// The wheel speeds named in one order, `FL = .., FR = .., ...`.
fn named(names: &[&str; 4], speeds: &Vector4<f64>) -> String {
    names
        .iter()
        .zip(speeds.iter())
        .map(|(name, speed)| format!("{name} = {speed}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The report for a twist about the body point `center` (zero: about C): the twist of C when
/// `center` is not C, and the wheel speeds in both orders.
pub fn twist_report(robot: &Robot, twist: &Vector3<f64>, center: &Vector2<f64>) -> String {
    let speeds = robot.wheel_speeds_about(twist, center);
    let ros2 = to_ros2_wheel_order(&speeds);
    let about = if *center == Vector2::zeros() {
        String::new()
    } else {
        let at_c = body_velocity_about(twist, center);
        format!(
            "centre of rotation (body): x = {} m, y = {} m; twist of C: v_x = {} m/s, \
             v_y = {} m/s, omega = {} rad/s\n",
            center.x, center.y, at_c.x, at_c.y, at_c.z
        )
    };
    format!(
        "twist (body): v_x = {} m/s, v_y = {} m/s, omega = {} rad/s\n\
         {about}\
         wheel speeds (rad/s), paper order (FL, FR, RL, RR): {}\n\
         wheel speeds (rad/s), ROS 2 order (FL, FR, RR, RL): {}\n\
         ROS 2 index i is paper index {:?}[i]\n",
        twist.x,
        twist.y,
        twist.z,
        named(&PAPER_WHEEL_ORDER, &speeds),
        named(&ROS2_WHEEL_ORDER_NAMES, &ros2),
        ROS2_WHEEL_ORDER,
    )
}

/// The report for wheel speeds (paper order): the twist, the null-space component and the
/// wheel speeds the twist alone would give.
pub fn wheels_report(robot: &Robot, wheels: &Vector4<f64>) -> String {
    let twist = robot.body_velocity_from_wheels(wheels);
    let null = null_direction().dot(wheels);
    let rigid = robot.wheel_speeds_from_body(&twist);
    let scale = wheels.amax();
    let verdict = if null.abs() <= 1e-9 * scale.max(f64::MIN_POSITIVE) {
        "consistent with a rigid motion".to_owned()
    } else {
        format!(
            "{:.1} % of the largest wheel speed is in the null space: check the wheel order, \
             the signs of the motors and encoders, and slip",
            // The ratio first: 100 |n·φ̇| would overflow for speeds near f64::MAX.
            100.0 * (null.abs() / scale)
        )
    };
    format!(
        "wheel speeds (rad/s), paper order (FL, FR, RL, RR): {}\n\
         twist (body): v_x = {} m/s, v_y = {} m/s, omega = {} rad/s\n\
         null-space component n . phi_dot = {} rad/s (n = (1, 1, -1, -1)/2): {}\n\
         wheel speeds of that twist (rad/s): {}\n",
        named(&PAPER_WHEEL_ORDER, wheels),
        twist.x,
        twist.y,
        twist.z,
        null,
        verdict,
        named(&PAPER_WHEEL_ORDER, &rigid),
    )
}

/// Runs `mecanum kinematics`.
///
/// # Errors
/// [`CliError::Input`] for malformed numbers or a bad scenario.
pub fn run(args: &Args) -> Result<(), CliError> {
    let (robot, label) = match &args.scenario {
        Some(path) => {
            // Only `[robot]` is needed: a robot-only file (no `[trajectory]`) will do.
            let (params, source) = read_robot(path, RobotKeys::Complete)?;
            let robot = Robot::new(params)
                .map_err(|e| CliError::input(format!("{source}: [robot]: {e}")))?;
            (robot, format!("the robot of {source}"))
        }
        None => (Robot::paper(), "the paper's robot".to_owned()),
    };
    let params = robot.params();
    crate::outln!(
        "{label}: r = {} m, a + b = {} m",
        params.wheel_radius,
        params.half_length + params.half_width
    )?;
    // clap's `requires` is not enforced inside the twist/wheels group: checked here.
    if args.center.is_some() && args.twist.is_none() {
        return Err(CliError::input(
            "--center needs --twist: a centre of rotation belongs to a twist, not to measured \
             wheel speeds"
                .to_owned(),
        ));
    }
    let report = match (&args.twist, &args.wheels) {
        (Some(text), _) => {
            let twist = numbers::<3>("twist", text, "v_x, v_y in m/s and omega in rad/s")?;
            let center = match &args.center {
                Some(text) => numbers::<2>("center", text, "x, y in m, body frame")?,
                None => [0.0, 0.0],
            };
            let speeds = robot.wheel_speeds_about(&Vector3::from(twist), &Vector2::from(center));
            finite("twist", text, speeds.iter().chain(&twist), "wheel speeds")?;
            twist_report(&robot, &Vector3::from(twist), &Vector2::from(center))
        }
        (None, Some(text)) => {
            let wheels = numbers::<4>("wheels", text, "rad/s, in the order FL, FR, RL, RR")?;
            let twist = robot.body_velocity_from_wheels(&Vector4::from(wheels));
            let rigid = robot.wheel_speeds_from_body(&twist);
            let null = null_direction().dot(&Vector4::from(wheels));
            let results = twist.iter().chain(&rigid).chain([&null]);
            finite("wheels", text, results, "twist and null-space component")?;
            wheels_report(&robot, &Vector4::from(wheels))
        }
        (None, None) => {
            return Err(CliError::input(
                "give --twist VX,VY,WZ or --wheels W1,W2,W3,W4",
            ));
        }
    };
    crate::out!("{report}")?;
    Ok(())
}
