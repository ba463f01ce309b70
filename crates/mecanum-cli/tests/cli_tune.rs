//! `mecanum tune` end to end: the files of docs/interfaces.md, byte-identical output for one
//! and two threads, exit statuses and messages for bad arguments and scenarios, and no output
//! on failure.
//!
//! Runs use a short scenario (1 s at a 2 ms step, from rest without feed-forward, so that the
//! weights matter) and small colonies to keep the opt-level-1 test build fast; the code path is
//! the one of the paper's 30 × 100 run.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SHORT: &str = "name = \"rest\"\n[robot]\npreset = \"paper\"\n[trajectory]\n\
[controller]\nfeedforward = false\n\
[simulation]\nduration = 1.0\nstep = 0.002\nsettling_time = 0.5\n";

const SHORT_INFINITY: &str = "name = \"rest-infinity\"\n[robot]\npreset = \"paper\"\n\
[trajectory]\nkind = \"infinity\"\n\
[controller]\nfeedforward = false\n[simulation]\nduration = 1.0\nstep = 0.002\nsettling_time = 0.5\n";

fn write_scenario(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    fs::write(&path, text).expect("write scenario");
    path
}

/// Runs `mecanum tune` with `args` and `RAYON_NUM_THREADS = threads`.
fn tune(args: &[&str], threads: usize) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("tune")
        .args(args)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .expect("the binary runs")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn path_str(path: &Path) -> &str {
    path.to_str().expect("temporary paths are UTF-8")
}

#[test]
fn tune_writes_best_json_and_history_csv_of_the_contract() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write_scenario(dir.path(), "rest.toml", SHORT);
    let out = dir.path().join("out");
    let output = tune(
        &[
            path_str(&scenario),
            "--out",
            path_str(&out),
            "--ants",
            "6",
            "--iterations",
            "4",
            "--seed",
            "9",
        ],
        2,
    );
    assert!(output.status.success(), "stderr: {}", stderr(&output));
    // Not a terminal: no progress bar, nothing on stderr, one line on stdout.
    assert_eq!(stderr(&output), "");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    assert!(stdout.starts_with("graph tuning: Q = "), "{stdout}");

    let best: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("best.json")).expect("best.json"))
            .expect("valid JSON");
    assert_eq!(best["method"], "graph");
    assert_eq!(best["seed"], 9);
    assert_eq!(best["ants"], 6);
    assert_eq!(best["iterations"], 4);
    assert_eq!(best["evaluations"], 24);
    assert_eq!(best["failed_evaluations"], 0);
    assert_eq!(best["q"].as_array().map(Vec::len), Some(4));
    assert_eq!(best["r"].as_array().map(Vec::len), Some(4));
    assert_eq!(best["scenarios"][0]["name"], "rest");
    let objective = best["objective"].as_f64().expect("objective is a number");
    assert!(objective > 0.0 && objective.is_finite());

    let history = fs::read_to_string(out.join("history.csv")).expect("history.csv");
    let mut lines = history.lines();
    let header = lines.next().expect("header");
    assert!(
        header.starts_with("iteration,evaluations,best_objective,"),
        "{header}"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 4, "one row per iteration");
    let last: Vec<&str> = rows[3].split(',').collect();
    assert_eq!(last[0], "4");
    assert_eq!(last[1], "24");
    // The last best-so-far is the reported objective, bit for bit.
    assert_eq!(
        last[2].parse::<f64>().map(f64::to_bits),
        Ok(objective.to_bits())
    );
}

#[test]
fn output_is_byte_identical_for_one_and_two_threads() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let circle = write_scenario(dir.path(), "rest.toml", SHORT);
    let infinity = write_scenario(dir.path(), "rest-infinity.toml", SHORT_INFINITY);
    for (method, ants, iterations) in [
        ("graph", "6", "4"),
        ("acor", "8", "8"),
        ("random", "5", "3"),
    ] {
        let run = |threads: usize| {
            let out = dir.path().join(format!("{method}-{threads}"));
            let output = tune(
                &[
                    path_str(&circle),
                    path_str(&infinity),
                    "--out",
                    path_str(&out),
                    "--method",
                    method,
                    "--ants",
                    ants,
                    "--iterations",
                    iterations,
                    "--seed",
                    "31",
                ],
                threads,
            );
            assert!(output.status.success(), "{method}: {}", stderr(&output));
            (
                fs::read(out.join("best.json")).expect("best.json"),
                fs::read(out.join("history.csv")).expect("history.csv"),
                // The summary line without the output paths, which differ.
                String::from_utf8_lossy(&output.stdout)
                    .split("; wrote")
                    .next()
                    .map(str::to_owned),
            )
        };
        let (one, two) = (run(1), run(2));
        assert!(
            one.0 == two.0,
            "{method}: best.json differs between 1 and 2 threads"
        );
        assert!(
            one.1 == two.1,
            "{method}: history.csv differs between 1 and 2 threads"
        );
        assert_eq!(one.2, two.2, "{method}: the summary line differs");
    }
}

#[test]
fn several_scenarios_are_tuned_on_the_mean_of_their_objectives() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let circle = write_scenario(dir.path(), "rest.toml", SHORT);
    let infinity = write_scenario(dir.path(), "rest-infinity.toml", SHORT_INFINITY);
    let out = dir.path().join("out");
    let output = tune(
        &[
            path_str(&circle),
            path_str(&infinity),
            "--out",
            path_str(&out),
            "--method",
            "random",
            "--ants",
            "4",
            "--iterations",
            "2",
        ],
        2,
    );
    assert!(output.status.success(), "stderr: {}", stderr(&output));
    let best: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("best.json")).expect("best.json"))
            .expect("valid JSON");
    let scenarios = best["scenarios"].as_array().expect("a list");
    assert_eq!(scenarios.len(), 2);
    assert_eq!(scenarios[1]["name"], "rest-infinity");
    let each: Vec<f64> = scenarios
        .iter()
        .map(|s| s["objective"].as_f64().expect("number"))
        .collect();
    // The cost is the mean, summed in the order given: the same bits.
    assert_eq!(best["objective"].as_f64(), Some((each[0] + each[1]) / 2.0));
    // The default seed is documented and fixed.
    assert_eq!(best["seed"], mecanum::tuning::DEFAULT_SEED);
}

/// Runs a tune that must fail with `status` and a message containing every `needle`, writing
/// nothing.
fn assert_fails(args: &[&str], out: &Path, status: i32, needles: &[&str]) {
    let output = tune(args, 1);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(status), "{args:?}: {message}");
    assert!(message.starts_with("error:"), "{args:?}: {message}");
    for needle in needles {
        assert!(
            message.contains(needle),
            "{args:?}: `{needle}` not in {message}"
        );
    }
    assert!(!out.join("best.json").exists(), "{args:?} wrote best.json");
    assert!(
        !out.join("history.csv").exists(),
        "{args:?} wrote history.csv"
    );
}

#[test]
fn bad_arguments_exit_2_naming_the_argument() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write_scenario(dir.path(), "rest.toml", SHORT);
    let out = dir.path().join("out");
    let (s, o) = (path_str(&scenario), path_str(&out));
    assert_fails(&[s, "--out", o, "--ants", "0"], &out, 2, &["--ants", "0"]);
    assert_fails(
        &[s, "--out", o, "--iterations", "0"],
        &out,
        2,
        &["--iterations"],
    );
    // `--ants -3` would be read as an unknown flag `-3`; `=` makes it the value.
    assert_fails(&[s, "--out", o, "--ants=-3"], &out, 2, &["--ants", "-3"]);
    assert_fails(&[s, "--out", o, "--ants", "many"], &out, 2, &["--ants"]);
    assert_fails(&[s, "--out", o, "--seed=-1"], &out, 2, &["--seed"]);
    assert_fails(
        &[s, "--out", o, "--method", "genetic"],
        &out,
        2,
        &["--method", "genetic", "graph, acor, random"],
    );
    assert_fails(&[s], &out, 2, &["--out"]);
    // An output "directory" that is a file is refused before the search.
    let file = write_scenario(dir.path(), "taken", "not a directory");
    assert_fails(
        &[s, "--out", path_str(&file)],
        &file,
        2,
        &["--out", "taken", "not a directory"],
    );
    assert_fails(&["--out", o], &out, 2, &["SCENARIO.toml"]);
    // ACO_R evaluates a 50-solution archive first: 4 × 2 = 8 evaluations cannot pay for it.
    assert_fails(
        &[
            s,
            "--out",
            o,
            "--method",
            "acor",
            "--ants",
            "4",
            "--iterations",
            "2",
        ],
        &out,
        2,
        &["acor", "50"],
    );
}

#[test]
fn bad_scenarios_exit_2_naming_the_file() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let good = write_scenario(dir.path(), "rest.toml", SHORT);
    let out = dir.path().join("out");
    let o = path_str(&out);
    let missing = dir.path().join("missing.toml");
    assert_fails(
        &[path_str(&good), path_str(&missing), "--out", o],
        &out,
        2,
        &["missing.toml", "cannot read"],
    );
    let malformed = write_scenario(
        dir.path(),
        "bad.toml",
        "[robot]\npreset = \"paper\"\n[trajectory]\n[simulation]\nstep = -0.001\n",
    );
    assert_fails(
        &[path_str(&malformed), "--out", o],
        &out,
        2,
        &["bad.toml", "simulation.step"],
    );
    let syntax = write_scenario(dir.path(), "syntax.toml", "[controller\n");
    assert_fails(&[path_str(&syntax), "--out", o], &out, 2, &["syntax.toml"]);
    let open = write_scenario(
        dir.path(),
        "open.toml",
        "[robot]\npreset = \"paper\"\n[trajectory]\n\
         [controller]\nkind = \"open-loop\"\ntorque = [0.0, 0.0, 0.0, 0.0]\n\
         [simulation]\nduration = 1.0\nsettling_time = 0.5\n",
    );
    assert_fails(
        &[
            path_str(&good),
            path_str(&open),
            "--out",
            o,
            "--ants",
            "2",
            "--iterations",
            "1",
        ],
        &out,
        2,
        &["open.toml", "controller.kind", "hybrid-lqr"],
    );
}

#[test]
fn every_candidate_failing_exits_1_and_writes_nothing() {
    let dir = tempfile::tempdir().expect("temporary directory");
    // A reference running away at 1e5 m/s: the simulator's position-error bound (1e4 m)
    // trips at t ≈ 0.1 s for any weights. (A start 20 km away is refused when the file is
    // read, exit 2.)
    let far = write_scenario(
        dir.path(),
        "far.toml",
        "[robot]\npreset = \"paper\"\n[trajectory]\nkind = \"line\"\nvelocity = [1e5, 0.0]\n\
         [simulation]\nduration = 1.0\nstep = 0.002\nsettling_time = 0.5\n",
    );
    let out = dir.path().join("out");
    assert_fails(
        &[
            path_str(&far),
            "--out",
            path_str(&out),
            "--ants",
            "3",
            "--iterations",
            "2",
        ],
        &out,
        1,
        &["all 6 candidate", "far.toml", "diverged"],
    );
}

fn read_best(out: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(out.join("best.json")).expect("best.json"))
        .expect("valid JSON")
}

/// Runs a tune that must succeed and returns its best.json.
fn tune_ok(args: &[&str], out: &Path) -> serde_json::Value {
    let mut all = args.to_vec();
    all.extend(["--out", path_str(out)]);
    let output = tune(&all, 2);
    assert!(output.status.success(), "{args:?}: {}", stderr(&output));
    read_best(out)
}

#[test]
fn new_options_are_byte_identical_for_one_and_two_threads() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let circle = write_scenario(dir.path(), "rest.toml", SHORT);
    let infinity = write_scenario(dir.path(), "rest-infinity.toml", SHORT_INFINITY);
    let cases: [&[&str]; 3] = [
        &[
            "--ants",
            "6",
            "--objective",
            "effort",
            "--tune-kinematic-gain",
            "--horizon",
            "0.6",
        ],
        &[
            "--ants",
            "6",
            "--method",
            "random",
            "--objective",
            "torque-bound",
            "--torque-bound",
            "20",
            "--horizon",
            "0.4",
        ],
        &[
            "--method",
            "acor",
            "--ants",
            "10",
            "--objective",
            "effort",
            "--effort-weight",
            "0.01",
            "--tune-kinematic-gain",
        ],
    ];
    for (case, options) in cases.iter().enumerate() {
        let run = |threads: usize| {
            let out = dir.path().join(format!("case{case}-{threads}"));
            let mut args = vec![
                path_str(&circle),
                path_str(&infinity),
                "--out",
                path_str(&out),
                "--iterations",
                "6",
                "--seed",
                "5",
            ];
            args.extend_from_slice(options);
            let output = tune(&args, threads);
            assert!(output.status.success(), "{options:?}: {}", stderr(&output));
            (
                fs::read(out.join("best.json")).expect("best.json"),
                fs::read(out.join("history.csv")).expect("history.csv"),
            )
        };
        let (one, two) = (run(1), run(2));
        assert!(one.0 == two.0, "{options:?}: best.json differs");
        assert!(one.1 == two.1, "{options:?}: history.csv differs");
    }
}

#[test]
fn horizon_gives_the_files_of_a_manually_shortened_scenario() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("rest.toml");
    let (with, without) = (dir.path().join("with"), dir.path().join("without"));
    let options = ["--ants", "6", "--iterations", "5", "--seed", "3"];
    fs::write(&path, SHORT).expect("write");
    let mut args = vec![path_str(&path), "--horizon", "0.6"];
    args.extend(options);
    let best = tune_ok(&args, &with);
    assert_eq!(best["horizon"], 0.6);
    assert_eq!(best["scenarios"][0]["duration"], 0.6);
    // The same file, shortened by hand (the settling time 0.5 is below 0.6, so unchanged).
    fs::write(&path, SHORT.replace("duration = 1.0", "duration = 0.6")).expect("write");
    let mut args = vec![path_str(&path)];
    args.extend(options);
    let best = tune_ok(&args, &without);
    assert!(best["horizon"].is_null());
    let text = |dir: &Path| fs::read_to_string(dir.join("best.json")).expect("best.json");
    let with_text = text(&with);
    assert!(with_text.contains("\n  \"horizon\": 0.6,\n"), "{with_text}");
    // Byte-identical but for the recorded option.
    assert_eq!(
        with_text.replace("\n  \"horizon\": 0.6,\n", "\n  \"horizon\": null,\n"),
        text(&without)
    );
    assert_eq!(
        fs::read(with.join("history.csv")).expect("history"),
        fs::read(without.join("history.csv")).expect("history")
    );
}

#[test]
fn effort_objective_lowers_the_tuned_peak_torque() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write_scenario(dir.path(), "rest.toml", SHORT);
    let s = path_str(&scenario);
    let colony = ["--ants", "10", "--iterations", "8"];
    let args = |extra: &[&'static str]| {
        let mut a = vec![s];
        a.extend(colony);
        a.extend_from_slice(extra);
        a
    };
    let paper = tune_ok(&args(&[]), &dir.path().join("paper"));
    let effort = tune_ok(
        &args(&["--objective", "effort"]),
        &dir.path().join("effort"),
    );
    let peak = |best: &serde_json::Value| {
        best["scenarios"][0]["tuned"]["peak_abs_torque"]
            .as_f64()
            .expect("a number")
    };
    assert!(
        peak(&effort) < 0.5 * peak(&paper),
        "effort {} vs paper {}",
        peak(&effort),
        peak(&paper)
    );
    // The paper's objective drives the R entries to (next to) their lower bound 0.01; the
    // effort objective does not.
    let r_min = |best: &serde_json::Value| {
        best["r"]
            .as_array()
            .expect("r")
            .iter()
            .filter_map(serde_json::Value::as_f64)
            .fold(f64::INFINITY, f64::min)
    };
    assert!(r_min(&effort) > 0.1, "{}", effort["r"]);
    assert_eq!(paper["objective_definition"]["kind"], "paper");
    assert_eq!(paper["objective_definition"]["formula"], "J");
    assert!(paper["objective_definition"]["effort_weight"].is_null());
    let definition = &effort["objective_definition"];
    assert_eq!(definition["kind"], "effort");
    assert_eq!(definition["effort_weight"], 0.002);
    assert!(definition["torque_bound"].is_null());
    // The reported cost is J + w·rms over the tuned run, and the RMS is √(effort / duration).
    let tuned = &effort["scenarios"][0]["tuned"];
    let f = |v: &serde_json::Value| v.as_f64().expect("a number");
    assert_eq!(
        f(&tuned["rms_torque"]),
        (f(&tuned["effort"]) / f(&effort["scenarios"][0]["duration"])).sqrt()
    );
    assert_eq!(
        f(&effort["objective"]),
        f(&tuned["tracking_objective"]) + 0.002 * f(&tuned["rms_torque"])
    );
    let bounded = tune_ok(
        &args(&["--objective", "torque-bound", "--torque-bound", "20"]),
        &dir.path().join("bounded"),
    );
    assert_eq!(bounded["objective_definition"]["torque_bound"], 20.0);
    assert!(peak(&bounded) < peak(&paper));
}

/// `mecanum simulate` of `SHORT` with the given weights and K_p: its summary's objective.
fn simulate_objective(dir: &Path, name: &str, q: &[f64], r: &[f64], kp: f64) -> f64 {
    let text = SHORT.replace(
        "feedforward = false\n",
        &format!(
            "feedforward = false\nq = {q:?}\nr = {r:?}\nkinematic_gain = [{kp:?}, {kp:?}, {kp:?}]\n"
        ),
    );
    let scenario = write_scenario(dir, &format!("{name}.toml"), &text);
    let out = dir.join(name);
    let output = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(["simulate", path_str(&scenario), "--out", path_str(&out)])
        .output()
        .expect("the binary runs");
    assert!(output.status.success(), "{}", stderr(&output));
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("valid JSON");
    summary["objective"].as_f64().expect("a number")
}

#[test]
fn tuned_kinematic_gain_is_reported_in_bounds_and_beats_the_default() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write_scenario(dir.path(), "rest.toml", SHORT);
    let best = tune_ok(
        &[
            path_str(&scenario),
            "--tune-kinematic-gain",
            "--ants",
            "10",
            "--iterations",
            "8",
        ],
        &dir.path().join("out"),
    );
    let kp = best["kinematic_gain"].as_f64().expect("K_p is reported");
    assert!((0.5..=20.0).contains(&kp), "{kp}");
    assert_eq!(best["parameters"][8], "kp");
    assert_eq!(best["bounds"]["lower"][8], 0.5);
    assert_eq!(best["bounds"]["upper"][8], 20.0);
    let list = |key: &str| -> Vec<f64> {
        serde_json::from_value(best[key].clone()).expect("a list of numbers")
    };
    let (q, r) = (list("q"), list("r"));
    // The tuned Q, R, K_p simulated on their own give the reported objective, bit for bit;
    // the same Q, R with the default K_p = 5 do no better.
    let tuned = simulate_objective(dir.path(), "tuned", &q, &r, kp);
    assert_eq!(best["objective"].as_f64(), Some(tuned));
    let default_gain = simulate_objective(dir.path(), "five", &q, &r, 5.0);
    assert!(tuned <= default_gain, "K_p {kp}: {tuned} > {default_gain}");
    // Without the flag: eight parameters, K_p null.
    let off = tune_ok(
        &[path_str(&scenario), "--ants", "2", "--iterations", "1"],
        &dir.path().join("off"),
    );
    assert!(off["kinematic_gain"].is_null());
    assert_eq!(off["parameters"].as_array().map(Vec::len), Some(8));
}

#[test]
fn bad_new_options_exit_2_naming_the_option() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write_scenario(dir.path(), "rest.toml", SHORT);
    let out = dir.path().join("out");
    let (s, o) = (path_str(&scenario), path_str(&out));
    let fails = |extra: &[&str], needles: &[&str]| {
        let mut args = vec![s, "--out", o, "--ants", "2", "--iterations", "1"];
        args.extend_from_slice(extra);
        assert_fails(&args, &out, 2, needles);
    };
    fails(
        &["--objective", "speed"],
        &["--objective", "speed", "paper, effort, torque-bound"],
    );
    fails(
        &["--effort-weight", "0.1"],
        &["--effort-weight", "only used with --objective effort"],
    );
    fails(
        &["--objective", "effort", "--effort-weight=-1"],
        &["--effort-weight", "-1", ">= 0"],
    );
    fails(
        &["--objective", "effort", "--effort-weight", "nan"],
        &["--effort-weight", "nan"],
    );
    fails(
        &["--objective", "torque-bound"],
        &[
            "--objective torque-bound",
            "requires --torque-bound B, the peak wheel torque in N m above",
        ],
    );
    fails(
        &["--objective", "torque-bound", "--torque-bound", "0"],
        &["--torque-bound", "0", "> 0"],
    );
    fails(
        &["--objective", "effort", "--torque-bound", "2"],
        &["--torque-bound", "only used with --objective torque-bound"],
    );
    fails(&["--horizon", "0"], &["--horizon", "> 0"]);
    fails(&["--horizon", "inf"], &["--horizon", "inf"]);
    fails(
        &["--horizon", "2"],
        &[
            "--horizon 2",
            "no longer than simulation.duration = 1 s",
            "rest.toml",
        ],
    );
    fails(
        &["--horizon", "0.001"],
        &["--horizon 0.001", "simulation.step = 0.002", "rest.toml"],
    );
    fails(&["--tune-kinematic-gain=yes"], &["--tune-kinematic-gain"]);
}

/// `SHORT` with comments on the keys `--write-scenarios` replaces and on others.
const COMMENTED: &str = "# A short run from rest.\nname = \"rest\"\n[robot]\n\
preset = \"paper\"   # the paper's robot\n[trajectory]\n\
[controller]\nq = [1.0, 1.0, 1.0, 1.0]   # diag(Q), to be tuned\nfeedforward = false   # the paper's law\n\
[simulation]\nduration = 1.0\nstep = 0.002\nsettling_time = 0.5\n";

#[test]
fn tuned_scenarios_keep_comments_and_run_to_the_tuned_objective() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let scenario = write_scenario(dir.path(), "rest.toml", COMMENTED);
    let (out, tuned_dir) = (dir.path().join("out"), dir.path().join("tuned"));
    let best = tune_ok(
        &[
            path_str(&scenario),
            "--tune-kinematic-gain",
            "--ants",
            "6",
            "--iterations",
            "3",
            "--write-scenarios",
            path_str(&tuned_dir),
        ],
        &out,
    );
    let text = fs::read_to_string(tuned_dir.join("rest.toml")).expect("the tuned scenario");
    for kept in [
        "# A short run from rest.",
        "preset = \"paper\"   # the paper's robot",
        "# diag(Q), to be tuned",
        "feedforward = false   # the paper's law",
    ] {
        assert!(text.contains(kept), "{kept:?} lost from:\n{text}");
    }
    // The weights as written: simulated, they give best.json's objective bit for bit.
    let tuned = mecanum::scenario::Scenario::from_toml_str(&text, "rest.toml", Path::new(""))
        .expect("the tuned scenario reads");
    let settings = tuned.hybrid_lqr().expect("hybrid LQR");
    let list = |key: &str| -> Vec<f64> {
        serde_json::from_value(best[key].clone()).expect("a list of numbers")
    };
    assert_eq!(settings.q.to_vec(), list("q"));
    assert_eq!(settings.r.to_vec(), list("r"));
    let kp = best["kinematic_gain"].as_f64().expect("K_p tuned");
    assert_eq!(settings.kinematic_gain, [kp; 3]);
    let simulated = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(["simulate", path_str(&tuned_dir.join("rest.toml")), "--out"])
        .arg(dir.path().join("sim"))
        .output()
        .expect("the binary runs");
    assert!(simulated.status.success(), "{}", stderr(&simulated));
    let summary: serde_json::Value = serde_json::from_str(
        &fs::read_to_string(dir.path().join("sim/summary.json")).expect("summary"),
    )
    .expect("valid JSON");
    assert_eq!(summary["objective"].as_f64(), best["objective"].as_f64());
    // `mecanum design` takes it as any scenario.
    let designed = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(["design", path_str(&tuned_dir.join("rest.toml")), "--out"])
        .arg(dir.path().join("gains.json"))
        .output()
        .expect("the binary runs");
    assert!(designed.status.success(), "{}", stderr(&designed));
}

#[test]
fn tuned_scenarios_in_out_join_its_set_and_keep_their_trajectory_file() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenarios");
    let scenarios = dir.path().join("scenarios");
    fs::create_dir(&scenarios).expect("scenario directory");
    fs::copy(
        fixtures.join("waypoints.csv"),
        scenarios.join("waypoints.csv"),
    )
    .expect("copy");
    let scenario = scenarios.join("waypoints.toml");
    fs::copy(fixtures.join("waypoints.toml"), &scenario).expect("copy");
    let out = dir.path().join("out");
    tune_ok(
        &[
            path_str(&scenario),
            "--ants",
            "2",
            "--iterations",
            "1",
            "--horizon",
            "0.5",
            "--write-scenarios",
            path_str(&out),
        ],
        &out,
    );
    let manifest = fs::read_to_string(out.join(".mecanum-tune.files")).expect("manifest");
    for name in ["best.json", "history.csv", "waypoints.toml"] {
        assert!(
            manifest.contains(name),
            "{name} not in the set:\n{manifest}"
        );
    }
    // The relative `file = "waypoints.csv"` names the copy the scenario read, so the tuned
    // file simulates from its own directory.
    let text = fs::read_to_string(out.join("waypoints.toml")).expect("tuned scenario");
    let absolute = fs::canonicalize(scenarios.join("waypoints.csv")).expect("csv");
    assert!(
        text.contains(&format!("file = {:?}", absolute.display().to_string())),
        "{text}"
    );
    let simulated = Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .args(["design", path_str(&out.join("waypoints.toml")), "--out"])
        .arg(dir.path().join("gains.json"))
        .output()
        .expect("the binary runs");
    assert!(simulated.status.success(), "{}", stderr(&simulated));
}

#[test]
fn tuned_scenario_names_that_are_no_file_names_or_twice_exit_2() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let first = write_scenario(dir.path(), "a.toml", SHORT);
    let second = write_scenario(dir.path(), "b.toml", SHORT);
    let slashed = write_scenario(
        dir.path(),
        "c.toml",
        &SHORT.replace("name = \"rest\"", "name = \"../up\""),
    );
    let tuned = dir.path().join("tuned");
    let out = dir.path().join("out");
    let cases: [(&[&str], &str); 2] = [
        (
            &[path_str(&first), path_str(&second)],
            "are both named \"rest\"",
        ),
        (&[path_str(&slashed)], "key `name` = \"../up\""),
    ];
    for (scenarios, needle) in cases {
        let mut args = scenarios.to_vec();
        args.extend(["--write-scenarios", path_str(&tuned), "--ants", "2"]);
        args.extend(["--out", path_str(&out)]);
        assert_fails(&args, &out, 2, &["--write-scenarios", needle]);
        assert!(!tuned.join("rest.toml").exists());
    }
}
