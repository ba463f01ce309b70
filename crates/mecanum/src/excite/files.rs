//! The files of `mecanum excite`: `excitation.csv` (a `kind = "twist"` trajectory file) and
//! `excitation.toml` (a scenario that follows it with the project's controller).

use std::fmt::Write;

use mecanum_model::RobotParams;
use mecanum_sim::{ActuatorLimits, Desaturate};

use super::program::Excitation;

fn number(v: f64) -> String {
    format!("{v:?}")
}

/// `excitation.csv`: `t,v_x,v_y,omega` every `spacing` s, ending with a zero row.
pub fn excitation_csv(excitation: &Excitation, spacing: f64) -> String {
    let mut out = String::from(
        "# The excitation program of `mecanum excite`: body twists held until the next row.\n\
         t,v_x,v_y,omega\n",
    );
    for sample in excitation.samples(spacing) {
        let [vx, vy, w] = sample.twist;
        let _ = writeln!(out, "{:?},{:?},{:?},{:?}", sample.t, vx, vy, w);
    }
    out
}

/// `excitation.toml`: the robot, its actuator limits, the twist trajectory `file` from the
/// start (0, 0) at heading 0, the paper's hybrid LQR with the feed-forward, and a 1 ms RK4
/// run of `duration` s.
pub fn excitation_toml(
    robot: &RobotParams,
    actuator: Option<&ActuatorLimits>,
    duration: f64,
    file: &str,
) -> String {
    let mut out = String::from(
        "# The excitation run planned by `mecanum excite`: the robot follows excitation.csv closed\n\
         # loop from (0, 0) at heading 0, the centre of the floor area. On the robot: log\n\
         # t, phi_1..phi_4 and tau_1..tau_4 (and gyro_z) at 500 Hz or faster, then run\n\
         # `mecanum identify LOG.csv --robot ROBOT.toml --out DIR`. In simulation:\n\
         # `mecanum simulate excitation.toml --out DIR` writes such a log.\n\
         name = \"excitation\"\n\n[robot]\n",
    );
    let [h1, h2] = robot.mass_center_offset;
    let _ = writeln!(out, "model = \"{}\"", robot.variant.as_str());
    for (key, value) in [
        ("platform_mass", robot.platform_mass),
        ("wheel_mass", robot.wheel_mass),
        ("platform_inertia", robot.platform_inertia),
        ("wheel_inertia", robot.wheel_inertia),
        ("wheel_radius", robot.wheel_radius),
        ("half_length", robot.half_length),
        ("half_width", robot.half_width),
        ("friction_coefficient", robot.friction_coefficient),
        ("gravity", robot.gravity),
        ("friction_smoothing", robot.friction_smoothing),
    ] {
        let _ = writeln!(out, "{key} = {}", number(value));
    }
    let _ = writeln!(out, "mass_center_offset = [{}, {}]", number(h1), number(h2));
    let _ = write!(
        out,
        "\n[trajectory]\nkind = \"twist\"\nfile = \"{file}\"\nstart = [0.0, 0.0]\nheading = 0.0\n\
         \n[controller]\nkind = \"hybrid-lqr\"\nfeedforward = true\n"
    );
    if let Some(a) = actuator {
        let _ = write!(out, "\n[actuator]\n");
        if let Some(max_torque) = a.max_torque {
            let _ = writeln!(out, "max_torque = {}", number(max_torque));
        }
        if let Some(line) = a.torque_speed {
            let _ = write!(
                out,
                "stall_torque = {}\nfree_speed = {}\n",
                number(line.stall_torque),
                number(line.free_speed)
            );
        }
        let _ = writeln!(
            out,
            "desaturate = \"{}\"",
            match a.desaturate {
                Desaturate::Clamp => "clamp",
                Desaturate::Scale => "scale",
            }
        );
        if let Some(speed) = a.max_wheel_speed {
            let _ = writeln!(out, "max_wheel_speed = {}", number(speed));
        }
    }
    let _ = write!(
        out,
        "\n[simulation]\nduration = {}\nstep = 0.001\n",
        number(duration)
    );
    out
}
