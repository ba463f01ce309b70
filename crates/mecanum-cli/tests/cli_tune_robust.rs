//! `mecanum tune --robust` end to end: best.json with its `robust` and `holdout` keys and the
//! printed hold-out line, byte-identical files for one and two threads, and exit status 2
//! naming the option for every refusal of docs/interfaces.md (nothing written).

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

/// 0.5 s of the paper's circle from rest at a 2 ms step.
const SHORT: &str = "name = \"rest\"\n[robot]\npreset = \"paper\"\n[trajectory]\n\
[controller]\nfeedforward = false\n\
[simulation]\nduration = 0.5\nstep = 0.002\nsettling_time = 0.25\n";

/// Two configurations: the second is the family (±20 %, ±1.5 N m), 6 robots.
const STUDY: &str = "seed = 4\nruns = 6\n\
[[configuration]]\nname = \"nominal\"\n\
[[configuration]]\nname = \"spread\"\nparameters = 0.2\ntorque_limit = 1.5\n";

fn tune(args: &[&str], threads: usize) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mecanum"))
        .arg("tune")
        .args(args)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .expect("the binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn files(dir: &Path) -> (String, String) {
    let s = |p: std::path::PathBuf| p.to_str().expect("UTF-8 paths").to_owned();
    let scenario = dir.join("rest.toml");
    let study = dir.join("family.toml");
    fs::write(&scenario, SHORT).expect("write scenario");
    fs::write(&study, STUDY).expect("write study");
    (s(scenario), s(study))
}

#[test]
fn robust_tuning_writes_its_keys_and_the_same_bytes_for_any_thread_count() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let (scenario, study) = files(dir.path());
    let run = |threads: usize| {
        let out = dir.path().join(format!("out-{threads}"));
        let output = tune(
            &[
                &scenario,
                "--robust",
                &study,
                "--robust-configuration",
                "spread",
                "--method",
                "random",
                "--ants",
                "4",
                "--iterations",
                "2",
                "--out",
                out.to_str().expect("UTF-8"),
            ],
            threads,
        );
        assert!(output.status.success(), "{}", text(&output.stderr));
        (
            fs::read_to_string(out.join("best.json")).expect("best.json"),
            text(&output.stdout),
        )
    };
    let (one, line) = run(1);
    let (two, _) = run(2);
    assert_eq!(one, two);
    let best: serde_json::Value = serde_json::from_str(&one).expect("JSON");
    assert_eq!(best["robust"]["configuration"], "spread");
    assert_eq!(best["robust"]["statistic"], "cvar90");
    assert_eq!(best["robust"]["samples"], 6);
    assert_eq!(best["robust"]["seed"], 4);
    assert_eq!(best["holdout"]["robots"], 256);
    let robust = best["holdout"]["robust"]["statistic"]
        .as_f64()
        .expect("a number");
    let nominal = best["holdout"]["nominal"]["statistic"]
        .as_f64()
        .expect("a number");
    assert!(robust.is_finite() && nominal.is_finite());
    // The printed line gives both hold-out statistics, as best.json does.
    assert!(
        line.contains("robust over configuration `spread` (6 robots, cvar90)"),
        "{line}"
    );
    assert!(
        line.contains(&format!("robust weights {robust:.6e}")),
        "{line}"
    );
    assert!(line.contains(&format!("{nominal:.6e}")), "{line}");
}

#[test]
fn refusals_exit_2_naming_the_option() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let (scenario, study) = files(dir.path());
    let out = dir.path().join("out");
    let out = out.to_str().expect("UTF-8");
    let cases: [(&[&str], &str); 6] = [
        (&["--robust", &study], "--robust-configuration (not given)"),
        (
            &["--robust", &study, "--robust-configuration", "sprad"],
            "--robust-configuration sprad: expected the name of a [[configuration]]",
        ),
        (
            &[
                "--robust",
                &study,
                "--robust-configuration",
                "spread",
                "--robust-samples",
                "0",
            ],
            "--robust-samples 0: expected a number of robots >= 1",
        ),
        (
            &["--robust", &study, "--robust-statistic", "median"],
            "[possible values: mean, cvar90, worst]",
        ),
        (&["--robust-samples", "4"], "--robust"),
        (
            &[
                "--robust",
                "missing.toml",
                "--robust-configuration",
                "spread",
            ],
            "missing.toml",
        ),
    ];
    for (args, message) in cases {
        let mut all = vec![
            scenario.as_str(),
            "--ants",
            "2",
            "--iterations",
            "1",
            "--out",
            out,
        ];
        all.extend_from_slice(args);
        let output = tune(&all, 1);
        let stderr = text(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(!Path::new(out).join("best.json").exists(), "{args:?}");
    }
}

/// A scenario with `[sensors]` is refused before the search (the family's robots run on the
/// true state), exit 2 naming the file and the table.
#[test]
fn a_scenario_with_sensors_is_refused_naming_the_table() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let (_, study) = files(dir.path());
    let sensed = dir.path().join("sensed.toml");
    fs::write(
        &sensed,
        format!(
            "{}control_period = 0.004\n[sensors]\nencoder_counts = 4096\n",
            SHORT.replace("name = \"rest\"", "name = \"sensed\"")
        ),
    )
    .expect("write scenario");
    let out = dir.path().join("out");
    let output = tune(
        &[
            sensed.to_str().expect("UTF-8"),
            "--robust",
            &study,
            "--robust-configuration",
            "spread",
            "--ants",
            "2",
            "--iterations",
            "1",
            "--out",
            out.to_str().expect("UTF-8"),
        ],
        1,
    );
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("sensed.toml: table `[sensors]` with --robust"),
        "{stderr}"
    );
    assert!(!out.join("best.json").exists());
}
