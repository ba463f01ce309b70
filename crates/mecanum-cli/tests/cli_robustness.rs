//! `mecanum robustness` end to end on a tiny study (a few runs, a short horizon): the output
//! files, byte-identical results for one and two threads, the run count on stderr, the
//! sampled-data files, and exit status 2 naming the key for bad input.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SHORT_CIRCLE: &str = "\
name = \"short-circle\"
[robot]
preset = \"paper\"
[trajectory]
[simulation]
duration = 0.6
settling_time = 0.3
";

const TINY_STUDY: &str = "\
seed = 5
runs = 3
envelope_interval = 0.1
[simulation]
control_period = 0.01
[sampled_data]
periods = [0.01, 0.05]
[[configuration]]
name = \"nominal\"
[[configuration]]
name = \"everything\"
parameters = 0.1
pose_noise = [0.001, 0.001, 0.01]
wheel_speed_noise = 0.05
delay = 1
torque_limit = 1.5
";

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    fs::write(&path, text).expect("write input");
    path
}

fn robustness(args: &[&std::ffi::OsStr], threads: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("robustness")
        .args(args)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .expect("the binary runs")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn tiny_study_writes_every_file_identically_on_one_and_two_threads() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write(dir.path(), "circle.toml", SHORT_CIRCLE);
    let study = write(dir.path(), "study.toml", TINY_STUDY);
    let outs = [dir.path().join("one"), dir.path().join("two")];
    for (out, threads) in outs.iter().zip(["1", "2"]) {
        let output = robustness(
            &[
                scenario.as_os_str(),
                "--study".as_ref(),
                study.as_os_str(),
                "--sampled-data".as_ref(),
                "--out".as_ref(),
                out.as_os_str(),
            ],
            threads,
        );
        assert!(output.status.success(), "{}", stderr(&output));
        let err = stderr(&output);
        assert!(
            err.contains("robustness: 6 closed-loop runs (2 configurations × 3) in "),
            "{err}"
        );
        let unit = if threads == "1" { "thread" } else { "threads" };
        assert!(err.contains(&format!("on {threads} {unit}\n")), "{err}");
    }
    let expected = [
        "robustness.json",
        "robustness.md",
        "envelope.csv",
        "envelope-nominal.svg",
        "envelope-everything.svg",
        "boxplot-objective.svg",
        "boxplot-settled-position-error.svg",
        "boxplot-peak-torque.svg",
        "sampled_data.json",
        "sampled_data.md",
    ];
    for name in expected {
        let one = fs::read(outs[0].join(name)).expect(name);
        let two = fs::read(outs[1].join(name)).expect(name);
        assert!(!one.is_empty(), "{name} is empty");
        assert_eq!(one, two, "{name} differs between 1 and 2 threads");
    }
    let json: serde_json::Value =
        serde_json::from_slice(&fs::read(outs[0].join("robustness.json")).expect("json"))
            .expect("valid JSON");
    assert_eq!(json["total_runs"], 6);
    assert_eq!(json["seed"], 5);
    let configurations = json["configurations"].as_array().expect("array");
    assert_eq!(configurations.len(), 2);
    assert_eq!(configurations[1]["name"], "everything");
    assert_eq!(configurations[1]["runs"], 3);
    // Saturated at 1.5 N m: the start from rest (about 29 N m unsaturated) hits the limit.
    assert_eq!(configurations[1]["peak_torque"]["worst"], 1.5);
    // Envelope grid: t = 0, 0.1, ..., 0.6 and one column triple per configuration.
    let csv = fs::read_to_string(outs[0].join("envelope.csv")).expect("csv");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "t,nominal_p5,nominal_median,nominal_p95,everything_p5,everything_median,everything_p95"
    );
    assert_eq!(lines.len(), 8);
    assert!(lines[7].starts_with("0.6,"), "{}", lines[7]);
    let svg = fs::read_to_string(outs[0].join("boxplot-objective.svg")).expect("svg");
    assert!(svg.starts_with("<svg") && svg.contains("everything"));
    let sampled: serde_json::Value =
        serde_json::from_slice(&fs::read(outs[0].join("sampled_data.json")).expect("json"))
            .expect("valid JSON");
    // The two study periods plus the two step multiples bracketing T* ≈ 97 ms.
    let periods: Vec<f64> = sampled["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .map(|r| r["period"].as_f64().expect("period"))
        .collect();
    assert_eq!(periods.len(), 4, "{periods:?}");
    assert_eq!(&periods[..2], &[0.01, 0.05]);
    let t_star = sampled["continuous_breakdown_period"]
        .as_f64()
        .expect("breaks down");
    assert!(
        periods[2] < t_star && t_star < periods[3],
        "{t_star} {periods:?}"
    );
}

#[test]
fn runs_and_seed_options_override_the_study() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write(dir.path(), "circle.toml", SHORT_CIRCLE);
    let study = write(dir.path(), "study.toml", TINY_STUDY);
    let out = dir.path().join("out");
    let output = robustness(
        &[
            scenario.as_os_str(),
            "--study".as_ref(),
            study.as_os_str(),
            "--runs".as_ref(),
            "2".as_ref(),
            "--seed".as_ref(),
            "9".as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
        ],
        "2",
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let json: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("robustness.json")).expect("json"))
            .expect("valid JSON");
    assert_eq!(
        (json["total_runs"].as_u64(), json["seed"].as_u64()),
        (Some(4), Some(9))
    );
    assert!(!out.join("sampled_data.json").exists());
}

#[test]
fn bad_input_exits_2_naming_the_key_and_writes_nothing() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write(dir.path(), "circle.toml", SHORT_CIRCLE);
    let open_loop = write(
        dir.path(),
        "open.toml",
        "[robot]\npreset = \"paper\"\n[trajectory]\n[controller]\nkind = \"open-loop\"\n\
         torque = [0, 0, 0, 0]\n[simulation]\nduration = 0.6\nsettling_time = 0.3\n",
    );
    let cases: [(&Path, &str, &str); 4] = [
        (
            &scenario,
            "[[configuration]]\nname = \"a\"\ndelay = 99\n",
            "key `configuration[0].delay` = 99",
        ),
        (
            &scenario,
            "[[configuration]]\nname = \"a\"\nparameters = { wheel_radius = 1.5 }\n",
            "key `configuration[0].parameters.wheel_radius` = 1.5",
        ),
        (
            &scenario,
            "[simulation]\ncontrol_period = 0.0025\n[[configuration]]\nname = \"a\"\n",
            "key `simulation.control_period`",
        ),
        (
            &open_loop,
            "[[configuration]]\nname = \"a\"\n",
            "key `controller.kind` = \"open-loop\"",
        ),
    ];
    for (i, (scenario, text, expected)) in cases.iter().enumerate() {
        let study = write(dir.path(), &format!("bad{i}.toml"), text);
        let out = dir.path().join(format!("out{i}"));
        let output = robustness(
            &[
                scenario.as_os_str(),
                "--study".as_ref(),
                study.as_os_str(),
                "--out".as_ref(),
                out.as_os_str(),
            ],
            "2",
        );
        assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
        let err = stderr(&output);
        assert!(err.contains(expected), "{err}");
        // Runs never remove a directory (a concurrent run may be using it), so a refused run
        // may leave `out` behind with its lock file (never unlinked), but no output in it.
        let files = fs::read_dir(&out).map_or(0, |entries| {
            entries
                .filter(|e| {
                    e.as_ref()
                        .map_or(true, |e| e.file_name() != ".mecanum.lock")
                })
                .count()
        });
        assert_eq!(files, 0, "output written for bad input {i}");
    }
    let study_path = dir.path().join("bad0.toml");
    assert!(
        stderr(&robustness(
            &[
                scenario.as_os_str(),
                "--study".as_ref(),
                study_path.as_os_str(),
                "--out".as_ref(),
                dir.path().join("x").as_os_str()
            ],
            "1"
        ))
        .contains(&study_path.display().to_string())
    );
    let zero_runs = robustness(
        &[
            scenario.as_os_str(),
            "--runs".as_ref(),
            "0".as_ref(),
            "--out".as_ref(),
            dir.path().join("z").as_os_str(),
        ],
        "1",
    );
    assert_eq!(zero_runs.status.code(), Some(2));
    let missing = robustness(
        &[
            scenario.as_os_str(),
            "--study".as_ref(),
            dir.path().join("none.toml").as_os_str(),
            "--out".as_ref(),
            dir.path().join("m").as_os_str(),
        ],
        "1",
    );
    assert_eq!(missing.status.code(), Some(2));
    assert!(stderr(&missing).contains("none.toml: cannot read the study file"));
}

/// `mecanum robustness` with one unperturbed configuration, one run and no `[simulation]`
/// overrides runs the same closed loop as `mecanum simulate` on the same scenario, with every
/// `[actuator]` key set (a binding wheel-speed limit among them): the same objective, errors
/// and peak torque, bit for bit. The line at (2, 1) m/s needs 60 rad/s on two wheels of the
/// paper's robot; the limit is 26 rad/s, so the outer loop's desaturation decides the run.
#[test]
fn robustness_and_simulate_run_the_same_nominal_closed_loop() {
    const LIMITED_LINE: &str = "\
name = \"limited-line\"
[robot]
preset = \"paper\"
[trajectory]
kind = \"line\"
start = [0.0, 0.0]
velocity = [2.0, 1.0]
heading = 0.0
[actuator]
max_torque = 8.0
stall_torque = 9.0
free_speed = 40.0
desaturate = \"scale\"
max_wheel_speed = 26.0
[simulation]
duration = 1.0
settling_time = 0.5
";
    const ONE_NOMINAL_RUN: &str = "\
seed = 3
runs = 1
envelope_interval = 0.1
[[configuration]]
name = \"nominal\"
";
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write(dir.path(), "limited-line.toml", LIMITED_LINE);
    let study = write(dir.path(), "study.toml", ONE_NOMINAL_RUN);
    let (robust_out, simulate_out) = (dir.path().join("robust"), dir.path().join("simulate"));
    let robust = robustness(
        &[
            scenario.as_os_str(),
            "--study".as_ref(),
            study.as_os_str(),
            "--out".as_ref(),
            robust_out.as_os_str(),
        ],
        "1",
    );
    assert!(
        robust.status.success(),
        "{}",
        String::from_utf8_lossy(&robust.stderr)
    );
    let simulated = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("simulate")
        .arg(&scenario)
        .arg("--out")
        .arg(&simulate_out)
        .output()
        .expect("the binary runs");
    assert!(
        simulated.status.success(),
        "{}",
        String::from_utf8_lossy(&simulated.stderr)
    );
    let json = |path: PathBuf| -> serde_json::Value {
        serde_json::from_str(&fs::read_to_string(path).expect("read")).expect("JSON")
    };
    let summary = json(simulate_out.join("summary.json"));
    let study = json(robust_out.join("robustness.json"));
    let nominal = &study["configurations"][0];
    assert_eq!(nominal["runs"], 1);
    assert_eq!(nominal["diverged"], 0);
    // With one run every percentile is that run's value.
    let of = |v: &serde_json::Value| v["median"].as_f64().expect("a median");
    assert_eq!(
        of(&nominal["objective"]),
        summary["objective"].as_f64().unwrap()
    );
    for axis in ["x", "y", "theta"] {
        assert_eq!(
            of(&nominal["max_abs_error"][axis]),
            summary["max_abs_error"][axis].as_f64().unwrap(),
            "max |e_{axis}|"
        );
        assert_eq!(
            of(&nominal["settled_max_abs_error"][axis]),
            summary["settled_max_abs_error"][axis].as_f64().unwrap(),
            "settled max |e_{axis}|"
        );
    }
    let peak = summary["torque"]["max"]
        .as_f64()
        .unwrap()
        .abs()
        .max(summary["torque"]["min"].as_f64().unwrap().abs());
    assert_eq!(of(&nominal["peak_torque"]), peak);
    // The limit binds: the fastest wheel is held near 26 rad/s, far below the line's 60.
    let fastest = ["min", "max"]
        .map(|k| {
            summary["wheel_speed"][k]
                .as_f64()
                .expect("wheel_speed")
                .abs()
        })
        .into_iter()
        .fold(0.0, f64::max);
    assert!(fastest > 20.0 && fastest < 26.0 * 1.01, "{fastest} rad/s");
}
