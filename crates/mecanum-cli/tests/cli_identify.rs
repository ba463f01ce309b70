//! `mecanum identify` and `mecanum excite` as processes: bad input exits 2 naming the file,
//! line and column or the key; weak data exit 1 naming the parameter; a simulated excitation
//! run identifies its robot and writes the four files.

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

fn mecanum(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

const ROBOT: &str = "[robot]\nwheel_radius = 0.06\nhalf_length = 0.2\nhalf_width = 0.18\n\
                     wheel_mass = 0.3\n";

const HEADER: &str = "t,phi_1,phi_2,phi_3,phi_4,tau_1,tau_2,tau_3,tau_4\n";

/// A log of `rows` rows at 1 kHz with wheel angles of a robot accelerating forward.
fn log(rows: usize) -> String {
    let mut text = String::from(HEADER);
    for i in 0..rows {
        let t = i as f64 * 1e-3;
        let phi = 5.0 * t * t;
        text.push_str(&format!("{t},{phi},{phi},{phi},{phi},0.1,0.1,0.1,0.1\n"));
    }
    text
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn identify(dir: &Path, log_text: &str, extra: &[&str]) -> Output {
    fs::write(dir.join("robot.toml"), ROBOT).expect("write");
    fs::write(dir.join("log.csv"), log_text).expect("write");
    let mut args = vec![
        "identify",
        "log.csv",
        "--robot",
        "robot.toml",
        "--out",
        "out",
    ];
    args.extend_from_slice(extra);
    mecanum(&args, dir)
}

#[test]
fn bad_logs_and_fixes_exit_2_naming_the_fault() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let good = log(2000);
    // A time that does not increase, on line 501 (the header is line 1).
    let mut lines: Vec<String> = good.lines().map(str::to_owned).collect();
    lines[500] = lines[499].clone();
    let repeated = lines.join("\n");
    let cases: Vec<(String, Vec<&str>, Vec<&str>)> = vec![
        (
            repeated,
            vec![],
            vec!["log.csv: line 501, column `t`", "strictly increasing"],
        ),
        (
            good.replace("tau_4", "torque_4"),
            vec![],
            vec!["log.csv: line 1: the header has no column `tau_4`"],
        ),
        (
            good.replacen("0.1,0.1,0.1,0.1\n0.001", "0.1,NaN,0.1,0.1\n0.001", 1),
            vec![],
            vec!["log.csv: line 2, column `tau_2`: \"NaN\" is not a finite number"],
        ),
        (
            log(50),
            vec![],
            vec!["log.csv: 50 samples, expected at least 200"],
        ),
        (
            good.clone(),
            vec!["--fix", "mass=3"],
            vec!["--fix \"mass=3\": unknown key `mass`"],
        ),
    ];
    for (text, extra, wanted) in cases {
        let output = identify(dir.path(), &text, &extra);
        assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
        for w in wanted {
            assert!(
                stderr(&output).contains(w),
                "wanted {w:?} in {}",
                stderr(&output)
            );
        }
        assert!(!dir.path().join("out/identify.json").exists());
    }
    // The paper's models are refused with the reason.
    fs::write(
        dir.path().join("paper.toml"),
        format!("{ROBOT}model = \"paper-lagrangian\"\n"),
    )
    .expect("write");
    let output = mecanum(
        &[
            "identify",
            "log.csv",
            "--robot",
            "paper.toml",
            "--out",
            "out",
        ],
        dir.path(),
    );
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(stderr(&output).contains("m_p = m"), "{}", stderr(&output));
}

#[test]
fn a_robot_at_rest_exits_1_naming_what_to_excite() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let mut text = String::from(HEADER);
    for i in 0..3000 {
        text.push_str(&format!("{},0,0,0,0,0,0,0,0\n", i as f64 * 1e-3));
    }
    let output = identify(dir.path(), &text, &[]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    let message = stderr(&output);
    assert!(
        message.contains("cannot separate") && message.contains("m = m_p + 4 I_w / r²"),
        "{message}"
    );
    assert!(message.contains("at rest"), "{message}");
}
