//! `mecanum simulate` end to end: outputs as in docs/interfaces.md, determinism, exit statuses
//! and messages for bad scenarios, and no partial output on failure.
//!
//! Runs use shortened copies of the fixtures (0.5 s instead of a lap) to keep the opt-level-1
//! test build fast; the code path is the same.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use mecanum::scenario::report::LOG_HEADER;

const HEADER: &str = "t,x,y,theta,x_dot,y_dot,theta_dot,x_d,y_d,theta_d,e_x,e_y,e_theta,\
phi_dot_1,phi_dot_2,phi_dot_3,phi_dot_4,tau_1,tau_2,tau_3,tau_4,phi_1,phi_2,phi_3,phi_4";

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/scenarios")
        .join(name)
}

/// The fixture's text with each `(from, to)` replacement applied (each must occur).
fn edited_fixture(name: &str, edits: &[(&str, &str)]) -> String {
    let mut text = fs::read_to_string(fixture(name)).expect("fixture readable");
    for (from, to) in edits {
        assert!(text.contains(from), "{name} has no `{from}`");
        text = text.replacen(from, to, 1);
    }
    text
}

/// paper-circle.toml cut to 0.5 s.
fn short_circle() -> String {
    edited_fixture(
        "paper-circle.toml",
        &[
            ("duration = 15.707963267948966", "duration = 0.5"),
            ("settling_time = 3.0", "settling_time = 0.25"),
        ],
    )
}

fn simulate(scenario: &Path, out: &Path) -> Output {
    simulate_with(scenario, out, &[])
}

fn write_scenario(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    fs::write(&path, text).expect("write scenario");
    path
}

fn parse_row(line: &str) -> Vec<f64> {
    line.split(',')
        .map(|v| v.parse::<f64>().expect("every CSV field is a number"))
        .collect()
}

#[test]
fn the_header_constant_is_the_contract() {
    assert_eq!(LOG_HEADER, HEADER);
}

#[test]
fn simulate_writes_the_log_and_summary_of_the_contract() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write_scenario(dir.path(), "circle.toml", &short_circle());
    let out = dir.path().join("out");
    let output = simulate(&scenario, &out);
    assert!(
        output.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("objective"), "{stdout}");

    let log = fs::read_to_string(out.join("log.csv")).expect("log.csv");
    let mut lines = log.lines();
    assert_eq!(lines.next(), Some(HEADER));
    let rows: Vec<Vec<f64>> = lines.map(parse_row).collect();
    assert!(rows.iter().all(|r| r.len() == 25));

    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("summary.json is JSON");
    for key in [
        "objective",
        "max_abs_error",
        "final_abs_error",
        "settled_max_abs_error",
        "torque",
        "wheel_speed",
        "steps",
        "scenario",
        "settings",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks `{key}`");
    }
    for key in ["x", "y", "theta"] {
        assert!(summary["max_abs_error"][key].is_f64());
        assert!(summary["final_abs_error"][key].is_f64());
    }
    assert_eq!(summary["scenario"], "paper-circle");
    let steps = summary["steps"].as_u64().expect("steps is an integer");
    // 0.5 s at 1 ms.
    assert_eq!(steps, 500);
    assert_eq!(
        rows.len() as u64,
        steps + 1,
        "one row per step, t = 0 included"
    );

    // The first row is the initial state of the file, the paper's q = (1, 0, π/2), at rest.
    let first = &rows[0];
    assert_eq!(first[0], 0.0);
    assert_eq!(
        &first[1..7],
        &[1.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0]
    );
    assert!((rows[steps as usize][0] - 0.5).abs() < 1e-12);

    // The summary agrees with the log. Numbers round-trip, so the final error and the maxima
    // match exactly; the RMS objective is re-summed here in another order (relative rounding
    // ≤ n·ε ≈ 1e-13 for 501 rows).
    let last = &rows[rows.len() - 1];
    for (k, key) in ["x", "y", "theta"].into_iter().enumerate() {
        assert_eq!(
            summary["final_abs_error"][key].as_f64(),
            Some(last[10 + k].abs())
        );
        let max = rows.iter().map(|r| r[10 + k].abs()).fold(0.0, f64::max);
        assert_eq!(summary["max_abs_error"][key].as_f64(), Some(max));
    }
    let mean_square = rows
        .iter()
        .map(|r| r[10] * r[10] + r[11] * r[11] + r[12] * r[12])
        .sum::<f64>()
        / rows.len() as f64;
    let objective = summary["objective"].as_f64().expect("objective");
    assert!(
        (objective - mean_square.sqrt()).abs() <= 1e-12 * objective.max(1e-300),
        "{objective} vs {}",
        mean_square.sqrt()
    );
    // e = desired − actual.
    for r in &rows {
        assert_eq!(r[10], r[7] - r[1]);
        assert_eq!(r[11], r[8] - r[2]);
    }
}

#[test]
fn two_runs_give_byte_identical_files() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write_scenario(dir.path(), "circle.toml", &short_circle());
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    assert!(simulate(&scenario, &a).status.success());
    assert!(simulate(&scenario, &b).status.success());
    for file in ["log.csv", "summary.json"] {
        let first = fs::read(a.join(file)).expect("first run");
        let second = fs::read(b.join(file)).expect("second run");
        assert!(!first.is_empty());
        assert!(first == second, "{file} differs between two runs");
    }
}

#[test]
fn every_shipped_fixture_runs() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let cases = [
        (
            "paper-infinity.toml",
            edited_fixture(
                "paper-infinity.toml",
                &[
                    ("duration = 31.41592653589793", "duration = 0.5"),
                    ("settling_time = 3.0", "settling_time = 0.25"),
                ],
            ),
        ),
        (
            "open-loop.toml",
            edited_fixture(
                "open-loop.toml",
                &[
                    ("duration = 2.0", "duration = 0.5"),
                    ("settling_time = 1.0", "settling_time = 0.25"),
                ],
            ),
        ),
        (
            "waypoints.toml",
            edited_fixture(
                "waypoints.toml",
                &[
                    ("duration = 10.0", "duration = 0.5"),
                    ("settling_time = 2.0", "settling_time = 0.25"),
                    (
                        "file = \"waypoints.csv\"",
                        &format!(
                            "file = {:?}",
                            fixture("waypoints.csv").display().to_string()
                        ),
                    ),
                ],
            ),
        ),
    ];
    for (name, text) in cases {
        let scenario = write_scenario(dir.path(), name, &text);
        let out = dir.path().join(name.replace(".toml", ""));
        let output = simulate(&scenario, &out);
        assert!(
            output.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let rows = fs::read_to_string(out.join("log.csv"))
            .expect("log")
            .lines()
            .count();
        assert_eq!(rows, 1 + 501, "{name}: the header and 501 rows");
    }
}

/// Runs a malformed scenario and checks: exit status 2, `error:` first, every `needles` in the
/// message, nothing written.
fn assert_rejected(text: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write_scenario(dir.path(), "bad.toml", text);
    let out = dir.path().join("out");
    let output = simulate(&scenario, &out);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{text}\nstderr: {stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert!(stderr.contains("bad.toml"), "the file is named: {stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "`{needle}` missing from: {stderr}");
    }
    assert!(!out.exists(), "nothing is written for a bad scenario");
}

#[test]
fn malformed_scenarios_exit_2_naming_the_key() {
    assert_rejected(
        "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nstep = -0.001\n",
        &["key `simulation.step` = -0.001: expected a finite number > 0"],
    );
    assert_rejected(
        "[robot]\nmass = 8.0\n",
        &["key `robot.mass`", "unknown field"],
    );
    assert_rejected(
        "[robot]\npreset = \"paper\"\n[trajectory]\n[controller]\nq = [1, 2, 3\n",
        &["invalid TOML", "line 5"],
    );
    assert_rejected(
        "[robot]\npreset = \"paper\"\n[trajectory]\n[controller]\nr = [1, 2, 3]\n",
        &["key `controller.r` has 3 entries, expected 4"],
    );
    assert_rejected(
        "[robot]\npreset = \"paper\"\n[trajectory]\n[controller]\nq = [1, 2, \"3\", 4]\n",
        &["key `controller.q[2]`", "expected f64"],
    );
    assert_rejected(
        "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nduration = 0.5\nstep = 1.0\n",
        &[
            "key `simulation.step` = 1.0",
            "no longer than simulation.duration",
        ],
    );
    assert_rejected(
        "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"waypoints\"\nfile = \"missing.csv\"\n",
        &["key `trajectory.file`", "missing.csv", "cannot read"],
    );
    assert_rejected(
        "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"figure8\"\n",
        &["key `trajectory.kind` = \"figure8\"", "\"infinity\""],
    );
}

#[test]
fn a_malformed_waypoint_csv_is_named_with_its_line() {
    let dir = tempfile::tempdir().expect("temporary directory");
    fs::write(dir.path().join("path.csv"), "t,x,y\n0,0,0\n1,abc,0\n").expect("write csv");
    let scenario = write_scenario(
        dir.path(),
        "bad.toml",
        "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"waypoints\"\nfile = \"path.csv\"\nheading = 0.0\n",
    );
    let output = simulate(&scenario, &dir.path().join("out"));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("path.csv"), "{stderr}");
    assert!(stderr.contains("line 3"), "{stderr}");
}

#[test]
fn a_missing_scenario_file_exits_2() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let output = simulate(&dir.path().join("nothing.toml"), &dir.path().join("out"));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.starts_with("error: ") && stderr.contains("nothing.toml"),
        "{stderr}"
    );
}

#[test]
fn a_diverging_simulation_exits_1_and_writes_nothing() {
    // Open-loop torques of 1e300 N m overflow the state to infinity within a few steps.
    let text = "[robot]\npreset = \"paper\"\n[trajectory]\n[controller]\nkind = \"open-loop\"\ntorque = [1e300, -1e300, 1e300, -1e300]\n\
                [simulation]\nduration = 0.5\nsettling_time = 0.25\n";
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write_scenario(dir.path(), "diverge.toml", text);
    let out = dir.path().join("out");
    let output = simulate(&scenario, &out);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert!(stderr.contains("diverge"), "{stderr}");
    assert!(!out.join("log.csv").exists() && !out.join("summary.json").exists());
}

#[test]
fn a_run_too_long_to_log_is_refused_before_it_starts() {
    // 1e4 s at 1 ms is 1e7 steps, twice the logging limit.
    assert_rejected(
        "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nduration = 10000.0\n",
        &[
            "`simulation.duration` = 10000.0",
            "`simulation.step` = 0.001",
            "at most 5e6 logged steps",
        ],
    );
}

#[test]
fn a_run_saturated_most_of_the_time_warns_on_standard_error() {
    let dir = tempfile::tempdir().expect("temporary directory");
    // 3 m/s from rest with 0.5 N m per wheel: every wheel is at its bound for the whole run.
    let line = write_scenario(
        dir.path(),
        "line.toml",
        "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"line\"\nstart = [0.0, 0.0]\nvelocity = [3.0, 0.0]\n\
         [actuator]\nmax_torque = 0.5\n[simulation]\nduration = 1.0\nsettling_time = 0.5\n",
    );
    let out = dir.path().join("line");
    let result = simulate(&line, &out);
    assert!(result.status.success(), "{result:?}");
    let stderr = String::from_utf8(result.stderr).expect("UTF-8");
    for wheel in ["wheel 1 (front-left)", "wheel 4 (rear-right)"] {
        assert!(
            stderr.contains(&format!(
                "warning: {}: {wheel} is saturated for 100.0 % of the run",
                line.display()
            )),
            "{stderr}"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("JSON");
    assert_eq!(
        summary["saturation"]["fraction_of_steps"],
        serde_json::json!([1.0, 1.0, 1.0, 1.0])
    );
    assert_eq!(
        summary["saturation"]["time"],
        serde_json::json!([1.0, 1.0, 1.0, 1.0])
    );
    assert_eq!(summary["settings"]["actuator"]["max_torque"], 0.5);
    assert_eq!(summary["settings"]["actuator"]["desaturate"], "clamp");

    // Without limits: no warning, nothing saturated.
    let circle = write_scenario(dir.path(), "circle.toml", &short_circle());
    let out = dir.path().join("circle");
    let result = simulate(&circle, &out);
    assert!(result.status.success(), "{result:?}");
    assert_eq!(String::from_utf8(result.stderr).expect("UTF-8"), "");
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("JSON");
    assert_eq!(
        summary["saturation"]["fraction_of_steps"],
        serde_json::json!([0.0, 0.0, 0.0, 0.0])
    );
    assert_eq!(summary["settings"]["actuator"], serde_json::Value::Null);
}

#[test]
fn an_old_torque_limit_is_refused_naming_the_new_key() {
    assert_rejected(
        &short_circle().replacen("[controller]\n", "[controller]\ntorque_limit = 1.5\n", 1),
        &["controller.torque_limit", "actuator.max_torque"],
    );
}

/// `mecanum simulate SCENARIO --out OUT` with extra arguments.
fn simulate_with(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("simulate")
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .expect("the binary runs")
}

#[test]
fn max_error_fails_a_saturated_line_and_passes_the_paper_circle() {
    let dir = tempfile::tempdir().expect("temporary directory");
    // The acceptance line of `max_wheel_speed`: (2, 1) m/s needs 60 rad/s on two wheels; at
    // 26 rad/s the robot runs at 43 % of the line's speed and falls ever further behind.
    let line = write_scenario(
        dir.path(),
        "line.toml",
        "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"line\"\nvelocity = [2.0, 1.0]\n\
         heading = 0.0\n[actuator]\nmax_torque = 1000.0\nmax_wheel_speed = 26.0\n\
         desaturate = \"scale\"\n[simulation]\nduration = 2.0\n",
    );
    let out = dir.path().join("line");
    let failed = simulate_with(&line, &out, &["--max-error", "0.01"]);
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert_eq!(failed.status.code(), Some(1), "{stderr}");
    // Behind by 2.3 m at 2 s (measured) over [1 s, 2 s]: the message names the bound and the
    // value; the warning before it says that the wheel-speed limit decided the motion.
    let error = stderr.lines().last().unwrap_or_default();
    assert!(
        stderr.starts_with("warning: ") && stderr.contains("max_wheel_speed = 26 rad/s"),
        "{stderr}"
    );
    assert!(
        error.starts_with("error: ")
            && error.contains("line.toml: --max-error 0.01 m exceeded: the settled tracking error")
            && error.contains("over [1 s, 2 s] is 2."),
        "{stderr}"
    );
    // A gate, not a crash: the outputs are there to look at.
    assert!(out.join("log.csv").is_file() && out.join("summary.json").is_file());

    // The paper's circle, one whole lap: settled max |e_x|, |e_y| = 6.0e-5 m, so a 1 mm bound
    // holds with a factor of 16 to spare; its peak torque, 23.2 N m, is within 30 N m.
    let circle = fixture("paper-circle.toml");
    let passed = simulate_with(
        &circle,
        &dir.path().join("circle"),
        &["--max-error", "0.001", "--max-torque", "30"],
    );
    assert!(passed.status.success(), "{passed:?}");
    // ... and beyond a 10 N m bound.
    let torque = simulate_with(&circle, &dir.path().join("circle"), &["--max-torque", "10"]);
    let stderr = String::from_utf8_lossy(&torque.stderr);
    assert_eq!(torque.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("--max-torque 10 N m exceeded: the peak applied wheel torque is 23.2"),
        "{stderr}"
    );
    // A bound that is not a number >= 0 is bad input, refused before the run.
    let bad = simulate_with(&circle, &dir.path().join("bad"), &["--max-error", "-1"]);
    assert_eq!(bad.status.code(), Some(2), "{bad:?}");
    assert!(!dir.path().join("bad").exists());
}

/// A line at (2, 1) m/s needs wheel speeds of (v_x ∓ v_y)/r = 20 and 60 rad/s on the paper's
/// wheels (r = 0.05 m): under `max_wheel_speed = 26` the outer loop's command is beyond the
/// limit at every sample, so `saturation.wheel_speed` is exactly 1 and a warning says so; under
/// 1000 rad/s it is 0; an open-loop run, whose outer loop the simulator cannot see, reports
/// null.
#[test]
fn a_binding_wheel_speed_limit_is_reported_and_warned_about() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let line = |max_speed: f64| {
        format!(
            "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"line\"\nvelocity = [2.0, 1.0]\n\
             heading = 0.0\n[actuator]\nmax_torque = 20.0\nmax_wheel_speed = {max_speed:?}\n\
             [simulation]\nduration = 1.0\nsettling_time = 0.5\n"
        )
    };
    let summary_of = |out: &Path| -> serde_json::Value {
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("valid JSON")
    };
    let bound = write_scenario(dir.path(), "bound.toml", &line(26.0));
    let output = simulate(&bound, &dir.path().join("bound"));
    assert!(output.status.success(), "{output:?}");
    let summary = summary_of(&dir.path().join("bound"));
    assert_eq!(summary["saturation"]["wheel_speed"].as_f64(), Some(1.0));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains(
            "the wheel-speed command is beyond actuator.max_wheel_speed = 26 rad/s in 100.0 % of \
             the steps"
        ),
        "{stderr}"
    );

    // `max_wheel_speed` alone, without `max_torque`: the same speed limit, no torque bound.
    let speed_only = write_scenario(
        dir.path(),
        "speed-only.toml",
        &line(26.0).replace("max_torque = 20.0\n", ""),
    );
    let output = simulate(&speed_only, &dir.path().join("speed-only"));
    assert!(output.status.success(), "{output:?}");
    let summary = summary_of(&dir.path().join("speed-only"));
    assert_eq!(summary["saturation"]["wheel_speed"].as_f64(), Some(1.0));
    assert!(summary["settings"]["actuator"]["max_torque"].is_null());
    assert_eq!(
        summary["settings"]["actuator"]["max_wheel_speed"].as_f64(),
        Some(26.0)
    );
    assert_eq!(
        summary["saturation"]["fraction_of_steps"][0].as_f64(),
        Some(0.0)
    );

    let free = write_scenario(dir.path(), "free.toml", &line(1000.0));
    let output = simulate(&free, &dir.path().join("free"));
    assert!(output.status.success(), "{output:?}");
    assert_eq!(
        summary_of(&dir.path().join("free"))["saturation"]["wheel_speed"].as_f64(),
        Some(0.0)
    );
    assert!(!String::from_utf8_lossy(&output.stderr).contains("wheel-speed command"));

    let open_loop = write_scenario(
        dir.path(),
        "open.toml",
        "[robot]\npreset = \"paper\"\n[trajectory]\n[controller]\nkind = \"open-loop\"\n\
         torque = [0, 0, 0, 0]\n[actuator]\nmax_torque = 1.0\nmax_wheel_speed = 5.0\n\
         [simulation]\nduration = 0.2\nsettling_time = 0.1\n",
    );
    let output = simulate(&open_loop, &dir.path().join("open"));
    assert!(output.status.success(), "{output:?}");
    assert!(summary_of(&dir.path().join("open"))["saturation"]["wheel_speed"].is_null());
}
