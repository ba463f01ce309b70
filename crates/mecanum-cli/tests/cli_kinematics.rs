//! `mecanum kinematics` as a process: a twist's wheel speeds named in both orders, and back.

use std::process::{Command, Output};

fn kinematics(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("kinematics")
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(output: &Output) -> String {
    assert!(
        output.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// The value after `NAME = ` on the line starting with `prefix`.
fn value(text: &str, prefix: &str, name: &str) -> f64 {
    let line = text
        .lines()
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line {prefix:?} in {text}"));
    let start = line
        .find(&format!("{name} = "))
        .unwrap_or_else(|| panic!("no {name} in {line}"))
        + name.len()
        + 3;
    let rest = &line[start..];
    let end = rest.find([',', ' ']).unwrap_or(rest.len());
    rest[..end].parse().expect("a number")
}

/// Sideways left at 0.1 m/s with the paper's robot (r = 0.05 m): φ̇ = J ν = (−2, 2, 2, −2) in
/// the paper's order (FL, FR, RL, RR), i.e. FL = −2, FR = 2, RR = −2, RL = 2 in ROS 2's.
#[test]
fn twist_to_named_wheel_speeds_and_back() {
    let text = stdout(&kinematics(&["--twist", "0,0.1,0"]));
    let paper = "wheel speeds (rad/s), paper order";
    let ros2 = "wheel speeds (rad/s), ROS 2 order";
    assert!(
        text.contains("paper order (FL, FR, RL, RR): FL = -2, FR = 2, RL = 2, RR = -2"),
        "{text}"
    );
    assert!(
        text.contains("ROS 2 order (FL, FR, RR, RL): FL = -2, FR = 2, RR = -2, RL = 2"),
        "{text}"
    );
    let speeds: Vec<f64> = ["FL", "FR", "RL", "RR"]
        .iter()
        .map(|name| value(&text, paper, name))
        .collect();
    assert_eq!(value(&text, ros2, "RL"), speeds[2]);
    let wheels = speeds
        .iter()
        .map(f64::to_string)
        .collect::<Vec<_>>()
        .join(",");
    let back = stdout(&kinematics(&["--wheels", &wheels]));
    let twist = "twist (body)";
    assert!(value(&back, twist, "v_x").abs() < 1e-12, "{back}");
    assert!((value(&back, twist, "v_y") - 0.1).abs() < 1e-12, "{back}");
    assert!(value(&back, twist, "omega").abs() < 1e-12, "{back}");
    assert!(back.contains("consistent with a rigid motion"), "{back}");
}

/// A wheel wired backwards, or a front and a rear wheel swapped, shows in the null space;
/// the rear pair swapped does not (sideways then reads as a turn: the test of a wiring needs
/// more than one motion).
#[test]
fn wiring_errors_show_in_the_null_space() {
    // Straight ahead (2, 2, 2, 2) with RR's sign flipped: n · φ̇ = 2.
    let text = stdout(&kinematics(&["--wheels", "2,2,2,-2"]));
    assert!(
        (value(&text, "null-space", "phi_dot") - 2.0).abs() < 1e-12,
        "{text}"
    );
    assert!(text.contains("check the wheel order"), "{text}");
    // Sideways (−2, 2, 2, −2) with FL and RL swapped: (2, 2, −2, −2) = 4 n.
    let text = stdout(&kinematics(&["--wheels", "2,2,-2,-2"]));
    assert!(
        (value(&text, "null-space", "phi_dot") - 4.0).abs() < 1e-12,
        "{text}"
    );
    // Sideways with RL and RR swapped, (−2, 2, −2, 2), is a pure turn.
    let text = stdout(&kinematics(&["--wheels", "-2,2,-2,2"]));
    assert!(text.contains("consistent with a rigid motion"), "{text}");
    assert!(value(&text, "twist (body)", "omega").abs() > 0.1, "{text}");
}

#[test]
fn bad_numbers_and_missing_input_exit_with_status_2() {
    for args in [
        &["--twist", "1,2"][..],
        &["--wheels", "1,2,x,4"][..],
        &["--twist", "nan,0,0"][..],
        &[][..],
    ] {
        let output = kinematics(args);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
    }
    let output = kinematics(&["--twist", "-0.1,0,0", "missing.toml"]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("missing.toml"), "{stderr}");
}

/// `--center X,Y`: turning at 1 rad/s about the front-left wheel's contact point (a, b) =
/// (0.2, 0.15) of the paper's robot leaves that wheel still (WPILib's
/// testOffCenterRotationInverseKinematics on this robot): ν of C = (b, −a, 1) = (0.15, −0.2, 1),
/// φ̇ = J ν = (0, 6, −8, 14) rad/s. `--center` without `--twist` is a usage error (status 2).
#[test]
fn twist_about_a_centre_of_rotation() {
    let text = stdout(&kinematics(&["--twist", "0,0,1", "--center", "0.2,0.15"]));
    let paper = "wheel speeds (rad/s), paper order";
    for (name, expected) in [("FL", 0.0), ("FR", 6.0), ("RL", -8.0), ("RR", 14.0)] {
        let got = value(&text, paper, name);
        assert!((got - expected).abs() < 1e-12, "{name}: {got} in {text}");
    }
    let centre = "centre of rotation (body)";
    assert!((value(&text, centre, "v_x") - 0.15).abs() < 1e-15, "{text}");
    assert!((value(&text, centre, "v_y") + 0.2).abs() < 1e-15, "{text}");
    for args in [
        &["--wheels", "1,2,3,4", "--center", "0,0"][..],
        &["--twist", "0,0,1", "--center", "0.2"][..],
    ] {
        assert_eq!(kinematics(args).status.code(), Some(2), "{args:?}");
    }
}
